//! Linear viscoelastic connection elements: a Prony-series relaxation
//! stiffness k(t) = κ [E∞ + Σ E_m e^(−t/τ_m)] (κ = element stiffness per unit
//! matrix modulus; τ_m in physical time, i.e. Table 1's t_m × a_T), and the
//! hereditary integral f(t) = ∫₀ᵗ k(t − s) dε(s) evaluated by the recursive
//! update with the strain linear within each step (exact for a piecewise
//! linear strain history):
//!
//! f_{n+1} = κ [E∞ ε_{n+1} + Σ h_m^{n+1}],
//! h_m^{n+1} = e^(−Δt/τ_m) h_m^n + E_m φ(Δt/τ_m) Δε,
//! φ(x) = (1 − e^(−x))/x, evaluated as (τ/Δt)·(−expm1(−Δt/τ)).
//!
//! φ is never formed as `1 − exp(−x)`: for a cold binder a_T reaches 1e19
//! (−70 °C), Δt/τ ~ 1e−20, and `1 − exp` cancels to 0, dropping every Prony
//! term (the response would jump to E∞). The incremental stiffness
//! κ [E∞ + Σ E_m φ(Δt/τ_m)] is the same at every step for a constant Δt, so
//! one factorisation serves the whole curve. Prony forms of eqn (1) (paper) as relaxation series: printed
//! E(t) = E0 − Σ E0 α e^(−t/τ) (E∞ = E0, E_m = −E0 α_m; rises with t);
//! relaxation E(t) = E0 (1 − Σα) + Σ E0 α e^(−t/τ).

use crate::material::{Prony, PronyForm};

/// A Prony relaxation modulus in physical time.
#[derive(Debug, Clone, PartialEq)]
pub struct Relaxation {
    /// Long-time modulus E∞, Pa.
    pub e_inf: f64,
    /// Terms (E_m in Pa, τ_m in s of physical time).
    pub terms: Vec<(f64, f64)>,
}

impl Relaxation {
    /// Eqn (1) in the chosen form, scaled by `factor`, with times shifted by `a_t` (WLF, eqn 2).
    pub fn from_prony(p: &Prony, form: PronyForm, factor: f64, a_t: f64) -> Self {
        let e0 = factor * p.e0_pa;
        match form {
            PronyForm::Printed => Self {
                e_inf: e0,
                terms: p
                    .terms
                    .iter()
                    .map(|t| (-e0 * t.alpha, t.tau_s * a_t))
                    .collect(),
            },
            PronyForm::Relaxation => Self {
                e_inf: e0 * (1.0 - p.alpha_sum()),
                terms: p
                    .terms
                    .iter()
                    .map(|t| (e0 * t.alpha, t.tau_s * a_t))
                    .collect(),
            },
        }
    }

    /// E(t), Pa.
    pub fn at(&self, t: f64) -> f64 {
        self.e_inf
            + self
                .terms
                .iter()
                .map(|&(e, tau)| e * libm::exp(-t / tau))
                .sum::<f64>()
    }

    /// Incremental modulus for a step Δt: E∞ + Σ E_m φ(Δt/τ_m).
    pub fn incremental(&self, dt: f64) -> f64 {
        self.e_inf + self.decay(dt).gain.iter().sum::<f64>()
    }

    /// The step coefficients for a step Δt: decay e^(−Δt/τ_m) and gain E_m φ(Δt/τ_m).
    pub fn decay(&self, dt: f64) -> Decay {
        Decay {
            factor: self
                .terms
                .iter()
                .map(|&(_, tau)| libm::exp(-dt / tau))
                .collect(),
            gain: self
                .terms
                .iter()
                .map(|&(e, tau)| e * tau / dt * (-libm::expm1(-dt / tau)))
                .collect(),
        }
    }

    /// Closed form of ∫₀ᵗ E(t − s) r ds for a constant strain rate r (tests).
    pub fn constant_rate_response(&self, r: f64, t: f64) -> f64 {
        r * (self.e_inf * t
            + self
                .terms
                .iter()
                .map(|&(e, tau)| e * tau * (-libm::expm1(-t / tau)))
                .sum::<f64>())
    }
}

/// Coefficients of one recursive step of length Δt (per Prony term).
#[derive(Debug, Clone, PartialEq)]
pub struct Decay {
    /// e^(−Δt/τ_m).
    pub factor: Vec<f64>,
    /// E_m φ(Δt/τ_m), Pa: the term's share of the incremental modulus.
    pub gain: Vec<f64>,
}

/// History of one scalar hereditary integral (per element).
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    /// h_m.
    pub h: Vec<f64>,
    /// Strain (elongation) at the last step.
    pub eps: f64,
}

impl History {
    /// Zero history for `n_terms` terms.
    pub fn new(n_terms: usize) -> Self {
        Self {
            h: vec![0.0; n_terms],
            eps: 0.0,
        }
    }

    /// Advance by one step to strain `eps_new`; returns f/κ at the new time.
    pub fn step(&mut self, rel: &Relaxation, d: &Decay, eps_new: f64) -> f64 {
        let de = eps_new - self.eps;
        for (m, h) in self.h.iter_mut().enumerate() {
            *h = d.factor[m] * *h + d.gain[m] * de;
        }
        self.eps = eps_new;
        rel.e_inf * eps_new + self.h.iter().sum::<f64>()
    }

    /// f/κ at the new time if the strain became `eps_new`, without storing it.
    pub fn peek(&self, rel: &Relaxation, d: &Decay, eps_new: f64) -> f64 {
        let de = eps_new - self.eps;
        let mut s = rel.e_inf * eps_new;
        for (m, h) in self.h.iter().enumerate() {
            s += d.factor[m] * h + d.gain[m] * de;
        }
        s
    }
}
