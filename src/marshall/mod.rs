//! The virtual Marshall test (paper §5, §6; Figs 7, 8, 11–13; Tables 3, 4):
//! diametral compression of the specimen network between two loading heads
//! at a constant rate, at the test temperature, giving the force–displacement
//! curve, the force at 3.8 mm, the stage-II slope and tangential angle.
//!
//! | file | what |
//! |---|---|
//! | [`loading`] | which nodes the heads drive (boundary options) |
//! | [`run`] | time stepping: hereditary (recursive Prony) or secant (Eqn 4) |
//! | [`summary`] | F(3.8 mm), stage-II slope, angle α, peak/flow |
//!
//! The core takes a [`MarshallInput`] and a built network and never sees a
//! scenario: `crate::pipeline` builds the input from one, runs ensembles and
//! writes the outputs.

pub mod loading;
pub mod run;
pub mod summary;

use serde::{Deserialize, Serialize};

/// How the loading heads act on the specimen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Boundary {
    /// Paper-like: nodes within `band_mm` of the top generatrix get the head's
    /// vertical displacement (all components prescribed: bonded head), nodes
    /// within `band_mm` of the bottom generatrix are held.
    Bands,
    /// Rigid cylindrical heads (inner radius `head_radius_mm`, arcs of
    /// ±`head_half_angle_deg`) in unilateral contact with the boundary
    /// particles; a particle in contact moves with its head (no slip).
    RigidHeads,
    /// Flat loading strips `strip_width_mm` wide (the indirect tensile test,
    /// EN 12697-23): the nodes of the bands within |x| ≤ width/2 (extension).
    Strips,
}

/// Where the matrix modulus of the connection elements comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModulusSource {
    /// The Table 2 interface modulus (`interface.youngs_modulus_pa`), constant in time.
    Table2,
    /// Eqn (1) (form: `readings.prony_form`) in reduced time t / a_T (eqn 2)
    /// at `matrix.temperature_c`, times `marshall.modulus_factor`.
    Prony,
}

/// How the time dependence enters the element force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Formulation {
    /// Linear viscoelastic hereditary integral per element (recursive Prony update).
    Hereditary,
    /// The paper's secant form f = k_n(t) u (Eqn 4), k_n(t) from the two-particle model.
    Secant,
}

/// Kinematics of the solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Geometry {
    /// Small strain (eqn 9), one factorisation for the whole curve.
    SmallStrain,
    /// Geometrically nonlinear (co-rotational Newton each step), as the real
    /// engines compute; bands only (with either formulation, and failure).
    Corotational,
}

/// Scenario section `marshall`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarshallConfig {
    /// Head speed, mm/min (EN 12697-34: 50.8).
    pub rate_mm_per_min: f64,
    /// Displacement at the end of the curve, mm.
    pub max_displacement_mm: f64,
    /// Number of equal time steps.
    pub steps: usize,
    /// Boundary option.
    pub boundary: Boundary,
    /// Depth of the loaded band below the top (and above the bottom) generatrix, mm.
    pub band_mm: f64,
    /// Width of the loading strips, mm (`strips`; EN 12697-23: 12.7 for a 100 mm specimen).
    #[serde(default = "default_strip_width")]
    pub strip_width_mm: f64,
    /// Inner radius of the rigid heads, mm (EN 12697-34 / ASTM D6927: 50.8; `rigid_heads`).
    pub head_radius_mm: f64,
    /// Half of the angle each rigid head's arc subtends, degrees (`rigid_heads`).
    pub head_half_angle_deg: f64,
    /// Particles each rigid head touches at seating (`rigid_heads`).
    pub seat_contacts: usize,
    /// Tangential behaviour of the rigid heads' contacts (`rigid_heads`):
    /// `no_slip` (default) or `frictionless` (normal contact only, as the
    /// engines' walls; an extension for the engine cross-check).
    #[serde(default)]
    pub head_contact: loading::HeadContact,
    /// Matrix modulus source.
    pub modulus: ModulusSource,
    /// Multiplier of eqn (1) for `modulus: prony` (the mastic factor 2 of §5.2 if uncalibrated).
    pub modulus_factor: f64,
    /// Where `modulus_factor` comes from.
    pub modulus_provenance: String,
    /// Formulation.
    pub formulation: Formulation,
    /// Kinematics.
    pub geometry: Geometry,
    /// Displacement window of the stage-II least-squares slope, mm.
    pub stage2_window_mm: [f64; 2],
    /// The physical test point of §6 (displacement mm, force kN) shown on the plot.
    pub physical_point: [f64; 2],
}

