//! Brittle failure in the engines (issue 14, item 7): the same network of
//! brittle bars loaded past its peak in LAMMPS (`fix bond/break`), YADE
//! (`CohFrictPhys` with fragile normal cohesion) and our event-by-event
//! solve ([`crate::marshall::run::run_stepping`] with `failure.law:
//! brittle`).
//!
//! ```text
//!   increment k: head to u_k ─┬─ LAMMPS: minimise → run 1 (fix bond/break looks) → again while bonds went
//!                             ├─ YADE:   predictor → damped relaxation (the fragile law acts every step)
//!                             └─ ours:   the first crossing cut exactly, the most critical element first, re-solved
//!   compared: the first 10 broken elements in order, the force after each increment, the peak
//! ```
//!
//! * **Elements.** Rate-independent linear bars, each element's k_n and
//!   initial length; strength f_t,e (N) per element, one `fix bond/break`
//!   per bond type (one type per element: LAMMPS' fix takes one type and
//!   one distance, r_max = L + f_t/k), YADE's `normalAdhesion`.
//! * **Scale.** Ours is small-strain, the engines' bars are geometrically
//!   exact (their force follows the distance, not the elongation along the
//!   initial axis), and the difference is of order u/L. A linear
//!   rate-independent network's breaking sequence does not depend on the
//!   strengths' scale (every displacement scales with it), so the strengths
//!   are scaled to put the first break at u₁ = [`FIRST_BREAK`] × the mean
//!   element length: there the geometric difference (~1e-6) is far below
//!   the strength-ratio gaps that set the order.
//! * **Quasi-static.** LAMMPS checks the bonds only at a minimised
//!   equilibrium (the zero-rate limit); YADE breaks during a damped
//!   relaxation (NewtonIntegrator damping 0.7, each increment started from
//!   the extrapolation of the last two equilibria, relaxed to an unbalanced
//!   force of [`decks::yade::FAILURE_UNBALANCED_TOL`]): the increments are
//!   small enough (the test states them) that a bond's force when it breaks
//!   is its equilibrium force to that tolerance.
//! * **Ties.** An engine breaks every bond over its strength at once (at one
//!   equilibrium, LAMMPS; in one step, YADE); ours breaks the most critical
//!   and re-solves. Where an engine breaks two of the first ten together,
//!   their order is not its answer: such a round is reported as a tie, and
//!   the check passes only without ties in the first ten.
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_precision_loss,
    reason = "bond ids of a few thousand elements as u32; increment counts far below 2^52"
)]

use super::{CrossError, read_log, run_lammps_script, run_yade_json};
use crate::decks::{self, LoadCase};
use crate::failure::{Events, Failure, FailureConfig, Law};
use crate::marshall::Formulation;
use crate::marshall::loading::Heads;
use crate::marshall::run::{Problem, run_stepping};
use crate::solver::viscoelastic::Relaxation;
use serde::Serialize;
use std::collections::BTreeSet;
use std::path::Path;
use std::time::{Duration, Instant};

/// The first break at this fraction of the mean element length (module doc).
pub const FIRST_BREAK: f64 = 1e-5;

/// Broken elements compared in order.
pub const FIRST: usize = 10;

/// The increments: our curve in `steps` increments to `reach` × the first
/// break's displacement u₁; the engines get them to `after` past our peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    /// Increments of our curve.
    pub steps: usize,
    /// Its end, × u₁.
    pub reach: f64,
    /// Increments past our peak handed to the engines.
    pub after: usize,
}

impl Default for Schedule {
    /// Increments of u₁/200 to 10 u₁, 10 past the peak: finer than the gaps
    /// between the first ten breaks of both cases of the test (at u₁/50 two
    /// of the lattice's fell in one increment).
    fn default() -> Self {
        Self {
            steps: 2000,
            reach: 10.0,
            after: 10,
        }
    }
}

/// Residual stiffness of a broken element in our solve (relative): the
/// engines delete the bond; 1e-9 keeps our matrix regular where a particle
/// loses every bond, and moves a force by ~1e-9 per broken neighbour.
pub const RESIDUAL: f64 = 1e-9;

