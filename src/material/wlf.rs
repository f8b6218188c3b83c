//! Williams–Landel–Ferry time–temperature shift (paper eqn 2).

use super::{RangeError, require_positive};
use serde::{Deserialize, Serialize};

/// WLF constants of §1.2 (after Chailleux et al. 2006).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wlf {
    /// c1 (dimensionless); paper: 15.
    pub c1: f64,
    /// c2 in K (= °C difference); paper: 160.
    pub c2_k: f64,
    /// Reference temperature in °C; paper: 20 °C.
    pub t_ref_c: f64,
}

impl Default for Wlf {
    fn default() -> Self {
        Self {
            c1: 15.0,
            c2_k: 160.0,
            t_ref_c: 20.0,
        }
    }
}

impl Wlf {
    /// Check: c1 > 0, c2 > 0.
    pub fn validate(&self, field: &str) -> Result<(), RangeError> {
        require_positive(&format!("{field}.c1"), self.c1)?;
        require_positive(&format!("{field}.c2_k"), self.c2_k)?;
        if !self.t_ref_c.is_finite() {
            return Err(RangeError::new(
                format!("{field}.t_ref_c"),
                self.t_ref_c,
                "a finite temperature in degC",
            ));
        }
        Ok(())
    }

    /// Check that `t_c` lies where eqn (2) is defined: c2 + T − Tref > 0.
    pub fn validate_temperature(&self, field: &str, t_c: f64) -> Result<(), RangeError> {
        if t_c.is_finite() && self.c2_k + t_c - self.t_ref_c > 0.0 {
            Ok(())
        } else {
            Err(RangeError::new(
                field,
                t_c,
                "T > t_ref_c - c2_k (eqn 2 has a pole at T = Tref - c2)",
            ))
        }
    }

    /// Eqn (2): log10 a_T = −c1 (T − Tref) / (c2 + T − Tref).
    pub fn log10_shift(&self, t_c: f64) -> f64 {
        let dt = t_c - self.t_ref_c;
        -self.c1 * dt / (self.c2_k + dt)
    }

    /// a_T = 10^(eqn 2). a_T(60 °C) = 1e-3 with the paper's constants.
    pub fn shift(&self, t_c: f64) -> f64 {
        libm::pow(10.0, self.log10_shift(t_c))
    }

    /// Reduced time ξ = t / a_T: at a temperature above Tref (a_T < 1) the
    /// material relaxes faster, so the physical time `t` counts as a longer
    /// time on the reference-temperature Prony series.
    pub fn reduced_time(&self, t: f64, t_c: f64) -> f64 {
        t / self.shift(t_c)
    }
}
