//! The network solver against closed forms (requirement: 1e-10 relative).
//!
//! * one bar, both ends driven (no free unknowns): f = k (n·Δu), head force
//!   k u n_z² for an inclined bar;
//! * a regular cubic lattice of N_c columns and N_l layers (bar length a,
//!   stiffness k), lateral dofs on rollers (a purely axial cubic lattice is a
//!   mechanism, so it is constrained): F = N_c k u / (N_l − 1);
//! * viscoelastic (hereditary) elements at a constant head speed r: the
//!   closed form F(t) = κ_eq r [E∞ t + Σ E_m τ_m (1 − e^(−t/τ_m))] for the
//!   lattice and for a chain of two different elements in series
//!   (κ_eq = κ1 κ2/(κ1 + κ2)); the secant form gives κ E(t) u(t).
//!
//! Each case runs through every solution path that applies: the small-strain
//! fast path (`run`), the general small-strain stepping (`run_stepping`) and
//! the co-rotational Newton stepping (`run_corotational`, exact for bars that
//! stay on their axis; hereditary via the shifted rest length).
use asphalt_dem::marshall::Formulation;
use asphalt_dem::marshall::MarshallError;
use asphalt_dem::marshall::loading::Heads;
use asphalt_dem::marshall::run::{Curve, Problem, run, run_corotational, run_stepping};

type Path = fn(&Problem) -> Result<Curve, MarshallError>;

/// The three solution paths: the small-strain fast path, the general
/// small-strain stepping and the co-rotational Newton stepping.
const PATHS: [(&str, Path); 3] = [
    ("run", run),
    ("run_stepping", run_stepping),
    ("run_corotational", run_corotational),
];
use asphalt_dem::network::{Element, Network};
use asphalt_dem::solver::viscoelastic::Relaxation;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// The simple cubic lattice of the cross-check (vertical and horizontal bars),
/// as a network, its heads and the lateral dofs held on rollers.
fn lattice(nc_side: usize, nl: usize, a: f64) -> (Network, Heads, Vec<usize>) {
    let (case, _) = asphalt_dem::crosscheck::cubic_columns_case(nc_side, nl, a, 1.0, 0.0);
    let rollers: Vec<usize> = case
        .rollers
        .iter()
        .flat_map(|&i| [3 * i as usize, 3 * i as usize + 1])
        .collect();
    let heads = Heads {
        top: case.top,
        bottom: case.bottom,
    };
    (case.network, heads, rollers)
}

fn elastic(k: f64) -> Relaxation {
    Relaxation {
        e_inf: k,
        terms: vec![],
    }
}

#[test]
fn single_inclined_bar() {
    let nodes = vec![[0.0, 0.0, 0.0], [0.3, 0.1, 0.7]];
    let radii = vec![0.1, 0.1];
    let net = Network {
        elements: vec![Element::new(0, 1, &nodes, &radii, 1.0)],
        nodes,
        radii,
    };
    let heads = Heads {
        top: vec![1],
        bottom: vec![0],
    };
    let k = 7.15e4;
    let p = Problem {
        network: &net,
        heads: &heads,
        k_of_eb: &|_, eb| Ok(eb),
        relaxation: elastic(k),
        formulation: Formulation::Hereditary,
        rate: 1e-3,
        max_u: 1e-3,
        steps: 10,
        contact: None,
        failure: None,
        extra_fixed: vec![],
        solver: Default::default(),
    };
    // Small strain only: the co-rotational bar turns as it shortens.
    for (name, path) in &PATHS[..2] {
        let c = path(&p).unwrap();
        let nz2 = 0.49 / (0.09 + 0.01 + 0.49);
        for (u, f) in c.u.iter().zip(&c.f_top).skip(1) {
            assert!(
                rel(*f, k * u * nz2) < 1e-10,
                "{name}: {f} vs {}",
                k * u * nz2
            );
        }
    }
}

