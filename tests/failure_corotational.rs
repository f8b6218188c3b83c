//! Element failure on the co-rotational path (issue 14 item 1: damage
//! f = (1 − ω) f on every path), an extension beyond the paper.
//!
//! ```text
//!   chain (series)                    specimen, tiny strengths
//!     ● held                          small strain  ─┐ same events, same
//!     |  k, f_t = 10 N × w_e                         ├ order, same points;
//!     ●  rollers                      co-rotational ─┘ peak within 2 u_p/L̄
//!     |
//!     ● driven down
//! ```
//!
//! * a straight chain pulled along its axis has no geometric nonlinearity:
//!   the co-rotational peak is the weakest element's strength (1e-9) and only
//!   it breaks, as on the small-strain path (tests/failure_closed_form.rs);
//! * in the small-displacement limit the co-rotational path is the
//!   small-strain one: on a 200-particle specimen whose elements fail below
//!   1 µm of head travel both break the same first 10 elements in the same
//!   order at the same curve points, and their peaks differ by less than 2 u_p/L̄
//!   (u_p the flow, L̄ the mean element length: the size of the geometric
//!   terms the small-strain path leaves out);
//! * at the paper's strengths the same specimen runs to the post-peak stop
//!   (compressed bars next to broken ones make the consistent tangent
//!   indefinite on larger specimens; the solve goes on with the tensile
//!   geometric part only: tests/marshall_fast_path.rs), with the direct and
//!   the iterative solver alike (same events, stability to 1e-6);
//! * stone-on-stone contacts with the gap of the current positions: a
//!   three-particle chain closed along its axis follows the series/parallel
//!   closed form (1e-9); on the 200-particle specimen they keep the
//!   particles apart to the post-peak stop (largest overlap < 1e-3 mm);
//! * a Newton solve that runs out of iterations is an error, never a result;
//!   the curve cross-check (elastic springs in the engines) refuses failure.
#![allow(
    clippy::cast_possible_truncation,
    reason = "node ids of a few nodes as u32"
)]
mod common;

use asphalt_dem::failure::{Failure, FailureConfig, Law};
use asphalt_dem::marshall::Formulation;
use asphalt_dem::marshall::run::{Problem, run_corotational};
use asphalt_dem::network::Element;
use asphalt_dem::pipeline;
use asphalt_dem::scenario::Scenario;
use asphalt_dem::solver::viscoelastic::Relaxation;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn peak(f: &[f64]) -> (usize, f64) {
    f.iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap()
}

/// A rate-independent (E∞ = 1, no Prony terms) problem on bands: `to` is
/// (final head displacement m, steps), `fixed` the further held dofs.
fn elastic_problem<'a>(
    net: &'a asphalt_dem::network::Network,
    heads: &'a asphalt_dem::marshall::loading::Heads,
    k_of: &'a dyn Fn(usize, f64) -> Result<f64, asphalt_dem::marshall::MarshallError>,
    failure: &'a Failure,
    to: (f64, usize),
    fixed: Vec<usize>,
) -> Problem<'a> {
    Problem {
        network: net,
        heads,
        k_of_eb: k_of,
        relaxation: Relaxation {
            e_inf: 1.0,
            terms: vec![],
        },
        formulation: Formulation::Hereditary,
        rate: 1e-3,
        max_u: to.0,
        steps: to.1,
        contact: None,
        failure: Some(failure),
        extra_fixed: fixed,
        solver: Default::default(),
    }
}

#[test]
fn corotational_brittle_chain_peaks_at_its_weakest_element() {
    // 8 vertical bars of 5 mm, k = 1e4 N/m, A = 1e-5 m², σ_t = 1 MPa:
    // f_t = 10 N × w; the weakest (w = 0.9, element 1) breaks at
    // u = 8 × 0.9 mm = 7.2 mm, a step end of 100 steps to 10 mm.
    let w = [1.3, 0.9, 1.7, 0.95, 1.1, 0.91, 1.25, 1.05];
    let n = w.len();
    let (net, heads, rollers) = common::bar_chain(n, 5e-3);
    let failure = Failure {
        config: FailureConfig {
            law: Law::Brittle,
            tensile_strength_pa: 1e6,
            residual_fraction: 1e-9,
            stone_contact: false,
            ..FailureConfig::default()
        },
        area: vec![1e-5; n],
        scatter: w.to_vec(),
        stone_modulus: 0.0,
        films: 0.0,
    };
    let k_of = |_e: usize, eb: f64| Ok(eb * 1e4);
    let p = elastic_problem(&net, &heads, &k_of, &failure, (10e-3, 100), rollers);
    let c = run_corotational(&p).unwrap();
    let (kp, fp) = peak(&c.f_top);
    assert!(rel(fp, 9.0) < 1e-9, "peak {fp} N");
    assert!(rel(c.u[kp], 7.2e-3) < 1e-9, "at {} m", c.u[kp]);
    let tr = c.failure.as_ref().unwrap();
    assert_eq!(tr.events.len(), 1, "one element breaks: {:?}", tr.events);
    assert_eq!(tr.events[0].element, 1);
    assert!(*c.f_top.last().unwrap() < 1e-6 * fp);
}

