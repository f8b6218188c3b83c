//! Energy balance of the time-dependent elements with failure (issue 14,
//! item 6; an extension beyond the paper).
//!
//! Reference: a generalised Maxwell element (eqn 1 in its relaxation form,
//! E(t) = E∞ + Σ E_m e^(−t/τ_m), every E_m > 0) stores
//! U = κ [½ E∞ ε² + Σ h_m²/(2 E_m)] (h_m = E_m (ε − ε_v,m), the arm's stress)
//! and its dashpots dissipate Σ κ h_m²/(E_m τ_m) per unit time; with the
//! strain linear in each step (the recursive update's assumption) both are
//! exact per step (`solver::viscoelastic`, unit tests to 1e-12).
//!
//! ```text
//!   head  ──►  W = ∫ F dh  (the curve's trapezoids + late work)
//!              = U (Σ s κ U_ve)  +  V (dashpots, Σ s κ D_ve)
//!                + D (events: Σ Δs κ [U_ve + ½ f_ve Δε] at the step's start)
//! ```
//!
//! Parameters: the 200-particle specimen (`common::small_failure_sets`),
//! brittle, `readings.prony_form: relaxation` (the printed form has negative
//! arm moduli and forms no balance), to 3.8 mm; small strain and
//! co-rotational (ε = L − L0), bands, no stone contacts.
//!
//! Tolerance, measured 2026-12-24 on the release binary: without events
//! (σ_t = 1 GPa) |W − U − V − D|/W = 5.6e-5 / 2.5e-5 / 1.0e-5 / 3.9e-6 at
//! 95 / 190 / 380 / 760 steps (the trapezoids on a force that is not linear
//! within a step); with 187 events (σ_t = 0.05 MPa) 6.6e-2 / 6.3e-2 / 4.1e-2
//! / 2.4e-2 / 1.6e-2 at 95 … 1520 steps (and 3.8e-3 at 12 160): an event
//! found at a step's end redistributes its load within one step, which the
//! arms with τ_m near Δt feel and the trapezoids do not resolve, so the
//! balance converges, more slowly than the step. Co-rotational, measured the
//! same day: 6.1e-5 / 2.7e-5 / 1.1e-5 / 4.0e-6 without events, with 142
//! events 6.8e-2 / 6.6e-2 / 4.4e-2 / 2.5e-2 at 95 … 760 steps. Asserted: <
//! 5e-5 at 190 steps and a fall by > 4 from 95 to 380 without events (both
//! paths); with them a fall by > 3 from 190 to 1520 steps and < 0.02 at 1520
//! (small strain), by > 2 from 190 to 760 and < 0.03 at 760 (co-rotational).
mod common;

use asphalt_dem::pipeline::simulate;
use asphalt_dem::scenario::Scenario;

fn balance(geometry: &str, strength: &str, steps: usize) -> (f64, usize) {
    let sets = common::small_failure_sets(&[
        "readings.prony_form=relaxation",
        "failure.max_displacement_mm=3.8",
        &format!("marshall.geometry={geometry}"),
        &format!("failure.tensile_strength_pa={strength}"),
        &format!("marshall.steps={steps}"),
    ]);
    let o = simulate(&Scenario::from_yaml("test", "", &sets).unwrap()).unwrap();
    let f = o.summary.failure.unwrap();
    assert!(f.stored_j.unwrap() > 0.0 && f.viscous_j.unwrap() > 0.0);
    (
        f.energy_balance.expect("positive Prony arms: a balance"),
        f.events,
    )
}

#[test]
fn viscoelastic_energy_balance_without_events_converges_with_the_step() {
    for geometry in ["small_strain", "corotational"] {
        let (b95, e) = balance(geometry, "1e9", 95);
        assert_eq!(e, 0);
        let (b190, _) = balance(geometry, "1e9", 190);
        let (b380, _) = balance(geometry, "1e9", 380);
        eprintln!(
            "{geometry}, no events: {b95:.3e} / {b190:.3e} / {b380:.3e} at 95 / 190 / 380 steps"
        );
        assert!(b190 < 5e-5, "{geometry}: {b190}");
        assert!(b95 / b380 > 4.0, "{geometry}: {b95} → {b380}");
    }
}

#[test]
fn viscoelastic_energy_balance_with_events_converges_with_the_step() {
    let (b190, e190) = balance("small_strain", "0.05e6", 190);
    let (b1520, e1520) = balance("small_strain", "0.05e6", 1520);
    eprintln!("{e190} / {e1520} events: {b190:.3e} at 190 steps, {b1520:.3e} at 1520");
    assert!(e190 > 100 && e1520 > 100);
    assert!(b1520 < 0.02, "{b1520}");
    assert!(b190 / b1520 > 3.0, "{b190} → {b1520}");
    let (c190, _) = balance("corotational", "0.05e6", 190);
    let (c760, e760) = balance("corotational", "0.05e6", 760);
    eprintln!("corotational, {e760} events: {c190:.3e} at 190 steps, {c760:.3e} at 760");
    assert!(e760 > 100);
    assert!(c760 < 0.03, "{c760}");
    assert!(c190 / c760 > 2.0, "{c190} → {c760}");
}

#[test]
fn the_printed_prony_form_forms_no_balance() {
    let sets = common::small_failure_sets(&["failure.max_displacement_mm=3.8"]);
    let o = simulate(&Scenario::from_yaml("test", "", &sets).unwrap()).unwrap();
    let f = o.summary.failure.unwrap();
    assert!(f.energy_balance.is_none() && f.viscous_j.is_none() && f.stored_j.is_none());
}
