//! Stone-on-stone contacts on the small-strain path (issue 14 items 2 and 6,
//! an extension beyond the paper): the unilateral contact set of a solve is
//! the minimiser of the convex energy of elements and contacts (½ k_s min(g, 0)²
//! each), found by a damped active-set Newton (docs/model.md, "Stone contact");
//! so no closed pair is left unengaged in an accepted state, the set settles
//! where the undamped rule cycled, the energy balance W = U + D is formed with
//! the contacts' energy in U, the search finds the pairs that close without
//! a margin, and the `its` strips take the contacts too.
//!
//! ```text
//!   ○○○  bonds fail ──▶  ○ ○ ○   surfaces meet (g = gap − films < 0):
//!   ○○○                  ○○ ○    a spring k_s (particle modulus) engages,
//!                                 U += ½ k_s g²; it leaves when g > 0
//! ```
//!
//! Parameters: the 200-particle specimen of `common::small_failure_sets`
//! (50 × 30 mm, 950 elements, 5 mm bands, brittle, σ_t = 0.5 MPa) with
//! `failure.stone_contact: true`; rate-independent elements
//! (`marshall.modulus: table2`) where an energy balance is formed.
mod common;

use asphalt_dem::marshall::Outcome;
use asphalt_dem::pipeline::{simulate, simulate_its};
use asphalt_dem::scenario::Scenario;

fn specimen(extra: &[&str]) -> Scenario {
    let sets = common::small_failure_sets(extra);
    Scenario::from_yaml("test", "", &sets).unwrap()
}

fn failure(o: &Outcome) -> &asphalt_dem::marshall::summary::FailureSummary {
    o.summary.failure.as_ref().unwrap()
}

#[test]
fn energy_balance_with_stone_contacts_converges_with_the_step() {
    // The work W of the head (trapezoids to each step's state before its
    // events) against U (elements' Σ f²/(2 k s) and engaged contacts'
    // ½ k_s g²) plus D (U's drop at the events' fixed head displacement).
    // A contact engaging or leaving inside a step is a kink of the
    // response, so the trapezoids' error is of second order in the step;
    // the events are found at the steps' ends (the late work counts the
    // work to the state before them). Measured 2026-12-25, to 1 mm:
    // |W − U − D|/W = 3.38e-5 / 8.23e-6 / 2.15e-6 at 100 / 200 / 400
    // steps (ratios 4.1, 3.8), peak 0.2283 kN, largest overlap of any
    // candidate 3.8e-4 mm. (The rule before, which kept a pair it had
    // released in a solve released to its end, stayed at 2.7e-4–3.1e-4 at
    // every step and let pairs overlap by 0.016 mm: their energy appeared
    // at a later solve from no work.)
    // Tolerance: < 2e-5 at 200 steps, halving the step cuts it by > 3,
    // overlap < 1e-3 mm.
    let balance = |steps: &str| {
        let o = simulate(&specimen(&[
            "marshall.modulus=table2",
            "failure.stone_contact=true",
            "failure.max_displacement_mm=1",
            "marshall.max_displacement_mm=1",
            "marshall.stage2_window_mm=[0.1, 0.5]",
            &format!("marshall.steps={steps}"),
        ]))
        .unwrap();
        let f = failure(&o);
        assert!(f.dissipated_j.unwrap() > 0.0 && f.stored_j.unwrap() > 0.0);
        assert!(f.max_stone_overlap_mm < 1e-3, "{}", f.max_stone_overlap_mm);
        let tr = o.curve.failure.as_ref().unwrap();
        assert!(tr.stones.iter().any(|&n| n > 0), "contacts engaged");
        f.energy_balance
            .expect("rate-independent with bands: a balance")
    };
    let (coarse, fine) = (balance("100"), balance("200"));
    eprintln!(
        "|W − U − D|/W = {coarse:.3e} at 100 steps, {fine:.3e} at 200 (ratio {:.2})",
        coarse / fine
    );
    assert!(fine < 2e-5, "{fine}");
    assert!(coarse / fine > 3.0, "{coarse} → {fine}");
}