/// A brittle network, its increments and our answer.
#[derive(Debug, Clone)]
pub struct FailureCheck {
    /// Case name.
    pub name: String,
    /// The network and heads (u = 0: the increments move the head).
    pub case: LoadCase,
    /// Strength f_t of each element, N (scaled, module doc).
    pub strengths: Vec<f64>,
    /// The upper head's displacement after each increment, m.
    pub increments: Vec<f64>,
    /// Our upper-head force after each increment (its events done), N.
    pub ours: Vec<f64>,
    /// Our events in order: (element, head displacement m).
    pub events: Vec<(u32, f64)>,
    /// Our wall time, s.
    pub seconds: f64,
}

/// Mean element length, m.
fn mean_length(case: &LoadCase) -> f64 {
    let els = &case.network.elements;
    els.iter().map(|e| e.length).sum::<f64>() / els.len() as f64
}

/// Index and value of the largest force (0 and NaN for none).
fn peak(v: &[f64]) -> (usize, f64) {
    v.iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, f64::NAN))
}

/// Our brittle curve of `case` with strengths `strengths` (N) over
/// `steps` steps to `max_u` (m); `events: None`: the linear curve (no failure).
fn ours_curve(
    case: &LoadCase,
    strengths: &[f64],
    events: Option<Events>,
    solver: crate::solver::SolverConfig,
    max_u: f64,
    steps: usize,
) -> Result<crate::marshall::run::Curve, CrossError> {
    let k: Vec<f64> = case.network.elements.iter().map(|e| e.k_n).collect();
    let k_of = |e: usize, eb: f64| Ok(eb * k[e]);
    let heads = Heads {
        top: case.top.clone(),
        bottom: case.bottom.clone(),
    };
    let failure = Failure {
        config: FailureConfig {
            law: Law::Brittle,
            tensile_strength_pa: 1.0,
            residual_fraction: RESIDUAL,
            stone_contact: false,
            // The curve ends at max_u (the failure's own limit would go on).
            max_displacement_mm: max_u * 1e3,
            events: events.unwrap_or(Events::MostCritical),
            ..FailureConfig::default()
        },
        area: vec![1.0; k.len()],
        scatter: strengths.to_vec(),
        stone_modulus: 0.0,
        films: 0.0,
    };
    let p = Problem {
        network: &case.network,
        heads: &heads,
        k_of_eb: &k_of,
        relaxation: Relaxation {
            e_inf: 1.0,
            terms: vec![],
        },
        formulation: Formulation::Hereditary,
        rate: 1e-3,
        max_u,
        steps,
        contact: None,
        failure: events.is_some().then_some(&failure),
        extra_fixed: case
            .rollers
            .iter()
            .flat_map(|&i| [3 * i as usize, 3 * i as usize + 1])
            .collect(),
        solver,
    };
    Ok(run_stepping(&p)?)
}

