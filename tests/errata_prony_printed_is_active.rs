//! Errata E-PRONY, the energy side: eqn (1) as printed, E(t) = E0 (1 − Σ α e^(−t/τ)),
//! with Table 1 rises from E(0) = 0.598 MPa to E0 = 46 MPa. A material with such a
//! relaxation modulus is not passive: over a closed strain cycle from rest it gives
//! back more work than it took, so no split of the work into a stored and a dissipated
//! part, both non-negative, exists for it — the energy balance W = U + D of the failure
//! runs cannot be formed for the printed form (docs/limitations.md), not for want of code.
//!
//! The cycle (strain ε of one element, per unit κ):
//!
//! ```text
//!   ε ┤   ┌──────────────┐
//!     │   │   hold T     │
//!   0 ┼───┘              └────────►  t
//!      jump up          jump down
//! ```
//!
//! Closed form for jumps (no time in them): the jump up takes ½ E(0) ε²; holding takes
//! nothing (dε = 0); the jump down, from σ = E(T) ε, takes ½ E(0) ε² − E(T) ε². In all
//! W = (E(0) − E(T)) ε², which a passive material keeps ≥ 0 for every T: E(T) ≤ E(0).
//! The printed form has E(T) > E(0) for every T > 0, the relaxation form E(T) < E(0).
//!
//! Parameters: Table 1 at its reference temperature (a_T = 1), factor 1, ε = 1e-3,
//! jumps as ramps of 1e-9 s (τ_min = 0.113 s) in 100 steps, holds of T = 0.01 … 100 s
//! in 1000 steps. The work is the recursive update's own (`History::step_work`, exact
//! for a strain linear within a step); tolerance 1e-6 relative to the closed form (measured
//! 2026-12-24: at most 6.1e-8, at T = 0.01 s, where the ramps' 1e-9 s is not quite a jump).

use asphalt_dem::material::{Prony, PronyForm};
use asphalt_dem::solver::viscoelastic::{History, Relaxation};

/// ∮ σ dε/κ over ramp up (to `eps` in `t_ramp`), hold `hold`, ramp down, from rest.
fn cycle_work(rel: &Relaxation, eps: f64, t_ramp: f64, hold: f64) -> f64 {
    let mut h = History::new(rel.terms.len());
    let mut w = 0.0;
    let mut go = |h: &mut History, dt: f64, to: f64| {
        w += h.step_work(rel, dt, to);
        h.step(rel, &rel.decay(dt), to);
    };
    let n_ramp = 100;
    for k in 1..=n_ramp {
        go(
            &mut h,
            t_ramp / n_ramp as f64,
            eps * k as f64 / n_ramp as f64,
        );
    }
    let n_hold = 1000;
    for _ in 0..n_hold {
        go(&mut h, hold / n_hold as f64, eps);
    }
    for k in (0..n_ramp).rev() {
        go(
            &mut h,
            t_ramp / n_ramp as f64,
            eps * k as f64 / n_ramp as f64,
        );
    }
    w
}

#[test]
fn the_printed_form_gives_back_more_work_than_it_took_over_a_closed_cycle() {
    let p = Prony::table1();
    let eps = 1e-3;
    for form in [PronyForm::Printed, PronyForm::Relaxation] {
        let rel = Relaxation::from_prony(&p, form, 1.0, 1.0);
        for hold in [0.01, 0.1, 1.0, 10.0, 100.0] {
            let w = cycle_work(&rel, eps, 1e-9, hold);
            let closed = (rel.at(0.0) - rel.at(hold)) * eps * eps;
            assert!(
                ((w - closed) / closed).abs() < 1e-6,
                "{form:?}, T = {hold} s: {w} against {closed}"
            );
            match form {
                // Negative: the element delivers work over the cycle (active).
                PronyForm::Printed => assert!(w < 0.0, "T = {hold}: {w}"),
                // Positive: it absorbs work (passive, dissipative).
                PronyForm::Relaxation => assert!(w > 0.0, "T = {hold}: {w}"),
            }
        }
    }
    // The arms behind it: the printed form's are negative springs, E_m = −E0 α_m.
    let printed = Relaxation::from_prony(&p, PronyForm::Printed, 1.0, 1.0);
    assert!(printed.terms.iter().all(|&(e, _)| e < 0.0));
    assert!(!printed.has_branch_energies());
    assert!(Relaxation::from_prony(&p, PronyForm::Relaxation, 1.0, 1.0).has_branch_energies());
}
