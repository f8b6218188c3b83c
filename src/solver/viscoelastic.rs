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

/// Below this x the closed forms of [`g_of`] and [`q_of`] cancel (to
/// ~3e-14 relative at it) and their series are used (truncated after the
/// x^14 term of g: < 1e-16 relative below it).
const SERIES_BELOW: f64 = 0.1;

/// g(x) = x − 2(1 − e^(−x)) + (1 − e^(−2x))/2 = ∫₀ˣ (1 − e^(−y))² dy; its
/// series Σ_{n≥3} (−1)^(n+1) (2^(n−1) − 2) xⁿ/n! = x³/3 − x⁴/4 + 7x⁵/60 − …
fn g_of(x: f64) -> f64 {
    if x < SERIES_BELOW {
        // Terms n = 3 … 14: xⁿ/n! by recurrence, 2^(n−1) − 2 exactly.
        let (mut term, mut sum) = (x * x * x / 6.0, 0.0);
        for n in 3..=14_i32 {
            let c = 2.0_f64.powi(n - 1) - 2.0;
            sum += if n % 2 == 1 { c * term } else { -c * term };
            term *= x / f64::from(n + 1);
        }
        sum
    } else {
        x + 2.0 * libm::expm1(-x) - 0.5 * libm::expm1(-2.0 * x)
    }
}

/// q(x) = (x + expm1(−x))/x² = Σ_{n≥2} (−x)^(n−2)/n! = 1/2 − x/6 + x²/24 − …
fn q_of(x: f64) -> f64 {
    if x < SERIES_BELOW {
        let (mut term, mut sum) = (0.5, 0.0);
        for n in 2..=14_i32 {
            sum += term;
            term *= -x / f64::from(n + 1);
        }
        sum
    } else {
        (x + libm::expm1(-x)) / (x * x)
    }
}

impl Relaxation {
    /// Is every branch a Maxwell arm with a positive stored energy
    /// (E∞ ≥ 0, every E_m > 0 and τ_m > 0)? The relaxation form is; the
    /// printed form (E_m = −E0 α_m) is not.
    pub fn has_branch_energies(&self) -> bool {
        self.e_inf >= 0.0 && self.terms.iter().all(|&(e, tau)| e > 0.0 && tau > 0.0)
    }
}

impl History {
    /// f/κ of the stored state: E∞ ε + Σ h_m.
    pub fn force(&self, rel: &Relaxation) -> f64 {
        rel.e_inf * self.eps + self.h.iter().sum::<f64>()
    }

    /// Stored energy per unit κ of a generalised Maxwell element, J/(N/m·Pa⁻¹):
    /// ½ E∞ ε² + Σ h_m²/(2 E_m), each h_m = E_m (ε − ε_v,m) the stress of
    /// arm m ([`Relaxation::has_branch_energies`]).
    pub fn energy(&self, rel: &Relaxation) -> f64 {
        0.5 * rel.e_inf * self.eps * self.eps
            + self
                .h
                .iter()
                .zip(&rel.terms)
                .map(|(h, &(e, _))| 0.5 * h * h / e)
                .sum::<f64>()
    }

    /// Energy the dashpots dissipate per unit κ over a step of length `dt`
    /// to strain `eps_new`, the strain linear within it (as the recursive
    /// update assumes): Σ_m ∫ h_m²/(E_m τ_m) dt with
    /// h_m(s) = h_m e^(−s/τ) + E_m τ_m r (1 − e^(−s/τ)), r = Δε/Δt, i.e.
    /// Σ_m [−h_m² expm1(−2x)/(2 E_m) + h_m Δε expm1(−x)²/x + E_m Δε² g(x)/x²],
    /// x = Δt/τ_m, g(x) = ∫₀ˣ (1 − e^(−y))² dy. Exact: with [`History::energy`]
    /// ΔU + D = ∫ f dε/κ over the step ([`History::step_work`]).
    pub fn step_dissipation(&self, rel: &Relaxation, dt: f64, eps_new: f64) -> f64 {
        let de = eps_new - self.eps;
        self.h
            .iter()
            .zip(&rel.terms)
            .map(|(&a, &(e, tau))| {
                let x = dt / tau;
                let em1 = libm::expm1(-x);
                -0.5 * a * a * libm::expm1(-2.0 * x) / e
                    + a * de * em1 * em1 / x
                    + e * de * de * g_of(x) / (x * x)
            })
            .sum()
    }