/// Build the check (our events advancing `events`, our solves by `solver`):
/// `strengths` (any scale) are scaled to break first at [`FIRST_BREAK`] ×
/// the mean length; our curve and the engines' increments on `schedule`.
///
/// # Errors
///
/// `CrossError` when our solve fails or nothing breaks.
pub fn failure_check(
    name: &str,
    case: LoadCase,
    strengths: &[f64],
    events: Events,
    solver: crate::solver::SolverConfig,
    schedule: Schedule,
) -> Result<FailureCheck, CrossError> {
    let Schedule {
        steps,
        reach,
        after,
    } = schedule;
    let mean_len = mean_length(&case);
    let no_break = || CrossError::Failed {
        engine: "asphalt-dem",
        why: "no element breaks in the probe".into(),
        log: String::new(),
    };
    // Where the first element breaks at these strengths: the network is
    // linear up to it, so from one solve at a unit head displacement,
    // u₁ = min over elements in tension of f_t,e / f_e(u = 1).
    let linear = ours_curve(&case, strengths, None, solver, 1.0, 1)?;
    let full: Vec<f64> = linear.displacement.iter().flatten().copied().collect();
    let u1 = case
        .network
        .elements
        .iter()
        .zip(strengths)
        .filter_map(|(e, s)| {
            let f = e.k_n * e.elongation(&full);
            (f > 0.0).then(|| s / f)
        })
        .fold(f64::INFINITY, f64::min);
    if !(u1.is_finite() && u1 > 0.0) {
        return Err(no_break());
    }
    let scale = FIRST_BREAK * mean_len / u1;
    let strengths: Vec<f64> = strengths.iter().map(|s| s * scale).collect();
    let max_u = reach * FIRST_BREAK * mean_len;
    let t0 = Instant::now();
    let c = ours_curve(&case, &strengths, Some(events), solver, max_u, steps)?;
    let seconds = t0.elapsed().as_secs_f64();
    let tr = c.failure.as_ref().ok_or_else(no_break)?;
    // After each increment: the last curve point at its displacement.
    let mut ours = Vec::with_capacity(steps);
    let mut increments = Vec::with_capacity(steps);
    for s in 1..=steps {
        let u = max_u * s as f64 / steps as f64;
        let last = (0..c.u.len())
            .rev()
            .find(|&p| (c.u[p] - u).abs() <= 1e-9 * max_u)
            .ok_or_else(|| CrossError::Failed {
                engine: "asphalt-dem",
                why: format!("no curve point at increment {s}"),
                log: String::new(),
            })?;
        increments.push(u);
        ours.push(c.f_top[last]);
    }
    let (peak, _) = peak(&ours);
    if peak + 1 + after > steps {
        return Err(CrossError::Failed {
            engine: "asphalt-dem",
            why: format!(
                "our force still rises at {reach} × the first break's displacement (peak at increment {} of {steps}): no peak to compare",
                peak + 1
            ),
            log: String::new(),
        });
    }
    let end = peak + 1 + after;
    increments.truncate(end);
    ours.truncate(end);
    // The engines go to (about) half the first break's displacement in one
    // increment (the last of ours below u₁/2): below it the network is
    // linear, and a first increment as small as u₁/200 from rest leaves
    // YADE at its round-off floor (an unbalanced force of 1.6e-7 at
    // 3.8e-10 m on the specimen, never below its 1e-7 tolerance).
    let skip = increments
        .iter()
        .take_while(|&&u| u < 0.5 * FIRST_BREAK * mean_len)
        .count()
        .saturating_sub(1);
    increments.drain(..skip);
    ours.drain(..skip);
    let events = tr
        .events
        .iter()
        .filter(|e| e.head_u <= increments[increments.len() - 1] * (1.0 + 1e-12))
        .map(|e| (e.element, e.head_u))
        .collect();
    Ok(FailureCheck {
        name: name.to_owned(),
        case: LoadCase { u: 0.0, ..case },
        strengths,
        increments,
        ours,
        events,
        seconds,
    })
}

/// The specimen check of a scenario (`crosscheck --failure`): its network
/// under its bands (element k_n as built), strengths σ_t A_e w_e from its
/// `failure` section (areas over the specimen's volume, Weibull scatter
/// from its seed), our curve on `schedule`.
///
/// # Errors
///
/// `CrossError` when `failure.law` is not `brittle` (the engines' bonds
/// are brittle; exit 2), the network fails, or our solve does.
pub fn specimen_check(
    sc: &crate::scenario::Scenario,
    schedule: Schedule,
) -> Result<FailureCheck, CrossError> {
    use crate::material::RangeError;
    let fl = &sc.failure;
    if fl.law != Law::Brittle {
        return Err(crate::marshall::MarshallError::from(RangeError::choice(
            "failure.law",
            fl.law.name(),
            "brittle with crosscheck --failure (the engines' bonds break, they do not soften)",
        ))
        .into());
    }
    super::require_bands(sc, "with crosscheck --failure")?;
    // Our curve is small-strain with failure (direct up to a larger size):
    // its memory as `marshall` counts it.
    let mut small = sc.clone();
    small.marshall.geometry = crate::marshall::Geometry::SmallStrain;
    crate::pipeline::check_memory(&small, crate::pipeline::Stage::Marshall)
        .map_err(crate::pipeline::PipelineError::from)?;
    let case = super::default_case(sc)?;
    let lengths: Vec<f64> = case.network.elements.iter().map(|e| e.length).collect();
    let r = 0.5e-3 * sc.specimen.diameter_mm;
    let volume = std::f64::consts::PI * r * r * sc.specimen.height_mm * 1e-3;
    let a = crate::failure::areas(&lengths, volume);
    let w = crate::failure::scatter(lengths.len(), fl.strength_weibull_modulus, sc.specimen.seed);
    let strengths: Vec<f64> = a
        .iter()
        .zip(&w)
        .map(|(a, w)| fl.tensile_strength_pa * a * w)
        .collect();
    let name = format!("{} ({} particles)", sc.name, case.network.nodes.len());
    // Our curve is the small-strain one with failure: `marshall`'s solver.
    let solver =
        crate::marshall::curve_solver(sc.solver, true, crate::marshall::Geometry::SmallStrain);
    failure_check(&name, case, &strengths, fl.events, solver, schedule)
}

