//! Prony series of the bitumen matrix (paper eqn 1, Table 1).
//!
//! The paper prints eqn (1) as E(t) = E0 (1 − Σ α_m e^(−t/t_m)). With Table 1's
//! constants that curve *rises* from 0.013·E0 at t = 0 to E0 as t → ∞, which is
//! a creep-like shape, not a relaxation modulus. The physical relaxation form
//! (a generalised Maxwell / standard-solid series) is
//! E(t) = E0 [1 − Σ α_m (1 − e^(−t/t_m))], which falls from E0 to
//! E0 (1 − Σ α_m). Both are provided; which one a run uses is the scenario's
//! `readings.prony_form` (see docs/errata.md, E-PRONY).

use super::RangeError;
use serde::{Deserialize, Serialize};

/// Table 1: E0 = 46 MPa.
pub const TABLE1_E0_PA: f64 = 46.0e6;
/// Table 1: the two Prony terms (α_m, t_m in s).
pub const TABLE1_TERMS: [(f64, f64); 2] = [(0.905, 0.113), (0.082, 2.960)];

/// Which algebraic form of eqn (1) to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PronyForm {
    /// Eqn (1) as printed: E0 (1 − Σ α e^(−t/τ)); rises with time.
    Printed,
    /// Relaxation form: E0 [1 − Σ α (1 − e^(−t/τ))]; falls with time.
    Relaxation,
}

/// One term of the series.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PronyTerm {
    /// Weight α_m (dimensionless, Table 1 "Factor").
    pub alpha: f64,
    /// Time constant t_m in s (Table 1 "Time", at the reference temperature).
    pub tau_s: f64,
}

/// A Prony series with instantaneous modulus E0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Prony {
    /// E0 in Pa (the "time-independent elasticity constant" of §1.2).
    pub e0_pa: f64,
    /// The terms.
    pub terms: Vec<PronyTerm>,
}

impl Prony {
    /// Table 1 of the paper.
    pub fn table1() -> Self {
        Self {
            e0_pa: TABLE1_E0_PA,
            terms: TABLE1_TERMS
                .iter()
                .map(|&(alpha, tau_s)| PronyTerm { alpha, tau_s })
                .collect(),
        }
    }

    /// Check: E0 > 0, every α in [0, 1], Σα < 1, every τ > 0.
    ///
    /// # Errors
    ///
    /// `RangeError` naming the key and its allowed range.
    pub fn validate(&self, field: &str) -> Result<(), RangeError> {
        super::require_modulus(&format!("{field}.e0_pa"), self.e0_pa)?;
        let mut sum = 0.0;
        for (i, t) in self.terms.iter().enumerate() {
            if !(t.alpha.is_finite() && (0.0..=1.0).contains(&t.alpha)) {
                return Err(RangeError::new(
                    format!("{field}.terms[{i}].alpha"),
                    t.alpha,
                    "[0, 1]",
                ));
            }
            super::require_in(
                &format!("{field}.terms[{i}].tau_s"),
                t.tau_s,
                f64::MIN_POSITIVE,
                1e12,
                "(0, 1e12] s",
            )?;
            sum += t.alpha;
        }
        if sum >= 1.0 {
            return Err(RangeError::new(
                format!("{field}.terms[*].alpha (sum)"),
                sum,
                "[0, 1) for the sum of all alpha",
            ));
        }
        Ok(())
    }

    /// Σ α_m.
    pub fn alpha_sum(&self) -> f64 {
        self.terms.iter().map(|t| t.alpha).sum()
    }

    /// Eqn (1) in the chosen form at (reduced) time `t` in s.
    pub fn modulus(&self, form: PronyForm, t: f64) -> f64 {
        match form {
            PronyForm::Printed => self.modulus_printed(t),
            PronyForm::Relaxation => self.modulus_relaxation(t),
        }
    }

    /// Eqn (1) as printed: E0 (1 − Σ α_m e^(−t/t_m)).
    pub fn modulus_printed(&self, t: f64) -> f64 {
        let s: f64 = self
            .terms
            .iter()
            .map(|m| m.alpha * libm::exp(-t / m.tau_s))
            .sum();
        self.e0_pa * (1.0 - s)
    }

    /// Relaxation form: E0 [1 − Σ α_m (1 − e^(−t/t_m))]; 1 − e^(−x) as
    /// −expm1(−x), exact for small x (no cancellation).
    pub fn modulus_relaxation(&self, t: f64) -> f64 {
        let s: f64 = self
            .terms
            .iter()
            .map(|m| m.alpha * -libm::expm1(-t / m.tau_s))
            .sum();
        self.e0_pa * (1.0 - s)
    }

    /// Long-time (equilibrium) value of the chosen form.
    pub fn modulus_long_time(&self, form: PronyForm) -> f64 {
        match form {
            PronyForm::Printed => self.e0_pa,
            PronyForm::Relaxation => self.e0_pa * (1.0 - self.alpha_sum()),
        }
    }
}