fn default_strip_width() -> f64 {
    12.7
}

/// Why a Marshall run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MarshallError {
    /// A value out of range.
    #[error(transparent)]
    Range(#[from] crate::material::RangeError),
    /// No node under a head.
    #[error(
        "marshall.band_mm = {band_mm}: no nodes under the {head} head; allowed range: a band deep enough to hold particle centres (more than one particle radius, since a centre lies at least a radius inside the mould; a diameter or more where the surface layer is sparse)"
    )]
    NoNodes {
        /// Band depth, mm.
        band_mm: f64,
        /// "top" or "bottom".
        head: &'static str,
    },
    /// Too few particles under a rigid head to seat it.
    #[error(
        "marshall.seat_contacts = {needed}: only {found} particles lie under the {head} head's arc; {}",
        if *found >= 2 { format!("allowed range: [2, {found}] (or widen marshall.head_half_angle_deg)") } else { "allowed: a wider marshall.head_half_angle_deg (at least 2 particles under each arc)".to_owned() }
    )]
    Seating {
        /// "top" or "bottom".
        head: &'static str,
        /// Particles under the arc.
        found: usize,
        /// Requested.
        needed: usize,
    },
    /// The unilateral contact did not settle.
    #[error(
        "marshall.steps: the unilateral contact set (the rigid heads' ties or the stone-on-stone contacts of failure) did not settle in step {step} after {passes} passes; allowed range: more marshall.steps (smaller steps), or with rigid heads a marshall.head_radius_mm that fits the specimen (the heads' default 50.8 mm is the Marshall breaking head's, for a 101.6 mm specimen); with failure on, a step past marshall.max_displacement_mm that does not settle ends the curve instead (the specimen has come apart), so a marshall.max_displacement_mm below this step's displacement (step {step} of marshall.steps; with marshall.steps scaled down with it to keep the step size, and marshall.stage2_window_mm inside it) keeps the curve up to it"
    )]
    ContactCycling {
        /// Step.
        step: usize,
        /// Passes made.
        passes: usize,
    },
    /// The co-rotational Newton solve of a step failed (a step too large
    /// for the geometry: it did not converge in its iterations, or even the
    /// tangent with only the tensile geometric part lost definiteness).
    #[error(
        "marshall.steps = {steps}: the co-rotational Newton solve of step {step} failed ({source}); allowed range: more marshall.steps (smaller steps); with failure on, a step past marshall.max_displacement_mm whose Newton solve does not converge or loses definiteness ends the curve instead, so a marshall.max_displacement_mm below this step's displacement (step {step} of {steps}; with marshall.steps scaled down with it to keep the step size, and marshall.stage2_window_mm inside it) keeps the curve up to it"
    )]
    Newton {
        /// Step.
        step: usize,
        /// Steps requested.
        steps: usize,
        /// The solver's error.
        source: crate::solver::SolveError,
    },
    /// The curve left f64's range (the input ranges should prevent it; this is the last guard).
    #[error(
        "the Marshall curve is not finite; the inputs that scale it: marshall.modulus_factor, matrix.binder.e0_pa, matrix.temperature_c, marshall.rate_mm_per_min, the particle, film and interface moduli"
    )]
    NonFinite,
    /// The model failed.
    #[error(transparent)]
    Contact(#[from] crate::contact::ContactError),
    /// An element stiffness of the network failed.
    #[error(transparent)]
    Network(#[from] crate::network::NetworkError),
    /// The linear system failed.
    #[error(transparent)]
    Solve(#[from] crate::solver::SolveError),
    /// The elements' failure data cannot be formed.
    #[error(transparent)]
    Failure(#[from] crate::failure::FailureError),
}

/// Most steps a curve may have: 2^32 (a u32 step index); what a run can
/// afford below that is decided by its memory estimate.
pub const MAX_STEPS: usize = 1 << 32;

impl MarshallError {
    /// The scenario key the error is about, if one.
    pub fn field(&self) -> Option<&str> {
        match self {
            MarshallError::Range(r) => Some(&r.field),
            MarshallError::NoNodes { .. } => Some("marshall.band_mm"),
            MarshallError::Seating { .. } => Some("marshall.seat_contacts"),
            MarshallError::ContactCycling { .. } | MarshallError::Newton { .. } => {
                Some("marshall.steps")
            }
            MarshallError::Contact(c) => c.field(),
            MarshallError::Network(n) => n.field(),
            MarshallError::Failure(f) => f.field(),
            MarshallError::NonFinite | MarshallError::Solve(_) => None,
        }
    }

    /// Is this the user's input (exit code 2) rather than a failure of the tool?
    pub fn is_input(&self) -> bool {
        match self {
            MarshallError::Range(_)
            | MarshallError::NoNodes { .. }
            | MarshallError::Seating { .. }
            | MarshallError::ContactCycling { .. }
            | MarshallError::Newton { .. }
            | MarshallError::NonFinite => true,
            MarshallError::Contact(c) => c.is_input(),
            MarshallError::Failure(f) => f.is_input(),
            MarshallError::Network(n) => n.is_input(),
            // The network passed its rigidity check: a singular system now is the tool's failure.
            MarshallError::Solve(_) => false,
        }
    }
}

/// Check the section against the specimen size.
///
/// # Errors
///
/// `RangeError` naming the key and its allowed range.
pub fn validate(
    cfg: &MarshallConfig,
    specimen_diameter_mm: f64,
) -> Result<(), crate::material::RangeError> {
    use crate::material::{RangeError, require_in, require_positive};
    require_in(
        "marshall.rate_mm_per_min",
        cfg.rate_mm_per_min,
        f64::MIN_POSITIVE,
        1e6,
        "(0, 1e6] mm/min (EN 12697-34: 50.8)",
    )?;
    require_positive("marshall.max_displacement_mm", cfg.max_displacement_mm)?;
    if cfg.max_displacement_mm >= 0.5 * specimen_diameter_mm {
        return Err(RangeError::new(
            "marshall.max_displacement_mm",
            cfg.max_displacement_mm,
            "(0, specimen radius): the heads cannot pass the specimen's centre",
        ));
    }
    let steps_range = || {
        format!(
            "[1, {MAX_STEPS}] (the curve's memory is checked against the machine's before a run)"
        )
    };
    if cfg.steps == 0 {
        return Err(RangeError::new("marshall.steps", 0.0, steps_range()));
    }
    require_positive("marshall.band_mm", cfg.band_mm)?;
    if cfg.boundary == Boundary::Strips {
        require_in(
            "marshall.strip_width_mm",
            cfg.strip_width_mm,
            1e-3,
            specimen_diameter_mm,
            &format!(
                "(0, specimen diameter = {}] mm (EN 12697-23: 12.7 for 100 mm)",
                crate::numfmt::fmt_num(specimen_diameter_mm)
            ),
        )?;
        if cfg.geometry == Geometry::Corotational {
            return Err(RangeError::choice(
                "marshall.geometry",
                "corotational",
                "small_strain with boundary strips",
            ));
        }
    }
    if cfg.steps > MAX_STEPS {
        return Err(RangeError::new(
            "marshall.steps",
            cfg.steps as f64,
            steps_range(),
        ));
    }
    if cfg.boundary == Boundary::RigidHeads {
        if !(cfg.head_radius_mm.is_finite() && cfg.head_radius_mm >= 0.5 * specimen_diameter_mm) {
            return Err(RangeError::new(
                "marshall.head_radius_mm",
                cfg.head_radius_mm,
                "[specimen radius, +inf) (EN 12697-34: 50.8 mm)",
            ));
        }
        if !(cfg.head_half_angle_deg > 0.0 && cfg.head_half_angle_deg <= 90.0) {
            return Err(RangeError::new(
                "marshall.head_half_angle_deg",
                cfg.head_half_angle_deg,
                "(0, 90]",
            ));
        }
        if cfg.seat_contacts < 2 {
            return Err(RangeError::new(
                "marshall.seat_contacts",
                cfg.seat_contacts as f64,
                "[2, +inf) (one particle per head leaves the specimen free to turn)",
            ));
        }
        if cfg.head_contact == loading::HeadContact::Frictionless && cfg.seat_contacts < 3 {
            return Err(RangeError::new(
                "marshall.seat_contacts",
                cfg.seat_contacts as f64,
                "[3, +inf) with head_contact: frictionless (four normal contacts leave the specimen a mechanism; eight hold the default specimen from the start)",
            ));
        }
        if cfg.geometry == Geometry::Corotational {
            return Err(RangeError::choice(
                "marshall.geometry",
                "corotational",
                "small_strain with boundary rigid_heads (corotational supports boundary: bands)",
            ));
        }
    }
    require_in(
        "marshall.modulus_factor",
        cfg.modulus_factor,
        f64::MIN_POSITIVE,
        1e6,
        "(0, 1e6] (the declared calibration is 0.87)",
    )?;
    let [a, b] = cfg.stage2_window_mm;
    if !(a.is_finite() && 0.0 <= a && a < cfg.max_displacement_mm) {
        return Err(RangeError::new(
            "marshall.stage2_window_mm[0]",
            a,
            format!(
                "[0, max_displacement_mm) = [0, {}) mm",
                crate::numfmt::fmt_num(cfg.max_displacement_mm)
            ),
        ));
    }
    if !(b.is_finite() && a < b && b <= cfg.max_displacement_mm) {
        return Err(RangeError::new(
            "marshall.stage2_window_mm[1]",
            b,
            format!(
                "(stage2_window_mm[0], max_displacement_mm] = ({}, {}] mm",
                crate::numfmt::fmt_num(a),
                crate::numfmt::fmt_num(cfg.max_displacement_mm)
            ),
        ));
    }
    // The least-squares slope needs at least two curve points in the window.
    let du = cfg.max_displacement_mm / cfg.steps as f64;
    let points = (b / du + 1e-9).floor() - (a / du - 1e-9).ceil() + 1.0;
    if points < 2.0 {
        return Err(RangeError::new(
            "marshall.steps",
            cfg.steps as f64,
            format!(
                "enough steps for two curve points in marshall.stage2_window_mm = [{}, {}] mm (step {} mm)",
                crate::numfmt::fmt_num(a),
                crate::numfmt::fmt_num(b),
                crate::numfmt::fmt_num(du)
            ),
        ));
    }
    // The plotted physical point of §6 (drawn on curve.svg).
    require_in(
        "marshall.physical_point[0]",
        cfg.physical_point[0],
        0.0,
        1e3,
        "[0, 1000] mm",
    )?;
    require_in(
        "marshall.physical_point[1]",
        cfg.physical_point[1],
        0.0,
        1e6,
        "[0, 1e6] kN",
    )?;
    Ok(())
}

/// The solver configuration of the curve: with failure on the small-strain
/// path, whose one solve per event is a low-rank update of the direct
/// factorisation, `auto` keeps the direct solver up to a larger size
/// ([`crate::solver::SolverConfig::for_failure`]); the co-rotational path
/// refactorises its tangent at every Newton iteration and keeps the usual switch.
pub fn curve_solver(
    solver: crate::solver::SolverConfig,
    failure_on: bool,
    geometry: Geometry,
) -> crate::solver::SolverConfig {
    if failure_on && geometry == Geometry::SmallStrain {
        solver.for_failure()
    } else {
        solver
    }
}

/// Check the `failure` section with the test it runs in.
///
/// # Errors
///
/// `RangeError` naming the key and its allowed range.
pub fn validate_failure(
    cfg: &MarshallConfig,
    failure: &crate::failure::FailureConfig,
    specimen_diameter_mm: f64,
) -> Result<(), crate::material::RangeError> {
    failure.validate(cfg.max_displacement_mm, specimen_diameter_mm)?;
    Ok(())
}

use crate::contact::ContactInput;
use crate::network::{Built, NetworkConfig};
use crate::solver::viscoelastic::Relaxation;

/// Everything a Marshall run needs besides the network: built from a
/// scenario by `crate::pipeline` (or by hand in a test).
#[derive(Debug, Clone, PartialEq)]
pub struct MarshallInput {
    /// The test's section.
    pub config: MarshallConfig,
    /// Cylinder diameter, mm (the heads' positions).
    pub specimen_diameter_mm: f64,
    /// The two-particle model inputs of the elements (SI).
    pub contact: ContactInput,
    /// The network section (its stiffness rule).
    pub network: NetworkConfig,
    /// The matrix modulus history E(t) in physical time.
    pub relaxation: Relaxation,
    /// The linear solver (scenario `solver`).
    pub solver: crate::solver::SolverConfig,
    /// Element failure (scenario `failure`; `law: none`: the paper's linear model).
    pub failure: crate::failure::FailureConfig,
    /// Cylinder height, mm (the element areas of `failure` and the stability's height correction).
    pub specimen_height_mm: f64,
    /// The specimen seed (the strength scatter's stream).
    pub seed: u64,
}

/// A whole Marshall run.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Summary values.
    pub summary: summary::Summary,
    /// The curve.
    pub curve: run::Curve,
    /// The network used.
    pub built: Built,
    /// Head nodes at u = 0 (bands: the driven and held nodes; rigid heads: the seated particles).
    pub heads: loading::Heads,
    /// Matrix modulus at the end of the curve, Pa.
    pub final_modulus_pa: f64,
}

/// Run the Marshall test on a built network through a chosen solution path
/// (`None`: the one the input's geometry selects; the tests compare paths).
///
/// # Errors
///
/// `MarshallError` when the heads find no nodes or cannot seat, the contact set does not settle, a solve fails, or the curve is not finite.
pub fn simulate(
    input: &MarshallInput,
    built: Built,
    path: Option<run::Path>,
) -> Result<Outcome, MarshallError> {
    let cfg = &input.config;
    let ((curve, summary), hd) = with_problem(input, &built, |problem, failure| {
        let path = path.unwrap_or(match cfg.geometry {
            Geometry::SmallStrain => run::run,
            Geometry::Corotational => run::run_corotational,
        });
        let curve = path(problem)?;
        let mut summary = summary::summarize(&curve, cfg.stage2_window_mm);
        if let Some(fl) = failure {
            summary::add_failure(
                &mut summary,
                &curve,
                fl,
                input.specimen_diameter_mm,
                input.specimen_height_mm,
            );
        }
        check_finite(&curve, &summary)?;
        Ok((curve, summary))
    })?;
    let t_end = *curve.t.last().unwrap_or(&0.0);
    Ok(Outcome {
        summary,
        final_modulus_pa: input.relaxation.at(t_end),
        curve,
        built,
        heads: hd,
    })
}

/// Every check [`simulate`] makes before its first solve — the heads find
/// their nodes, every element's stiffness is computable, the failure law
/// accepts every element ([`crate::failure::Failure::bonds`]) — without
/// running the test (`validate`).
///
/// # Errors
///
/// The `MarshallError` [`simulate`] would stop with before its first solve.
pub fn check(input: &MarshallInput, built: &Built) -> Result<(), MarshallError> {
    with_problem(input, built, |problem, _| run::check(problem)).map(|_| ())
}

/// Set up the problem of `input` on `built` (heads, stiffness rule,
/// failure) and hand it to `go`; returns what `go` does and the heads.
fn with_problem<R>(
    input: &MarshallInput,
    built: &Built,
    go: impl FnOnce(&run::Problem, Option<&crate::failure::Failure>) -> Result<R, MarshallError>,
) -> Result<(R, loading::Heads), MarshallError> {
    let cfg = &input.config;
    validate(cfg, input.specimen_diameter_mm)?;
    let radius = 0.5e-3 * input.specimen_diameter_mm;
    let rigid = match cfg.boundary {
        Boundary::Bands | Boundary::Strips => None,
        Boundary::RigidHeads => Some(loading::rigid_heads(
            &built.network.nodes,
            &built.network.radii,
            &loading::HeadGeometry {
                radius: cfg.head_radius_mm * 1e-3,
                half_angle: cfg.head_half_angle_deg.to_radians(),
                seat_contacts: cfg.seat_contacts,
                contact: cfg.head_contact,
            },
        )?),
    };
    let half_width = match cfg.boundary {
        Boundary::Strips => 0.5e-3 * cfg.strip_width_mm,
        _ => f64::INFINITY,
    };
    let hd = match &rigid {
        None => loading::strips(
            &built.network.nodes,
            radius,
            cfg.band_mm * 1e-3,
            cfg.band_mm,
            half_width,
        )
        .map_err(|e| match (e, cfg.boundary) {
            (MarshallError::NoNodes { head, .. }, Boundary::Strips) => {
                MarshallError::Range(crate::material::RangeError::new(
                    "marshall.strip_width_mm",
                    cfg.strip_width_mm,
                    format!(
                        "a strip wide enough to hold particle centres under the {head} strip within marshall.band_mm = {} mm (the its command sets it from its.strip_width_mm; EN 12697-23: 12.7)",
                        crate::numfmt::fmt_num(cfg.band_mm)
                    ),
                ))
            }
            (e, _) => e,
        })?,
        Some(r) => r.seated(),
    };
    let base = input.contact;
    let net = &built.network;
    let cache = std::cell::Cell::new((f64::NAN, 0.0));
    let k_of_eb = |e: usize, eb: f64| -> Result<f64, MarshallError> {
        let mut c = base;
        c.bond.youngs_modulus_pa = eb;
        match input.network.stiffness {
            crate::network::StiffnessRule::Uniform => {
                let (last, k) = cache.get();
                #[allow(clippy::float_cmp, reason = "a cache keyed on the exact modulus")]
                let hit = last == eb;
                if hit {
                    return Ok(k);
                }
                let k = crate::contact::element_stiffness(&c)?.k_total;
                cache.set((eb, k));
                Ok(k)
            }
            crate::network::StiffnessRule::TwoParticle => {
                let parts = built.pairs.get(e).ok_or_else(|| {
                    crate::material::RangeError::choice(
                        "network.stiffness",
                        "two_particle",
                        "a network built under the same rule (this one was built under another)",
                    )
                })?;
                Ok(parts.k_total(c.bond))
            }
            crate::network::StiffnessRule::GapDependent => {
                let el = &net.elements[e];
                let (ri, rj) = (net.radii[el.i as usize], net.radii[el.j as usize]);
                Ok(crate::network::gap_dependent_k(
                    &input.network,
                    &c,
                    ri,
                    rj,
                    el.gap,
                )?)
            }
        }
    };
    let rel = &input.relaxation;
    validate_failure(cfg, &input.failure, input.specimen_diameter_mm)?;
    let failure = input.failure.enabled().then(|| {
        let lengths: Vec<f64> = net.elements.iter().map(|e| e.length).collect();
        let (r, h) = (radius, input.specimen_height_mm * 1e-3);
        crate::failure::Failure::new(
            input.failure.clone(),
            &lengths,
            std::f64::consts::PI * r * r * h,
            input.seed,
            input.contact.particle.youngs_modulus_pa,
            2.0 * input.contact.delta_m,
        )
    });
    let problem = run::Problem {
        network: net,
        heads: &hd,
        k_of_eb: &k_of_eb,
        relaxation: rel.clone(),
        formulation: cfg.formulation,
        rate: cfg.rate_mm_per_min * 1e-3 / 60.0,
        max_u: cfg.max_displacement_mm * 1e-3,
        steps: cfg.steps,
        contact: rigid.as_ref(),
        extra_fixed: rigid
            .as_ref()
            .and_then(|r| r.axial_pin(&net.nodes))
            .into_iter()
            .collect(),
        solver: curve_solver(input.solver, failure.is_some(), cfg.geometry),
        failure: failure.as_ref(),
    };
    let r = go(&problem, failure.as_ref())?;
    Ok((r, hd))
}

/// Every number of the curve and its summary is finite (the last guard;
/// the input ranges should make it hold).
fn check_finite(curve: &run::Curve, s: &summary::Summary) -> Result<(), MarshallError> {
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    let ok = finite(&curve.t)
        && finite(&curve.u)
        && finite(&curve.f_top)
        && finite(&curve.f_bottom)
        && curve.displacement.iter().all(|d| finite(d))
        && finite(&[
            s.force_at_3_8mm_kn.unwrap_or(0.0),
            s.stage2_slope_kn_per_mm,
            s.tangent_angle_deg,
            s.secant_kn_per_mm.unwrap_or(0.0),
            s.head_force_mismatch,
        ]);
    if ok {
        Ok(())
    } else {
        Err(MarshallError::NonFinite)
    }
}

/// Table 4, no film: F(3.8 mm) = 10.99 kN.
pub const TABLE4_NO_FILM_KN: f64 = 10.99;
