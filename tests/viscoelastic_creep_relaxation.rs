//! One viscoelastic element (src/solver/viscoelastic.rs): the recursive
//! Prony update against the closed-form relaxation and creep of linear
//! viscoelasticity (e.g. Findley, Lai & Onaran, *Creep and Relaxation of
//! Nonlinear Viscoelastic Materials*, 1976, ch. 5).
//!
//! * Relaxation: strain ramped to ε₀ over the first step Δt, then held:
//!
//!   ```text
//!   σ(t) = (ε₀/Δt) ∫₀^Δt E(t − s) ds
//!        = (ε₀/Δt) [E∞ Δt + Σ E_m τ_m (e^(−(t−Δt)/τ_m) − e^(−t/τ_m))] → ε₀ E(t)
//!   ```
//!
//!   The update is exact for piecewise-linear strain: 1e-12 relative (the
//!   difference of exponentials is evaluated as e^(−t/τ) expm1(Δt/τ)).
//! * Creep of the standard linear solid E(t) = E∞ + E₁ e^(−t/τ) under a
//!   constant stress σ₀ applied at t = 0: ε(t) = σ₀ J(t),
//!   J(t) = 1/E∞ − (1/E∞ − 1/(E∞ + E₁)) e^(−t/τ_c), τ_c = τ (E∞ + E₁)/E∞.
//!   Stress control inverts the update each step (E_incr Δε = σ₀ − σ_hist);
//!   piecewise-linear strain is an approximation here, so the error falls
//!   with Δt² (checked: halving Δt divides it by about 4) and is below 1e-5
//!   relative at Δt = τ/100.
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "small test sizes and ids, far below the target types' ranges; non-negative by construction in this test"
)]
use asphalt_dem::solver::viscoelastic::{History, Relaxation};

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn relaxation_after_a_one_step_ramp() {
    // Table 1's shape at 20 °C (a_T = 1), relaxation form.
    let r = Relaxation {
        e_inf: 0.6e6,
        terms: vec![(41.6e6, 0.113), (3.8e6, 2.96), (0.9e6, 17.5)],
    };
    let (dt, eps0) = (1e-3, 2e-3);
    let decay = r.decay(dt);
    let mut h = History::new(r.terms.len());
    for n in 1..=5000 {
        let t = n as f64 * dt;
        let s = h.step(&r, &decay, eps0);
        let exact = eps0 / dt
            * (r.e_inf * dt
                + r.terms
                    .iter()
                    .map(|&(e, tau)| e * tau * libm::exp(-t / tau) * libm::expm1(dt / tau))
                    .sum::<f64>());
        assert!(rel(s, exact) < 1e-12, "t = {t}: {s} vs {exact}");
        if n == 5000 {
            // Long after the ramp the stress is ε₀ E(t) (ramp effect O(Δt/τ)).
            assert!(rel(s, eps0 * r.at(t)) < 1e-3);
        }
    }
}

/// Creep strain at time `t_end` by stress-controlled steps of `dt`; the load
/// step at t = 0 is the limit Δt → 0 of the update (E_incr → E(0)).
fn creep(r: &Relaxation, sigma0: f64, dt: f64, t_end: f64) -> Vec<(f64, f64)> {
    let mut h = History::new(r.terms.len());
    let eps0 = sigma0 / r.at(0.0);
    for (m, &(e, _)) in r.terms.iter().enumerate() {
        h.h[m] = e * eps0;
    }
    h.eps = eps0;
    let decay = r.decay(dt);
    let e_incr = r.incremental(dt);
    let mut out = vec![(0.0, eps0)];
    let steps = (t_end / dt).round() as usize;
    for n in 1..=steps {
        let hist = h.peek(r, &decay, h.eps);
        let eps = h.eps + (sigma0 - hist) / e_incr;
        let s = h.step(r, &decay, eps);
        assert!(rel(s, sigma0) < 1e-12);
        out.push((n as f64 * dt, eps));
    }
    out
}

#[test]
fn creep_of_the_standard_linear_solid() {
    let (e_inf, e1, tau) = (1.0e6, 4.0e6, 0.5);
    let r = Relaxation {
        e_inf,
        terms: vec![(e1, tau)],
    };
    let sigma0 = 1.0e4;
    let tau_c = tau * (e_inf + e1) / e_inf;
    let j = |t: f64| 1.0 / e_inf - (1.0 / e_inf - 1.0 / (e_inf + e1)) * libm::exp(-t / tau_c);
    let worst = |dt: f64| {
        creep(&r, sigma0, dt, 5.0 * tau_c)
            .iter()
            .map(|&(t, e)| rel(e, sigma0 * j(t)))
            .fold(0.0, f64::max)
    };
    let (e1_, e2_) = (worst(tau / 100.0), worst(tau / 200.0));
    eprintln!(
        "creep: worst relative error {e1_:.3e} (dt = tau/100), {e2_:.3e} (tau/200), ratio {:.2}",
        e1_ / e2_
    );
    assert!(e1_ < 1e-5);
    let ratio = e1_ / e2_;
    assert!((3.5..4.5).contains(&ratio), "order: ratio {ratio}");
}