/// (element, curve point) of each event.
fn events(o: &asphalt_dem::marshall::Outcome) -> Vec<(u32, u32)> {
    let tr = o.curve.failure.as_ref().unwrap();
    tr.events.iter().map(|e| (e.element, e.point)).collect()
}

fn specimen(extra: &[&str]) -> Scenario {
    let sets = common::small_failure_sets(extra);
    Scenario::from_yaml("test", "", &sets).unwrap()
}

#[test]
fn corotational_failure_is_the_small_strain_one_at_small_displacement() {
    // σ_t = 2 kPa with Weibull scatter (m = 4): the elements fail below
    // 1 µm; 400 steps of 25 nm to 10 µm.
    let tiny = [
        "failure.tensile_strength_pa=2000",
        "failure.strength_weibull_modulus=4",
        "marshall.max_displacement_mm=0.01",
        "marshall.steps=400",
        "marshall.stage2_window_mm=[0.002,0.008]",
    ];
    let small = pipeline::simulate(&specimen(&tiny)).unwrap();
    let mut with = tiny.to_vec();
    with.push("marshall.geometry=corotational");
    let co = pipeline::simulate(&specimen(&with)).unwrap();
    let (a, b) = (events(&small), events(&co));
    assert!(a.len() > 100, "{} events", a.len());
    assert_eq!(a[..10], b[..10], "the first ten events and their points");
    let (kp, fp) = peak(&small.curve.f_top);
    let (_, fc) = peak(&co.curve.f_top);
    let els = &small.built.network.elements;
    let mean_length = els.iter().map(|e| e.length).sum::<f64>() / els.len() as f64;
    let tol = 2.0 * small.curve.u[kp] / mean_length;
    eprintln!(
        "{} / {} events, the same first {}; peak {fp} N against {fc} N: {:.2e} (tolerance {tol:.2e})",
        a.len(),
        b.len(),
        a.iter().zip(&b).take_while(|(x, y)| x == y).count(),
        rel(fc, fp)
    );
    assert!(rel(fc, fp) < tol, "peaks {fp} and {fc} N");
}

#[test]
fn corotational_failure_runs_past_the_peak() {
    let o = pipeline::simulate(&specimen(&["marshall.geometry=corotational"])).unwrap();
    let f = o.summary.failure.as_ref().unwrap();
    eprintln!(
        "stability {} kN, flow {} mm, quotient {} kN/mm, {} events, end {}",
        f.stability_kn, f.flow_mm, f.quotient_kn_per_mm, f.events, f.end_reason
    );
    assert!(f.post_peak_drop, "{}", f.end_reason);
    for v in [f.stability_kn, f.flow_mm, f.quotient_kn_per_mm] {
        assert!(v.is_finite() && v > 0.0);
    }
    assert!(f.events > 0);
    // The same run with the iterative solver.
    let it = pipeline::simulate(&specimen(&[
        "marshall.geometry=corotational",
        "solver.kind=iterative",
    ]))
    .unwrap();
    let fi = it.summary.failure.as_ref().unwrap();
    assert_eq!(events(&o), events(&it), "the same events with both solvers");
    eprintln!(
        "iterative: stability {} kN ({:.1e} from direct)",
        fi.stability_kn,
        rel(fi.stability_kn, f.stability_kn)
    );
    assert!(rel(fi.stability_kn, f.stability_kn) < 1e-6);
}

