//! Failure of the connection elements (extension beyond the paper, issue 14;
//! the paper's model is linear to the end of its curve, its conclusions say
//! stage III is not modelled). Switched on by the scenario section
//! `failure` (`law: brittle | linear_softening`); absent or `law: none`,
//! every path is the paper's linear one, unchanged.
//!
//! | file | what |
//! |---|---|
//! | [`law`] | the saw-tooth of one element: brittle, linear softening with G_f |
//! | this file | the scenario section, each element's area, strength and teeth |
//!
//! **The limit is on force.** Element e carries f_t,e = σ_t A_e w_e in
//! tension (compression never damages it), with σ_t = `tensile_strength_pa`,
//! A_e its cross-section and w_e its strength scatter (mean 1).
//!
//! **Cross-sections.** A Voronoi tessellation of the particle centres
//! satisfies Σ_e A_e L_e / 3 = V (each facet is the base of two pyramids of
//! height L_e/2). The network does not store facets, so the areas are taken
//! proportional to L_e², scaled to satisfy that identity over the specimen
//! volume V: A_e = L_e² · 3V / Σ L³. A crack plane crossing the specimen then
//! cuts elements whose areas sum to about its own area, at any resolution.
//!
//! **Scatter.** Optional: w_e from a Weibull distribution of modulus m
//! (`strength_weibull_modulus`, scaled to mean 1), drawn in element order
//! from its own stream of the specimen seed (`Stream::Strength`), so the
//! packing's random sequence is untouched.
//!
//! **Damage with viscoelasticity.** f = s_i f_ve: the undamaged element's
//! hereditary (or secant) force f_ve keeps its own history, driven by the
//! element's elongation whatever its damage; the tooth factor s_i = 1 − ω
//! scales it. The teeth are placed with the reference stiffness k₀ = k_n(E_ref)
//! (E_ref the long-time modulus), so the energy statement of [`law`] holds
//! exactly for rate-independent elements and approximately otherwise.

pub mod law;
pub mod stone;

pub use law::{Law, Softening, Teeth};
use serde::{Deserialize, Serialize};

/// Which elements an event advances, at one head displacement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Events {
    /// The most critical element (largest force over strength), then a
    /// re-solve: sequentially linear, the default.
    MostCritical,
    /// Every element over its strength at once, then a re-solve: what the
    /// engines do (LAMMPS' `fix bond/break` at an equilibrium); fewer
    /// solves where many elements go together, a different cascade.
    AllOver,
}

impl Events {
    /// The rule's name as the scenario spells it (`failure.events`).
    pub fn name(self) -> &'static str {
        match self {
            Events::MostCritical => "most_critical",
            Events::AllOver => "all_over",
        }
    }
}

/// Scenario section `failure` (every key has a default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FailureConfig {
    /// `none` (default: the paper's linear model), `brittle` or `linear_softening`.
    pub law: Law,
    /// Tensile strength σ_t of an element's cross-section, Pa.
    pub tensile_strength_pa: f64,
    /// Fracture energy G_f, J/m² (`linear_softening`).
    pub fracture_energy_j_per_m2: f64,
    /// Teeth of the saw-tooth (`linear_softening`), [2, 1000].
    pub teeth: u16,
    /// Weibull modulus m of the strength scatter; 0: every element has σ_t.
    pub strength_weibull_modulus: f64,
    /// Secant factor left to a broken element (keeps the system positive definite).
    pub residual_fraction: f64,
    /// The curve goes on (at the step of `marshall`) to this head displacement, mm …
    pub max_displacement_mm: f64,
    /// … or until, after the peak, the force falls below this fraction of it.
    pub stop_fraction: f64,
    /// Stone-on-stone contact between particles whose surfaces meet
    /// ([`stone`]); off by default: an experimental option (docs/limitations.md).
    pub stone_contact: bool,
    /// Candidate pairs of the stone contact: initial gap (minus films) up to this, mm.
    pub contact_margin_mm: f64,
    /// `most_critical` (default) or `all_over`: the elements an event advances.
    pub events: Events,
    /// Where the strength parameters come from.
    pub provenance: String,
}

impl Default for FailureConfig {
    fn default() -> Self {
        Self {
            law: Law::None,
            tensile_strength_pa: 0.5e6,
            fracture_energy_j_per_m2: 300.0,
            teeth: 10,
            strength_weibull_modulus: 0.0,
            residual_fraction: 1e-6,
            max_displacement_mm: 10.0,
            stop_fraction: 0.3,
            stone_contact: false,
            contact_margin_mm: 0.5,
            events: Events::MostCritical,
            provenance: "assumed (docs/model.md, Failure): not from the paper, not fitted"
                .to_owned(),
        }
    }
}

