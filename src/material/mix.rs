//! Mix volumetrics (extension beyond the paper, issue 13): from the binder
//! content, the air voids and the densities to the volume fraction of
//! aggregate, VMA and VFB — the standard phase relations of a compacted
//! asphalt mix (EN 12697-8, Asphalt Institute MS-2), with the aggregate's
//! absorption neglected (effective = bulk aggregate density).
//!
//! With P_b the binder content by mass of the mix, ρ_a and ρ_b the densities
//! of aggregate and binder, V_a the air voids:
//!
//! ```text
//!   ρ_max = 1 / ((1 − P_b)/ρ_a + P_b/ρ_b)        maximum (voidless) density
//!   ρ_bulk = (1 − V_a) ρ_max                     bulk density
//!   φ_agg = ρ_bulk (1 − P_b) / ρ_a              aggregate volume fraction
//!   VMA = 1 − φ_agg,   VFB = (VMA − V_a) / VMA
//! ```
//!
//! The model's particles are the aggregate above the cut-off; the rest is
//! in the mastic. Their volume fraction is φ_agg (1 − p(d_min)/100) with
//! p the sieve curve's percent passing at the smallest particle drawn.

use super::{RangeError, require_in};
use serde::{Deserialize, Serialize};

/// Scenario section `mix`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mix {
    /// Binder content by mass of the whole mix, % (AC 16: about 4.5–5.5).
    pub binder_content_percent: f64,
    /// Air voids of the compacted specimen, % of its volume.
    pub air_voids_percent: f64,
    /// Aggregate particle density, kg/m³ (granite: about 2650).
    pub aggregate_density_kg_m3: f64,
    /// Binder density, kg/m³ (paving grade bitumen: about 1030).
    pub binder_density_kg_m3: f64,
}

/// The phase relations' results.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Volumetrics {
    /// Maximum (voidless) density, kg/m³.
    pub max_density_kg_m3: f64,
    /// Bulk density, kg/m³.
    pub bulk_density_kg_m3: f64,
    /// Volume fraction of all aggregate.
    pub aggregate_volume_fraction: f64,
    /// Voids in the mineral aggregate, %.
    pub vma_percent: f64,
    /// Voids filled with binder, %.
    pub vfb_percent: f64,
    /// Volume fraction of the modelled particles (aggregate above the smallest size drawn).
    pub particle_volume_fraction: f64,
    /// Mass share of the aggregate above the smallest size drawn, %.
    pub modelled_aggregate_percent: f64,
}

impl Mix {
    /// Check the ranges, naming the keys.
    ///
    /// # Errors
    ///
    /// `RangeError` naming the key and its allowed range.
    pub fn validate(&self) -> Result<(), RangeError> {
        require_in(
            "mix.binder_content_percent",
            self.binder_content_percent,
            f64::MIN_POSITIVE,
            30.0,
            "(0, 30] % by mass",
        )?;
        require_in(
            "mix.air_voids_percent",
            self.air_voids_percent,
            0.0,
            30.0,
            "[0, 30] %",
        )?;
        require_in(
            "mix.aggregate_density_kg_m3",
            self.aggregate_density_kg_m3,
            500.0,
            6000.0,
            "[500, 6000] kg/m3",
        )?;
        require_in(
            "mix.binder_density_kg_m3",
            self.binder_density_kg_m3,
            500.0,
            3000.0,
            "[500, 3000] kg/m3",
        )?;
        // VMA − V_a = ρ_bulk P_b / ρ_b > 0 for every value in these ranges:
        // the binder always has room, VFB is in (0, 100].
        Ok(())
    }

    /// The phase relations, with `passing_at_dmin_percent` of the aggregate
    /// below the smallest modelled particle.
    pub fn volumetrics(&self, passing_at_dmin_percent: f64) -> Volumetrics {
        let pb = 0.01 * self.binder_content_percent;
        let va = 0.01 * self.air_voids_percent;
        let (ra, rb) = (self.aggregate_density_kg_m3, self.binder_density_kg_m3);
        let max = 1.0 / ((1.0 - pb) / ra + pb / rb);
        let bulk = (1.0 - va) * max;
        let agg = bulk * (1.0 - pb) / ra;
        let vma = 1.0 - agg;
        let modelled = 1.0 - 0.01 * passing_at_dmin_percent;
        Volumetrics {
            max_density_kg_m3: max,
            bulk_density_kg_m3: bulk,
            aggregate_volume_fraction: agg,
            vma_percent: 100.0 * vma,
            vfb_percent: 100.0 * (vma - va) / vma,
            particle_volume_fraction: agg * modelled,
            modelled_aggregate_percent: 100.0 * modelled,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Mix;

    /// A hand calculation: P_b = 5 %, V_a = 4 %, 2650 and 1030 kg/m³.
    /// ρ_max = 1/(0.95/2650 + 0.05/1030) = 2456.80 kg/m³, ρ_bulk = 2358.52,
    /// φ_agg = 2358.52 · 0.95 / 2650 = 0.845509, VMA = 15.449 %,
    /// VFB = (15.449 − 4)/15.449 = 74.108 %.
    #[test]
    fn hand_calculation() {
        let m = Mix {
            binder_content_percent: 5.0,
            air_voids_percent: 4.0,
            aggregate_density_kg_m3: 2650.0,
            binder_density_kg_m3: 1030.0,
        };
        let v = m.volumetrics(34.0);
        let max = 1.0 / (0.95 / 2650.0 + 0.05 / 1030.0);
        assert!((v.max_density_kg_m3 - max).abs() < 1e-9);
        assert!((v.max_density_kg_m3 - 2456.80).abs() < 0.01);
        assert!((v.aggregate_volume_fraction - 0.845_509).abs() < 1e-6);
        assert!((v.vma_percent - 15.4489).abs() < 1e-3);
        assert!((v.vfb_percent - 74.108).abs() < 1e-3);
        assert!((v.particle_volume_fraction - 0.845_509 * 0.66).abs() < 1e-6);
        m.validate().unwrap();
    }
}
