//! Named readings of the paper's ambiguous or inconsistent equations.
//!
//! Each enum is one choice; each variant names the evidence for it. The
//! defaults are those of the canonical scenario, chosen by the calibration of
//! Table 2 (see `calibrate` and docs/errata.md, where every entry E-… below is
//! argued with numbers).

use serde::{Deserialize, Serialize};

/// E-PREFACTOR: the constant in front of the bar integral of eqn (16).
///
/// The energy of §4.2 gives k = Ẽ ∬ dA / L = 2π Ẽ ∫ r / L dr; eqn (15) carries a
/// stray ½ and so eqns (16), (17), (22) print π, while eqns (18) and (19)
/// are only consistent with 2π.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Prefactor {
    /// Each equation as printed: k12 by (18) (2π), k23 by (19) (= 2π), k34 by (22) (π).
    AsPrinted,
    /// π everywhere, eqn (16) as printed: k12 = π Ẽ Rp (17), k23 = π Ẽf Rp² / (2δ), k34 as (22).
    Pi,
    /// 2π everywhere, the energy-consistent value: k12 = 2π Ẽ Rp (18), k23 (19), k34 = 2 × (22).
    TwoPi,
}

/// E-EQN20: how the particle and its film combine into k13.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum K13Form {
    /// The series formula the text states: k13 = k12 k23 / (k12 + k23).
    Series,
    /// Eqn (20) as printed: 2π Ẽ Rp / (1 + Ẽf δ / (Ẽ Rp)) (modulus ratio inverted).
    PrintedEqn20,
}

/// E-EQN21: the length of a co-axial interface line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GapGeometry {
    /// Eqn (21) as printed: L = Lg + (R − z(r)), one curved surface.
    OneSided,
    /// Both spheres curve away: L = Lg + 2 (R − z(r)).
    TwoSphere,
}

/// E-FILMR: whether the film adds to the radius used in eqns (21), (22).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FilmRadius {
    /// §4.3: R = Rp + δ.
    Adds,
    /// §4.1: "its influence to particle geometry is neglected", R = Rp.
    Neglected,
}

/// E-FILMGAP: what the film does to the interface gap.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FilmGap {
    /// The gap stays Lg0 (the centres move apart by 2δ).
    Fixed,
    /// The gap shrinks by δ (one film grows into it).
    ShrinksByDelta,
    /// Centre distance fixed, both films grow into the gap: Lg = Lg0 − 2δ.
    ShrinksByTwoDelta,
}

impl FilmGap {
    /// How many film thicknesses the gap loses.
    pub fn shrink_factor(self) -> f64 {
        match self {
            Self::Fixed => 0.0,
            Self::ShrinksByDelta => 1.0,
            Self::ShrinksByTwoDelta => 2.0,
        }
    }

    /// The variant's scenario name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Fixed => "fixed",
            Self::ShrinksByDelta => "shrinks_by_delta",
            Self::ShrinksByTwoDelta => "shrinks_by_two_delta",
        }
    }
}

/// How eqn (22) is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InterfaceIntegral {
    /// The closed form (Lg + R) ln((Lg + R)/Lg) − R (substitute u = √(R² − r²)).
    ClosedForm,
    /// The `quadrature` crate's double-exponential rule on the printed integrand.
    Quadrature,
}

/// All readings of one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Readings {
    /// E-PREFACTOR.
    pub prefactor: Prefactor,
    /// E-EQN20.
    pub k13_form: K13Form,
    /// E-EQN21.
    pub gap_geometry: GapGeometry,
    /// E-FILMR.
    pub film_radius: FilmRadius,
    /// E-FILMGAP.
    pub film_gap: FilmGap,
    /// Evaluation of eqn (22).
    pub interface_integral: InterfaceIntegral,
    /// E-PRONY (used by the Marshall test).
    pub prony_form: crate::material::PronyForm,
}

impl Readings {
    /// Every combination of the geometric/algebraic readings that change the
    /// element stiffness (the integral method and the Prony form do not).
    pub fn stiffness_combinations() -> Vec<Readings> {
        let mut out = Vec::new();
        for prefactor in [Prefactor::AsPrinted, Prefactor::Pi, Prefactor::TwoPi] {
            for k13_form in [K13Form::Series, K13Form::PrintedEqn20] {
                for gap_geometry in [GapGeometry::OneSided, GapGeometry::TwoSphere] {
                    for film_radius in [FilmRadius::Adds, FilmRadius::Neglected] {
                        for film_gap in [
                            FilmGap::Fixed,
                            FilmGap::ShrinksByDelta,
                            FilmGap::ShrinksByTwoDelta,
                        ] {
                            out.push(Readings {
                                prefactor,
                                k13_form,
                                gap_geometry,
                                film_radius,
                                film_gap,
                                interface_integral: InterfaceIntegral::ClosedForm,
                                prony_form: crate::material::PronyForm::Printed,
                            });
                        }
                    }
                }
            }
        }
        out
    }

    /// A short label, e.g. `as_printed/series/one_sided/adds/shrinks_by_two_delta`.
    pub fn label(&self) -> String {
        let v = |x: &dyn erased::Name| x.name();
        format!(
            "{}/{}/{}/{}/{}",
            v(&self.prefactor),
            v(&self.k13_form),
            v(&self.gap_geometry),
            v(&self.film_radius),
            self.film_gap.name()
        )
    }
}

mod erased {
    pub trait Name {
        fn name(&self) -> String;
    }
    impl<T: serde::Serialize> Name for T {
        fn name(&self) -> String {
            serde_json::to_value(self)
                .ok()
                .and_then(|v| v.as_str().map(str::to_owned))
                .unwrap_or_default()
        }
    }
}
