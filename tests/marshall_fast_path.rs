//! The fast paths of the Marshall solve against the general stepping
//! (src/marshall/run.rs, module doc).
//!
//! Reference: the correspondence principle of linear viscoelasticity — when
//! every element relaxes with the same shape E(t) and the driven nodes do not
//! change, the displacement field is the elastic one times the head
//! displacement, so one solve gives the whole curve. Sketch:
//!
//! ```text
//!   run          : K_κ û = 0 (free dofs), F_n = F̂ · H_n      1 solve
//!   run_stepping : E_incr K_κ Δu_n = −(history forces)      190 solves
//! ```
//!
//! Parameters: the default specimen (1012 nodes, 4812 elements), the
//! canonical scenario (hereditary, bands, 190 steps) and its secant and
//! gap-dependent variants. Tolerance: 1e-10 relative on every force and on
//! the final displacement field (both are exact up to rounding).
//!
//! Also here: the co-rotational hereditary path tends to the small-strain one
//! as the displacement goes to zero (difference O(u/L)).
use asphalt_dem::marshall::{self, run};
use asphalt_dem::pipeline;
use asphalt_dem::scenario::Scenario;
use asphalt_dem::solver::SolverKind;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn compare(sc: &Scenario, what: &str) {
    let (_, built) = asphalt_dem::pipeline::specimen_and_network(sc).unwrap();
    let fast = pipeline::simulate_path(sc, built.clone(), Some(run::run)).unwrap();
    let step = pipeline::simulate_path(sc, built, Some(run::run_stepping)).unwrap();
    let (a, b) = (&fast.curve, &step.curve);
    assert_eq!(a.u, b.u);
    let worst = a
        .f_top
        .iter()
        .zip(&b.f_top)
        .skip(1)
        .map(|(x, y)| rel(*x, *y))
        .fold(0.0, f64::max);
    let fmax = b.f_top.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let umax = b
        .displacement
        .iter()
        .flatten()
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    let worst_u = a
        .displacement
        .iter()
        .flatten()
        .zip(b.displacement.iter().flatten())
        .map(|(x, y)| (x - y).abs() / umax)
        .fold(0.0, f64::max);
    eprintln!(
        "{what}: F(3.8) {} kN, worst force {worst:.2e}, displacement {worst_u:.2e}",
        fast.summary.force_at_3_8mm_kn.unwrap_or(f64::NAN)
    );
    assert!(worst < 1e-10, "{what}: force {worst:e} (F max {fmax})");
    assert!(worst_u < 1e-10, "{what}: displacement {worst_u:e}");
}

#[test]
fn hereditary_fast_path_equals_stepping() {
    compare(&Scenario::canonical(), "hereditary");
}

#[test]
fn secant_fast_paths_equal_stepping() {
    let mut sc = Scenario::canonical();
    sc.marshall.formulation = marshall::Formulation::Secant;
    compare(&sc, "secant, uniform");
    sc.network.stiffness = asphalt_dem::network::StiffnessRule::GapDependent;
    compare(&sc, "secant, gap dependent");
}

#[test]
fn corotational_hereditary_tends_to_small_strain() {
    let mut sc = Scenario::canonical();
    let (_, built) = asphalt_dem::pipeline::specimen_and_network(&sc).unwrap();
    let mut last = f64::INFINITY;
    for max_u in [0.38, 0.038] {
        sc.marshall.max_displacement_mm = max_u;
        sc.marshall.stage2_window_mm = [0.0, max_u];
        sc.marshall.steps = 19;
        sc.marshall.geometry = marshall::Geometry::SmallStrain;
        let small = pipeline::simulate_on(&sc, built.clone()).unwrap().curve;
        sc.marshall.geometry = marshall::Geometry::Corotational;
        let co = pipeline::simulate_on(&sc, built.clone()).unwrap().curve;
        let d = rel(*co.f_top.last().unwrap(), *small.f_top.last().unwrap());
        eprintln!("u = {max_u} mm: co-rotational vs small strain {d:.3e}");
        // O(u/L): L ≈ 9.3 mm mean element length.
        assert!(d < 2.0 * max_u / 7.1, "{d}");
        assert!(d < last);
        last = d;
    }
}

#[test]
fn corotational_secant_equilibrium_does_not_depend_on_the_step() {
    // Secant elements are elastic, so the co-rotational state at 3.8 mm is
    // one equilibrium whatever the path: one step of 3.8 mm (whose first
    // Newton iterates meet an indefinite consistent tangent — in the
    // factorisation, or in conjugate gradients with the iterative solver —
    // and go on with the tensile geometric part; solver::corotational)
    // against 19 steps.
    let mut sc = Scenario::canonical();
    let (_, built) = asphalt_dem::pipeline::specimen_and_network(&sc).unwrap();
    sc.marshall.geometry = marshall::Geometry::Corotational;
    sc.marshall.formulation = marshall::Formulation::Secant;
    sc.marshall.stage2_window_mm = [0.0, 3.8];
    let mut f = Vec::new();
    for (steps, kind) in [
        (19, SolverKind::Direct),
        (1, SolverKind::Direct),
        (1, SolverKind::Iterative),
    ] {
        sc.marshall.steps = steps;
        sc.solver.kind = kind;
        let c = pipeline::simulate_on(&sc, built.clone()).unwrap().curve;
        f.push(*c.f_top.last().unwrap());
    }
    eprintln!(
        "F(3.8 mm): 19 steps {} N, 1 step {} N (iterative {} N)",
        f[0], f[1], f[2]
    );
    assert!(rel(f[1], f[0]) < 1e-9, "{f:?}");
    assert!(rel(f[2], f[0]) < 1e-9, "{f:?}");
}
