//! Sieve curve and the mean particle size of the "average particle size"
//! approach (paper eqn 24, Fig 9).
//!
//! Eqn (24): d̄ = Σ w_i d̄_i / Σ w_i, where w_i is the mass percentage retained
//! between sieve d_{i−1} and d_i and d̄_i = (d_i + d_{i−1}) / 2; fractions
//! below the cut-off (1 mm in the paper) are left out.

use super::RangeError;
use serde::{Deserialize, Serialize};

/// A sieve curve: sieve sizes (mm, strictly increasing) and the mass
/// percentage passing each sieve (non-decreasing, within 0–100).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gradation {
    /// Sieve openings in mm, strictly increasing.
    pub sieves_mm: Vec<f64>,
    /// Mass percentage passing each sieve, non-decreasing, 0–100.
    pub passing_percent: Vec<f64>,
    /// Fractions finer than this size (mm) are left out of eqn (24); paper: 1 mm.
    pub cutoff_mm: f64,
}

/// One fraction retained between two sieves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fraction {
    /// Lower sieve d_{i−1} in mm.
    pub lower_mm: f64,
    /// Upper sieve d_i in mm.
    pub upper_mm: f64,
    /// Mass percentage retained w_i.
    pub mass_percent: f64,
}

impl Fraction {
    /// d̄_i = (d_i + d_{i−1}) / 2 (eqn 24).
    pub fn mid_mm(&self) -> f64 {
        0.5 * (self.lower_mm + self.upper_mm)
    }
}

impl Gradation {
    /// An AC 16 sieve curve shipped as the canonical gradation.
    ///
    /// The paper's Fig 9 is not in its text; its data are not available. This
    /// curve is a typical AC 16 envelope chosen to match the two numbers the
    /// text does state: 34 % by mass passes 1 mm (§5.2) and eqn (24) over the
    /// fractions ≥ 1 mm gives d̄ = 7.1 mm (7.12 mm before rounding). It is an
    /// assumption, declared in docs/errata.md (E-FIG9).
    pub fn ac16_canonical() -> Self {
        Self {
            sieves_mm: vec![0.063, 0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 5.6, 8.0, 11.2, 16.0],
            passing_percent: vec![
                7.0, 11.0, 17.0, 25.0, 34.0, 42.0, 52.0, 61.0, 73.0, 89.0, 100.0,
            ],
            cutoff_mm: 1.0,
        }
    }

    /// Check the table: equal lengths, ≥ 2 sieves, sizes positive and strictly
    /// increasing, percentages within [0, 100] and non-decreasing, cutoff ≥ 0.
    ///
    /// # Errors
    ///
    /// `RangeError` naming the key and its allowed range.
    pub fn validate(&self, field: &str) -> Result<(), RangeError> {
        let n = self.sieves_mm.len();
        if n < 2 {
            return Err(RangeError::new(
                format!("{field}.sieves_mm (length)"),
                n as f64,
                "at least 2 sieves",
            ));
        }
        if self.passing_percent.len() != n {
            return Err(RangeError::new(
                format!("{field}.passing_percent (length)"),
                self.passing_percent.len() as f64,
                format!(
                    "the same length as {field}.sieves_mm, which has {n} sieves (one percentage per sieve; check both keys)"
                ),
            ));
        }
        for i in 0..n {
            let d = self.sieves_mm[i];
            if !(d.is_finite() && d > 0.0) {
                return Err(RangeError::new(
                    format!("{field}.sieves_mm[{i}]"),
                    d,
                    "(0, +inf) mm",
                ));
            }
            if i > 0 && d <= self.sieves_mm[i - 1] {
                return Err(RangeError::new(
                    format!("{field}.sieves_mm[{i}]"),
                    d,
                    "strictly greater than the previous sieve (sizes must increase)",
                ));
            }
            let p = self.passing_percent[i];
            if !(p.is_finite() && (0.0..=100.0).contains(&p)) {
                return Err(RangeError::new(
                    format!("{field}.passing_percent[{i}]"),
                    p,
                    "[0, 100] %",
                ));
            }
            if i > 0 && p < self.passing_percent[i - 1] {
                return Err(RangeError::new(
                    format!("{field}.passing_percent[{i}]"),
                    p,
                    "not below the previous value (a sieve curve is monotone)",
                ));
            }
        }
        if !(self.cutoff_mm.is_finite() && self.cutoff_mm >= 0.0) {
            return Err(RangeError::new(
                format!("{field}.cutoff_mm"),
                self.cutoff_mm,
                "[0, +inf) mm",
            ));
        }
        if self.passing_percent[n - 1] < 100.0 {
            // The packing draws sizes between the sieves only: mass above
            // the top sieve has no size (and 0–1 fractions are not %).
            return Err(RangeError::new(
                format!("{field}.passing_percent[{}]", n - 1),
                self.passing_percent[n - 1],
                format!(
                    "100 % at the largest sieve ({field}.sieves_mm[{}] = {} mm): the mass above it would have no size; add a larger sieve passing 100 (percentages, not fractions)",
                    n - 1,
                    crate::numfmt::fmt_num(self.sieves_mm[n - 1])
                ),
            ));
        }
        if self.passing_percent[n - 1] <= self.passing_percent[0] {
            return Err(RangeError::new(
                format!("{field}.passing_percent[{}]", n - 1),
                self.passing_percent[n - 1],
                "above passing_percent[0]: a sieve curve must retain some mass",
            ));
        }
        if self
            .fractions_above_cutoff()
            .iter()
            .all(|f| f.mass_percent <= 0.0)
        {
            return Err(RangeError::new(
                format!("{field}.cutoff_mm"),
                self.cutoff_mm,
                "below the largest sieve with mass retained above it",
            ));
        }
        Ok(())
    }

    /// Mass percentage passing the sieve of size `d_mm` (linear between sieves).
    pub fn passing_at(&self, d_mm: f64) -> f64 {
        let s = &self.sieves_mm;
        let p = &self.passing_percent;
        if d_mm <= s[0] {
            return p[0];
        }
        for i in 1..s.len() {
            if d_mm <= s[i] {
                let w = (d_mm - s[i - 1]) / (s[i] - s[i - 1]);
                return p[i - 1] + w * (p[i] - p[i - 1]);
            }
        }
        p[p.len() - 1]
    }

    /// The fractions between consecutive sieves whose lower sieve is at or
    /// above the cut-off.
    pub fn fractions_above_cutoff(&self) -> Vec<Fraction> {
        let mut out = Vec::new();
        for i in 1..self.sieves_mm.len() {
            if self.sieves_mm[i - 1] >= self.cutoff_mm {
                out.push(Fraction {
                    lower_mm: self.sieves_mm[i - 1],
                    upper_mm: self.sieves_mm[i],
                    mass_percent: self.passing_percent[i] - self.passing_percent[i - 1],
                });
            }
        }
        out
    }

    /// Eqn (24): the mass-weighted mean diameter of the fractions ≥ cut-off, mm.
    pub fn mean_diameter_mm(&self) -> f64 {
        let f = self.fractions_above_cutoff();
        let sw: f64 = f.iter().map(|x| x.mass_percent).sum();
        let swd: f64 = f.iter().map(|x| x.mass_percent * x.mid_mm()).sum();
        swd / sw
    }
}
