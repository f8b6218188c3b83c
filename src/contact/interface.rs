//! The matrix interface between two layered particles (paper eqns 21, 22).
//!
//! Eqn (21): L_int(r) = Lg + (R − z(r)), z(r) = √(R² − r²) (one curved
//! surface, as printed), or Lg + 2 (R − z(r)) when both spheres curve away
//! ([`GapGeometry::TwoSphere`]).
//!
//! Eqn (22): k34 = c Ẽb ∫₀^R r / L_int(r) dr. With u = √(R² − r²), r dr = −u du,
//! ∫₀^R r / (Lg + R − √(R² − r²)) dr = ∫₀^R u / (Lg + R − u) du
//! = (Lg + R) ln((Lg + R)/Lg) − R. The two-sphere integral is
//! ½ · (the one-sided one at gap Lg/2).

use super::ContactError;
use super::readings::{GapGeometry, InterfaceIntegral};
use std::cell::Cell;

/// How many curved surfaces a line crosses.
fn surfaces(g: GapGeometry) -> f64 {
    match g {
        GapGeometry::OneSided => 1.0,
        GapGeometry::TwoSphere => 2.0,
    }
}

/// Eqn (21): length of the co-axial interface line at radius `r` ≤ `big_r`.
pub fn interface_length(geometry: GapGeometry, lg: f64, big_r: f64, r: f64) -> f64 {
    lg + surfaces(geometry) * sagitta(big_r, r)
}

/// The sagitta R − √(R² − r²) of a sphere of radius R at radius r ≤ R, written
/// as r² / (R + √(R² − r²)): no cancellation near r = 0.
pub fn sagitta(big_r: f64, r: f64) -> f64 {
    let z = libm::sqrt(((big_r - r) * (big_r + r)).max(0.0));
    r * r / (big_r + z)
}

/// Closed form of ∫₀^R r / L_int(r) dr (m) for eqn (22).
///
/// One-sided: (Lg + R) ln(1 + R/Lg) − R = Lg [(1 + x) ln(1 + x) − x], x = R/Lg.
/// For a gap much wider than the radius (x < 0.1) the two terms nearly cancel,
/// so the bracket is summed as its series Σ_{n≥2} (−x)^n / (n (n − 1)).
pub fn integral_closed_form(geometry: GapGeometry, lg: f64, big_r: f64) -> f64 {
    match geometry {
        GapGeometry::OneSided => {
            let x = big_r / lg;
            if x < 0.1 {
                lg * wide_gap_series(x)
            } else {
                (lg + big_r) * libm::log1p(x) - big_r
            }
        }
        GapGeometry::TwoSphere => {
            0.5 * integral_closed_form(GapGeometry::OneSided, 0.5 * lg, big_r)
        }
    }
}

/// (1 + x) ln(1 + x) − x for 0 ≤ x < 0.1 without cancellation: the series
/// Σ_{n≥2} (−x)^n / (n (n − 1)), summed until a term no longer changes the sum.
fn wide_gap_series(x: f64) -> f64 {
    let mut sum = 0.0;
    let mut p = -x;
    for n in 2..60 {
        p *= -x;
        let term = p / f64::from(n * (n - 1));
        let next = sum + term;
        #[allow(
            clippy::float_cmp,
            reason = "stop when the term is below the sum's last bit"
        )]
        let converged = next == sum;
        sum = next;
        if converged {
            break;
        }
    }
    sum
}

/// Result of the numerical evaluation of eqn (22)'s integral.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadratureOutcome {
    /// The integral ∫₀^R r / L_int dr in m.
    pub integral: f64,
    /// The crate's error estimate, m.
    pub error_estimate: f64,
    /// Integrand evaluations over all pieces.
    pub evaluations: u32,
}

/// Relative accuracy asked of the quadrature.
pub const QUADRATURE_RTOL: f64 = 1e-14;

/// Eqn (22)'s integral by the `quadrature` crate (double-exponential rule),
/// on the printed integrand r / L_int(r), independent of the closed form.
///
/// The integrand is made dimensionless (x = r/R), so the crate's *absolute*
/// tolerance is a relative one; [0, 1] is split at √(2g)·4^k (g = Lg/R), where
/// the integrand x / (g + x²/2 + …) peaks for thin gaps. The integrand is
/// guarded: a non-finite value (which the crate silently turns into 0) is an
/// error, and so is an error estimate above the target.
///
/// # Errors
///
/// `ContactError` when an input is outside its range (naming the key), the film fills the gap, a phase stiffness is not finite, or the eqn (22) quadrature fails.
pub fn integral_quadrature(
    geometry: GapGeometry,
    lg: f64,
    big_r: f64,
) -> Result<QuadratureOutcome, ContactError> {
    if !(lg.is_finite() && lg > 0.0 && big_r.is_finite() && big_r > 0.0) {
        return Err(ContactError::Quadrature(format!(
            "gap {lg} m and radius {big_r} m must be finite and positive"
        )));
    }
    let g = lg / big_r;
    let f = |x: f64| x / interface_length(geometry, g, 1.0, x);
    let o = integrate_unit(f, libm::sqrt(2.0 * g / surfaces(geometry)), lg)?;
    Ok(QuadratureOutcome {
        integral: o.integral * big_r,
        error_estimate: o.error_estimate * big_r,
        evaluations: o.evaluations,
    })
}

