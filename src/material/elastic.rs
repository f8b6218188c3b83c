//! Isotropic linear elastic solid and its confined modulus (paper eqn 10).

use super::RangeError;
use serde::{Deserialize, Serialize};

/// Granite, the paper's particle material (§1.2, from MatWeb): E = 30 GPa.
pub const GRANITE_E_PA: f64 = 3.0e10;
/// Granite Poisson's ratio (§1.2): ν = 0.25.
pub const GRANITE_NU: f64 = 0.25;
/// Bitumen matrix Poisson's ratio (§1.2): ν_m = 0.46.
pub const BITUMEN_NU: f64 = 0.46;

/// An isotropic elastic solid given by Young's modulus and Poisson's ratio.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Elastic {
    /// Young's modulus E in Pa.
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν, dimensionless.
    pub poisson_ratio: f64,
}

impl Elastic {
    /// Build a checked solid; `field` prefixes the keys named in errors.
    ///
    /// E must be finite and positive; ν must lie in the open interval (−1, 0.5)
    /// (at ν = 0.5 the confined modulus of eqn (10) is still finite, but the
    /// solid is incompressible and the bar model of §4.2 no longer applies).
    ///
    /// # Errors
    ///
    /// `RangeError` naming the key and its allowed range.
    pub fn new(
        field: &str,
        youngs_modulus_pa: f64,
        poisson_ratio: f64,
    ) -> Result<Self, RangeError> {
        let s = Self {
            youngs_modulus_pa,
            poisson_ratio,
        };
        s.validate(field)?;
        Ok(s)
    }

    /// Granite defaults of §1.2.
    pub fn granite() -> Self {
        Self {
            youngs_modulus_pa: GRANITE_E_PA,
            poisson_ratio: GRANITE_NU,
        }
    }

    /// Check the ranges; `field` is the scenario section, e.g. `particle`.
    ///
    /// # Errors
    ///
    /// `RangeError` naming the key and its allowed range.
    pub fn validate(&self, field: &str) -> Result<(), RangeError> {
        super::require_modulus(
            &format!("{field}.youngs_modulus_pa"),
            self.youngs_modulus_pa,
        )?;
        let nu = self.poisson_ratio;
        if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
            return Err(RangeError::new(
                format!("{field}.poisson_ratio"),
                nu,
                "(-1, 0.5)",
            ));
        }
        Ok(())
    }

    /// Confined (laterally restrained) modulus of eqn (10): Ẽ = E / (1 − ν²).
    pub fn confined_modulus(&self) -> f64 {
        confined_modulus(self.youngs_modulus_pa, self.poisson_ratio)
    }
}

/// Eqn (10): Ẽ = E / (1 − ν²), in the unit of `e`.
pub fn confined_modulus(e: f64, nu: f64) -> f64 {
    e / (1.0 - nu * nu)
}