impl FailureConfig {
    /// Is failure switched off (the section is then left out of a resolved scenario)?
    pub fn is_off(&self) -> bool {
        !self.enabled()
    }

    /// Teeth of the elements' law: an element past its last one is broken.
    pub fn teeth_count(&self) -> u16 {
        match self.law {
            Law::LinearSoftening => self.teeth,
            Law::None | Law::Brittle => 1,
        }
    }

    /// Is failure switched on?
    pub fn enabled(&self) -> bool {
        self.law != Law::None
    }

    /// Check the ranges (named keys).
    ///
    /// # Errors
    ///
    /// `RangeError` naming the key and its allowed range.
    pub fn validate(
        &self,
        marshall_max_mm: f64,
        specimen_diameter_mm: f64,
    ) -> Result<(), crate::material::RangeError> {
        use crate::material::{RangeError, require_in};
        // Each key's own range, whatever the law: a section is checked
        // whole (a value the law does not use now is still refused).
        require_in(
            "failure.tensile_strength_pa",
            self.tensile_strength_pa,
            1.0,
            1e10,
            "[1, 1e10] Pa",
        )?;
        require_in(
            "failure.fracture_energy_j_per_m2",
            self.fracture_energy_j_per_m2,
            1e-6,
            1e7,
            "[1e-6, 1e7] J/m^2",
        )?;
        if !(2..=1000).contains(&self.teeth) {
            return Err(RangeError::new(
                "failure.teeth",
                f64::from(self.teeth),
                "[2, 1000]",
            ));
        }
        let m = self.strength_weibull_modulus;
        if !(m.is_finite() && (m == 0.0 || (1.0..=100.0).contains(&m))) {
            return Err(RangeError::new(
                "failure.strength_weibull_modulus",
                m,
                "0 (no scatter) or [1, 100]",
            ));
        }
        require_in(
            "failure.residual_fraction",
            self.residual_fraction,
            1e-12,
            1e-2,
            "[1e-12, 1e-2]",
        )?;
        require_in(
            "failure.contact_margin_mm",
            self.contact_margin_mm,
            0.0,
            0.5 * specimen_diameter_mm,
            "[0, specimen radius] mm",
        )?;
        require_in(
            "failure.stop_fraction",
            self.stop_fraction,
            0.0,
            0.99,
            "[0, 0.99] (0: run to failure.max_displacement_mm)",
        )?;
        if !self.enabled() {
            if self.stone_contact {
                // A switch that would do nothing: the contacts engage once
                // bonds fail, and with no law none does.
                return Err(RangeError::choice(
                    "failure.stone_contact",
                    "true",
                    "false with failure.law: none (stone contacts act once bonds fail; set failure.law: brittle or linear_softening to use them)",
                ));
            }
            // The curve's end follows marshall.max_displacement_mm alone.
            return Ok(());
        }
        if self.law == Law::LinearSoftening && self.residual_fraction * f64::from(self.teeth) >= 1.0
        {
            return Err(RangeError::new(
                "failure.teeth",
                f64::from(self.teeth),
                format!(
                    "[2, {}) with failure.residual_fraction = {} (the last tooth's secant, about 1/teeth, must stay above the residual)",
                    crate::numfmt::fmt_num((1.0 / self.residual_fraction).ceil()),
                    crate::numfmt::fmt_num(self.residual_fraction)
                ),
            ));
        }
        if !(self.max_displacement_mm.is_finite()
            && self.max_displacement_mm >= marshall_max_mm
            && self.max_displacement_mm < 0.5 * specimen_diameter_mm)
        {
            return Err(RangeError::new(
                "failure.max_displacement_mm",
                self.max_displacement_mm,
                format!(
                    "[marshall.max_displacement_mm = {}, specimen radius {}) mm",
                    crate::numfmt::fmt_num(marshall_max_mm),
                    crate::numfmt::fmt_num(0.5 * specimen_diameter_mm)
                ),
            ));
        }
        Ok(())
    }
}

