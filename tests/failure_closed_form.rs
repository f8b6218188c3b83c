//! Element failure (issue 14, an extension beyond the paper) against closed forms.
//!
//! ```text
//!   chain (series)         bundle (parallel)          one bar
//!     ● held                ●  ●  ●  ●  held plate     ● held
//!     |                     |  |  |  |                 |   f_t, G_f A
//!     ●  rollers            |  |  |  |                 ●  driven down
//!     |                     ●  ●  ●  ●  driven plate
//!     ● driven down (the "top" head: it moves −z as in the Marshall test)
//! ```
//!
//! * brittle chain: the peak is the weakest element's strength (1e-9) and
//!   only it breaks;
//! * Daniels' fibre bundle (Daniels 1945, Proc. R. Soc. A 183:405): N equal
//!   bars of strengths s₍₁₎ ≤ … ≤ s₍N₎ between rigid plates under
//!   displacement control carry at most max_i s₍i₎ (N − i + 1) (1e-9), and
//!   break in the order of their strengths;
//! * a softening bar dissipates G_f A (1e-9: the saw-tooth is built to), its
//!   peak is f_t; the same bar cut into 2, 4, 8 elements (one 1 % weaker)
//!   localises in the weak one and dissipates G_f A within the stated
//!   tolerance (the events' extra release, which vanishes with more teeth);
//! * the energy balance W = stored + dissipated along the whole curve (1e-9);
//! * a viscoelastic (Prony) softening bar: its force is s_i times the
//!   closed-form hereditary force of the undamaged bar at every point (1e-9).
#![allow(
    clippy::cast_possible_truncation,
    reason = "node ids of a few hundred nodes as u32"
)]
mod common;

use asphalt_dem::failure::{Events, Failure, FailureConfig, Law};
use asphalt_dem::marshall::Formulation;
use asphalt_dem::marshall::loading::Heads;
use asphalt_dem::marshall::run::{Curve, Problem, run_stepping};
use asphalt_dem::network::{Element, Network};
use asphalt_dem::solver::viscoelastic::Relaxation;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn config(law: Law, teeth: u16) -> FailureConfig {
    FailureConfig {
        law,
        tensile_strength_pa: 1e6,
        fracture_energy_j_per_m2: 200.0,
        teeth,
        residual_fraction: 1e-9,
        // Bars only: no particle surfaces to meet.
        stone_contact: false,
        ..FailureConfig::default()
    }
}

/// `n` parallel vertical bars hanging from a held row of nodes, their lower
/// ends driven down together (a rigid plate pulling them).
fn bundle(n: usize, len: f64) -> (Network, Heads) {
    let mut nodes = Vec::new();
    for i in 0..n {
        nodes.push([i as f64, 0.0, 0.0]);
        nodes.push([i as f64, 0.0, -len]);
    }
    let radii = vec![0.25 * len; 2 * n];
    let elements = (0..n)
        .map(|i| Element::new(2 * i as u32, 2 * i as u32 + 1, &nodes, &radii, 1.0))
        .collect();
    let heads = Heads {
        top: (0..n).map(|i| 2 * i as u32 + 1).collect(),
        bottom: (0..n).map(|i| 2 * i as u32).collect(),
    };
    (
        Network {
            nodes,
            radii,
            elements,
        },
        heads,
    )
}

/// Run to `max_u` (m) in `steps` steps with stiffness `k[e]` (N/m),
/// rate-independent elements.
fn run_case(
    net: &Network,
    heads: &Heads,
    rollers: Vec<usize>,
    k: &[f64],
    failure: &Failure,
    max_u: f64,
    steps: usize,
) -> Curve {
    let k_of = |e: usize, eb: f64| Ok(eb * k[e]);
    let p = Problem {
        network: net,
        heads,
        k_of_eb: &k_of,
        relaxation: Relaxation {
            e_inf: 1.0,
            terms: vec![],
        },
        formulation: Formulation::Hereditary,
        rate: 1e-3,
        max_u,
        steps,
        contact: None,
        failure: Some(failure),
        extra_fixed: rollers,
        solver: Default::default(),
    };
    run_stepping(&p).unwrap()
}

