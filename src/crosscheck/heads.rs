//! Frictionless rigid heads in the engines (issue 15, item 4).
//!
//! Ours: `marshall.boundary: rigid_heads` with `head_contact: frictionless`
//! — small strain, the contact exact (a tied particle's normal displacement
//! follows its head, [`crate::marshall::run`]). The engines: penalty
//! contacts of stiffness k_w, geometrically exact — LAMMPS a cylinder about
//! the moving axis ([`decks::lammps::heads_script`]), YADE one frictionless
//! facet per candidate, laid tangent to its moved cylinder at the particle
//! before each relaxation chunk ([`decks::yade::heads_json`]; a plane fixed
//! at seating misses the cylinder by s²/2ρ as the particle slides by s, and
//! the frictionless specimen rolls: that is comparable to the penalty
//! penetrations and lost two contacts by 0.2 mm). Each increment starts
//! from our solution there (started from the previous increment instead,
//! hftn and FIRE crawl along the rolling mode: 10^5 steps per increment).
//! Two differences remain, and each is measured, not assumed:
//!
//! * **Penalty.** F(k_w) = F∞ + a/k_w + b/k_w² + …: each engine runs at
//!   k_w = β k with β = 10², 10³, 10⁴ (k the element stiffness); Richardson
//!   on the two stiffest gives F∞ ≈ (β₃F₃ − β₂F₂)/(β₃ − β₂), and its error is
//!   bounded by the difference from the same extrapolation on the two
//!   softest (that one's error, b/(β₁β₂), is 100 times the other's).
//! * **Small strain.** Ours is linear in u while the contact set stays; the
//!   engine's F/u drifts with u (element rotations, the contact normals
//!   turning as particles slide, O(u/ℓ)). On the first increments, where our
//!   contact set does not change, the drift per metre is fitted,
//!   g = max |(F/u)_k/(F/u)_1 − 1| / (u_k − u_1), and g u_k is the
//!   small-strain difference at increment k.
//!
//! Tolerance at increment k: 2 (e_k + g u_k) relative (e_k the extrapolation
//! error over |F|); the contact count on each head must equal ours exactly.

use super::{CrossError, read_log, run_lammps_script, run_yade_json};
use crate::decks::{self, HeadsDeck, LoadCase};
use crate::marshall::loading::{HeadContact, HeadGeometry, rigid_heads};
use serde::Serialize;
use std::path::Path;
use std::time::{Duration, Instant};

/// Particles each head touches at seating in the check: with three, the
/// default, one leaves at the first increment and the five left let the
/// specimen move rigidly (zero force: not a comparison); with eight the
/// specimen is held from the first increment.
pub const SEAT_CONTACTS: usize = 8;
/// The check's specimen: the paper's particles and element density in a
/// 50 × 30 mm cylinder (150 particles, 713 elements) between heads of its
/// radius. On the paper's 1012-particle specimen the engines' minimisers
/// crawl: frictionless heads leave a soft mode (the specimen rolls in the
/// heads, resisted only through the offset of the two seated head axes);
/// even started from our solution LAMMPS' hftn stalls at a force norm of
/// 2e-4 F and FIRE needs 10⁵ steps (54 s) per increment for 5e-5
/// (measured, docs/crosscheck.md).
pub const SPECIMEN: &[&str] = &[
    "specimen.particles=150",
    "network.target_elements=713",
    "specimen.diameter_mm=50",
    "specimen.height_mm=30",
    "marshall.head_radius_mm=25",
];
/// Our step, mm: the curve is run in equal steps and read at the increments
/// (frictionless elastic contact in small strain has one solution at each
/// displacement, whatever the path to it).
pub const STEP_MM: f64 = 0.01;
/// The engines' increments, mm: four before any particle enters (one leaves
/// each head at the first), then after the lower head's fifth contact (at
/// 0.19 mm in our curve) and its sixth (0.25 mm).
pub const INCREMENTS_MM: [f64; 6] = [0.01, 0.02, 0.05, 0.1, 0.2, 0.3];
/// LAMMPS' force-norm tolerance relative to our head force (at least
/// [`decks::lammps::FTOL`]); YADE relaxes to an unbalanced-force ratio of
/// [`decks::yade::HEADS_UNBALANCED_TOL`].
pub const FORCE_TOLERANCE: f64 = 1e-6;
/// Wall stiffness over element stiffness, LAMMPS.
pub const WALL_FACTORS: [f64; 3] = [1e2, 1e3, 1e4];
/// Wall stiffness over element stiffness, YADE: its damped relaxation slows
/// with the wall (at 10³ k about 2 min per increment on this machine, 10⁴ k
/// more), so one decade softer; the extrapolation error bound is then
/// about 100 times larger (c²/(β₁β₂) with c ≈ 0.9), and measured as such.
pub const YADE_WALL_FACTORS: [f64; 3] = [1e1, 1e2, 1e3];
/// YADE's increments, mm: the release at the first (one particle leaves
/// each head) and the linear stretch. At 0.2 mm (after the lower head's
/// fifth contact) its relaxation at 10³ k did not reach the tolerance in
/// 2 × 10⁶ steps (measured, 2026-12-13), so the entries of contacts are
/// checked against LAMMPS only.
pub const YADE_INCREMENTS_MM: [f64; 3] = [0.01, 0.02, 0.05];

