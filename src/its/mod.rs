//! The virtual indirect tensile test (EN 12697-23; extension beyond the
//! paper, issue 14): the same specimen, network, failure law and loading
//! machinery as the Marshall test ([`crate::marshall`]), with flat loading
//! strips instead of the Marshall heads, the standard's rate and its test
//! temperature. ITS = 2P/(π D h), P the peak force, D and h the specimen's
//! diameter and height.
//!
//! As we read EN 12697-23: loading strips 12.7 mm wide for a 100 mm
//! specimen, a constant deformation rate of 50 mm/min, a test temperature
//! chosen between 5 and 25 °C (EN 12697-12 uses it for water sensitivity);
//! the default here is 15 °C. The strips are bonded to the nodes of the
//! bands under them (`marshall.band_mm` deep, |x| ≤ width/2); the modulus is
//! eqn (1) shifted by eqn (2) to `its.temperature_c`.

use serde::{Deserialize, Serialize};

/// Scenario section `its` (every key has a default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ItsConfig {
    /// Test temperature, °C (EN 12697-23: 5–25; default 15).
    pub temperature_c: f64,
    /// Deformation rate, mm/min (EN 12697-23: 50).
    pub rate_mm_per_min: f64,
    /// Loading strip width, mm (EN 12697-23: 12.7 for 100 mm).
    pub strip_width_mm: f64,
}

impl Default for ItsConfig {
    fn default() -> Self {
        Self {
            temperature_c: 15.0,
            rate_mm_per_min: 50.0,
            strip_width_mm: 12.7,
        }
    }
}

impl ItsConfig {
    /// Is this section the default (it is then left out of a resolved scenario)?
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// Check the ranges (named keys).
    ///
    /// # Errors
    ///
    /// `RangeError` naming the key and its allowed range.
    pub fn validate(&self, specimen_diameter_mm: f64) -> Result<(), crate::material::RangeError> {
        use crate::material::require_in;
        require_in(
            "its.temperature_c",
            self.temperature_c,
            -30.0,
            60.0,
            "[-30, 60] degC (EN 12697-23: 5-25)",
        )?;
        require_in(
            "its.rate_mm_per_min",
            self.rate_mm_per_min,
            1e-6,
            1e6,
            "(0, 1e6] mm/min (EN 12697-23: 50)",
        )?;
        require_in(
            "its.strip_width_mm",
            self.strip_width_mm,
            1e-3,
            specimen_diameter_mm,
            &format!(
                "(0, specimen diameter = {}] mm (EN 12697-23: 12.7 for 100 mm)",
                crate::numfmt::fmt_num(specimen_diameter_mm)
            ),
        )
    }

    /// The Marshall section that runs this test: strips, the ITS rate.
    pub fn loading(
        &self,
        marshall: &crate::marshall::MarshallConfig,
    ) -> crate::marshall::MarshallConfig {
        crate::marshall::MarshallConfig {
            boundary: crate::marshall::Boundary::Strips,
            strip_width_mm: self.strip_width_mm,
            rate_mm_per_min: self.rate_mm_per_min,
            ..marshall.clone()
        }
    }
}

/// The result of one indirect tensile test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ItsSummary {
    /// Indirect tensile strength 2P/(π D h), MPa.
    pub its_mpa: f64,
    /// Peak force P, kN.
    pub peak_force_kn: f64,
    /// Strip displacement at the peak, mm.
    pub displacement_at_peak_mm: f64,
    /// Test temperature, °C.
    pub temperature_c: f64,
    /// Deformation rate, mm/min.
    pub rate_mm_per_min: f64,
    /// Strip width, mm.
    pub strip_width_mm: f64,
    /// Nodes under the (upper, lower) strip.
    pub strip_nodes: [usize; 2],
    /// Did the force fall below `failure.stop_fraction` of the peak before
    /// the curve ended? If not, P (and the ITS) is only the largest force
    /// seen: a lower bound.
    pub post_peak_drop: bool,
}

/// ITS = 2P/(π D h), MPa, for P in N and D, h in mm.
pub fn strength_mpa(p_n: f64, d_mm: f64, h_mm: f64) -> f64 {
    2.0 * p_n / (std::f64::consts::PI * d_mm * h_mm)
}