/// Why the elements' failure data cannot be formed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FailureError {
    /// An element whose softening envelope would snap back (δ_f ≤ δ₀).
    #[error(
        "failure.fracture_energy_j_per_m2 = {}: element {element} would snap back (its ultimate elongation 2 G_f A / f_t is below f_t / k); allowed range: >= {} J/m^2 with these strengths and stiffnesses (or law: brittle)",
        crate::numfmt::fmt_num(*given),
        crate::numfmt::fmt_num(*needed)
    )]
    SnapBack {
        /// The given G_f.
        given: f64,
        /// The smallest G_f every element accepts.
        needed: f64,
        /// The first offending element.
        element: usize,
    },
    /// An element whose G_f no saw-tooth of these teeth can dissipate.
    #[error(
        "failure.fracture_energy_j_per_m2 = {}: element {element} needs more energy than {teeth} teeth whose last secant stays above failure.residual_fraction can dissipate; allowed range: <= {} J/m^2 with these settings (or more failure.teeth, a smaller failure.residual_fraction)",
        crate::numfmt::fmt_num(*given),
        crate::numfmt::fmt_num(*most)
    )]
    TooTough {
        /// The given G_f.
        given: f64,
        /// The largest G_f every element accepts.
        most: f64,
        /// The first offending element.
        element: usize,
        /// Teeth.
        teeth: u16,
    },
}

impl FailureError {
    /// Always the user's input (exit code 2).
    pub fn is_input(&self) -> bool {
        true
    }

    /// The scenario key the error is about.
    pub fn field(&self) -> Option<&str> {
        Some("failure.fracture_energy_j_per_m2")
    }
}

/// The failure data of a network: per element the area A_e (m²) and scatter w_e.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// The section.
    pub config: FailureConfig,
    /// Cross-section A_e of each element, m².
    pub area: Vec<f64>,
    /// Strength factor w_e of each element (mean 1; all 1 without scatter).
    pub scatter: Vec<f64>,
    /// Particle Young's modulus for the stone contacts, Pa.
    pub stone_modulus: f64,
    /// Thickness of the films between two particles (2δ), m.
    pub films: f64,
}

/// One element's law: tensile strength f_t (N) and its teeth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bond {
    /// Tensile strength f_t, N.
    pub f_t: f64,
    /// The saw-tooth.
    pub teeth: Teeth,
}

impl Bond {
    /// Strength (N) of tooth `i` (`inf` once broken).
    pub fn strength(&self, i: u16) -> f64 {
        self.f_t * self.teeth.strength(i)
    }
}

/// Voronoi-consistent areas A_e = L_e² · 3V / Σ L³ (module doc).
pub fn areas(lengths: &[f64], volume: f64) -> Vec<f64> {
    let s: f64 = lengths.iter().map(|l| l * l * l).sum();
    let c = 3.0 * volume / s;
    lengths.iter().map(|l| c * l * l).collect()
}

/// Weibull strength factors of mean 1 (modulus m; m = 0: all 1), drawn in
/// element order from the stream `Strength` of `seed`.
pub fn scatter(n: usize, m: f64, seed: u64) -> Vec<f64> {
    if m == 0.0 {
        return vec![1.0; n];
    }
    let mut r = crate::specimen::rng::Random::new(seed, crate::specimen::rng::Stream::Strength);
    let mean = libm::tgamma(1.0 + 1.0 / m);
    (0..n)
        .map(|_| {
            // Inverse CDF on the open (0, 1): never ln 0, never w = 0.
            let u = 1.0 - r.unit() - 0.5 / 9_007_199_254_740_992.0;
            libm::pow(-libm::log(u), 1.0 / m) / mean
        })
        .collect()
}

impl Failure {
    /// The specimen's failure data: areas over volume `volume` (m³), scatter
    /// from `seed`, stone contacts of particle modulus `stone_modulus` (Pa)
    /// through films `films` (m) thick.
    pub fn new(
        config: FailureConfig,
        lengths: &[f64],
        volume: f64,
        seed: u64,
        stone_modulus: f64,
        films: f64,
    ) -> Self {
        let scatter = scatter(lengths.len(), config.strength_weibull_modulus, seed);
        Self {
            area: areas(lengths, volume),
            scatter,
            config,
            stone_modulus,
            films,
        }
    }