/// A deterministic sequence in (0, 1) (a fixed LCG: the test's own numbers).
fn uniform(n: usize) -> Vec<f64> {
    let mut s: u64 = 2014;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        })
        .collect()
}

fn peak(c: &Curve) -> (usize, f64) {
    c.f_top
        .iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap()
}

#[test]
fn brittle_chain_peaks_at_its_weakest_element() {
    // 8 bars, k = 1e4 N/m, A = 1e-5 m², σ_t = 1 MPa: f_t = 10 N × w.
    let w = [1.3, 0.9, 1.7, 0.95, 1.1, 0.91, 1.25, 1.05];
    let (net, heads, rollers) = common::bar_chain(8, 5e-3);
    let k = vec![1e4; 8];
    let failure = Failure {
        config: config(Law::Brittle, 1),
        area: vec![1e-5; 8],
        scatter: w.to_vec(),
        stone_modulus: 0.0,
        films: 0.0,
    };
    // The weakest (0.9, element 1) breaks at u = 8 × 9 N / 1e4 N/m = 7.2 mm.
    let c = run_case(&net, &heads, rollers, &k, &failure, 10e-3, 7);
    let (kp, fp) = peak(&c);
    assert!(rel(fp, 9.0) < 1e-9, "peak {fp} N");
    assert!(rel(c.u[kp], 7.2e-3) < 1e-9, "at {} m", c.u[kp]);
    let tr = c.failure.as_ref().unwrap();
    assert_eq!(tr.events.len(), 1, "one element breaks: {:?}", tr.events);
    assert_eq!(tr.events[0].element, 1);
    // After the break the chain carries the residual only.
    assert!(*c.f_top.last().unwrap() < 1e-6 * fp);
}

#[test]
fn daniels_bundle_peak_and_breaking_order() {
    let n = 200;
    let s = uniform(n);
    let (net, heads) = bundle(n, 5e-3);
    let k = vec![1e4; n];
    let failure = Failure {
        config: config(Law::Brittle, 1),
        area: vec![1e-5; n],
        scatter: s.clone(),
        stone_modulus: 0.0,
        films: 0.0,
    };
    // Strength f_i = 10 N × s_i; under displacement control the bundle
    // carries k δ per intact bar; the peak is max_i f₍i₎ (N − i + 1).
    let mut sorted: Vec<(f64, usize)> = s.iter().map(|&v| 10.0 * v).zip(0..n).collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let exact = sorted
        .iter()
        .enumerate()
        .map(|(i, (f, _))| f * (n - i) as f64)
        .fold(0.0, f64::max);
    let c = run_case(&net, &heads, vec![], &k, &failure, 1.2e-3, 12);
    let (_, fp) = peak(&c);
    assert!(rel(fp, exact) < 1e-9, "peak {fp} vs Daniels {exact}");
    let order = common::event_elements(&c);
    let expected: Vec<u32> = sorted.iter().map(|&(_, e)| e as u32).collect();
    assert_eq!(order, expected, "bars break weakest first");
}

/// The failure of one softening bar: A = 1e-5 m², σ_t = 1 MPa (f_t = 10 N),
/// G_f = 2000 J/m², `teeth` teeth.
fn softening_bar(teeth: u16) -> Failure {
    let mut cfg = config(Law::LinearSoftening, teeth);
    cfg.fracture_energy_j_per_m2 = 2000.0;
    Failure {
        config: cfg,
        area: vec![1e-5],
        scatter: vec![1.0],
        stone_modulus: 0.0,
        films: 0.0,
    }
}