/// Our side of the check and the engines' deck.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadsCheck {
    /// The deck (its `k_wall` is set per run).
    pub deck: HeadsDeck,
    /// The element stiffness k, N/m (Table 2, uniform).
    pub k_element: f64,
    /// Our force on the upper head after each increment, N.
    pub ours: Vec<f64>,
    /// Our contacts (upper, lower head) after each increment.
    pub contacts: Vec<[usize; 2]>,
    /// Our wall time, s.
    pub seconds: f64,
}

/// Build the check on the scenario's specimen: frictionless rigid heads
/// with [`SEAT_CONTACTS`] seated particles, the Table 2 modulus
/// (rate-independent, secant), our curve in steps of `step_mm` read at
/// `increments_mm` (each a whole number of steps).
///
/// # Errors
///
/// `CrossError` when the network, the heads or our curve fail.
pub fn heads_check(
    sc: &crate::scenario::Scenario,
    increments_mm: &[f64],
    step_mm: f64,
) -> Result<HeadsCheck, CrossError> {
    use crate::marshall::{Boundary, Formulation, ModulusSource};
    let mut s = sc.clone();
    s.marshall.boundary = Boundary::RigidHeads;
    s.marshall.head_contact = HeadContact::Frictionless;
    s.marshall.seat_contacts = SEAT_CONTACTS;
    s.marshall.modulus = ModulusSource::Table2;
    s.marshall.formulation = Formulation::Secant;
    s.marshall.geometry = crate::marshall::Geometry::SmallStrain;
    let u_mm = increments_mm.iter().fold(0.0, |m: f64, u| m.max(*u));
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a few hundred steps"
    )]
    let step_of = |u: f64| (u / step_mm).round().max(1.0) as usize;
    s.marshall.steps = step_of(u_mm);
    s.marshall.max_displacement_mm = u_mm;
    s.marshall.stage2_window_mm = [0.0, u_mm];
    let (_, built) = crate::pipeline::specimen_and_network(&s)?;
    let t0 = Instant::now();
    let o = crate::pipeline::simulate_on(&s, built)?;
    let seconds = t0.elapsed().as_secs_f64();
    let at: Vec<usize> = increments_mm.iter().map(|&u| step_of(u)).collect();
    // Our state at each increment, where the engines start from: the same
    // curve stopped there.
    let mut starts = Vec::new();
    for &k in &at {
        let mut t = s.clone();
        t.marshall.steps = k;
        #[allow(clippy::cast_precision_loss, reason = "a few hundred steps")]
        let uk = step_mm * k as f64;
        t.marshall.max_displacement_mm = uk;
        t.marshall.stage2_window_mm = [0.0, uk];
        let ok = crate::pipeline::simulate_on(&t, o.built.clone())?;
        starts.push(
            o.built
                .network
                .nodes
                .iter()
                .zip(&ok.curve.displacement)
                .map(|(x, d)| [x[0] + d[0], x[1] + d[1], x[2] + d[2]])
                .collect::<Vec<[f64; 3]>>(),
        );
    }
    let net = o.built.network;
    let m = &s.marshall;
    let heads = rigid_heads(
        &net.nodes,
        &net.radii,
        &HeadGeometry {
            radius: m.head_radius_mm * 1e-3,
            half_angle: m.head_half_angle_deg.to_radians(),
            seat_contacts: m.seat_contacts,
            contact: m.head_contact,
        },
    )?;
    let k_element = crate::contact::element_stiffness(&s.contact_input())
        .map_err(crate::marshall::MarshallError::from)?
        .k_total;
    let mut network = net;
    for e in &mut network.elements {
        e.k_n = k_element;
    }
    let ids = |c: &[crate::marshall::loading::Candidate]| c.iter().map(|c| c.node).collect();
    let case = LoadCase {
        top: ids(&heads.top),
        bottom: ids(&heads.bottom),
        u: *o.curve.u.last().unwrap_or(&0.0),
        network,
        rollers: Vec::new(),
        affine: None,
    };
    Ok(HeadsCheck {
        deck: HeadsDeck {
            case,
            heads,
            k_wall: k_element,
            increments: at.iter().map(|&k| o.curve.u[k]).collect(),
            starts,
            force_tolerance: at
                .iter()
                .map(|&k| (FORCE_TOLERANCE * o.curve.f_top[k].abs()).max(decks::lammps::FTOL))
                .collect(),
        },
        k_element,
        ours: at.iter().map(|&k| o.curve.f_top[k]).collect(),
        contacts: at.iter().map(|&k| o.curve.contacts[k]).collect(),
        seconds,
    })
}