    /// ∫ f dε/κ over a step of length `dt` to strain `eps_new` (the strain
    /// linear within it): E∞ (ε₁² − ε₀²)/2 + Δε Σ_m [−h_m expm1(−x)/x
    /// + E_m Δε (x + expm1(−x))/x²], x = Δt/τ_m.
    pub fn step_work(&self, rel: &Relaxation, dt: f64, eps_new: f64) -> f64 {
        let de = eps_new - self.eps;
        0.5 * rel.e_inf * (eps_new * eps_new - self.eps * self.eps)
            + de * self
                .h
                .iter()
                .zip(&rel.terms)
                .map(|(&a, &(e, tau))| {
                    let x = dt / tau;
                    -a * libm::expm1(-x) / x + e * de * q_of(x)
                })
                .sum::<f64>()
    }
}

#[cfg(test)]
mod energy_tests {
    use super::*;

    /// Work = ΔU + D over single steps, for fast, balanced and slow arms
    /// (x from 1e-6 to 1000: the series of g and q, the closed forms, and
    /// either side of the switch at x = 0.1).
    #[test]
    fn step_energy_balances_the_work() {
        let rel = Relaxation {
            e_inf: 2.0e6,
            terms: vec![(5.0e6, 1e-3), (3.0e6, 0.1), (1.0e6, 1e4), (2.0e6, 1.0)],
        };
        for dt in [1e-2, 5e-2, 1.0, 2e-3, 9.9e-3, 0.0999, 0.1001, 0.5] {
            let d = rel.decay(dt);
            let mut h = History::new(3);
            for (n, eps) in [1e-4, 3e-4, 2e-4, -1e-4, 5e-4].into_iter().enumerate() {
                let w = h.step_work(&rel, dt, eps);
                let u0 = h.energy(&rel);
                let dis = h.step_dissipation(&rel, dt, eps);
                assert!(dis >= 0.0, "dissipation {dis}");
                let mut next = h.clone();
                next.step(&rel, &d, eps);
                let du = next.energy(&rel) - u0;
                let scale = w.abs().max(u0).max(1e-300);
                assert!(
                    (w - du - dis).abs() <= 1e-12 * scale,
                    "dt {dt} step {n}: W {w}, ΔU {du}, D {dis}"
                );
                h = next;
            }
        }
    }

    /// The dissipation against a fine midpoint sum of h²/(E τ) along the
    /// step's own closed-form h(s).
    #[test]
    fn step_dissipation_matches_a_fine_sum() {
        let rel = Relaxation {
            e_inf: 0.0,
            terms: vec![(4.0e6, 0.02), (1.0e6, 3.0)],
        };
        let mut h = History::new(2);
        h.h = vec![50.0, -20.0];
        h.eps = 1e-5;
        let (dt, eps1) = (0.1, 4e-5);
        let r = (eps1 - h.eps) / dt;
        let n = 200_000;
        let mut sum = 0.0;
        for i in 0..n {
            let s = (i as f64 + 0.5) * dt / n as f64;
            for (m, &(e, tau)) in rel.terms.iter().enumerate() {
                let hm = h.h[m] * (-s / tau).exp() + e * tau * r * (1.0 - (-s / tau).exp());
                sum += hm * hm / (e * tau) * dt / n as f64;
            }
        }
        let d = h.step_dissipation(&rel, dt, eps1);
        assert!((d - sum).abs() <= 1e-8 * d, "{d} against {sum}");
    }
}