#[test]
fn softening_bar_dissipates_g_f_a() {
    // One bar, k = 1e4 N/m, A = 1e-5 m², f_t = 10 N (δ₀ = 1 mm),
    // G_f = 200 J/m²: G_f A = 2e-3 J, δ_f = 2 G_f A / f_t = 0.4 mm … times 1:
    // x_f = δ_f/δ₀ must exceed 1, so G_f = 2000 J/m²: δ_f = 4 mm.
    let (net, heads, rollers) = common::bar_chain(1, 5e-3);
    for teeth in [2, 10, 40] {
        let failure = softening_bar(teeth);
        let c = run_case(&net, &heads, rollers.clone(), &[1e4], &failure, 6e-3, 30);
        let tr = c.failure.as_ref().unwrap();
        let (_, fp) = peak(&c);
        assert!(rel(fp, 10.0) < 1e-9, "{teeth}: peak {fp}");
        assert_eq!(
            tr.events.len(),
            usize::from(teeth),
            "{teeth}: every tooth once"
        );
        let d = *tr.dissipated.last().unwrap();
        assert!(rel(d, 2000.0 * 1e-5) < 1e-9, "{teeth}: dissipated {d} J");
        let w = asphalt_dem::marshall::summary::external_work(&c);
        let stored = *tr.stored.last().unwrap();
        assert!(
            rel(w, d + stored) < 1e-9,
            "{teeth}: W {w} vs {}",
            d + stored
        );
    }
}

#[test]
fn softening_energy_does_not_depend_on_the_resolution() {
    // A 10 mm bar of EA/L = 1e4 N/m cut into n elements (k_e = n 1e4 N/m,
    // each A = 1e-5 m²), the middle one 1 % weaker: it alone softens, and
    // the energy released is G_f A whatever n, up to the saw-tooth's
    // discretisation: at each tooth the rest of the chain gives back elastic
    // energy during the drop at a fixed displacement, so the release exceeds
    // G_f A by an amount that falls like 1/teeth. Measured excess (n = 2, 4, 8):
    // 10 teeth 6.2 / 11.2 / 14.7 %, 20 teeth 3.3 / 6.3 / 8.7 %, 80 teeth
    // 0.86 / 1.7 / 2.5 %. Asserted: exact for n = 1 (1e-9), never below G_f A,
    // ≤ 3 % at 80 teeth, and the excess at 80 teeth ≤ 0.35 of that at 20 (1/N: 0.25).
    let g_fa = 2000.0 * 1e-5;
    let mut excess = std::collections::BTreeMap::new();
    for teeth in [20u16, 80] {
        for n in [1usize, 2, 4, 8] {
            let (net, heads, rollers) = common::bar_chain(n, 10e-3 / n as f64);
            let k = vec![n as f64 * 1e4; n];
            let mut w = vec![1.0; n];
            w[n / 2] = 0.99;
            let mut cfg = config(Law::LinearSoftening, teeth);
            cfg.fracture_energy_j_per_m2 = 2000.0;
            let failure = Failure {
                config: cfg,
                area: vec![1e-5; n],
                scatter: w,
                stone_modulus: 0.0,
                films: 0.0,
            };
            let c = run_case(&net, &heads, rollers, &k, &failure, 6e-3, 30);
            let tr = c.failure.as_ref().unwrap();
            assert!(
                tr.events.iter().all(|e| e.element as usize == n / 2),
                "n = {n}: only the weak element softens"
            );
            assert_eq!(tr.events.len(), usize::from(teeth), "n = {n}: it breaks");
            let d = *tr.dissipated.last().unwrap();
            if n == 1 {
                assert!(rel(d, g_fa) < 1e-9, "{teeth} teeth, one element: {d}");
            } else {
                assert!(d > g_fa, "{teeth} teeth, n = {n}: {d} below G_f A");
            }
            excess.insert((teeth, n), d / g_fa - 1.0);
        }
    }
    for n in [2, 4, 8] {
        let (e20, e80) = (excess[&(20, n)], excess[&(80, n)]);
        assert!(e80 <= 0.03, "n = {n}: excess {e80} at 80 teeth");
        assert!(e80 <= 0.35 * e20, "n = {n}: {e80} vs {e20} at 20 teeth");
    }
}