    /// Each element's bond given its reference stiffness k₀ (N/m).
    ///
    /// # Errors
    ///
    /// `FailureError::SnapBack` when an element's softening envelope would snap back.
    pub fn bonds(&self, k0: &[f64]) -> Result<Vec<Bond>, FailureError> {
        let c = &self.config;
        let mut needed: f64 = 0.0;
        let mut most = f64::INFINITY;
        let (mut snap, mut tough) = (None, None);
        let mut out = Vec::with_capacity(k0.len());
        for (e, &k) in k0.iter().enumerate() {
            let f_t = c.tensile_strength_pa * self.area[e] * self.scatter[e];
            let teeth = match c.law {
                Law::None | Law::Brittle => Teeth::brittle(c.residual_fraction),
                Law::LinearSoftening => {
                    // x_f = δ_f/δ₀ = (2 G_f A / f_t) / (f_t / k).
                    let unit = f_t * f_t / (2.0 * self.area[e] * k);
                    let x_f = c.fracture_energy_j_per_m2 / unit;
                    match Teeth::softening(c.teeth, x_f, c.residual_fraction) {
                        Ok(t) => t,
                        Err(Softening::SnapBack) => {
                            // G_f at which x_f = 1 (with a margin of 1e-9).
                            needed = needed.max(unit * (1.0 + 1e-9));
                            snap.get_or_insert(e);
                            Teeth::brittle(c.residual_fraction)
                        }
                        Err(Softening::TooTough { max_x_f }) => {
                            most = most.min(max_x_f * unit * (1.0 - 1e-9));
                            tough.get_or_insert(e);
                            Teeth::brittle(c.residual_fraction)
                        }
                    }
                }
            };
            out.push(Bond { f_t, teeth });
        }
        match (snap, tough) {
            (Some(element), _) => Err(FailureError::SnapBack {
                given: c.fracture_energy_j_per_m2,
                needed,
                element,
            }),
            (None, Some(element)) => Err(FailureError::TooTough {
                given: c.fracture_energy_j_per_m2,
                most,
                element,
                teeth: c.teeth,
            }),
            (None, None) => Ok(out),
        }
    }
}

/// One event: an element advanced one tooth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Event {
    /// Index of the curve point the event follows (the state it was found in).
    pub point: u32,
    /// Element.
    pub element: u32,
    /// Tooth reached (its `teeth.n`: broken).
    pub tooth: u16,
    /// Head displacement, m.
    pub head_u: f64,
    /// The element's tension when it was found over its strength, N.
    pub force: f64,
}

/// The damage along a curve (one entry per curve point where per point).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// Elements broken (last tooth passed) at each point.
    pub broken: Vec<u32>,
    /// Elements with ω > 0 at each point.
    pub damaged: Vec<u32>,
    /// Active stone-on-stone contacts at each point.
    pub stones: Vec<u32>,
    /// Most overlap of a stone-contact candidate over the curve (−g), m.
    pub max_overlap: f64,
    /// Most overlap of any two particles at the end of the curve, m.
    pub overlap_at_end: f64,
    /// Every event in order.
    pub events: Vec<Event>,
    /// Final tooth of each element.
    pub stage: Vec<u16>,
    /// Final damage ω = 1 − s of each element.
    pub omega: Vec<f64>,
    /// Energy released by the events (and, with rigid heads, the ties'
    /// snaps) up to each point, J (rate-independent elements with bands,
    /// strips or rigid heads, small strain, or co-rotational with bands,
    /// with or without stone contacts — small strain: none starting closed;
    /// time-dependent elements of positive Prony arms with bands or strips
    /// and without stone contacts; empty otherwise).
    pub dissipated: Vec<f64>,
    /// Elastic energy Σ f²/(2 k s) at each point, plus Σ f²/(2 k_s) = Σ ½ k_s g²
    /// of the engaged stone contacts, or Σ s κ U_ve of time-dependent
    /// elements, J (same condition).
    pub stored: Vec<f64>,
    /// Energy the matrix's dashpots dissipated up to each point, J
    /// (time-dependent elements of positive Prony moduli, hereditary, with
    /// bands and without stone contacts; empty otherwise).
    pub viscous: Vec<f64>,
    /// Running total of the released energy, J.
    pub release: f64,
    /// Work the curve's trapezoids miss, J: where the events are found at
    /// the steps' ends (co-rotational, rigid heads, stone contacts,
    /// time-dependent elements) the curve keeps each step's state after its
    /// events, and the head's work ran to the state before them:
    /// Σ ½ (F_before − F_after) Δh over those steps, and likewise over the
    /// ties' snaps with rigid heads (the force still tied against the one
    /// settled). 0 where the step is cut at each event (the curve then has
    /// both states).
    pub late_work: f64,
    /// Why the curve ended early, if it did (past `marshall.max_displacement_mm`).
    pub ended: Option<String>,
    /// Snapshots for the ParaView series (at most [`FRAMES`] + 2: evenly
    /// spaced in steps, the end of the peak's step, the end of the curve).
    pub frames: Vec<Snapshot>,
    /// The frame at the end of the step that holds the curve's peak (after
    /// that step's events).
    pub peak_frame: Option<usize>,
}

/// Snapshots a run keeps for the damage series, besides the final state.
pub const FRAMES: usize = 20;

/// The state at one curve point.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Snapshot {
    /// Curve point index.
    pub point: usize,
    /// Node displacements, m.
    pub displacement: Vec<[f64; 3]>,
    /// Damage ω of each element.
    pub omega: Vec<f64>,
}
