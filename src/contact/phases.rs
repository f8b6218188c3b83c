//! Stiffness of the particle and film phases (paper eqns 16–20).
//!
//! Every phase is a bundle of co-axial lines in parallel (eqn 16):
//! k = c · Ẽ · ∫₀^R r / L(r) dr, where c is the prefactor of the reading
//! [`Prefactor`] (π as printed in 16, 2π from the energy of eqns 11–14).

use super::readings::{K13Form, Prefactor};
use std::f64::consts::PI;

/// Which phase a prefactor is asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Particle hemisphere, k12 (eqns 17/18).
    Particle,
    /// Film disc, k23 (eqn 19).
    Film,
    /// Matrix interface, k34 (eqn 22).
    Interface,
}

/// The constant c of eqn (16), k = c Ẽ ∫ r/L dr, for a phase under a reading.
pub fn prefactor(reading: Prefactor, phase: Phase) -> f64 {
    match (reading, phase) {
        (Prefactor::Pi, _) => PI,
        (Prefactor::TwoPi, _) => 2.0 * PI,
        // Eqn (18) = 2π Ẽ Rp and eqn (19) = π Ẽf Rp²/δ = 2π Ẽf ∫₀^Rp r/δ dr.
        (Prefactor::AsPrinted, Phase::Particle | Phase::Film) => 2.0 * PI,
        // Eqn (22) prints π.
        (Prefactor::AsPrinted, Phase::Interface) => PI,
    }
}

/// Eqns (17)/(18): particle hemisphere, L(r) = √(Rp² − r²), so
/// ∫₀^Rp r / √(Rp² − r²) dr = Rp and k12 = c Ẽ Rp (= 2π Ẽ Rp, eqn 18, for c = 2π).
pub fn k12(c: f64, e_conf: f64, rp: f64) -> f64 {
    c * e_conf * rp
}

/// Eqn (19): film disc of radius Rp and height δ, L(r) = δ, so
/// ∫₀^Rp r/δ dr = Rp²/(2δ) and k23 = c Ẽf Rp² / (2δ) (= Ẽf π Rp² / δ for c = 2π).
/// Returns +∞ for δ = 0 (no film: no spring in the chain).
pub fn k23(c: f64, ef_conf: f64, rp: f64, delta: f64) -> f64 {
    if delta == 0.0 {
        f64::INFINITY
    } else {
        c * ef_conf * rp * rp / (2.0 * delta)
    }
}

/// k13: the particle and its film in series, by the chosen form.
///
/// * [`K13Form::Series`]: k12 k23 / (k12 + k23), the formula the text states
///   before eqn (20);
/// * [`K13Form::PrintedEqn20`]: k12 / (1 + Ẽf δ / (Ẽ Rp)), eqn (20) as printed
///   (with k12 of the reading; = 2π Ẽ Rp / (…) under 2π or as printed). The
///   series formula simplifies to k12 / (1 + k12/k23) = k12 / (1 + 2 Ẽ δ / (Ẽf Rp))
///   under 2π: the printed form inverts the modulus ratio.
pub fn k13(
    form: K13Form,
    k12: f64,
    k23: f64,
    e_conf: f64,
    ef_conf: f64,
    rp: f64,
    delta: f64,
) -> f64 {
    match form {
        K13Form::Series => series2(k12, k23),
        K13Form::PrintedEqn20 => k12 / (1.0 + ef_conf * delta / (e_conf * rp)),
    }
}

/// Two springs in series; an infinite spring drops out.
pub fn series2(a: f64, b: f64) -> f64 {
    if a.is_infinite() {
        b
    } else if b.is_infinite() {
        a
    } else {
        a * b / (a + b)
    }
}