/// The required relative agreement of the forces: 2 u_p / L̄ (u_p our
/// peak's head displacement, L̄ the mean element length). The engines'
/// bars are geometrically exact and ours small-strain; their force differs
/// by O(u/L) (element rotations): measured 0.56 u_p/L̄ on the lattice and
/// 0.30 u_p/L̄ on the 200-particle specimen (docs/crosscheck.md).
pub fn tolerance(fc: &FailureCheck) -> f64 {
    let (p, _) = peak(&fc.ours);
    2.0 * fc.increments.get(p).copied().unwrap_or(0.0) / mean_length(&fc.case)
}

/// An engine's failure curve.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineFailure {
    /// Upper-head force after each increment, N.
    pub force_top: Vec<f64>,
    /// The breaking rounds in order: (increment, elements broken together).
    pub rounds: Vec<(usize, Vec<u32>)>,
    /// Every equilibrium met the engine's own criterion.
    pub converged: bool,
    /// Engine version.
    pub version: String,
    /// Wall time, s.
    pub seconds: f64,
    /// Log file.
    pub log: String,
}

/// The numbers after `key` on each line that starts with it, each line
/// with at least `min` fields, every field a number; `None` otherwise.
fn keyed(text: &str, key: &str, min: usize) -> Option<Vec<Vec<f64>>> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix(key))
        .map(|rest| {
            let v: Option<Vec<f64>> = rest.split_whitespace().map(|x| x.parse().ok()).collect();
            v.filter(|v| v.len() >= min)
        })
        .collect()
}

/// A non-negative integer printed as a number (`%g` may print 1e+06).
fn index(x: f64, below: usize) -> Option<usize> {
    (x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x < below as f64).then_some(x as usize)
}

fn failed(engine: &'static str, log: &Path, why: String) -> CrossError {
    CrossError::Failed {
        engine,
        why,
        log: log.display().to_string(),
    }
}

