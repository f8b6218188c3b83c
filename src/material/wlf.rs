//! Williams–Landel–Ferry time–temperature shift (paper eqn 2).

use super::RangeError;
use serde::{Deserialize, Serialize};

/// Largest |log10 a_T| a run may use: a shift of 1e100 is far beyond any
/// physical binder (the paper's 60 °C gives 1e-3, −70 °C gives 1e19) and keeps
/// τ·a_T finite for every τ ≤ 1e12 s.
pub const MAX_LOG10_SHIFT: f64 = 100.0;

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
    /// Check: c1 in (0, 1e3], c2 in (0, 1e4] K, Tref in [−273.15, 1e3] °C.
    ///
    /// # Errors
    ///
    /// `RangeError` naming the key and its allowed range.
    pub fn validate(&self, field: &str) -> Result<(), RangeError> {
        super::require_in(
            &format!("{field}.c1"),
            self.c1,
            f64::MIN_POSITIVE,
            1e3,
            "(0, 1e3]",
        )?;
        super::require_in(
            &format!("{field}.c2_k"),
            self.c2_k,
            f64::MIN_POSITIVE,
            1e4,
            "(0, 1e4] K",
        )?;
        if !(self.t_ref_c.is_finite() && (-273.15..=1e3).contains(&self.t_ref_c)) {
            return Err(RangeError::new(
                format!("{field}.t_ref_c"),
                self.t_ref_c,
                "[-273.15, 1000] degC",
            ));
        }
        Ok(())
    }

    /// Check that `t_c` lies where eqn (2) gives a usable shift: c2 + T − Tref > 0
    /// (the pole) and |log10 a_T| ≤ [`MAX_LOG10_SHIFT`], so that every
    /// relaxation time τ·a_T and every ratio Δt/(τ·a_T) stays inside f64's range.
    ///
    /// # Errors
    ///
    /// `RangeError` naming the key and its allowed range.
    pub fn validate_temperature(&self, field: &str, t_c: f64) -> Result<(), RangeError> {
        let (lo, hi) = self.temperature_range();
        if t_c.is_finite() && t_c >= lo && t_c <= hi {
            Ok(())
        } else {
            let hi_txt = if hi.is_finite() {
                format!("{} degC]", crate::numfmt::fmt_num(hi))
            } else {
                "+inf)".to_owned()
            };
            Err(RangeError::new(
                field,
                t_c,
                format!(
                    "[{} degC, {hi_txt}: eqn (2) gives |log10 a_T| <= {MAX_LOG10_SHIFT} there (pole at Tref - c2 = {} degC)",
                    crate::numfmt::fmt_num(lo),
                    crate::numfmt::fmt_num(self.t_ref_c - self.c2_k)
                ),
            ))
        }
    }

    /// The temperatures (°C) where |log10 a_T| ≤ [`MAX_LOG10_SHIFT`] (lower,
    /// upper; the upper bound is +inf when c1 ≤ the limit, as for the paper).
    pub fn temperature_range(&self) -> (f64, f64) {
        // log10 a_T = −c1 x/(c2 + x), x = T − Tref > −c2. Cold side (x < 0):
        // c1 (−x) ≤ L (c2 + x)  ⇔  x ≥ −L c2 / (L + c1).
        let l = MAX_LOG10_SHIFT;
        let lo = self.t_ref_c - l * self.c2_k / (l + self.c1);
        // Hot side (x > 0): −log10 a_T → c1 as x → ∞; beyond L only if c1 > L.
        let hi = if self.c1 > l {
            self.t_ref_c + l * self.c2_k / (self.c1 - l)
        } else {
            f64::INFINITY
        };
        (lo, hi)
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
