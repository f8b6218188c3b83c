//! Two particles of unequal radius (src/contact/pair.rs), an extension of
//! the paper's eqns (16)–(23) (issue 13; docs/model.md "Unequal particles").
//!
//! ```text
//!    R1 (film δ1)            R2 (film δ2)
//!     ◯ ─ k13(R1,δ1) ─ k34(Lg; R1 ≠ R2) ─ k13(R2,δ2) ─ ◯
//!   L(r) = Lg + w (h1(r) + h2(r)),  h = R − √(R² − r²),  r ≤ min(R1, R2)
//!   w = 1 (two_sphere), ½ (one_sided, eqn 21 as printed for R1 = R2)
//! ```
//!
//! Requirements: (1) for R1 = R2 and δ1 = δ2 the element is the paper's, to
//! 1e-12; (2) the general integrand at R1 = R2 is eqn (22)'s closed form, to
//! 1e-12; (3) the unequal closed form equals a 50-digit reference (mpmath,
//! hand-run) to 1e-12 and the guarded quadrature to 1e-11 over radius ratios
//! 1.001–64 and gaps 1e-4–10 R2; (4) a hand-checked unequal element, every
//! phase written out; (5) continuity as R2 → R1; (6) symmetry in i, j.
#![allow(missing_docs, reason = "test file")]

mod common;

use asphalt_dem::contact::pair::{
    PairInput, integral, integral_quadrature, pair_parts, two_sphere_closed_form,
};
use asphalt_dem::contact::{GapGeometry, InterfaceIntegral, element_stiffness, interface};
use asphalt_dem::scenario::Scenario;
use common::rel_diff;
use std::f64::consts::PI;

const GEOMETRIES: [GapGeometry; 2] = [GapGeometry::OneSided, GapGeometry::TwoSphere];

#[test]
fn equal_radii_are_the_papers_element() {
    for film in ["0", "4", "12", "50"] {
        for geometry in ["one_sided", "two_sphere"] {
            for method in ["closed_form", "quadrature"] {
                let sets = [
                    format!("film.thickness_um={film}"),
                    format!("readings.gap_geometry={geometry}"),
                    format!("readings.interface_integral={method}"),
                ];
                let sc = Scenario::from_yaml("test", "", &sets).unwrap();
                let c = sc.contact_input();
                let paper = element_stiffness(&c).unwrap().k_total;
                let pair = pair_parts(&PairInput::from_equal(&c))
                    .unwrap()
                    .k_total(c.bond);
                assert!(
                    rel_diff(pair, paper) <= 1e-12,
                    "{sets:?}: pair {pair} vs paper {paper}"
                );
            }
        }
    }
}

#[test]
fn general_integrand_reduces_to_eqn22() {
    for g in GEOMETRIES {
        for (lg, r) in [(0.6e-3, 3.55e-3), (1e-5, 8e-3), (2e-3, 0.5e-3)] {
            let general = integral_quadrature(g, lg, r, r).unwrap();
            let eqn22 = interface::integral_closed_form(g, lg, r);
            assert!(
                rel_diff(general, eqn22) <= 1e-12,
                "{g:?} {lg} {r}: {general} vs {eqn22}"
            );
        }
    }
}

/// References: mpmath 1.3.0, 50 digits, `quad` of r / L(r) on [0, R2] split
/// at R2 (1 − 10^-k), k = 1…11 (tools run by hand; values rounded to f64).
#[test]
fn unequal_closed_form_against_50_digit_reference() {
    // (Lg, R1, R2, two-sphere, one-sided)
    let refs = [
        (
            1e-4,
            4.012e-3,
            0.5e-3,
            5.499_370_940_930_374e-4,
            7.290_811_941_866_49e-4,
        ),
        (
            6e-4,
            3.55e-3,
            2.0e-3,
            1.538_690_893_055_167_5e-3,
            2.020_718_803_408_527e-3,
        ),
    ];
    for (lg, r1, r2, two, one) in refs {
        let cf_two = integral(
            InterfaceIntegral::ClosedForm,
            GapGeometry::TwoSphere,
            lg,
            r1,
            r2,
        )
        .unwrap();
        let cf_one = integral(
            InterfaceIntegral::ClosedForm,
            GapGeometry::OneSided,
            lg,
            r1,
            r2,
        )
        .unwrap();
        let q_two = integral(
            InterfaceIntegral::Quadrature,
            GapGeometry::TwoSphere,
            lg,
            r1,
            r2,
        )
        .unwrap();
        let q_one = integral(
            InterfaceIntegral::Quadrature,
            GapGeometry::OneSided,
            lg,
            r1,
            r2,
        )
        .unwrap();
        for (v, want, what) in [
            (cf_two, two, "closed form, two-sphere"),
            (cf_one, one, "closed form, one-sided"),
            (q_two, two, "quadrature, two-sphere"),
            (q_one, one, "quadrature, one-sided"),
        ] {
            assert!(rel_diff(v, want) <= 1e-12, "{what}: {v} vs {want}");
        }
    }
}