/// Run LAMMPS on the check in `dir`.
///
/// # Errors
///
/// `CrossError` when LAMMPS is missing or fails, or its output is incomplete.
pub fn run_lammps_failure(
    fc: &FailureCheck,
    dir: &Path,
    limit: Duration,
) -> Result<EngineFailure, CrossError> {
    let net = &fc.case.network;
    let rmax: Vec<f64> = net
        .elements
        .iter()
        .zip(&fc.strengths)
        .map(|(e, s)| e.length + s / e.k_n)
        .collect();
    // Force-norm tolerance: 1e-7 of the weakest strength (the forces are
    // of the strengths' size), over the round-off floor of √atoms terms.
    let weakest = fc.strengths.iter().copied().fold(f64::INFINITY, f64::min);
    let ftol = 1e-7 * weakest * (net.nodes.len() as f64).sqrt();
    let script = decks::lammps::failure_script(&fc.case, &rmax, &fc.increments, ftol);
    // Stale dumps of an earlier run would be read as this one's.
    if let Ok(rd) = std::fs::read_dir(dir) {
        for entry in rd.flatten() {
            if entry.file_name().to_string_lossy().starts_with("broken_") {
                let _ = std::fs::remove_file(entry.path());
            }
        }
    }
    let t0 = Instant::now();
    let last = run_lammps_script(&fc.case, dir, 1, limit, script)?;
    let seconds = t0.elapsed().as_secs_f64();
    let log = dir.join("run-np1.log");
    let text = read_log("lammps", &log)?;
    let converged = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("Stopping criterion = "))
        .all(|c| c == "force tolerance");
    let bad = |what: &str| failed("lammps", &log, format!("unreadable {what} in the output"));
    let steps = keyed(&text, "ASPHALT_DEM_STEP", 4).ok_or_else(|| bad("ASPHALT_DEM_STEP line"))?;
    let n = net.elements.len();
    let mut alive: BTreeSet<u32> = (0..n as u32).collect();
    let mut rounds = Vec::new();
    for b in keyed(&text, "ASPHALT_DEM_BROKEN", 2).ok_or_else(|| bad("ASPHALT_DEM_BROKEN line"))? {
        let (Some(k), Some(step)) = (index(b[0], usize::MAX), index(b[1], usize::MAX)) else {
            return Err(bad("ASPHALT_DEM_BROKEN line"));
        };
        let file = dir.join(format!("broken_{k}_{step}.txt"));
        let dump = std::fs::read_to_string(&file)
            .map_err(|e| failed("lammps", &log, format!("{}: {e}", file.display())))?;
        let entries = dump.split("ITEM: ENTRIES").nth(1).unwrap_or("");
        // Bond types 1..=n (one per element), one per line.
        let mut now = BTreeSet::new();
        for l in entries.lines().skip(1).filter(|l| !l.trim().is_empty()) {
            let t = l
                .trim()
                .parse::<f64>()
                .ok()
                .and_then(|t| index(t, n + 1))
                .filter(|&t| t >= 1)
                .ok_or_else(|| bad(&format!("bond type `{}` in {}", l.trim(), file.display())))?;
            now.insert(t as u32 - 1);
        }
        let gone: Vec<u32> = alive.difference(&now).copied().collect();
        alive = now;
        rounds.push((k, gone));
    }
    engine_failure(
        fc,
        &steps,
        rounds,
        converged,
        (last.version, seconds),
        "lammps",
        &log,
    )
}

/// Run YADE on the check in `dir`.
///
/// # Errors
///
/// `CrossError` when YADE is missing or fails, or its output is incomplete.
pub fn run_yade_failure(
    fc: &FailureCheck,
    dir: &Path,
    limit: Duration,
) -> Result<EngineFailure, CrossError> {
    let json = decks::yade::failure_json(&fc.case, &fc.strengths, &fc.increments);
    let t0 = Instant::now();
    let last = run_yade_json(&fc.case, dir, limit, json)?;
    let seconds = t0.elapsed().as_secs_f64();
    let log = dir.join("run.log");
    let text = read_log("yade", &log)?;
    let bad = |what: &str| failed("yade", &log, format!("unreadable {what} in the output"));
    let steps = keyed(&text, "ASPHALT_DEM_STEP", 6).ok_or_else(|| bad("ASPHALT_DEM_STEP line"))?;
    #[allow(clippy::float_cmp, reason = "the flag is printed as 0 or 1")]
    let converged = steps.iter().all(|s| s[5] == 1.0);
    // ASPHALT_DEM_BROKEN k iteration bond: one round per (k, iteration).
    let n = fc.case.network.elements.len();
    let mut rounds: Vec<(usize, Vec<u32>)> = Vec::new();
    let mut last_key = None;
    for b in keyed(&text, "ASPHALT_DEM_BROKEN", 3).ok_or_else(|| bad("ASPHALT_DEM_BROKEN line"))? {
        let (Some(k), Some(it), Some(bond)) = (
            index(b[0], usize::MAX),
            index(b[1], usize::MAX),
            index(b[2], n),
        ) else {
            return Err(bad("ASPHALT_DEM_BROKEN line"));
        };
        let bond = bond as u32;
        if last_key == Some((k, it)) {
            if let Some(r) = rounds.last_mut() {
                r.1.push(bond);
            }
        } else {
            rounds.push((k, vec![bond]));
            last_key = Some((k, it));
        }
    }
    engine_failure(
        fc,
        &steps,
        rounds,
        converged,
        (last.version, seconds),
        "yade",
        &log,
    )
}