#[test]
fn newton_out_of_iterations_is_an_error() {
    // One free node held by three bars to fixed nodes (a rigid corner),
    // started 0.3 m away from equilibrium: one iteration is not enough.
    let nodes = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.3, 0.3, 0.8],
    ];
    let radii = [0.1; 4];
    let elements: Vec<Element> = (0..3)
        .map(|i| Element::new(i, 3, &nodes, &radii, 1e4))
        .collect();
    let mut prescribed = vec![true; 12];
    prescribed[9..].iter_mut().for_each(|p| *p = false);
    let mut u0 = vec![0.0; 12];
    u0[9..].copy_from_slice(&[0.3, 0.3, 0.3]);
    let solve = |iterations: usize| {
        asphalt_dem::solver::corotational::solve(
            &nodes,
            &elements,
            &prescribed,
            &u0,
            1e-9,
            iterations,
            &Default::default(),
            &mut None,
        )
    };
    let e = solve(1).unwrap_err();
    assert!(
        matches!(
            e,
            asphalt_dem::solver::SolveError::NewtonNotConverged { iterations: 1, .. }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("Newton did not converge"), "{e}");
    let eq = solve(50).unwrap();
    assert!(eq.residual <= 1e-9 * asphalt_dem::solver::corotational::STALL_FLOOR);
}

#[test]
fn curve_crosscheck_refuses_failure() {
    let Err(e) = asphalt_dem::crosscheck::curve_check(&specimen(&[]), 5, 0.1) else {
        panic!("the curve cross-check must refuse failure");
    };
    assert!(e.is_input(), "{e}");
    assert!(e.to_string().contains("failure.law"), "{e}");
}

#[test]
fn corotational_stone_contact_engages_when_the_gap_closes() {
    // Three particles (r = 1 mm) on a vertical line: 0 held at z = 0, 1 on
    // rollers at 5 mm, 2 driven down from 7.1 mm (gap 1–2 of 0.1 mm; 0–1
    // is 3 mm apart). Bonds 0–1 and 1–2 of k = 1e4 N/m in series: 1–2
    // closes by u/2, so the surfaces meet at u* = 0.2 mm; then 1–2 is
    // k + k_s in parallel (k_s = E π r²/(2r), E = 30 GPa) in series with 0–1:
    //   F = k u / 2                                   (u ≤ u*),
    //   F = k u* / 2 + (u − u*) k (k + k_s)/(2k + k_s) (u > u*).
    // A fourth particle, held, sits level with 2 at 2.03 mm (gap 0.03 mm):
    // with a candidate margin of 0.05 mm the pair 2–3 is the only initial
    // candidate and only opens, and 1–2 joins the candidates by a search as
    // it comes within the margin (at u = 0.1 mm), inserted before 2–3.
    // Along the axis the co-rotational path has no geometric terms: 1e-9 at
    // every step (0.01 mm steps), compression breaks nothing.
    //
    //        ● 2 ● 3 (held)      ↓ 2 driven
    //        ● 1 (rollers)
    //        ● 0 (held)
    let nodes = vec![
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 5e-3],
        [0.0, 0.0, 7.1e-3],
        [2.03e-3, 0.0, 7.1e-3],
    ];
    let radii = vec![1e-3; 4];
    let net = asphalt_dem::network::Network {
        elements: vec![
            Element::new(0, 1, &nodes, &radii, 1.0),
            Element::new(1, 2, &nodes, &radii, 1.0),
        ],
        nodes,
        radii,
    };
    let heads = asphalt_dem::marshall::loading::Heads {
        top: vec![2],
        bottom: vec![0],
    };
    let e = 3e10;
    let failure = Failure {
        config: FailureConfig {
            law: Law::Brittle,
            tensile_strength_pa: 1e6,
            residual_fraction: 1e-9,
            stone_contact: true,
            contact_margin_mm: 0.05,
            max_displacement_mm: 0.4,
            ..FailureConfig::default()
        },
        area: vec![1e-5; 2],
        scatter: vec![1.0; 2],
        stone_modulus: e,
        films: 0.0,
    };
    let k = 1e4;
    let k_of = |_e: usize, eb: f64| Ok(eb * k);
    let p = elastic_problem(
        &net,
        &heads,
        &k_of,
        &failure,
        (0.4e-3, 40),
        vec![3, 4, 9, 10, 11],
    );
    let c = run_corotational(&p).unwrap();
    let k_s = e * std::f64::consts::PI * 1e-3 / 2.0;
    let u_star = 0.2e-3;
    for (u, f) in c.u.iter().zip(&c.f_top).skip(1) {
        let exact = if *u > u_star * (1.0 + 1e-9) {
            k * u_star / 2.0 + (u - u_star) * k * (k + k_s) / (2.0 * k + k_s)
        } else {
            k * u / 2.0
        };
        assert!(rel(*f, exact) < 1e-9, "u = {u}: {f} vs {exact}");
    }
    assert_eq!(c.u.len(), 41, "to 0.4 mm");
    let tr = c.failure.as_ref().unwrap();
    assert!(tr.events.is_empty(), "compression breaks nothing");
    assert_eq!(*tr.stones.last().unwrap(), 1);
    assert_eq!(tr.stones[20], 0, "not yet engaged at u*");
}