/// One engine run at one wall stiffness.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeadsRun {
    /// Wall stiffness, N/m.
    pub k_wall: f64,
    /// Upper-head force after each increment, N.
    pub force_top: Vec<f64>,
    /// Lower-head force after each increment, N.
    pub force_bottom: Vec<f64>,
    /// Particles in contact with (upper, lower) head after each increment.
    pub contacts: Vec<[usize; 2]>,
    /// Every increment met the engine's own convergence criterion.
    pub converged: bool,
    /// Engine version.
    pub version: String,
    /// Wall time, s.
    pub seconds: f64,
}

/// `ASPHALT_DEM_HEADS k top bottom n_top n_bottom [unbalanced ok]` lines.
/// A line with a token that is not a number is left out (it then counts as
/// a missing increment), so a bad token cannot shift the columns.
fn heads_lines(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix("ASPHALT_DEM_HEADS"))
        .filter_map(|rest| {
            rest.split_whitespace()
                .map(str::parse::<f64>)
                .collect::<Result<Vec<f64>, _>>()
                .ok()
        })
        .filter(|v| v.len() >= 5)
        .collect()
}

#[allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "contact counts printed by the engines"
)]
fn heads_run(
    hc: &HeadsCheck,
    k_wall: f64,
    engine: &'static str,
    log: &Path,
    (converged, version, seconds): (bool, String, f64),
    flag: Option<usize>,
) -> Result<HeadsRun, CrossError> {
    let text = read_log(engine, log)?;
    let lines = heads_lines(&text);
    if lines.len() != hc.deck.increments.len() {
        return Err(CrossError::Failed {
            engine,
            why: format!(
                "printed {} of {} increments",
                lines.len(),
                hc.deck.increments.len()
            ),
            log: log.display().to_string(),
        });
    }
    #[allow(clippy::float_cmp, reason = "the flag is printed as 0 or 1")]
    let all_ok = flag.is_none_or(|i| lines.iter().all(|v| v.get(i) == Some(&1.0)));
    Ok(HeadsRun {
        k_wall,
        force_top: lines.iter().map(|v| v[1]).collect(),
        force_bottom: lines.iter().map(|v| v[2]).collect(),
        contacts: lines
            .iter()
            .map(|v| [v[3] as usize, v[4] as usize])
            .collect(),
        converged: converged && all_ok,
        version,
        seconds,
    })
}

/// Run LAMMPS on the heads at wall stiffness `k_wall` in `dir`.
///
/// # Errors
///
/// `CrossError` when LAMMPS is missing or fails, or prints fewer increments.
pub fn run_lammps_heads(
    hc: &HeadsCheck,
    k_wall: f64,
    dir: &Path,
    limit: Duration,
) -> Result<HeadsRun, CrossError> {
    let deck = HeadsDeck {
        k_wall,
        ..hc.deck.clone()
    };
    let script = decks::lammps::heads_script(&deck);
    let t0 = Instant::now();
    let last = run_lammps_script(&deck.case, dir, 1, limit, script)?;
    let seconds = t0.elapsed().as_secs_f64();
    let log = dir.join("run-np1.log");
    let text = read_log("lammps", &log)?;
    // Every minimisation stops on its force tolerance.
    let criteria: Vec<&str> = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("Stopping criterion = "))
        .collect();
    let converged =
        criteria.len() == deck.increments.len() && criteria.iter().all(|c| *c == "force tolerance");
    heads_run(
        hc,
        k_wall,
        "lammps",
        &log,
        (converged, last.version, seconds),
        None,
    )
}

