//! Eqn (22) of Rimša et al. (2014): the interface integral
//! ∫₀^R r / (Lg + R − √(R² − r²)) dr, by the `quadrature` crate on the printed
//! integrand and by the closed form (Lg + R) ln((Lg + R)/Lg) − R
//! (substitute u = √(R² − r²)). Requirement: agreement to ≤ 1e-12 relative
//! for gaps 1 µm … 5 mm, R = 3.55 mm, both gap geometries; the closed form also
//! matches a 40-digit evaluation (Python `decimal`).
#![allow(
    clippy::float_cmp,
    reason = "exact equalities are what these checks assert (bit-identical results)"
)]
#![allow(clippy::excessive_precision)] // the 40-digit reference values are kept as computed

use asphalt_dem::contact::GapGeometry;
use asphalt_dem::contact::interface::{
    integral_closed_form, integral_quadrature, integrate_guarded,
};

const R: f64 = 3.55e-3;

#[test]
fn quadrature_equals_closed_form_1um_to_5mm() {
    let mut worst: f64 = 0.0;
    for g in [GapGeometry::OneSided, GapGeometry::TwoSphere] {
        for i in 0..=40 {
            // 1 µm … 5 mm, log-spaced.
            let lg = 1e-6 * libm::pow(5000.0, i as f64 / 40.0);
            let q = integral_quadrature(g, lg, R).unwrap();
            let c = integral_closed_form(g, lg, R);
            let rel = ((q.integral - c) / c).abs();
            worst = worst.max(rel);
            assert!(
                rel <= 1e-12,
                "{g:?} Lg = {lg:e}: quadrature {} vs closed {c} (rel {rel:e})",
                q.integral
            );
        }
    }
    eprintln!("worst relative difference quadrature vs closed form: {worst:e}");
}

#[test]
fn closed_form_matches_40_digit_values() {
    for (lg, exact) in [
        (1e-6, 0.02547937007648090511093543557177976362981),
        (6.680954e-4, 0.004222718140141146185962591754894444685380),
        (5e-3, 0.001037018317899560459228224218913709342873),
    ] {
        let c = integral_closed_form(GapGeometry::OneSided, lg, R);
        assert!(
            ((c - exact) / exact).abs() < 4e-16 * 8.0,
            "Lg = {lg}: {c} vs {exact}"
        );
    }
}

#[test]
fn two_sphere_is_half_the_one_sided_at_half_gap() {
    let lg = 3e-4;
    let two = integral_closed_form(GapGeometry::TwoSphere, lg, R);
    let one = integral_closed_form(GapGeometry::OneSided, lg / 2.0, R);
    assert_eq!(two, 0.5 * one);
}

#[test]
fn guard_turns_nan_into_an_error() {
    // The crate would count the NaN as 0 and report a finite integral.
    let raw = quadrature::integrate(
        |x: f64| if x > 0.5 { f64::NAN } else { 1.0 },
        0.0,
        1.0,
        1e-10,
    );
    assert!(
        raw.integral.is_finite(),
        "the crate's own behaviour changed: {raw:?}"
    );
    let e = integrate_guarded(
        |x: f64| if x > 0.5 { f64::NAN } else { 1.0 },
        0.0,
        1.0,
        1e-10,
    )
    .unwrap_err();
    assert!(e.to_string().contains("integrand is NaN"), "{e}");
    assert!(integral_quadrature(GapGeometry::OneSided, 0.0, R).is_err());
    assert!(integral_quadrature(GapGeometry::OneSided, f64::NAN, R).is_err());
}