#[test]
fn cubic_lattice_columns_in_series() {
    let (net, heads, rollers) = lattice(4, 6, 7.1e-3);
    let k = 7.15e4;
    for formulation in [Formulation::Hereditary, Formulation::Secant] {
        let p = Problem {
            network: &net,
            heads: &heads,
            k_of_eb: &|_, eb| Ok(eb),
            relaxation: elastic(k),
            formulation,
            rate: 50.8e-3 / 60.0,
            max_u: 3.8e-3,
            steps: 19,
            contact: None,
            failure: None,
            extra_fixed: rollers.clone(),
            solver: Default::default(),
        };
        for (name, path) in PATHS {
            let c = path(&p).unwrap();
            for (u, f) in c.u.iter().zip(&c.f_top).skip(1) {
                let exact = 16.0 * k * u / 5.0;
                assert!(
                    rel(*f, exact) < 1e-10,
                    "{name} {formulation:?}: {f} vs {exact}"
                );
            }
            for (a, b) in c.f_top.iter().zip(&c.f_bottom).skip(1) {
                assert!(rel(*a, *b) < 1e-10);
            }
        }
    }
}

#[test]
fn viscoelastic_lattice_matches_the_closed_form_ramp_response() {
    let (net, heads, rollers) = lattice(3, 4, 7.1e-3);
    // Table 1 shape at 20 °C (a_T = 1) so the terms matter over the ramp.
    let r = Relaxation {
        e_inf: 0.6e6,
        terms: vec![(41.6e6, 0.113), (3.8e6, 2.96)],
    };
    let kappa = 1.7e-2; // N/m per Pa
    let rate = 50.8e-3 / 60.0;
    let p = Problem {
        network: &net,
        heads: &heads,
        k_of_eb: &|_, eb| Ok(kappa * eb),
        relaxation: r.clone(),
        formulation: Formulation::Hereditary,
        rate,
        max_u: 3.8e-3,
        steps: 400,
        contact: None,
        failure: None,
        extra_fixed: rollers,
        solver: Default::default(),
    };
    for (name, path) in PATHS {
        let c = path(&p).unwrap();
        for (t, f) in c.t.iter().zip(&c.f_top).skip(1) {
            // 9 columns, 3 bars each in series: strain rate per bar = rate / 3 (per metre of elongation).
            let exact = 9.0 * kappa * r.constant_rate_response(rate / 3.0, *t);
            assert!(rel(*f, exact) < 1e-10, "{name} t = {t}: {f} vs {exact}");
        }
    }
}

#[test]
fn two_element_chain_and_secant_form() {
    let nodes = vec![[0.0, 0.0, 0.0], [0.0, 0.0, 0.01], [0.0, 0.0, 0.03]];
    let radii = vec![0.004; 3];
    let els = vec![
        Element::new(0, 1, &nodes, &radii, 1.0),
        Element::new(1, 2, &nodes, &radii, 1.0),
    ];
    let net = Network {
        nodes,
        radii,
        elements: els,
    };
    let heads = Heads {
        top: vec![2],
        bottom: vec![0],
    };
    let r = Relaxation {
        e_inf: 1e6,
        terms: vec![(5e6, 0.2), (2e6, 1.5)],
    };
    let (k1, k2) = (2e-2, 5e-2);
    let kofe = |e: usize, eb: f64| Ok(if e == 0 { k1 * eb } else { k2 * eb });
    let rate = 1e-3;
    let rollers = vec![3, 4];
    let mk = |f| Problem {
        network: &net,
        heads: &heads,
        k_of_eb: &kofe,
        relaxation: r.clone(),
        formulation: f,
        rate,
        max_u: 3e-3,
        steps: 300,
        contact: None,
        failure: None,
        extra_fixed: rollers.clone(),
        solver: Default::default(),
    };
    let keq = k1 * k2 / (k1 + k2);
    for (name, path) in PATHS {
        let c = path(&mk(Formulation::Hereditary)).unwrap();
        for (t, f) in c.t.iter().zip(&c.f_top).skip(1) {
            let exact = keq * r.constant_rate_response(rate, *t);
            assert!(rel(*f, exact) < 1e-10, "{name}: {f} vs {exact}");
        }
        let c = path(&mk(Formulation::Secant)).unwrap();
        for ((t, u), f) in c.t.iter().zip(&c.u).zip(&c.f_top).skip(1) {
            assert!(rel(*f, keq * r.at(*t) * u) < 1e-10, "{name}");
        }
    }
}