/// Run YADE on the heads at wall stiffness `k_wall` in `dir`.
///
/// # Errors
///
/// `CrossError` when YADE is missing or fails, or prints fewer increments.
pub fn run_yade_heads(
    hc: &HeadsCheck,
    k_wall: f64,
    dir: &Path,
    limit: Duration,
) -> Result<HeadsRun, CrossError> {
    let deck = HeadsDeck {
        k_wall,
        ..hc.deck.clone()
    };
    let json = decks::yade::heads_json(&deck);
    let t0 = Instant::now();
    let last = run_yade_json(&deck.case, dir, limit, json)?;
    let seconds = t0.elapsed().as_secs_f64();
    let log = dir.join("run.log");
    // Each increment's flag (its relaxation reached the heads' tolerance,
    // decks::yade::HEADS_UNBALANCED_TOL); `last.converged` asks 1e-9 of the
    // final state, the one-step criterion.
    heads_run(
        hc,
        k_wall,
        "yade",
        &log,
        (true, last.version, seconds),
        Some(6),
    )
}

/// One increment of the comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeadsRow {
    /// Head displacement, mm.
    pub u_mm: f64,
    /// Our force, N.
    pub ours: f64,
    /// The engine's force at each wall stiffness, N.
    pub engine: Vec<f64>,
    /// Extrapolated to a rigid wall, N.
    pub extrapolated: f64,
    /// |extrapolated − ours| / |ours|.
    pub rel_diff: f64,
    /// Extrapolation error bound over |ours|.
    pub extrapolation: f64,
    /// Small-strain difference g u over |ours|.
    pub small_strain: f64,
    /// 2 (extrapolation + small_strain).
    pub tolerance: f64,
    /// Our contacts (upper, lower).
    pub ours_contacts: [usize; 2],
    /// The engine's contacts at the stiffest wall.
    pub engine_contacts: [usize; 2],
    /// The engine's contacts were the same at every wall stiffness (else
    /// F(1/k_w) is not smooth and the extrapolation means nothing).
    pub same_contacts_every_wall: bool,
}

/// One engine's agreement with our frictionless heads.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeadsComparison {
    /// Engine.
    pub engine: String,
    /// Engine version.
    pub version: String,
    /// Wall stiffnesses, N/m.
    pub k_walls: Vec<f64>,
    /// Fitted small-strain drift g, relative per metre of head displacement.
    pub drift_per_m: f64,
    /// Increments over which g was fitted (our contact set unchanged).
    pub drift_increments: usize,
    /// Per increment.
    pub rows: Vec<HeadsRow>,
    /// Worst rel_diff / tolerance.
    pub worst_ratio: f64,
    /// Every engine run converged.
    pub converged: bool,
    /// Contact counts equal to ours at every increment, and the same at
    /// every wall stiffness.
    pub contacts_equal: bool,
    /// Converged, contacts equal, within the tolerance everywhere.
    pub pass: bool,
    /// Engine wall time over all runs, s.
    pub seconds: f64,
}