/// ∫₀¹ f(x) dx of a dimensionless interface integrand (x = r/R) that peaks
/// where the gap and the sagitta meet, x ≈ `width` for thin gaps: [0, 1] is
/// split at width/4 · 4^k below 1/2, a coarse pass sets the scale, and the
/// crate's *absolute* tolerance is then [`QUADRATURE_RTOL`] of it (a relative
/// one). An error estimate above 100 × that, or a non-finite integrand, is
/// an error. `lg` (m) only labels the message. Shared by eqn (22) and the
/// unequal pair ([`super::pair`]).
///
/// # Errors
///
/// `ContactError::Quadrature` when the integrand is not finite or the rule misses its tolerance.
pub(crate) fn integrate_unit<F: Fn(f64) -> f64 + Copy>(
    f: F,
    width: f64,
    lg: f64,
) -> Result<QuadratureOutcome, ContactError> {
    let mut cuts = vec![0.0];
    let mut x = 0.25 * width;
    while x < 0.5 {
        cuts.push(x);
        x *= 4.0;
    }
    cuts.push(1.0);
    // A coarse pass sets the scale for the absolute tolerance.
    let mut coarse = 0.0;
    for p in cuts.windows(2) {
        coarse += integrate_guarded(f, p[0], p[1], 1e-6)?.integral;
    }
    if !(coarse.is_finite() && coarse > 0.0) {
        return Err(ContactError::Quadrature(format!(
            "coarse pass gave {coarse}"
        )));
    }
    let target = QUADRATURE_RTOL * coarse / (cuts.len() - 1) as f64;
    let mut total = 0.0;
    let mut err = 0.0;
    let mut evals = 0;
    for p in cuts.windows(2) {
        let o = integrate_guarded(f, p[0], p[1], target)?;
        total += o.integral;
        err += o.error_estimate;
        evals += o.num_function_evaluations;
    }
    if err.is_nan() || err > 100.0 * QUADRATURE_RTOL * total {
        return Err(ContactError::Quadrature(format!(
            "error estimate {err:e} exceeds 100 x {QUADRATURE_RTOL:e} x integral {total:e} (gap {lg} m)"
        )));
    }
    Ok(QuadratureOutcome {
        integral: total,
        error_estimate: err,
        evaluations: evals,
    })
}

/// `quadrature::integrate` with the integrand guarded: the crate replaces a
/// non-finite integrand value by 0 without saying so; here the first such
/// abscissa is recorded and the whole integration is an error.
///
/// # Errors
///
/// `ContactError` when an input is outside its range (naming the key), the film fills the gap, a phase stiffness is not finite, or the eqn (22) quadrature fails.
pub fn integrate_guarded<F: Fn(f64) -> f64>(
    f: F,
    a: f64,
    b: f64,
    target_absolute_error: f64,
) -> Result<quadrature::Output, ContactError> {
    let bad = Cell::new(None::<(f64, f64)>);
    let o = quadrature::integrate(
        |x| {
            let v = f(x);
            if !v.is_finite() && bad.get().is_none() {
                bad.set(Some((x, v)));
            }
            v
        },
        a,
        b,
        target_absolute_error,
    );
    match bad.get() {
        Some((x, v)) => Err(ContactError::Quadrature(format!(
            "integrand is {v} at x = {x}"
        ))),
        None if !o.integral.is_finite() => Err(ContactError::Quadrature(format!(
            "integral is {}",
            o.integral
        ))),
        None => Ok(o),
    }
}

/// The integral of eqn (22) by the chosen method, in m.
///
/// # Errors
///
/// `ContactError` when an input is outside its range (naming the key), the film fills the gap, a phase stiffness is not finite, or the eqn (22) quadrature fails.
pub fn integral(
    method: InterfaceIntegral,
    geometry: GapGeometry,
    lg: f64,
    big_r: f64,
) -> Result<f64, ContactError> {
    match method {
        InterfaceIntegral::ClosedForm => Ok(integral_closed_form(geometry, lg, big_r)),
        InterfaceIntegral::Quadrature => Ok(integral_quadrature(geometry, lg, big_r)?.integral),
    }
}

/// Eqn (22): k34 = c Ẽb ∫₀^R r / L_int dr.
pub fn k34(c: f64, eb_conf: f64, integral: f64) -> f64 {
    c * eb_conf * integral
}

#[cfg(test)]
mod tests {
    use super::{integral_closed_form, wide_gap_series};
    use crate::contact::GapGeometry;

    #[test]
    fn wide_gaps_keep_their_digits() {
        // Both branches agree where they meet (x = 0.1).
        let x = 0.1;
        let direct = (1.0 + x) * libm::log1p(x) - x;
        assert!(((wide_gap_series(x) - direct) / direct).abs() < 1e-14);
        // At x = 1e-6 the series' leading term x²/2 is the whole answer to 1e-6;
        // the direct form (cancellation of two terms ≈ x) would keep ~4 digits.
        let x = 1e-6;
        let s = wide_gap_series(x);
        // Reference (mpmath, 50-digit arithmetic), rounded to f64.
        let exact = 4.999_998_333_334_167e-13;
        assert!(((s - exact) / exact).abs() < 1e-15, "{s}");
        let cancelled = (1.0 + x) * libm::log1p(x) - x;
        assert!(
            ((cancelled - exact) / exact).abs() > 1e-12,
            "the direct form loses digits here"
        );
        // The integral is positive and falls like R²/(2 Lg) for a wide gap.
        let i = integral_closed_form(GapGeometry::OneSided, 1.0, 1e-4);
        assert!(((i - 0.5e-8) / 0.5e-8).abs() < 1e-4, "{i}");
    }
}
