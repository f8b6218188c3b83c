//! Two particles of **unequal** radius (extension beyond the paper, issue 13):
//! eqns (16)–(23) with each particle's own radius and film.
//!
//! The paper takes R_i = R_j. Here particle i has bare radius Rp_i and film
//! δ_i, and the five springs of Fig 3b are
//!
//! ```text
//!   k13_i (eqns 17–20 with Rp_i, δ_i) ─ k34 (eqns 21–22 between R_1 ≠ R_2) ─ k13_j (Rp_j, δ_j)
//! ```
//!
//! * k13 of each particle: [`phases::k12`], [`phases::k23`], [`phases::k13`]
//!   with its own Rp and δ (the paper's formulas, unchanged);
//! * the radius in eqns (21)/(22): R_i = Rp_i + δ_i (reading `film_radius:
//!   adds`) or Rp_i;
//! * the interface gap: Lg = Lg0 − s (δ_i + δ_j)/2 with s the reading's
//!   shrink factor (0, 1, 2): for δ_i = δ_j it is the paper's Lg0 − s δ;
//! * the interface lines: co-axial lines of radius r ≤ ρ = min(R_1, R_2),
//!   each spanning the gap plus the sagitta h_i(r) = R_i − √(R_i² − r²) of the
//!   surfaces they meet. `two_sphere`: L = Lg + h_1 + h_2; `one_sided` (eqn 21
//!   as printed, one curved surface): L = Lg + (h_1 + h_2)/2, the mean
//!   sagitta. Both are eqn (21)'s readings for R_1 = R_2;
//! * k34 = c Ẽb ∫₀^ρ r / L(r) dr, k_total by eqn (23) with k46 = k13_j.
//!
//! ## The interface integral in closed form
//!
//! Two-sphere, gap g, R_1 ≥ R_2: I(g) = ∫₀^{R_2} r dr / (a − √(R_1² − r²) − √(R_2² − r²)),
//! a = g + R_1 + R_2. With u = √(R_2² − r²), s = √(u² + c), c = R_1² − R_2²,
//! and the denominator rationalised, (a − u − s)(a − u + s) = 2a (p − u),
//! p = (a² − c)/(2a), the integrand is u (a − u + s) / (2a (p − u)), whose
//! primitive is elementary (partial fractions and Euler's substitution).
//! With q = (a² + c)/(2a) = a − p and p − R_2 = g (g + 2R_1)/(2a) (written
//! so, not as a difference):
//!
//! ```text
//! 2a I = J1 − S + p K
//!   J1 = R_2²/2 − q R_2 + p q ln(p/(p − R_2))
//!   S  = R_1 R_2 / 2 + (c/4) ln((R_1 + R_2)/(R_1 − R_2))
//!   K  = −R_1 + √c − p ln(R_1 + R_2) − (c/a) ln √c
//!        + q ln((q R_1 + p R_2 + c)/(p − R_2)) − q ln((q + √c)/p)
//! ```
//!
//! One-sided: ∫ r/(Lg + (h_1 + h_2)/2) dr = 2 I(2 Lg). Against a 40- to
//! 50-digit quadrature (mpmath) the closed form keeps 1.1e-13 for R_1/R_2 ∈
//! [1 + 1e-9, 64] and g/R_2 ∈ [1e-4, 10]; wider gaps lose digits like the
//! equal-radius form (3.7e-12 at g/R_2 = 100), so above g/R_2 = 10 the
//! integral is taken by quadrature. For R_1 = R_2 exactly the paper's closed form
//! ([`interface::integral_closed_form`]) is used, so the equal-radius
//! element is the paper's to the last bit.

use super::phases::{self, Phase};
use super::readings::{GapGeometry, InterfaceIntegral, Readings};
use super::{ContactError, ContactInput, interface};

use crate::material::Elastic;

/// Above this gap-to-smaller-radius ratio the unequal closed form hands over
/// to quadrature (its terms cancel for wide gaps).
const WIDE_GAP: f64 = 10.0;

/// The two particles of one element and the shared solids, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairInput {
    /// Bare radii Rp_i, Rp_j, m.
    pub rp_m: [f64; 2],
    /// Film thicknesses δ_i, δ_j, m.
    pub delta_m: [f64; 2],
    /// Gap between the bare particles, m.
    pub gap0_m: f64,
    /// Particle solid.
    pub particle: Elastic,
    /// Film solid.
    pub film: Elastic,
    /// Interface (matrix bond) solid.
    pub bond: Elastic,
    /// The readings.
    pub readings: Readings,
}

