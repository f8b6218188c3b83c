//! Eqns (16)–(20) and (23) of Rimša et al. (2014), phase by phase, against hand
//! values (Python, double precision):
//!
//! * k12 = 2π Ẽ Rp = 2π · 3.2e10 · 3.55e-3 = 7.13769850895601e8 N/m (eqn 18);
//! * k23 = Ẽf π Rp² / δ = 50735667.174 · π · (3.55e-3)² / 50e-6 = 4.017445095572336e7 N/m (eqn 19);
//! * k13 = k12 k23 / (k12 + k23) (series); eqn (20) as printed inverts the ratio;
//! * eqn (23) equals eqn (6) with k45 = k23, k56 = k12.
#![allow(
    clippy::float_cmp,
    reason = "exact equalities are what these checks assert (bit-identical results)"
)]
use approx::assert_relative_eq;
use asphalt_dem::contact::phases::{self, Phase};
use asphalt_dem::contact::total::{eqn23, series};
use asphalt_dem::contact::{K13Form, Prefactor, element_stiffness};
use asphalt_dem::scenario::Scenario;
use std::f64::consts::PI;

const E_T: f64 = 3.2e10;
const EF_T: f64 = 50735667.17402334;
const RP: f64 = 3.55e-3;

#[test]
fn k12_eqn18() {
    let c = phases::prefactor(Prefactor::AsPrinted, Phase::Particle);
    assert_relative_eq!(
        phases::k12(c, E_T, RP),
        713769850.895601,
        max_relative = 1e-14
    );
    // Eqn (17) as printed (π): half of it.
    assert_relative_eq!(
        phases::k12(PI, E_T, RP),
        713769850.895601 / 2.0,
        max_relative = 1e-14
    );
}

#[test]
fn k23_eqn19() {
    let c = phases::prefactor(Prefactor::AsPrinted, Phase::Film);
    assert_relative_eq!(
        phases::k23(c, EF_T, RP, 50e-6),
        40174450.95572336,
        max_relative = 1e-13
    );
    assert!(phases::k23(c, EF_T, RP, 0.0).is_infinite());
}

#[test]
fn k13_series_and_printed_eqn20() {
    let k12 = 713769850.895601;
    let k23 = 40174450.95572336;
    let series_k13 = phases::k13(K13Form::Series, k12, k23, E_T, EF_T, RP, 50e-6);
    assert_relative_eq!(series_k13, k12 * k23 / (k12 + k23), max_relative = 1e-15);
    // Series simplified: k12 / (1 + 2 Ẽ δ / (Ẽf Rp)).
    assert_relative_eq!(
        series_k13,
        k12 / (1.0 + 2.0 * E_T * 50e-6 / (EF_T * RP)),
        max_relative = 1e-13
    );
    // Printed eqn (20): k12 / (1 + Ẽf δ / (Ẽ Rp)) — the film barely matters.
    let printed = phases::k13(K13Form::PrintedEqn20, k12, k23, E_T, EF_T, RP, 50e-6);
    assert_relative_eq!(
        printed,
        k12 / (1.0 + EF_T * 50e-6 / (E_T * RP)),
        max_relative = 1e-15
    );
    assert!((printed / k12 - 1.0).abs() < 1e-4);
    assert!(series_k13 / k12 < 0.06);
}

#[test]
fn eqn23_is_eqn6() {
    let (a, b) = (3.7e7, 7.2e4);
    assert_relative_eq!(eqn23(a, b, a), series(&[a, b, a]), max_relative = 1e-15);
    assert_relative_eq!(
        eqn23(a, b, a),
        1.0 / (2.0 / a + 1.0 / b),
        max_relative = 1e-15
    );
    assert_eq!(series(&[f64::INFINITY, b]), b);
}

#[test]
fn whole_element_by_hand() {
    // Canonical scenario with δ = 12 µm, every phase recomputed here.
    let sc = Scenario::from_yaml(
        "test",
        asphalt_dem::scenario::CANONICAL_YAML,
        &["film.thickness_um=12".into()],
    )
    .unwrap();
    let inp = sc.contact_input();
    let r = element_stiffness(&inp).unwrap();
    let d = 12e-6;
    let big_r = RP + d; // film adds to the radius
    let lg = inp.gap0_m - d; // gap shrinks by δ
    let eb_t = inp.bond.youngs_modulus_pa / (1.0 - 0.46 * 0.46);
    let i1 = (lg + big_r) * ((lg + big_r) / lg).ln() - big_r;
    let k34 = PI * eb_t * i1;
    let k12 = 2.0 * PI * E_T * RP;
    let k23 = EF_T * PI * RP * RP / d;
    let k13 = k12 * k23 / (k12 + k23);
    let kt = 1.0 / (2.0 / k13 + 1.0 / k34);
    assert_relative_eq!(r.k34, k34, max_relative = 1e-12);
    assert_relative_eq!(r.k13, k13, max_relative = 1e-13);
    assert_relative_eq!(r.k_total, kt, max_relative = 1e-12);
    assert_relative_eq!(r.gap_m, lg, max_relative = 1e-15);
    assert_relative_eq!(r.radius_m, big_r, max_relative = 1e-15);
}

#[test]
fn film_thicker_than_gap_is_an_error() {
    let e = Scenario::from_yaml(
        "test",
        asphalt_dem::scenario::CANONICAL_YAML,
        &["film.thickness_um=700".into()],
    )
    .unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("film.thickness_um") && m.contains("allowed range is [0, "),
        "{m}"
    );
}
