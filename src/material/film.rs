//! Bitumen film thickness law (paper eqn 3, after Koroliov 1986).

use super::RangeError;
use serde::{Deserialize, Serialize};

/// δ = B · D^m with δ in µm and D in mm (eqn 3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilmLaw {
    /// B (µm / mm^m); paper, granite: 11.
    pub b: f64,
    /// m (dimensionless); paper, granite: 0.84.
    pub m: f64,
}

impl Default for FilmLaw {
    fn default() -> Self {
        Self { b: 11.0, m: 0.84 }
    }
}

impl FilmLaw {
    /// Check: B in (0, 1000], m in [−10, 10].
    ///
    /// # Errors
    ///
    /// `RangeError` naming the key and its allowed range.
    pub fn validate(&self, field: &str) -> Result<(), RangeError> {
        super::require_in(
            &format!("{field}.b"),
            self.b,
            f64::MIN_POSITIVE,
            1e3,
            "(0, 1000] um/mm^m",
        )?;
        super::require_in(&format!("{field}.m"), self.m, -10.0, 10.0, "[-10, 10]")?;
        Ok(())
    }

    /// Eqn (3): film thickness in µm for a particle diameter `d_mm` in mm.
    pub fn thickness_um(&self, d_mm: f64) -> f64 {
        self.b * libm::pow(d_mm, self.m)
    }
}
