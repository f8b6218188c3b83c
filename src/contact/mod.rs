//! Normal stiffness of one connection element: two layered particles joined
//! through a matrix interface (paper §4, eqns 6, 16–23).
//!
//! Sketch of the five springs in series along the centre line (Fig 3b):
//!
//! ```text
//!   centre i                                                 centre j
//!     1 ── particle ── 2 ─ film ─ 3 ── interface ── 4 ─ film ─ 5 ── particle ── 6
//!          k12 (17/18)    k23 (19)      k34 (21/22)    k45=k23      k56=k12
//!     └────── k13 (20) ──────┘                         └────── k46 = k13 ──────┘
//! ```
//!
//! | file | equations |
//! |---|---|
//! | [`readings`] | the named choices where the paper's equations disagree |
//! | [`phases`] | eqn (16) general bar integral; k12 (17/18), k23 (19), k13 (20 / series) |
//! | [`interface`] | L_int (21), k34 (22) by closed form and by quadrature |
//! | [`total`] | eqn (6) series sum, eqn (23) three-spring form, the whole element |
//! | [`pair`] | extension: eqns (16)–(23) for two particles of unequal radius and film |

use crate::numfmt::fmt_num;

pub mod interface;
pub mod pair;
pub mod phases;
pub mod readings;
pub mod total;

pub use readings::{
    FilmGap, FilmRadius, GapGeometry, InterfaceIntegral, K13Form, Prefactor, Readings,
};
pub use total::{ContactInput, ContactResult, element_stiffness};

impl ContactError {
    /// Is this the user's input (exit code 2) rather than a failure of the tool?
    pub fn is_input(&self) -> bool {
        !matches!(self, ContactError::Quadrature(_))
    }

    /// The scenario key the error is about, if one.
    pub fn field(&self) -> Option<&str> {
        match self {
            ContactError::Range(r) => Some(&r.field),
            ContactError::FilmFillsGap { .. } => Some("film.thickness_um"),
            _ => None,
        }
    }
}

/// Why a connection-element stiffness could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContactError {
    /// An input is outside its allowed range.
    #[error(transparent)]
    Range(#[from] crate::material::RangeError),
    /// The film leaves no gap for the interface.
    #[error(
        "film.thickness_um = {} um leaves no interface gap: with readings.film_gap = {reading} the gap is {} um - {shrink} x {} um = {} um; allowed range is [0, {}) um",
        fmt_num(*delta_um), fmt_num(*gap_um), fmt_num(*delta_um), fmt_num(*left_um), fmt_num(*max_um)
    )]
    FilmFillsGap {
        /// Film thickness δ in µm.
        delta_um: f64,
        /// Initial gap Lg0 in µm.
        gap_um: f64,
        /// How many film thicknesses the gap loses (1 or 2).
        shrink: f64,
        /// What is left, µm.
        left_um: f64,
        /// Largest admissible δ, µm.
        max_um: f64,
        /// The reading's name.
        reading: &'static str,
    },
    /// The quadrature of eqn (22) met a non-finite integrand value (the
    /// `quadrature` crate would otherwise count it as 0) or missed its tolerance.
    #[error("eqn (22) quadrature failed: {0}")]
    Quadrature(String),
    /// A phase stiffness left f64's range (or is not positive).
    #[error(
        "the two-particle stiffness {phase} = {} is not a finite positive number; the inputs that set it: {keys}",
        fmt_num(*value)
    )]
    NonFinite {
        /// Which stiffness.
        phase: &'static str,
        /// Its value.
        value: f64,
        /// The scenario keys it comes from.
        keys: &'static str,
    },
}