#[test]
fn closed_form_equals_quadrature_over_ratios_and_gaps() {
    let mut worst: f64 = 0.0;
    for ratio in [1.001, 1.1, 2.0, 4.0, 16.0, 64.0] {
        for x in [1e-4, 1e-3, 1e-2, 0.1, 1.0, 10.0] {
            let (r2, r1) = (1e-3, 1e-3 * ratio);
            let cf = two_sphere_closed_form(x * r2, r1, r2);
            let q = integral_quadrature(GapGeometry::TwoSphere, x * r2, r1, r2).unwrap();
            let d = rel_diff(cf, q);
            worst = worst.max(d);
            assert!(d <= 1e-11, "ratio {ratio}, gap {x} R2: {cf} vs {q}");
        }
    }
    eprintln!("closed form vs quadrature, worst relative difference {worst:.1e}");
}

/// Granite particles of 8 and 1 mm diameter with their eqn (3) films
/// (11 D^0.84 µm: 63.42 and 11 µm), bare gap 0.2 mm, the canonical
/// readings (as printed: c = 2π for k12, k23 and π for k34; series k13;
/// one-sided; film adds to the radius; gap shrinks by the mean film).
#[test]
fn hand_checked_unequal_element() {
    let sc = Scenario::canonical();
    let mut c = sc.contact_input();
    c.film.youngs_modulus_pa = 4e7;
    let law = sc.film.law;
    let (d1, d2) = (8.0, 1.0);
    let (f1, f2) = (law.thickness_um(d1) * 1e-6, law.thickness_um(d2) * 1e-6);
    assert!((f1 * 1e6 - 11.0 * 8f64.powf(0.84)).abs() < 1e-12);
    let input = PairInput {
        rp_m: [0.5e-3 * d1, 0.5e-3 * d2],
        delta_m: [f1, f2],
        gap0_m: 0.2e-3,
        ..PairInput::from_equal(&c)
    };
    // By hand: Ẽ = E / (1 − ν²) (eqn 10).
    let conf = |e: f64, nu: f64| e / (1.0 - nu * nu);
    let e = conf(3e10, 0.25);
    let ef = conf(4e7, 0.46);
    let eb = conf(c.bond.youngs_modulus_pa, c.bond.poisson_ratio);
    let k13 = |rp: f64, d: f64| {
        let k12 = 2.0 * PI * e * rp; // eqn (18)
        let k23 = PI * ef * rp * rp / d; // eqn (19)
        k12 * k23 / (k12 + k23) // series
    };
    let (k13_1, k13_2) = (k13(4e-3, f1), k13(0.5e-3, f2));
    let lg = 0.2e-3 - 0.5 * (f1 + f2);
    let (r1, r2) = (4e-3 + f1, 0.5e-3 + f2);
    let i = integral_quadrature(GapGeometry::OneSided, lg, r1, r2).unwrap();
    let k34 = PI * eb * i; // eqn (22) as printed
    let k_total = 1.0 / (1.0 / k13_1 + 1.0 / k34 + 1.0 / k13_2); // eqn (6)/(23)
    let parts = pair_parts(&input).unwrap();
    assert!(rel_diff(parts.k13[0], k13_1) <= 1e-14);
    assert!(rel_diff(parts.k13[1], k13_2) <= 1e-14);
    assert!(rel_diff(parts.gap_m, lg) <= 1e-15);
    assert!(
        rel_diff(parts.integral_m, i) <= 1e-12,
        "{} vs {i}",
        parts.integral_m
    );
    assert!(rel_diff(parts.k_total(c.bond), k_total) <= 1e-12);
    eprintln!(
        "8 + 1 mm: k13 = {k13_1:.6e}, {k13_2:.6e} N/m, k34 = {k34:.6e} N/m, k_total = {k_total:.6e} N/m"
    );
}

#[test]
fn continuous_as_the_radii_meet_and_symmetric() {
    let c = Scenario::from_yaml("t", "", &["film.thickness_um=12".into()])
        .unwrap()
        .contact_input();
    let equal = pair_parts(&PairInput::from_equal(&c))
        .unwrap()
        .k_total(c.bond);
    for eps in [1e-6, 1e-9] {
        let mut p = PairInput::from_equal(&c);
        p.rp_m[1] *= 1.0 + eps;
        let k = pair_parts(&p).unwrap().k_total(c.bond);
        assert!(
            rel_diff(k, equal) <= 10.0 * eps,
            "eps {eps}: {k} vs {equal}"
        );
        let mut q = p;
        q.rp_m.swap(0, 1);
        q.delta_m.swap(0, 1);
        let ks = pair_parts(&q).unwrap().k_total(c.bond);
        assert!(rel_diff(ks, k) <= 1e-15, "symmetry: {ks} vs {k}");
    }
}