/// Compare an engine's runs (ascending wall stiffness, three of them) with
/// ours; fewer than three, or fewer than two increments of our linear
/// stretch, leave the tolerance undefined and the comparison failed.
pub fn compare_heads(engine: &str, hc: &HeadsCheck, runs: &[HeadsRun]) -> HeadsComparison {
    let n = hc.ours.len();
    let rich = |a: &HeadsRun, b: &HeadsRun, k: usize| {
        (b.k_wall * b.force_top[k] - a.k_wall * a.force_top[k]) / (b.k_wall - a.k_wall)
    };
    let extrapolated: Vec<f64> = (0..n)
        .map(|k| match runs {
            [.., a, b] => rich(a, b, k),
            [a] => a.force_top[k],
            [] => f64::NAN,
        })
        .collect();
    let error: Vec<f64> = (0..n)
        .map(|k| match runs {
            [.., a, b, c] => (rich(b, c, k) - rich(a, b, k)).abs(),
            _ => f64::INFINITY,
        })
        .collect();
    let u = &hc.deck.increments;
    // Our linear stretch: contacts as after the first increment, F/u constant.
    let linear = (0..n)
        .take_while(|&k| {
            hc.contacts[k] == hc.contacts[0]
                && ((hc.ours[k] / u[k]) / (hc.ours[0] / u[0]) - 1.0).abs() < 1e-12
        })
        .count();
    let drift = (1..linear)
        .map(|k| ((extrapolated[k] / u[k]) / (extrapolated[0] / u[0]) - 1.0).abs() / (u[k] - u[0]))
        .fold(if linear >= 2 { 0.0 } else { f64::INFINITY }, f64::max);
    let stiffest = runs.last();
    let rows: Vec<HeadsRow> = (0..n)
        .map(|k| {
            let ours = hc.ours[k];
            let extrapolation = error[k] / ours.abs();
            let small_strain = drift * u[k];
            HeadsRow {
                u_mm: 1e3 * u[k],
                ours,
                engine: runs.iter().map(|r| r.force_top[k]).collect(),
                extrapolated: extrapolated[k],
                rel_diff: ((extrapolated[k] - ours) / ours).abs(),
                extrapolation,
                small_strain,
                tolerance: 2.0 * (extrapolation + small_strain),
                ours_contacts: hc.contacts[k],
                engine_contacts: stiffest.map_or([0, 0], |r| r.contacts[k]),
                same_contacts_every_wall: runs.iter().all(|r| r.contacts[k] == runs[0].contacts[k]),
            }
        })
        .collect();
    let worst_ratio = rows
        .iter()
        .map(|r| r.rel_diff / r.tolerance)
        .fold(
            0.0,
            |m: f64, x| if x.is_nan() { f64::INFINITY } else { m.max(x) },
        );
    let converged = runs.len() == 3 && runs.iter().all(|r| r.converged);
    let contacts_equal = rows
        .iter()
        .all(|r| r.ours_contacts == r.engine_contacts && r.same_contacts_every_wall);
    // A comparison needs the three walls and a measured drift (two
    // increments of our linear stretch): without them the tolerance is not
    // defined and nothing passes.
    let measured = runs.len() == 3 && linear >= 2 && drift.is_finite();
    let worst_ratio = if measured { worst_ratio } else { f64::INFINITY };
    HeadsComparison {
        engine: engine.to_owned(),
        version: runs.first().map_or_else(String::new, |r| r.version.clone()),
        k_walls: runs.iter().map(|r| r.k_wall).collect(),
        drift_per_m: drift,
        drift_increments: linear,
        rows,
        worst_ratio,
        converged,
        contacts_equal,
        pass: measured && converged && contacts_equal && worst_ratio <= 1.0,
        seconds: runs.iter().map(|r| r.seconds).sum(),
    }
}

/// Run one engine at each of its wall factors (`engine`: "lammps",
/// [`WALL_FACTORS`], or "yade", [`YADE_WALL_FACTORS`]), each in its own
/// subdirectory of `dir`, and compare.
///
/// # Errors
///
/// `CrossError` when the engine is missing or fails.
pub fn run_heads(
    engine: &str,
    hc: &HeadsCheck,
    dir: &Path,
    limit: Duration,
) -> Result<HeadsComparison, CrossError> {
    let mut runs = Vec::new();
    let factors = if engine == "yade" {
        YADE_WALL_FACTORS
    } else {
        WALL_FACTORS
    };
    for beta in factors {
        let k_wall = beta * hc.k_element;
        let sub = dir.join(format!("{engine}-kw{beta:e}"));
        runs.push(match engine {
            "yade" => run_yade_heads(hc, k_wall, &sub, limit)?,
            _ => run_lammps_heads(hc, k_wall, &sub, limit)?,
        });
    }
    Ok(compare_heads(engine, hc, &runs))
}

/// The comparison as a text table.
pub fn heads_rows_text(c: &HeadsComparison) -> String {
    let mut o = format!(
        "{} ({}): frictionless rigid heads, walls {:?} N/m, small-strain drift {:.3e} /m (over {} increments)\n",
        c.engine, c.version, c.k_walls, c.drift_per_m, c.drift_increments
    );
    o.push_str(&format!(
        "{:>8} {:>16} {:>16} {:>9} {:>9} {:>9} {:>9} {:>7} {:>7}\n",
        "u mm", "ours N", "engine inf N", "rel", "extrap", "strain", "tol", "ours n", "eng n"
    ));
    for r in &c.rows {
        o.push_str(&format!(
            "{:>8.4} {:>16.9e} {:>16.9e} {:>9.2e} {:>9.2e} {:>9.2e} {:>9.2e} {:>3},{:<3} {:>3},{:<3}\n",
            r.u_mm,
            r.ours,
            r.extrapolated,
            r.rel_diff,
            r.extrapolation,
            r.small_strain,
            r.tolerance,
            r.ours_contacts[0],
            r.ours_contacts[1],
            r.engine_contacts[0],
            r.engine_contacts[1]
        ));
    }
    o.push_str(&format!(
        "worst rel/tol {:.3}, converged {}, contacts equal {}, pass {}\n",
        c.worst_ratio, c.converged, c.contacts_equal, c.pass
    ));
    o
}
