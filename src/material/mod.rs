//! Materials of the model (paper §1.2 and §5.2).
//!
//! One file per concept:
//!
//! | file | paper | what |
//! |---|---|---|
//! | [`elastic`] | eqn (10) | isotropic elastic solid, confined modulus Ẽ = E/(1−ν²) |
//! | [`prony`] | eqn (1), Table 1 | Prony series of the bitumen matrix (printed and relaxation forms) |
//! | [`wlf`] | eqn (2) | Williams–Landel–Ferry temperature shift |
//! | [`film`] | eqn (3) | bitumen film thickness law δ = B·D^m |
//! | [`gradation`] | eqn (24), Fig 9 | sieve curve → mean particle size |
//! | [`matrix`] | eqn (25), Fig 10 | matrix thickness between particles, mastic stiffening factor |

pub mod elastic;
pub mod film;
pub mod gradation;
pub mod matrix;
pub mod mix;
pub mod prony;
pub mod wlf;

pub use elastic::Elastic;
pub use film::FilmLaw;
pub use gradation::Gradation;
pub use mix::{Mix, Volumetrics};
pub use prony::{Prony, PronyForm, PronyTerm};
pub use wlf::Wlf;

/// A material input outside its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {}: allowed range is {allowed}", shown.clone().unwrap_or_else(|| crate::numfmt::fmt_num(*value)))]
pub struct RangeError {
    /// Dotted scenario key (or parameter name) of the offending value.
    pub field: String,
    /// The value given (NaN for a choice, see `shown`).
    pub value: f64,
    /// The allowed range, in words.
    pub allowed: String,
    /// The value as text, for a choice (an enum value) rather than a number.
    pub shown: Option<String>,
}

impl RangeError {
    /// `field = value` is outside `allowed` (the range in words).
    pub fn new(field: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            value,
            allowed: allowed.into(),
            shown: None,
        }
    }

    /// A choice (enum value) `field = shown` that is not allowed here.
    pub fn choice(field: impl Into<String>, shown: &str, allowed: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            value: f64::NAN,
            allowed: allowed.into(),
            shown: Some(shown.to_owned()),
        }
    }
}

/// Largest modulus any input may have, Pa: 1e13 is ten times diamond's
/// (1.2e12); beyond it the products of eqns (10)–(23) leave f64's range.
pub const MAX_MODULUS_PA: f64 = 1e13;
/// Smallest modulus any input may have, Pa: softer than any binder at any
/// temperature; far below it (1e-308) the stiffnesses underflow to 0.
pub const MIN_MODULUS_PA: f64 = 1.0;

/// `Ok(())` when `value` is a modulus in [[`MIN_MODULUS_PA`], [`MAX_MODULUS_PA`]].
///
/// # Errors
///
/// `RangeError` naming the key and its allowed range.
pub fn require_modulus(field: &str, value: f64) -> Result<(), RangeError> {
    if value.is_finite() && (MIN_MODULUS_PA..=MAX_MODULUS_PA).contains(&value) {
        Ok(())
    } else {
        Err(RangeError::new(
            field,
            value,
            "[1, 1e13] Pa (1 Pa: softer than any binder; 1e13: ten times diamond's modulus)",
        ))
    }
}

/// `Ok(())` when `value` is finite and in [lo, hi] (`what` states the range in words).
///
/// # Errors
///
/// `RangeError` naming the key and its allowed range.
pub fn require_in(field: &str, value: f64, lo: f64, hi: f64, what: &str) -> Result<(), RangeError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(RangeError::new(field, value, what))
    }
}

/// `Ok(())` when `value` is finite and strictly positive.
///
/// # Errors
///
/// `RangeError` naming the key and its allowed range.
pub fn require_positive(field: &str, value: f64) -> Result<(), RangeError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(RangeError::new(field, value, "(0, +inf)"))
    }
}