fn engine_failure(
    fc: &FailureCheck,
    steps: &[Vec<f64>],
    rounds: Vec<(usize, Vec<u32>)>,
    converged: bool,
    (version, seconds): (String, f64),
    engine: &'static str,
    log: &Path,
) -> Result<EngineFailure, CrossError> {
    if steps.len() != fc.increments.len() {
        return Err(failed(
            engine,
            log,
            format!(
                "printed {} of {} increments",
                steps.len(),
                fc.increments.len()
            ),
        ));
    }
    // The bonds the engine counts after each increment are those its
    // reported rounds left (a misread dump or log would differ).
    let n = fc.case.network.elements.len();
    let mut gone = 0;
    let mut next = 0;
    for (k, s) in steps.iter().enumerate() {
        while next < rounds.len() && rounds[next].0 <= k + 1 {
            gone += rounds[next].1.len();
            next += 1;
        }
        if index(s[3], n + 1) != Some(n - gone.min(n)) {
            return Err(failed(
                engine,
                log,
                format!(
                    "increment {}: {} bonds printed, {} left by the rounds read",
                    k + 1,
                    s[3],
                    n - gone.min(n)
                ),
            ));
        }
    }
    Ok(EngineFailure {
        force_top: steps.iter().map(|s| s[1]).collect(),
        rounds,
        converged,
        version,
        seconds,
        log: log.display().to_string(),
    })
}

/// One engine's agreement with our failure curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailureComparison {
    /// Engine.
    pub engine: String,
    /// Case.
    pub case: String,
    /// Elements (bonds).
    pub elements: usize,
    /// Increments.
    pub increments: usize,
    /// Our first broken elements in order.
    pub ours_first: Vec<u32>,
    /// The engine's, in order (a tied round sorted by id).
    pub engine_first: Vec<u32>,
    /// Ties among the first: the engine's rounds that broke more than one
    /// of them, plus pairs of ours at different displacements inside one
    /// engine increment.
    pub ties: usize,
    /// Our peak force over the increments, N.
    pub ours_peak_n: f64,
    /// The engine's, N.
    pub engine_peak_n: f64,
    /// Increment of our peak (1-based) and of the engine's.
    pub peak_increment: [usize; 2],
    /// |Δ peak| / our peak.
    pub rel_peak: f64,
    /// Increments after which the same elements are broken in both.
    pub agreeing_increments: usize,
    /// Largest relative force difference at those increments.
    pub worst_rel_force: f64,
    /// Every equilibrium met the engine's criterion.
    pub converged: bool,
    /// Required relative agreement of the peak and of the forces.
    pub tolerance: f64,
    /// Same first elements in the same order, no ties, the peak and the
    /// agreeing forces within the tolerance, converged.
    pub pass: bool,
    /// Engine version.
    pub version: String,
    /// Engine wall time, s.
    pub seconds: f64,
}

