//! Eqn (2) of Rimša et al. (2014), WLF shift with c1 = 15, c2 = 160, Tref = 20 °C.
//! Hand values: log a_T(60) = −15·40/200 = −3; log a_T(40) = −15·20/180 = −5/3.
#![allow(
    clippy::float_cmp,
    reason = "exact equalities are what these checks assert (bit-identical results)"
)]
mod common;

use approx::assert_relative_eq;
use asphalt_dem::material::Wlf;

#[test]
fn wlf_case_verdict() {
    common::check_case("eqn2_wlf_shift");
}

#[test]
fn wlf_hand_values() {
    let w = Wlf::default();
    assert_relative_eq!(w.shift(60.0), 1e-3, max_relative = 1e-14);
    assert_eq!(w.shift(20.0), 1.0);
    assert_relative_eq!(w.shift(40.0), 0.021544346900318832, max_relative = 1e-14);
    assert_relative_eq!(w.reduced_time(2.0, 60.0), 2000.0, max_relative = 1e-14);
}

#[test]
fn wlf_pole_is_an_error() {
    let w = Wlf::default();
    assert!(
        w.validate_temperature("matrix.temperature_c", -140.0)
            .is_err()
    );
    // Near the pole a_T leaves any physical range: |log10 a_T| <= 100 holds
    // down to Tref - 100 c2 / (100 + c1) = -119.13 degC.
    for t in [-139.0, -120.0] {
        assert!(w.validate_temperature("matrix.temperature_c", t).is_err());
    }
    for t in [-119.0, -70.0, 60.0, 1e6] {
        assert!(w.validate_temperature("matrix.temperature_c", t).is_ok());
    }
    let (lo, hi) = w.temperature_range();
    assert!((lo - (20.0 - 100.0 * 160.0 / 115.0)).abs() < 1e-12 && hi == f64::INFINITY);
}