#[test]
fn stone_contact_engages_when_the_gap_closes() {
    // Two particles (r = 1 mm) 2.1 mm apart (gap 0.1 mm) joined by a bond of
    // k_b = 1e4 N/m, the upper one pushed down: F = k_b u until the surfaces
    // meet at u = 0.1 mm, then F = k_b u + k_s (u − 0.1 mm) with the linear
    // stone contact k_s = E π r² / (2 r) (E = 30 GPa). Compression never
    // damages the bond. 1e-9 at every step (0.01 mm steps).
    let nodes = vec![[0.0, 0.0, 0.0], [0.0, 0.0, 2.1e-3]];
    let radii = vec![1e-3, 1e-3];
    let net = Network {
        elements: vec![Element::new(0, 1, &nodes, &radii, 1.0)],
        nodes,
        radii,
    };
    let heads = Heads {
        top: vec![1],
        bottom: vec![0],
    };
    let mut cfg = config(Law::Brittle, 1);
    cfg.stone_contact = true;
    let e = 3e10;
    let failure = Failure {
        config: cfg,
        area: vec![1e-5],
        scatter: vec![1.0],
        stone_modulus: e,
        films: 0.0,
    };
    let c = run_case(&net, &heads, vec![], &[1e4], &failure, 0.2e-3, 20);
    let k_s = e * std::f64::consts::PI * 1e-3 / 2.0;
    for (u, f) in c.u.iter().zip(&c.f_top).skip(1) {
        let exact = 1e4 * u
            + if *u > 0.1e-3 * (1.0 + 1e-9) {
                k_s * (u - 0.1e-3)
            } else {
                0.0
            };
        assert!(rel(*f, exact) < 1e-9, "u = {u}: {f} vs {exact}");
    }
    let tr = c.failure.as_ref().unwrap();
    assert!(tr.events.is_empty(), "compression breaks nothing");
    assert_eq!(*tr.stones.last().unwrap(), 1);
}

#[test]
fn cascade_rule_most_critical_against_all_over() {
    // A bar A (k) in parallel with a chain B–C (k each, k/2 in series)
    // between a held node P and a node Q, driven through a soft spring S
    // (k_s = k/100). A carries 2/3 of the load and breaks at 10 N; the soft
    // drive keeps the force (F ≈ 15 N), so the chain's force jumps from 5 N
    // to 14.8 N, over both B (12 N) and C (13 N):
    //
    //   P ●━━━━━━━━━━━━━━━● Q ~~~~ S ~~~~ ● driven down
    //     ╰──B──● M ──C──╯
    //
    // * most_critical: B (ratio 1.23) breaks, the chain unloads, C holds;
    // * all_over: B and C break in the same event round.
    let len = 5e-3;
    let nodes: Vec<[f64; 3]> = (0..4).map(|i| [0.0, 0.0, -(i as f64) * len]).collect();
    let radii = vec![0.25 * len; 4];
    let pairs = [(0, 2), (0, 1), (1, 2), (2, 3)];
    let elements = pairs
        .iter()
        .map(|&(i, j)| Element::new(i, j, &nodes, &radii, 1.0))
        .collect();
    let net = Network {
        nodes,
        radii,
        elements,
    };
    let heads = Heads {
        top: vec![3],
        bottom: vec![0],
    };
    let rollers = vec![3, 4, 6, 7];
    let k = [1e4, 1e4, 1e4, 1e2];
    let broken = |events: Events| {
        let failure = Failure {
            config: FailureConfig {
                events,
                ..config(Law::Brittle, 1)
            },
            area: vec![1e-5; 4],
            // f_t = 10 N × w: A 10 N, B 12 N, C 13 N, S never.
            scatter: vec![1.0, 1.2, 1.3, 1e9],
            stone_modulus: 0.0,
            films: 0.0,
        };
        let c = run_case(&net, &heads, rollers.clone(), &k, &failure, 0.2, 20);
        let tr = c.failure.unwrap();
        let order: Vec<u32> = tr.events.iter().map(|e| e.element).collect();
        // Every event of the cascade at A's breaking displacement.
        assert!(
            tr.events
                .iter()
                .all(|e| rel(e.head_u, tr.events[0].head_u) < 1e-12),
            "{:?}",
            tr.events
        );
        order
    };
    assert_eq!(broken(Events::MostCritical), vec![0, 1]);
    assert_eq!(broken(Events::AllOver), vec![0, 1, 2]);
}