/// Compare an engine's failure curve with ours.
pub fn compare_failure(
    engine: &str,
    fc: &FailureCheck,
    e: &EngineFailure,
    tol: f64,
) -> FailureComparison {
    let ours_first: Vec<u32> = fc.events.iter().take(FIRST).map(|e| e.0).collect();
    let mut engine_first = Vec::new();
    let mut ties = 0;
    for (_, r) in &e.rounds {
        if engine_first.len() >= FIRST {
            break;
        }
        let mut r = r.clone();
        r.sort_unstable();
        if r.len() > 1 {
            ties += 1;
        }
        engine_first.extend(r);
    }
    engine_first.truncate(FIRST);
    // Two of our first ten at different displacements inside one engine
    // increment: the engine meets both at once (LAMMPS at one equilibrium,
    // YADE within one relaxation), so its order between them is not the
    // statics' — unresolved, counted as a tie whatever the engine printed.
    let first_u: Vec<f64> = fc.events.iter().take(FIRST).map(|e| e.1).collect();
    let increment_of = |u: f64| fc.increments.iter().position(|&x| u <= x * (1.0 + 1e-12));
    let unresolved = first_u
        .windows(2)
        .filter(|w| w[1] > w[0] && increment_of(w[0]) == increment_of(w[1]))
        .count();
    let (po, fo) = peak(&fc.ours);
    let (pe, fe) = peak(&e.force_top);
    let rel_peak = ((fe - fo) / fo).abs();
    // Every increment after which the same elements are broken in both (a
    // NaN is the worst difference).
    let mut same: Vec<(f64, f64)> = Vec::new();
    let (mut ours_set, mut engine_set) = (BTreeSet::new(), BTreeSet::new());
    let (mut next_event, mut next_round) = (0, 0);
    for (k, &u) in fc.increments.iter().enumerate() {
        while next_event < fc.events.len() && fc.events[next_event].1 <= u * (1.0 + 1e-12) {
            ours_set.insert(fc.events[next_event].0);
            next_event += 1;
        }
        while next_round < e.rounds.len() && e.rounds[next_round].0 <= k + 1 {
            engine_set.extend(e.rounds[next_round].1.iter().copied());
            next_round += 1;
        }
        if ours_set == engine_set {
            same.push((fc.ours[k], e.force_top[k]));
        }
    }
    let agreeing = same.len();
    let worst = same
        .iter()
        .map(|(o, f)| {
            let r = ((f - o) / o).abs();
            if r.is_nan() { f64::INFINITY } else { r }
        })
        .fold(0.0, f64::max);
    let ties = ties + unresolved;
    let pass = e.converged
        && ties == 0
        && ours_first.len() == FIRST
        && ours_first == engine_first
        && rel_peak <= tol
        && worst <= tol;
    FailureComparison {
        engine: engine.to_owned(),
        case: fc.name.clone(),
        elements: fc.case.network.elements.len(),
        increments: fc.increments.len(),
        ours_first,
        engine_first,
        ties,
        ours_peak_n: fo,
        engine_peak_n: fe,
        peak_increment: [po + 1, pe + 1],
        rel_peak,
        agreeing_increments: agreeing,
        worst_rel_force: worst,
        converged: e.converged,
        tolerance: tol,
        pass,
        version: e.version.clone(),
        seconds: e.seconds,
    }
}

/// A comparison as text.
pub fn failure_text(c: &FailureComparison) -> String {
    format!(
        "{} {}: {} elements, {} increments; first {}: ours {:?}, engine {:?} ({} ties); peak ours {:.6e} N (increment {}), engine {:.6e} N (increment {}), rel {:.2e}; same broken elements at {} increments, worst force there {:.2e}; converged {}; tolerance {:.1e}; {} ({:.1} s, {})\n",
        c.engine,
        c.case,
        c.elements,
        c.increments,
        FIRST,
        c.ours_first,
        c.engine_first,
        c.ties,
        c.ours_peak_n,
        c.peak_increment[0],
        c.engine_peak_n,
        c.peak_increment[1],
        c.rel_peak,
        c.agreeing_increments,
        c.worst_rel_force,
        c.converged,
        c.tolerance,
        if c.pass {
            "pass".to_owned()
        } else {
            format!("FAIL ({})", why(c).join(", "))
        },
        c.seconds,
        c.version
    )
}

/// Why a comparison failed.
fn why(c: &FailureComparison) -> Vec<&'static str> {
    let mut v = Vec::new();
    if !c.converged {
        v.push("an equilibrium did not meet the engine's criterion");
    }
    if c.ours_first.len() < FIRST {
        v.push("fewer than 10 of our elements break");
    } else if c.ours_first != c.engine_first {
        v.push("a different first 10");
    }
    if c.ties > 0 {
        v.push("ties among the first 10");
    }
    if c.rel_peak.is_nan() || c.rel_peak > c.tolerance {
        v.push("the peak differs beyond the tolerance");
    }
    if c.worst_rel_force.is_nan() || c.worst_rel_force > c.tolerance {
        v.push("a force differs beyond the tolerance");
    }
    v
}