/// What of the element does not depend on the matrix modulus: its two
/// layered particles and the interface integral. k34 is linear in Ẽb, so
/// k_total at any E_b is [`PairParts::k_total`] without a new integral.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairParts {
    /// k13 of particle i and of particle j, N/m.
    pub k13: [f64; 2],
    /// ∫₀^ρ r / L(r) dr, m.
    pub integral_m: f64,
    /// The constant c of eqn (22) under the reading.
    pub c34: f64,
    /// The interface gap Lg used, m.
    pub gap_m: f64,
}

impl PairParts {
    /// Eqn (23) at interface modulus `bond`: k34 = c Ẽb I.
    pub fn k_total(&self, bond: Elastic) -> f64 {
        let k34 = interface::k34(self.c34, bond.confined_modulus(), self.integral_m);
        super::total::eqn23(self.k13[0], k34, self.k13[1])
    }
}

impl PairInput {
    /// The equal-radius input of the paper's element as a pair.
    pub fn from_equal(c: &ContactInput) -> Self {
        Self {
            rp_m: [c.rp_m; 2],
            delta_m: [c.delta_m; 2],
            gap0_m: c.gap0_m,
            particle: c.particle,
            film: c.film,
            bond: c.bond,
            readings: c.readings,
        }
    }

    /// Interface gap Lg = Lg0 − s (δ_i + δ_j)/2.
    pub fn gap(&self) -> f64 {
        let s = self.readings.film_gap.shrink_factor();
        self.gap0_m - s * 0.5 * (self.delta_m[0] + self.delta_m[1])
    }

    /// Radius of layered particle `k` in eqns (21)/(22).
    pub fn radius(&self, k: usize) -> f64 {
        match self.readings.film_radius {
            super::FilmRadius::Adds => self.rp_m[k] + self.delta_m[k],
            super::FilmRadius::Neglected => self.rp_m[k],
        }
    }
}

/// Eqn (21) generalised: the interface line at radius r ≤ min(R_1, R_2).
pub fn interface_length(geometry: GapGeometry, lg: f64, r1: f64, r2: f64, r: f64) -> f64 {
    lg + weight(geometry) * (interface::sagitta(r1, r) + interface::sagitta(r2, r))
}

/// The weight w of the two sagittas: ½ one-sided (eqn 21 as printed), 1 two-sphere.
fn weight(geometry: GapGeometry) -> f64 {
    match geometry {
        GapGeometry::OneSided => 0.5,
        GapGeometry::TwoSphere => 1.0,
    }
}

/// The two-sphere integral I(g) in closed form for r1 ≠ r2 (module doc).
pub fn two_sphere_closed_form(g: f64, r1: f64, r2: f64) -> f64 {
    let (r1, r2) = if r1 >= r2 { (r1, r2) } else { (r2, r1) };
    let a = g + r1 + r2;
    let c = (r1 - r2) * (r1 + r2);
    let sc = libm::sqrt(c);
    let q = (a * a + c) / (2.0 * a);
    let p = (a * a - c) / (2.0 * a);
    let pm = g * (g + 2.0 * r1) / (2.0 * a);
    let j1 = 0.5 * r2 * r2 - q * r2 + p * q * libm::log(p / pm);
    let s = 0.5 * r2 * r1 + 0.25 * c * libm::log((r1 + r2) / (r1 - r2));
    let k = -r1 + sc - p * libm::log(r1 + r2) - (c / a) * libm::log(sc)
        + q * libm::log((q * r1 + p * r2 + c) / pm)
        - q * libm::log((q + sc) / p);
    (j1 - s + p * k) / (2.0 * a)
}

/// ∫₀^ρ r / L(r) dr by the guarded quadrature, on the dimensionless
/// integrand x = r/ρ, split where the thin-gap peak sits.
///
/// # Errors
///
/// `ContactError::Quadrature` when an input is not finite and positive or
/// the rule misses its tolerance.
pub fn integral_quadrature(
    geometry: GapGeometry,
    lg: f64,
    r1: f64,
    r2: f64,
) -> Result<f64, ContactError> {
    if ![lg, r1, r2].iter().all(|v| v.is_finite() && *v > 0.0) {
        return Err(ContactError::Quadrature(format!(
            "gap {lg} m and radii {r1}, {r2} m must be finite and positive"
        )));
    }
    let rho = r1.min(r2);
    let (g, a, b) = (lg / rho, r1 / rho, r2 / rho);
    let f = |x: f64| x / interface_length(geometry, g, a, b, x);
    // Thin gaps: L ≈ g + w x² (1/a + 1/b)/2 peaks at x ≈ √(2g / (w (1/a + 1/b))).
    let width = libm::sqrt(2.0 * g / (weight(geometry) * (1.0 / a + 1.0 / b)));
    Ok(interface::integrate_unit(f, width, lg)?.integral * rho)
}

