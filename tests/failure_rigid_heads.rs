//! Element failure under the rigid curved heads (issue 14, an extension
//! beyond the paper; `marshall.boundary: rigid_heads` with `failure.law`).
//!
//! Sketch (a section across the specimen's axis):
//!
//! ```text
//!        ╭───── upper head, radius R, moves down at the loading rate ─────╮
//!      ·  ·  ·   particles enter the head's tie set when their gap closes,
//!    ·  ·  ·  ·  leave it when the head would pull them (re-solved until the
//!      ·  ·  ·   set settles), in every solve of an event cascade too
//!        ╰───── lower head, fixed ─────────────────────────────────────────╯
//! ```
//!
//! With unilateral heads the driven set can change inside a step, so the
//! events are found at the steps' ends (docs/model.md, Failure) and each
//! re-solve of a cascade settles the heads' contact set again.
//!
//! Parameters: a 200-particle specimen (50 × 30 mm, 950 elements, Prony at
//! 60 °C as the canonical scenario), heads of radius 25 mm (the specimen's),
//! ±60°, three seated particles each, 100 steps to 2 mm, brittle or
//! linear_softening at the section's defaults (σ_t = 0.5 MPa, G_f = 300 J/m²,
//! 10 teeth), no stone contact (but in the test that turns them on).
//! Measured (2026-12-21): no slip, brittle: peak 0.187115 kN at 0.400 mm,
//! 271 events; frictionless: 0.132738 kN at 2.360 mm, 17 events.
mod common;

use asphalt_dem::marshall::Outcome;
use asphalt_dem::pipeline::simulate;
use asphalt_dem::scenario::Scenario;

const SMALL: [&str; 11] = [
    "specimen.particles=200",
    "specimen.diameter_mm=50",
    "specimen.height_mm=30",
    "network.target_elements=950",
    "marshall.boundary=rigid_heads",
    "marshall.head_radius_mm=25",
    "marshall.seat_contacts=3",
    "marshall.max_displacement_mm=2",
    "marshall.steps=100",
    "marshall.stage2_window_mm=[0.5,1.5]",
    "failure.stone_contact=false",
];

