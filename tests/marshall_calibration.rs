//! The declared Marshall calibration: the multiplier of eqn (1) for which the
//! no-film default specimen gives Table 4's 10.99 kN at 3.8 mm. Requirement:
//! re-derived from scratch it equals the canonical scenario's
//! `marshall.modulus_factor` (to its 7 printed digits); the provenance says so.
use asphalt_dem::marshall::{self, TABLE4_NO_FILM_KN};
use asphalt_dem::pipeline;
use asphalt_dem::scenario::Scenario;

#[test]
fn canonical_modulus_factor_is_the_calibration() {
    let sc = Scenario::canonical();
    let (factor, f) = pipeline::calibrate_modulus_factor(&sc).unwrap();
    eprintln!("modulus factor {factor} -> {f} kN");
    assert!(((f - TABLE4_NO_FILM_KN) / TABLE4_NO_FILM_KN).abs() < 1e-12);
    assert!(
        ((sc.marshall.modulus_factor - factor) / factor).abs() < 5e-7,
        "{} vs {factor}",
        sc.marshall.modulus_factor
    );
    assert!(
        sc.marshall
            .modulus_provenance
            .contains("calibrated to Table 4")
    );
}

#[test]
fn hereditary_and_secant_agree_at_60c_and_heads_balance() {
    // At 60 °C a_T = 1e-3, so Table 1's times become 0.11 ms and 3 ms: the
    // matrix is at its long-time modulus over the whole 4.5 s curve and the two
    // formulations differ only in the first steps.
    let sc = Scenario::canonical();
    let h = pipeline::simulate(&sc).unwrap();
    let mut s2 = sc.clone();
    s2.marshall.formulation = marshall::Formulation::Secant;
    let s = pipeline::simulate(&s2).unwrap();
    let (a, b) = (
        h.summary.force_at_3_8mm_kn.unwrap_or(f64::NAN),
        s.summary.force_at_3_8mm_kn.unwrap_or(f64::NAN),
    );
    eprintln!("hereditary {a} kN, secant {b} kN");
    assert!(((a - b) / b).abs() < 1e-3);
    assert!(h.summary.head_force_mismatch < 1e-10);
    assert!(h.summary.peak_force_kn.is_none());
}

#[test]
fn corotational_geometry_tends_to_small_strain_as_u_vanishes() {
    // The small-strain solution is the tangent of the co-rotational one at u = 0:
    // their relative difference must vanish linearly with the head displacement
    // (first order: the specimen and heads are not symmetric enough to cancel it).
    let diff = |u_mm: f64| {
        let mut sc = Scenario::canonical();
        sc.marshall.formulation = marshall::Formulation::Secant;
        sc.marshall.steps = 1;
        sc.marshall.max_displacement_mm = u_mm;
        sc.marshall.stage2_window_mm = [0.0, u_mm];
        let lin = pipeline::simulate(&sc).unwrap();
        sc.marshall.geometry = marshall::Geometry::Corotational;
        let nl = pipeline::simulate(&sc).unwrap();
        assert!(nl.summary.head_force_mismatch < 1e-9);
        let (a, b) = (lin.curve.f_top[1], nl.curve.f_top[1]);
        ((a - b) / a).abs()
    };
    let (d1, d2) = (diff(0.02), diff(0.2));
    eprintln!(
        "relative difference corotational vs small strain: {d1:e} at 0.02 mm, {d2:e} at 0.2 mm"
    );
    assert!(d1 < 1e-3);
    assert!(
        d2 / d1 > 7.0 && d2 / d1 < 13.0,
        "not first order: ratio {}",
        d2 / d1
    );
}