#[test]
fn the_contact_set_settles_to_the_displacement_limit() {
    // 95 steps to 10 mm (0.105 mm a step, table2, brittle): the undamped
    // rule either cycled (400 passes: "the specimen has come apart") or,
    // keeping released pairs released, let them overlap by up to 9.9 mm;
    // with the energy descent every step settles. Measured 2026-12-25: the
    // curve reaches failure.max_displacement_mm, 502 events, overlap at
    // the end 0.41 mm (under 141 kN: the small-strain contacts do not let
    // particles slide round each other, so the skeleton jams and the
    // force rises — docs/limitations.md), |W − U − D|/W = 2.4e-4.
    let o = simulate(&specimen(&[
        "marshall.modulus=table2",
        "failure.stone_contact=true",
        "marshall.steps=95",
    ]))
    .unwrap();
    let f = failure(&o);
    eprintln!(
        "end {} at {} mm, events {}, overlap {:.3e} mm, balance {:?}",
        f.end_reason, f.end_displacement_mm, f.events, f.overlap_at_end_mm, f.energy_balance
    );
    assert_eq!(f.end_reason, "failure.max_displacement_mm");
    assert!((f.end_displacement_mm - 10.0).abs() < 1e-9);
    assert!(f.overlap_at_end_mm < 0.5, "{}", f.overlap_at_end_mm);
    assert!(f.energy_balance.unwrap() < 1e-3);
}

#[test]
fn contacts_are_found_without_a_margin() {
    // failure.contact_margin_mm: 0 starts with no candidates (no pair
    // touches): the search after each solve finds the pairs that close, so
    // the run is the default margin's. Measured 2026-12-25 (the first
    // test's case, 100 steps): 49 events either way, peak 0.226196290193 kN
    // to 4e-14, 194 contacts engaged at the end, balance 3.376e-5 both.
    let run = |margin: &str| {
        simulate(&specimen(&[
            "marshall.modulus=table2",
            "failure.stone_contact=true",
            &format!("failure.contact_margin_mm={margin}"),
            "failure.max_displacement_mm=1",
            "marshall.max_displacement_mm=1",
            "marshall.stage2_window_mm=[0.1, 0.5]",
            "marshall.steps=100",
        ]))
        .unwrap()
    };
    let (none, wide) = (run("0"), run("0.5"));
    let (f0, f1) = (failure(&none), failure(&wide));
    assert_eq!(f0.events, f1.events);
    assert_eq!(f0.stone_contacts, f1.stone_contacts);
    assert!(f0.stone_contacts[0] > 0, "contacts engaged");
    assert!(
        ((f0.peak_force_kn - f1.peak_force_kn) / f1.peak_force_kn).abs() < 1e-9,
        "{} vs {}",
        f0.peak_force_kn,
        f1.peak_force_kn
    );
}

#[test]
fn its_strips_take_stone_contacts() {
    // The `its` strips drive a fixed set of nodes, as the bands do, so the
    // same contact solve holds there (refused before 2026-12-25: the
    // undamped rule let pairs overlap by up to 91 mm). Measured 2026-12-25,
    // the printed Prony modulus at 15 °C: without contacts P = 0.2248 kN and
    // 6.08 mm of overlap at the end; with them P = 0.1907 kN at 0.280 mm,
    // 1.5e-4 mm of overlap, a drop after the peak (2.3–2.7 s, release build).
    let its = |contacts: &str| {
        let (_, o) =
            simulate_its(&specimen(&[&format!("failure.stone_contact={contacts}")])).unwrap();
        o
    };
    let (without, with) = (its("false"), its("true"));
    let (f0, f1) = (failure(&without), failure(&with));
    eprintln!(
        "P {:.4} / {:.4} kN, overlap at the end {:.3e} / {:.3e} mm",
        f0.peak_force_kn, f1.peak_force_kn, f0.overlap_at_end_mm, f1.overlap_at_end_mm
    );
    assert!(f0.overlap_at_end_mm > 1.0, "{}", f0.overlap_at_end_mm);
    assert!(f1.overlap_at_end_mm < 1e-3, "{}", f1.overlap_at_end_mm);
    assert!(
        f1.max_stone_overlap_mm < 1e-3,
        "{}",
        f1.max_stone_overlap_mm
    );
    assert!(f1.post_peak_drop);
    let i = with.summary.its.as_ref().unwrap();
    assert!(i.its_mpa > 0.0 && i.its_mpa.is_finite());
}
