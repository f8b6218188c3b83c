//! The matrix between particles (paper §5.2): theoretical matrix thickness
//! (eqn 25) and the mastic stiffening factor (Fig 10).

/// Eqn (25): h = r (k^(−1/3) − 1), the theoretical matrix thickness around a
/// particle of radius `r` when particles take the volume fraction `k`
/// (in the unit of `r`). Paper: r = 3.55 mm, k = 0.77 → h = 0.3232 mm.
pub fn matrix_thickness(r: f64, k: f64) -> f64 {
    r * (libm::cbrt(1.0 / k) - 1.0)
}

/// Mastic stiffening factor of §5.2 for AC 16 PD 70/100 (read off Fig 10 by the
/// paper for 24 % filler by volume): the matrix modulus is twice the binder's.
pub const AC16_MASTIC_FACTOR: f64 = 2.0;

/// Matrix (mastic) modulus: the binder modulus times the stiffening factor.
pub fn mastic_modulus(binder_modulus: f64, factor: f64) -> f64 {
    binder_modulus * factor
}
