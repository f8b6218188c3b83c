//! The whole loading curve in the engines (issue 15): our co-rotational
//! Marshall curve of the paper's specimen in 10 increments to the Marshall
//! end point 3.8 mm, and the same network loaded along the same increments
//! in LAMMPS (displace, minimise; shrink-wrapped box) and YADE (move, relax),
//! each increment with the springs our step used:
//!
//! ```text
//!   increment k:  bond_coeff K_e = k_e(t_k)/2, r0_e = L0_e(t_k)   (changed bonds only)
//!                 displace_atoms top −Δu ; minimize          →  F_top(k) vs ours
//! ```
//!
//! * rate-independent elements (`marshall.modulus: table2`, secant): a large-
//!   displacement elastic network — LAMMPS to 1e-9 at every increment, YADE to 1e-6;
//! * the gap-dependent secant curve with a 50 µm film (each element's own
//!   k(t): the engines get new bond stiffnesses per increment) — LAMMPS to
//!   1e-9 (10 increments), YADE (its Python loop sets each bond's kn) to
//!   1e-6 (4 increments here, 10 in the bench);
//! * the hereditary curve (each element a spring κ E_incr with rest length
//!   L0 − a_n/E_incr within a step) — LAMMPS to 1e-9.
//!
//! The engines re-solve each increment's equilibrium with our springs; the
//! viscoelastic update of those springs is ours alone (tests/marshall_closed_form.rs).
#![allow(missing_docs, reason = "test file")]

mod common;

use asphalt_dem::crosscheck::{self, compare_curve, curve_check, run_lammps_curve, run_yade_curve};
use asphalt_dem::scenario::Scenario;
use std::time::Duration;

const POINTS: usize = 10;
const U_MM: f64 = 3.8;
/// YADE's damped relaxation slows with the stiffest element (a 10 µm gap):
/// about 30 s per increment of the gap-dependent curve, so CI runs 4 of them
/// (`cargo bench --bench crosscheck -- --curve` runs 10).
const YADE_GAP_POINTS: usize = 4;

fn dir(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("asphalt-dem-curve-{name}-{}", std::process::id()))
}

fn scenario(sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| (*s).to_owned()).collect();
    Scenario::from_yaml("test", "", &sets).unwrap()
}

/// Our curve in `points` increments and the engine's, compared at every increment.
fn check(engine: &str, name: &str, sets: &[&str], points: usize) {
    let cc = curve_check(&scenario(sets), points, U_MM).unwrap();
    let d = dir(&format!("{engine}-{name}"));
    let (e, tol) = if engine == "lammps" {
        let e = run_lammps_curve(&cc, &d, 1, Duration::from_secs(900)).unwrap();
        (e, crosscheck::LAMMPS_CURVE_TOL)
    } else {
        let e = run_yade_curve(&cc, &d, Duration::from_secs(1800)).unwrap();
        (e, crosscheck::YADE_CURVE_TOL)
    };
    let c = compare_curve(engine, name, &cc, &e, tol);
    for r in &c.rows {
        eprintln!(
            "{engine} {name}: u {:.2} mm: ours {:.12e} N, engine {:.12e} N, rel {:.1e}",
            r[0], r[1], r[2], r[3]
        );
    }
    eprintln!(
        "{engine} {name}: worst rel F {:.2e}, rel u (last) {:.2e}, converged {}",
        c.worst_rel_force, c.rel_displacement, c.converged
    );
    assert!(
        c.converged,
        "{engine} did not meet its own tolerance at every increment"
    );
    assert!(c.pass, "{c:?}");
    std::fs::remove_dir_all(&d).unwrap();
}

fn lammps_case(name: &str, sets: &[&str]) {
    check("lammps", name, sets, POINTS);
}

#[test]
fn lammps_elastic_curve_to_the_marshall_end_point() {
    if !common::engine_available("lmp", "lammps") {
        return;
    }
    lammps_case(
        "elastic",
        &["marshall.modulus=table2", "marshall.formulation=secant"],
    );
}

#[test]
fn lammps_gap_dependent_secant_curve() {
    if !common::engine_available("lmp", "lammps") {
        return;
    }
    lammps_case(
        "gap-secant",
        &[
            "network.stiffness=gap_dependent",
            "film.thickness_um=50",
            "marshall.formulation=secant",
        ],
    );
}

#[test]
fn lammps_hereditary_curve() {
    if !common::engine_available("lmp", "lammps") {
        return;
    }
    lammps_case("hereditary", &["marshall.formulation=hereditary"]);
}

fn yade_case(name: &str, sets: &[&str], points: usize) {
    check("yade", name, sets, points);
}

#[test]
fn yade_elastic_curve_to_the_marshall_end_point() {
    if !common::engine_available("yade", "yade") {
        return;
    }
    yade_case(
        "elastic",
        &["marshall.modulus=table2", "marshall.formulation=secant"],
        POINTS,
    );
}

#[test]
fn yade_gap_dependent_secant_curve() {
    if !common::engine_available("yade", "yade") {
        return;
    }
    yade_case(
        "gap-secant",
        &[
            "network.stiffness=gap_dependent",
            "film.thickness_um=50",
            "marshall.formulation=secant",
        ],
        YADE_GAP_POINTS,
    );
}