/// The interface integral of an unequal pair by the reading's method; for
/// equal radii the paper's own function.
///
/// # Errors
///
/// `ContactError::Quadrature` when the quadrature fails.
pub fn integral(
    method: InterfaceIntegral,
    geometry: GapGeometry,
    lg: f64,
    r1: f64,
    r2: f64,
) -> Result<f64, ContactError> {
    #[allow(clippy::float_cmp, reason = "the paper's case is exactly equal radii")]
    if r1 == r2 {
        return interface::integral(method, geometry, lg, r1);
    }
    let (w, g) = match geometry {
        GapGeometry::OneSided => (2.0, 2.0 * lg),
        GapGeometry::TwoSphere => (1.0, lg),
    };
    match method {
        InterfaceIntegral::ClosedForm if g <= WIDE_GAP * r1.min(r2) => {
            Ok(w * two_sphere_closed_form(g, r1, r2))
        }
        _ => integral_quadrature(geometry, lg, r1, r2),
    }
}

/// Everything of one unequal element but the matrix modulus.
///
/// # Errors
///
/// `ContactError` when an input is out of range (naming the key), the films
/// fill the gap, a phase stiffness is not finite, or the quadrature fails.
pub fn pair_parts(input: &PairInput) -> Result<PairParts, ContactError> {
    // Each particle's own range checks (the paper's, with the gap check
    // below done for the pair, not per particle).
    use crate::material::RangeError;
    input.particle.validate("particle")?;
    input.film.validate("film")?;
    input.bond.validate("interface")?;
    for k in 0..2 {
        if !(input.rp_m[k].is_finite() && input.rp_m[k] > 0.0) {
            return Err(RangeError::new(
                "particle.diameter_mm (a particle's radius)",
                input.rp_m[k] * 1e3,
                "(0, +inf) mm",
            )
            .into());
        }
        if !(input.delta_m[k].is_finite() && input.delta_m[k] >= 0.0) {
            return Err(RangeError::new(
                "film.thickness_um",
                input.delta_m[k] * 1e6,
                "[0, +inf) um",
            )
            .into());
        }
    }
    if !(input.gap0_m.is_finite() && input.gap0_m > 0.0) {
        return Err(RangeError::new(
            "the element's gap (network.min_gap_mm floors it)",
            input.gap0_m * 1e3,
            "(0, +inf) mm",
        )
        .into());
    }
    let lg = input.gap();
    if lg <= 0.0 {
        let s = input.readings.film_gap.shrink_factor();
        let d = 0.5 * (input.delta_m[0] + input.delta_m[1]);
        return Err(ContactError::FilmFillsGap {
            delta_um: d * 1e6,
            gap_um: input.gap0_m * 1e6,
            shrink: s,
            left_um: lg * 1e6,
            max_um: input.gap0_m * 1e6 / s.max(f64::MIN_POSITIVE),
            reading: input.readings.film_gap.name(),
        });
    }
    let rd = input.readings;
    let e = input.particle.confined_modulus();
    let ef = input.film.confined_modulus();
    let k13: [f64; 2] = std::array::from_fn(|k| {
        let (rp, d) = (input.rp_m[k], input.delta_m[k]);
        let k12 = phases::k12(phases::prefactor(rd.prefactor, Phase::Particle), e, rp);
        let k23 = phases::k23(phases::prefactor(rd.prefactor, Phase::Film), ef, rp, d);
        phases::k13(rd.k13_form, k12, k23, e, ef, rp, d)
    });
    let integral_m = integral(
        rd.interface_integral,
        rd.gap_geometry,
        lg,
        input.radius(0),
        input.radius(1),
    )?;
    let parts = PairParts {
        k13,
        integral_m,
        c34: phases::prefactor(rd.prefactor, Phase::Interface),
        gap_m: lg,
    };
    let k = parts.k_total(input.bond);
    if !(k.is_finite() && k > 0.0) {
        return Err(ContactError::NonFinite {
            phase: "k_total",
            value: k,
            keys: "particle.youngs_modulus_pa, film.youngs_modulus_pa, interface.youngs_modulus_pa",
        });
    }
    Ok(parts)
}
