//! Eqn (25) of Rimša et al. (2014): h = r (k^(−1/3) − 1); r = 3.55 mm, k = 0.77
//! → h = 0.32315411 mm (Python), printed 0.32 mm. Mastic factor 2 (§5.2).
#![allow(
    clippy::float_cmp,
    reason = "exact equalities are what these checks assert (bit-identical results)"
)]
mod common;

use approx::assert_relative_eq;
use asphalt_dem::material::matrix::{AC16_MASTIC_FACTOR, mastic_modulus, matrix_thickness};

#[test]
fn eqn25_case_verdict() {
    common::check_case("eqn25_matrix_thickness");
}

#[test]
fn eqn25_hand_values() {
    assert_relative_eq!(
        matrix_thickness(3.55, 0.77),
        0.32315411360725593,
        max_relative = 1e-14
    );
    // k = 1/8 → k^(−1/3) = 2 → h = r.
    assert_relative_eq!(matrix_thickness(1.0, 0.125), 1.0, max_relative = 1e-15);
    assert_eq!(mastic_modulus(46e6, AC16_MASTIC_FACTOR), 92e6);
}