fn run(extra: &[&str]) -> Outcome {
    let sets: Vec<String> = SMALL.iter().chain(extra).map(|s| (*s).to_owned()).collect();
    simulate(&Scenario::load(None, &sets).unwrap()).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn rigid_heads_fail_with_a_peak_a_drop_and_the_marshall_values() {
    // Whether the force falls below failure.stop_fraction of the peak by
    // failure.max_displacement_mm (10 mm). Not with rough heads and the
    // softening law: the heads take up ever more particles (16 + 16 tied at
    // 10 mm, a fifth of the diameter; 3 + 3 at the start) and the force
    // rises to the end (1.170 kN at 10 mm, measured) — flagged as no drop,
    // the peak a lower bound (docs/limitations.md).
    for (contact, law, drop) in [
        ("no_slip", "brittle", true),
        ("no_slip", "linear_softening", false),
        ("frictionless", "brittle", true),
        ("frictionless", "linear_softening", true),
    ] {
        let o = run(&[
            &format!("marshall.head_contact={contact}"),
            &format!("failure.law={law}"),
        ]);
        let case = format!("{contact}, {law}");
        let f = o.summary.failure.as_ref().unwrap();
        assert!(f.stability_kn.is_finite() && f.stability_kn > 0.0, "{case}");
        assert!(f.flow_mm.is_finite() && f.flow_mm > 0.0, "{case}");
        assert!(f.quotient_kn_per_mm.is_finite(), "{case}");
        assert!(f.broken_elements > 0 && f.events > 0, "{case}");
        assert_eq!(f.post_peak_drop, drop, "{case}: {}", f.end_reason);
        if drop {
            assert!(
                f.end_over_peak < 0.3,
                "{case}: end/peak {}",
                f.end_over_peak
            );
        } else {
            assert_eq!(f.end_reason, "failure.max_displacement_mm", "{case}");
            assert!((f.end_displacement_mm - 10.0).abs() < 1e-9, "{case}");
        }
        // The peak is the largest force of the curve: these curves do not
        // rise above it again after a drop (`summary::peak_of`).
        let top = o.curve.f_top.iter().fold(0.0_f64, |m, f| m.max(*f));
        assert!(rel(f.peak_force_kn, top * 1e-3) < 1e-12, "{case}");
        assert_eq!(f.max_after_drop_kn, None, "{case}");
        // Each head carries what the other does (no slip: every tied dof
        // is a reaction; frictionless heads are left out, their early
        // force-free steps compare round-off).
        if contact == "no_slip" {
            assert!(o.summary.head_force_mismatch < 1e-9, "{case}");
        }
    }
}

#[test]
fn without_breaking_the_rigid_heads_curve_is_unchanged() {
    // σ_t at the top of its range: no element breaks, so the failure
    // bookkeeping (event search, damage factors 1, its solves) must give
    // the linear rigid-heads curve step for step.
    let linear = run(&[]);
    let strong = run(&["failure.law=brittle", "failure.tensile_strength_pa=1e10"]);
    assert_eq!(strong.summary.failure.as_ref().unwrap().events, 0);
    let n = linear.curve.f_top.len();
    assert!(strong.curve.f_top.len() >= n);
    for k in 1..n {
        let (a, b) = (strong.curve.f_top[k], linear.curve.f_top[k]);
        assert!(rel(a, b) < 1e-12, "step {k}: {a} vs {b}");
        assert_eq!(
            strong.curve.contacts[k], linear.curve.contacts[k],
            "step {k}"
        );
    }
}

#[test]
fn direct_and_iterative_solves_agree_with_rigid_heads() {
    // Measured: peaks equal to 2.8e-16 (no slip) and 3.5e-15 (frictionless),
    // the same 271 / 17 events.
    for contact in ["no_slip", "frictionless"] {
        let solve = |kind: &str| {
            run(&[
                "failure.law=brittle",
                &format!("marshall.head_contact={contact}"),
                &format!("solver.kind={kind}"),
            ])
        };
        let (d, i) = (solve("direct"), solve("iterative"));
        assert_eq!(d.summary.solver.kind, "direct");
        assert_eq!(i.summary.solver.kind, "iterative");
        let (fd, fi) = (
            d.summary.failure.as_ref().unwrap(),
            i.summary.failure.as_ref().unwrap(),
        );
        assert!(rel(fi.peak_force_kn, fd.peak_force_kn) < 1e-9, "{contact}");
        assert_eq!(
            common::event_elements(&d.curve),
            common::event_elements(&i.curve),
            "{contact}: the events"
        );
    }
}

#[test]
fn the_peak_does_not_move_with_the_step() {
    // Events at the steps' ends: the peak could move with the step.
    // Measured (no slip, brittle): 50 / 100 / 200 / 400 steps to 2 mm give
    // 0.187115344978165 kN at 0.400 mm each (differences ≤ 1.4e-15: the
    // peak sits on a grid point common to all four, just before a cascade,
    // with the same 34 elements broken; the force at a head position
    // depends, to round-off, only on which elements have broken). Asserted: 1e-12 against
    // 400 steps. This specimen's peak does not test convergence; the
    // canonical one's moves with the step (tests/failure_marshall.rs).
    let peak = |n: usize| {
        run(&["failure.law=brittle", &format!("marshall.steps={n}")])
            .summary
            .failure
            .unwrap()
    };
    let fine = peak(400);
    for n in [50, 100, 200] {
        let f = peak(n);
        assert!(
            rel(f.peak_force_kn, fine.peak_force_kn) < 1e-12,
            "{n} steps: {} vs {}",
            f.peak_force_kn,
            fine.peak_force_kn
        );
        assert!((f.flow_mm - fine.flow_mm).abs() < 1e-9, "{n} steps");
    }
}

#[test]
fn stone_contacts_with_rigid_heads_keep_the_particles_apart() {
    // The heads' tie set and the stone contacts settle together: for each
    // tie set the contacts' damped passes (docs/model.md, "Stone contact"),
    // then the ties again (refused until 2026-12-25: the undamped rule
    // cycled, on the canonical specimen in step 142 of 190 after 400
    // passes). Measured 2026-12-25, brittle: no slip 0.20816 kN at 0.26 mm,
    // 227 events, overlap at the end 2.9e-4 mm against 1.45 mm without
    // contacts; frictionless 0.13967 kN at 2.54 mm, 41 events, 3.2e-5 mm.
    for slip in ["no_slip", "frictionless"] {
        let head = format!("marshall.head_contact={slip}");
        let without = run(&["failure.law=brittle", &head]);
        let with = run(&["failure.law=brittle", &head, "failure.stone_contact=true"]);
        let (f0, f1) = (
            without.summary.failure.as_ref().unwrap(),
            with.summary.failure.as_ref().unwrap(),
        );
        eprintln!(
            "{slip}: peak {:.5} / {:.5} kN, overlap at the end {:.3e} / {:.3e} mm",
            f0.peak_force_kn, f1.peak_force_kn, f0.overlap_at_end_mm, f1.overlap_at_end_mm
        );
        assert!(f1.post_peak_drop, "{slip}");
        assert!(
            f1.max_stone_overlap_mm < 1e-3,
            "{slip}: {}",
            f1.max_stone_overlap_mm
        );
        assert!(
            f1.overlap_at_end_mm < 1e-3,
            "{slip}: {}",
            f1.overlap_at_end_mm
        );
        let tr = with.curve.failure.as_ref().unwrap();
        assert!(tr.stones.iter().any(|&n| n > 0), "{slip}: contacts engaged");
        assert!(f1.peak_force_kn.is_finite() && f1.peak_force_kn > 0.0);
    }
}

#[test]
fn energy_balance_with_rigid_heads_converges_with_the_step() {
    // W (the upper head's work: trapezoids to each step's state before its
    // events and its ties' snaps, the lower head fixed) against U (Σ f²/(2 k s) of the
    // elements) plus D (U's drop at the events' fixed head displacement,
    // and at the ties' snaps). A tie leaves when the head pulls its
    // particle, found at a solve's end, so the particle snaps off with the
    // pull it has reached: that releases ½ P² C (C the compliance it
    // sees), at the same head displacement, dissipated as an event's
    // energy is. On the canonical specimen a cluster whose bonds have all
    // broken (residual stiffness 1e-6 k) is held by the lower head until
    // 6.86 mm; its snap off (P = 0.037 N, C ≈ 19 m/N) released 0.0135 J,
    // 1.58e-3 of W, which the balance missed when formed without the snaps
    // (1.58e-3 / 1.56e-3 at 190 / 380 steps, with a temporary switch, not
    // kept). Entries before a snap are no snap (the head has moved onto
    // those particles): an O(Δh²) term of the work. The curve must reach
    // past 6.86 mm for the no-slip run to hold that snap.
    // Measured 2026-12-25 (canonical specimen, `marshall.modulus: table2`,
    // brittle, to 10 mm): no slip 1.16e-6 / 2.60e-7 / 7.7e-8 at 190 / 380
    // / 760 steps; frictionless 2.10e-6 / 5.80e-7 / 1.58e-7.
    // Tolerance: < 5e-6 at 190 steps, and doubling the steps cuts it by > 3.
    let balance = |slip: &str, steps: usize| {
        let sc = Scenario::load(
            None,
            &[
                "failure.law=brittle".to_owned(),
                "marshall.boundary=rigid_heads".to_owned(),
                "marshall.modulus=table2".to_owned(),
                format!("marshall.head_contact={slip}"),
                format!("marshall.steps={steps}"),
            ],
        )
        .unwrap();
        let o = simulate(&sc).unwrap();
        let f = o.summary.failure.unwrap();
        assert!(f.dissipated_j.unwrap() > 0.0 && f.stored_j.unwrap() > 0.0);
        if slip == "no_slip" {
            assert!(f.end_displacement_mm > 6.9, "{}", f.end_displacement_mm);
        }
        f.energy_balance
            .expect("rate-independent elements: a balance with rigid heads too")
    };
    for slip in ["no_slip", "frictionless"] {
        let (coarse, fine) = (balance(slip, 190), balance(slip, 380));
        eprintln!(
            "{slip}: |W − U − D|/W = {coarse:.3e} at 190 steps, {fine:.3e} at 380 (ratio {:.2})",
            coarse / fine
        );
        assert!(coarse < 5e-6, "{slip}: {coarse}");
        assert!(coarse / fine > 3.0, "{slip}: {coarse} → {fine}");
    }
}