#[test]
fn corotational_stone_contacts_keep_the_particles_apart() {
    // The small specimen at the paper's strengths to the post-peak stop,
    // co-rotational (measured 2026-12-24): without stone contacts the
    // particles pass through each other (2.08 mm overlap at the end); with
    // them the largest overlap of any accepted state is 2.2e-4 mm and
    // 1.6e-4 mm at the end (the contacts' elastic indentation; the
    // small-strain path leaves 2.8 mm on this specimen, its normals being
    // the initial centre lines: docs/limitations.md), the curve still drops.
    let without = pipeline::simulate(&specimen(&["marshall.geometry=corotational"])).unwrap();
    let fw = without.summary.failure.as_ref().unwrap();
    assert!(fw.overlap_at_end_mm > 1.0, "{}", fw.overlap_at_end_mm);
    let with = pipeline::simulate(&specimen(&[
        "marshall.geometry=corotational",
        "failure.stone_contact=true",
    ]))
    .unwrap();
    let f = with.summary.failure.as_ref().unwrap();
    eprintln!(
        "stability {} kN, flow {} mm, {} events, overlap max {} mm, at the end {} mm",
        f.stability_kn, f.flow_mm, f.events, f.max_stone_overlap_mm, f.overlap_at_end_mm
    );
    assert!(f.post_peak_drop, "{}", f.end_reason);
    assert!(f.max_stone_overlap_mm < 1e-3, "{}", f.max_stone_overlap_mm);
    assert!(f.overlap_at_end_mm < 1e-3, "{}", f.overlap_at_end_mm);
    let tr = with.curve.failure.as_ref().unwrap();
    assert!(tr.stones.iter().any(|&n| n > 0), "contacts engaged");
    // The iterative solver (Newton corrections to 1e-8 with contacts): the
    // same events, stability to 1e-6 (measured 4.7e-13).
    let it = pipeline::simulate(&specimen(&[
        "marshall.geometry=corotational",
        "failure.stone_contact=true",
        "solver.kind=iterative",
    ]))
    .unwrap();
    assert_eq!(it.summary.solver.kind, "iterative");
    let fi = it.summary.failure.as_ref().unwrap();
    assert_eq!(
        events(&with),
        events(&it),
        "the same events with both solvers"
    );
    assert!(rel(fi.stability_kn, f.stability_kn) < 1e-6);
}

#[test]
fn corotational_energy_balance_converges_with_the_step() {
    // Rate-independent elements (marshall.modulus: table2) on the
    // co-rotational path, with and without stone contacts: the work W of the
    // head (trapezoids from each step's start to its state before the
    // events) against the elastic energy U of elements and engaged contacts
    // plus the release D of the events (U's drop at the fixed head
    // displacement). Between events the response is nonlinear (geometry,
    // contacts closing inside a step), so the trapezoids' error is of
    // second order in the step: measured 2026-12-24, |W − U − D|/W =
    // 1.18e-5 / 2.98e-6 / 7.47e-7 without contacts and 2.16e-4 / 5.16e-5 /
    // 1.32e-5 with them at 100 / 200 / 400 steps (ratios 3.9–4.2).
    // Tolerance: < 1e-4 at 200 steps, and halving the step cuts it by > 3.
    for contacts in ["false", "true"] {
        let balance = |steps: &str| {
            let o = pipeline::simulate(&specimen(&[
                "marshall.geometry=corotational",
                "marshall.modulus=table2",
                &format!("failure.stone_contact={contacts}"),
                &format!("marshall.steps={steps}"),
            ]))
            .unwrap();
            let f = o.summary.failure.unwrap();
            assert!(f.dissipated_j.unwrap() > 0.0 && f.stored_j.unwrap() > 0.0);
            f.energy_balance.expect("rate-independent: a balance")
        };
        let (coarse, fine) = (balance("100"), balance("200"));
        eprintln!(
            "contacts {contacts}: |W − U − D|/W = {coarse:.3e} at 100 steps, {fine:.3e} at 200 (ratio {:.2})",
            coarse / fine
        );
        assert!(fine < 1e-4, "contacts {contacts}: {fine}");
        assert!(
            coarse / fine > 3.0,
            "contacts {contacts}: {coarse} → {fine}"
        );
    }
    // Time-dependent elements (the default modulus): no balance is formed.
    let o = pipeline::simulate(&specimen(&["marshall.geometry=corotational"])).unwrap();
    let f = o.summary.failure.unwrap();
    assert!(f.energy_balance.is_none() && f.stored_j.is_none());
    assert!(f.external_work_j > 0.0);
}
