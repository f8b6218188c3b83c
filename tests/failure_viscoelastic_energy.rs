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
//!   head  ──►  W = ∫ F dh  (the curve's trapezoids + late work: to each
//!                           step's trial state, before its events)
//!              = U (Σ s κ U_ve)  +  V (dashpots, Σ s κ D_ve)
//!                + D (events: Σ κ [s₀ (U₀ + W_trial) − s₁ (U₀ + W₁)])
//! ```
//!
//! Parameters: the 200-particle specimen (`common::small_failure_sets`),
//! brittle, `readings.prony_form: relaxation` (the printed form has negative
//! arm moduli and forms no balance), to 3.8 mm; small strain and
//! co-rotational (ε = L − L0), bands, no stone contacts.
//!
//! Tolerance, measured 2026-12-24 on the release binary, |W − U − V − D|/W
//! at 95 / 190 / 380 / 760 steps:
//! * 60 °C without events (σ_t = 1 GPa): 5.6e-5 / 2.5e-5 / 1.0e-5 / 3.9e-6
//!   (co-rotational 6.1e-5 / 2.7e-5 / 1.1e-5 / 4.0e-6): the trapezoids on a
//!   force not linear within a step;
//! * 0 °C with ≈ 300 events: 3.9e-5 / 1.0e-5 / 2.5e-6 / 6.3e-7 (co-rotational
//!   1.3e-4 / 3.6e-5 / 9.1e-6 / 1.6e-6): second order, events and all;
//! * 60 °C with 187 events (σ_t = 0.05 MPa): 2.7e-2 / 3.6e-2 / 2.9e-2 /
//!   1.8e-2, 1.1e-2 at 1520 steps and 2.8e-3 at 12 160: there the arms with
//!   τ_m below Δt carry, after an event's load moved within one step, a
//!   stress that relaxes within a fraction of the next step, which its two
//!   end points do not resolve.
//!
//! Asserted: without events < 5e-5 at 190 steps and a fall by > 4 from 95
//! to 380 (both paths); at 0 °C a fall by > 8 from 95 to 380 and < 2e-5 at
//! 380 (both paths); at 60 °C with events < 0.02 at 1520 steps and a fall
//! by > 2.5 from 190 (small strain).
mod common;

use asphalt_dem::pipeline::simulate;
use asphalt_dem::scenario::Scenario;

fn balance(geometry: &str, strength: &str, steps: usize) -> (f64, usize) {
    balance_at(geometry, "60", strength, steps)
}

fn balance_at(geometry: &str, celsius: &str, strength: &str, steps: usize) -> (f64, usize) {
    let sets = common::small_failure_sets(&[
        &format!("matrix.temperature_c={celsius}"),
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
    for geometry in ["small_strain", "corotational"] {
        let (b95, e95) = balance_at(geometry, "0", "0.5e6", 95);
        let (b380, e380) = balance_at(geometry, "0", "0.5e6", 380);
        eprintln!(
            "{geometry}, 0 °C, {e95} / {e380} events: {b95:.3e} at 95 steps, {b380:.3e} at 380"
        );
        assert!(e95 > 200 && e380 > 200);
        assert!(b380 < 2e-5, "{geometry}: {b380}");
        assert!(b95 / b380 > 8.0, "{geometry}: {b95} → {b380}");
    }
    let (b190, e190) = balance("small_strain", "0.05e6", 190);
    let (b1520, e1520) = balance("small_strain", "0.05e6", 1520);
    eprintln!("60 °C, {e190} / {e1520} events: {b190:.3e} at 190 steps, {b1520:.3e} at 1520");
    assert!(e190 > 100 && e1520 > 100);
    assert!(b1520 < 0.02, "{b1520}");
    assert!(b190 / b1520 > 2.5, "{b190} → {b1520}");
}

#[test]
fn the_printed_prony_form_forms_no_balance() {
    let sets = common::small_failure_sets(&["failure.max_displacement_mm=3.8"]);
    let o = simulate(&Scenario::from_yaml("test", "", &sets).unwrap()).unwrap();
    let f = o.summary.failure.unwrap();
    assert!(f.energy_balance.is_none() && f.viscous_j.is_none() && f.stored_j.is_none());
}