#[test]
fn damage_scales_the_hereditary_force_of_a_viscoelastic_bar() {
    // f = s_i f_ve (docs/model.md "Damage with viscoelasticity"): the
    // undamaged element's hereditary force keeps its own history, driven by
    // the elongation whatever the damage, and the tooth factor s_i scales
    // it. One bar under displacement control has elongation δ = v t, so
    // f_ve is the closed form of a Prony bar at a constant rate,
    //   f_ve(t) = κ v [E∞ t + E₁ τ₁ (1 − e^(−t/τ₁))],   κ = k₀/E∞,
    // (the exponential recursion is exact for a piecewise-linear history).
    // Parameters: E∞ = 1 MPa, E₁ = 2 MPa, τ₁ = 0.5 s, k₀ = 1e4 N/m,
    // A = 1e-5 m², σ_t = 1 MPa (f_t = 10 N), G_f = 2000 J/m² (x_f = 4),
    // 10 teeth, v = 1 mm/s to 6 mm in 60 steps. Asserted at every point:
    // f/f_ve is one of the teeth's factors s_0 = 1 … s_10 (1e-9), never
    // rises, is 1 before the first event and the residual once broken.
    let (e_inf, e1, tau, k0, v) = (1e6, 2e6, 0.5, 1e4, 1e-3);
    let (net, heads, rollers) = common::bar_chain(1, 5e-3);
    let failure = softening_bar(10);
    let kappa = k0 / e_inf;
    let k_of = |_: usize, eb: f64| Ok(eb * kappa);
    let p = Problem {
        network: &net,
        heads: &heads,
        k_of_eb: &k_of,
        relaxation: Relaxation {
            e_inf,
            terms: vec![(e1, tau)],
        },
        formulation: Formulation::Hereditary,
        rate: v,
        max_u: 6e-3,
        steps: 60,
        contact: None,
        failure: Some(&failure),
        extra_fixed: rollers,
        solver: Default::default(),
    };
    let c = run_stepping(&p).unwrap();
    let teeth = asphalt_dem::failure::Teeth::softening(10, 4.0, 1e-9).unwrap();
    let factors: Vec<f64> = (0..=10).map(|i| teeth.factor(i)).collect();
    let tr = c.failure.as_ref().unwrap();
    assert_eq!(tr.events.len(), 10, "every tooth once: {:?}", tr.events);
    let first = tr.events[0].point as usize;
    let mut last = 1.0_f64;
    let mut seen = std::collections::BTreeSet::new();
    for k in 1..c.t.len() {
        let t = c.t[k];
        assert!(rel(c.u[k], v * t) < 1e-12, "point {k}: δ = v t");
        let f_ve = kappa * v * (e_inf * t + e1 * tau * (-(-t / tau).exp_m1()));
        let r = c.f_top[k] / f_ve;
        let tooth = factors
            .iter()
            .position(|&s| rel(r, s) < 1e-9)
            .unwrap_or_else(|| panic!("point {k}: f/f_ve = {r} is no tooth's factor {factors:?}"));
        assert!(r <= last * (1.0 + 1e-12), "point {k}: the damage healed");
        if k < first {
            assert_eq!(tooth, 0, "point {k}: intact before the first event");
        }
        seen.insert(tooth);
        last = r;
    }
    // The curve passes through every tooth (measured: s_0 … s_10 all seen,
    // the first event at point 5 of 61), not intact → broken at once.
    assert_eq!(seen.len(), 11, "teeth seen {seen:?}");
    assert!(rel(last, 1e-9) < 1e-9, "broken: the residual, {last}");
}
