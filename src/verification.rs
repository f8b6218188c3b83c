//! Paper-claim verification cases.
//!
//! Each file `verification/<id>.yaml` states one claim of the paper: the
//! requirement, its source (table, equation, page text), the paper's values,
//! the tolerance, the reading used, whether a declared calibration is
//! involved, and the pinned verdict. [`evaluate`] computes the values with the
//! library and decides the verdict; the test named in the case asserts that
//! the computed verdict equals the pinned one and snapshots the numbers into
//! `golden/`. The report reads the same files, so case, test and report agree.

use crate::contact::ContactError;
use crate::scenario::Scenario;
use crate::sweep;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The four verdicts a paper number can get.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Computed from stated inputs within the tolerance.
    Reproduced,
    /// Within the tolerance, but only with a declared calibration or assumption.
    ReproducedWithCalibration,
    /// Outside the tolerance; the case's `reason` says why.
    NotReproducible,
    /// The paper does not give what the number needs (e.g. a curve it only
    /// plots); nothing is computed and nothing is claimed.
    NotComputable,
}

/// How close a computed value must be to the paper's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Tolerance {
    /// Rounds to the paper value at this many significant figures.
    SignificantFigures {
        /// Number of significant figures printed.
        digits: i32,
    },
    /// Rounds to the paper value at this many decimals.
    Decimals {
        /// Number of decimals printed.
        decimals: i32,
    },
    /// |computed − paper| ≤ rel · |paper|.
    Relative {
        /// Relative tolerance.
        rel: f64,
    },
    /// A qualitative claim; the evaluator states the measured condition.
    Condition {
        /// What the condition is, in words.
        description: String,
    },
    /// The claim cannot be computed from what the paper gives.
    NotComputable {
        /// What is missing, in words.
        missing: String,
    },
}

impl Tolerance {
    /// Does `computed` meet the paper value `paper` under this tolerance?
    pub fn accepts(&self, paper: f64, computed: f64) -> bool {
        let half = match self {
            Tolerance::SignificantFigures { digits } => {
                let e = libm::floor(libm::log10(paper.abs()));
                0.5 * libm::pow(10.0, e - f64::from(*digits - 1))
            }
            Tolerance::Decimals { decimals } => 0.5 * libm::pow(10.0, -f64::from(*decimals)),
            Tolerance::Relative { rel } => return (computed - paper).abs() <= rel * paper.abs(),
            Tolerance::Condition { .. } | Tolerance::NotComputable { .. } => return false,
        };
        // Half-open rounding interval [p − h, p + h), with a relative slack of
        // 1e-12 for the representation of the printed decimal.
        let slack = 1e-12 * paper.abs().max(half);
        computed >= paper - half - slack && computed < paper + half - slack
    }
}

/// One value the paper states.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperValue {
    /// What it is, e.g. "delta = 12 um".
    pub label: String,
    /// The printed value (`null` for a qualitative claim).
    pub value: Option<f64>,
    /// Unit.
    pub unit: String,
}

/// A verification case file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// File stem and evaluator key.
    pub id: String,
    /// What must hold.
    pub requirement: String,
    /// Where the paper says it.
    pub source: String,
    /// The paper's values, in the evaluator's order.
    pub paper: Vec<PaperValue>,
    /// How close is close enough.
    pub tolerance: Tolerance,
    /// The readings/inputs used (in words; the scenario is the canonical one).
    pub reading: String,
    /// Whether a declared calibration or assumption enters.
    pub calibrated: bool,
    /// The pinned verdict.
    pub verdict: Verdict,
    /// Why (required for `not_reproducible`, welcome otherwise).
    pub reason: Option<String>,
    /// The test that pins the verdict.
    pub test: String,
    /// The case's own inputs (film thicknesses, moduli, runs …), read by its
    /// evaluator; each evaluator states what it takes.
    #[serde(default)]
    pub inputs: serde_yaml::Value,
}

/// One computed value against the paper's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Computed {
    /// Same label as the paper value (or an informational one).
    pub label: String,
    /// The paper value, if any.
    pub paper: Option<f64>,
    /// Our value (`null` when the case is not computable).
    pub computed: Option<f64>,
    /// Unit.
    pub unit: String,
    /// Within the tolerance (for a condition: the condition holds).
    pub pass: bool,
    /// Informational rows do not enter the verdict.
    pub informational: bool,
}

/// The evaluation of one case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// Case id.
    pub id: String,
    /// The values.
    pub computed: Vec<Computed>,
    /// The verdict the numbers give.
    pub verdict: Verdict,
}

/// Why a case could not be evaluated.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// The file could not be read.
    #[error("verification case {path}: {source}")]
    Read {
        /// Path.
        path: String,
        /// Cause.
        source: std::io::Error,
    },
    /// The file is not a case.
    #[error("verification case {path}: {source}")]
    Yaml {
        /// Path.
        path: String,
        /// Cause.
        source: serde_yaml::Error,
    },
    /// The file is inconsistent.
    #[error("verification case {path}: {message}")]
    File {
        /// Path.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A case's `inputs` do not fit its evaluator.
    #[error("verification case `{id}`: inputs: {source}")]
    Inputs {
        /// Case id.
        id: String,
        /// Cause.
        source: serde_yaml::Error,
    },
    /// No evaluator for this id.
    #[error("verification case `{0}` has no evaluator")]
    Unknown(String),
    /// The model failed.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// A specimen, network or Marshall run failed.
    #[error(transparent)]
    Pipeline(#[from] crate::pipeline::PipelineError),
}

/// Read one case file.
///
/// # Errors
///
/// `CaseError` when the case file cannot be read or parsed, has no evaluator, or its model run fails.
pub fn load_case(path: &Path) -> Result<Case, CaseError> {
    let ferr = |m: String| CaseError::File {
        path: path.display().to_string(),
        message: m,
    };
    let text = std::fs::read_to_string(path).map_err(|source| CaseError::Read {
        path: path.display().to_string(),
        source,
    })?;
    let case: Case = serde_yaml::from_str(&text).map_err(|source| CaseError::Yaml {
        path: path.display().to_string(),
        source,
    })?;
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or_default();
    if case.id != stem {
        return Err(ferr(format!("id `{}` differs from the file name", case.id)));
    }
    if matches!(
        case.verdict,
        Verdict::NotReproducible | Verdict::NotComputable
    ) && case.reason.is_none()
    {
        return Err(ferr(
            "a not_reproducible or not_computable verdict needs a reason".into(),
        ));
    }
    Ok(case)
}

/// Read every `*.yaml` case in `dir`, sorted by id.
///
/// # Errors
///
/// `CaseError` when the case file cannot be read or parsed, has no evaluator, or its model run fails.
pub fn load_all(dir: &Path) -> Result<Vec<Case>, CaseError> {
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .map_err(|source| CaseError::Read {
            path: dir.display().to_string(),
            source,
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    paths.sort();
    paths.iter().map(|p| load_case(p)).collect()
}

fn row(case: &Case, i: usize, computed: f64) -> Computed {
    let p = &case.paper[i];
    let pass = p.value.is_some_and(|v| case.tolerance.accepts(v, computed));
    Computed {
        label: p.label.clone(),
        paper: p.value,
        computed: Some(computed),
        unit: p.unit.clone(),
        pass,
        informational: false,
    }
}

fn condition(case: &Case, i: usize, measure: f64, holds: bool) -> Computed {
    let p = &case.paper[i];
    Computed {
        label: p.label.clone(),
        paper: p.value,
        computed: Some(measure),
        unit: p.unit.clone(),
        pass: holds,
        informational: false,
    }
}

fn info(label: &str, computed: f64, unit: &str) -> Computed {
    Computed {
        label: label.to_owned(),
        paper: None,
        computed: Some(computed),
        unit: unit.to_owned(),
        pass: true,
        informational: true,
    }
}

/// The scenario with the Marshall test on Table 2's constant interface modulus.
fn table2_marshall(sc: &Scenario) -> Scenario {
    let mut s = sc.clone();
    s.marshall.modulus = crate::marshall::ModulusSource::Table2;
    s
}

/// One Marshall run of a case: film thickness δ (µm) and film modulus E_f (Pa).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct Run {
    film_thickness_um: f64,
    film_modulus_pa: f64,
}

/// Marshall summaries of `runs` on one network.
fn marshall_forces(
    sc: &Scenario,
    runs: &[Run],
) -> Result<Vec<crate::marshall::summary::Summary>, CaseError> {
    let (_, built) = crate::pipeline::specimen_and_network(sc)?;
    runs.iter()
        .map(|r| {
            let mut s = sc.clone();
            s.film.thickness_um = Some(r.film_thickness_um);
            s.film.youngs_modulus_pa = r.film_modulus_pa;
            Ok(crate::pipeline::simulate_on(&s, built.clone())?.summary)
        })
        .collect()
}

/// F(3.8 mm) of a summary, kN (every paper run reaches 3.8 mm).
fn f38(s: &crate::marshall::summary::Summary) -> f64 {
    s.force_at_3_8mm_kn.unwrap_or(f64::NAN)
}

/// The case's `inputs` as the evaluator's type.
fn inputs<T: serde::de::DeserializeOwned>(case: &Case) -> Result<T, CaseError> {
    serde_yaml::from_value(case.inputs.clone()).map_err(|source| CaseError::Inputs {
        id: case.id.clone(),
        source,
    })
}

/// Inputs of the cases that take film thicknesses.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Deltas {
    deltas_um: Vec<f64>,
    #[serde(default)]
    table2_printed: Vec<f64>,
}

/// Inputs of the Marshall cases.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Runs {
    runs: Vec<Run>,
    #[serde(default)]
    paper_numbers: Vec<f64>,
}

/// An evaluator: the computed rows of one case.
type Evaluator = fn(&Case, &Scenario) -> Result<Vec<Computed>, CaseError>;

/// The evaluator of each case id.
fn evaluator(id: &str) -> Option<Evaluator> {
    Some(match id {
        "table1_prony" => table1_prony,
        "eqn2_wlf_shift" => eqn2_wlf_shift,
        "eqn24_mean_diameter" => eqn24_mean_diameter,
        "eqn25_matrix_thickness" => eqn25_matrix_thickness,
        "table2_film_stiffness" => table2_film_stiffness,
        "text_film50_percent" => text_film50_percent,
        "text_film4_percent" => text_film4_percent,
        "text_film12_to_50_percent" => text_film12_to_50_percent,
        "fig5_monotone_in_delta" => fig5_monotone_in_delta,
        "fig6_saturation_in_ef" => fig6_saturation_in_ef,
        "table4_marshall_force" => table4_marshall_force,
        "table3_tangent_angles" => table3_tangent_angles,
        "text_marshall_percentages" => text_marshall_percentages,
        "fig12_physical_curve" => not_computable,
        _ => return None,
    })
}

/// k_total at film thickness `d_um` with the scenario's film modulus.
fn k_at(sc: &Scenario, d_um: f64) -> Result<f64, CaseError> {
    let base = sc.contact_input();
    Ok(sweep::k_total(&base, d_um, base.film.youngs_modulus_pa)?)
}

/// Table 1: the Prony constants as the scenario holds them.
fn table1_prony(case: &Case, sc: &Scenario) -> Result<Vec<Computed>, CaseError> {
    let b = &sc.matrix.binder;
    let vals = [
        b.e0_pa,
        b.terms[0].alpha,
        b.terms[0].tau_s,
        b.terms[1].alpha,
        b.terms[1].tau_s,
    ];
    Ok(vals
        .iter()
        .enumerate()
        .map(|(i, &v)| row(case, i, v))
        .collect())
}

/// Eqn (2): a_T at `inputs.temperature_c`.
fn eqn2_wlf_shift(case: &Case, sc: &Scenario) -> Result<Vec<Computed>, CaseError> {
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct In {
        temperature_c: f64,
    }
    let i: In = inputs(case)?;
    Ok(vec![row(case, 0, sc.matrix.wlf.shift(i.temperature_c))])
}

/// Eqn (24): the mean diameter, and the share passing `inputs.passing_at_mm`.
fn eqn24_mean_diameter(case: &Case, sc: &Scenario) -> Result<Vec<Computed>, CaseError> {
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct In {
        passing_at_mm: f64,
    }
    let i: In = inputs(case)?;
    Ok(vec![
        row(case, 0, sc.gradation.mean_diameter_mm()),
        row(case, 1, sc.gradation.passing_at(i.passing_at_mm)),
    ])
}

/// Eqn (25): the matrix thickness.
fn eqn25_matrix_thickness(case: &Case, sc: &Scenario) -> Result<Vec<Computed>, CaseError> {
    Ok(vec![row(case, 0, sc.matrix_thickness_mm())])
}

/// Table 2: k_total at each of `inputs.deltas_um`.
fn table2_film_stiffness(case: &Case, sc: &Scenario) -> Result<Vec<Computed>, CaseError> {
    let i: Deltas = inputs(case)?;
    i.deltas_um
        .iter()
        .enumerate()
        .map(|(n, &d)| Ok(row(case, n, k_at(sc, d)?)))
        .collect()
}

/// "~5.7 %": the rise of k from δ = deltas_um[0] to deltas_um[1].
fn text_film50_percent(case: &Case, sc: &Scenario) -> Result<Vec<Computed>, CaseError> {
    let i: Deltas = inputs(case)?;
    let (k0, k50) = (k_at(sc, i.deltas_um[0])?, k_at(sc, i.deltas_um[1])?);
    let (p0, p50) = (i.table2_printed[0], i.table2_printed[1]);
    Ok(vec![
        row(case, 0, 100.0 * (k50 - k0) / k0),
        info(
            "(k50 - k0) / k50, the other reading of 'difference'",
            100.0 * (k50 - k0) / k50,
            "%",
        ),
        info(
            &format!("Table 2 as printed: ({p50} - {p0}) / {p0}"),
            100.0 * (p50 - p0) / p0,
            "%",
        ),
    ])
}

/// "~0.29 %": the rise of k from δ = deltas_um[0] to deltas_um[1].
fn text_film4_percent(case: &Case, sc: &Scenario) -> Result<Vec<Computed>, CaseError> {
    let i: Deltas = inputs(case)?;
    let (k0, k4) = (k_at(sc, i.deltas_um[0])?, k_at(sc, i.deltas_um[1])?);
    let (p0, p4) = (i.table2_printed[0], i.table2_printed[1]);
    Ok(vec![
        row(case, 0, 100.0 * (k4 - k0) / k0),
        info(
            &format!("Table 2 as printed: ({p4} - {p0}) / {p0}"),
            100.0 * (p4 - p0) / p0,
            "%",
        ),
    ])
}

/// "24 % … 56 %": the film's and k's rise from deltas_um[0] to deltas_um[1],
/// and k's rise at each Fig 5 film modulus.
fn text_film12_to_50_percent(case: &Case, sc: &Scenario) -> Result<Vec<Computed>, CaseError> {
    let i: Deltas = inputs(case)?;
    let (d0, d1) = (i.deltas_um[0], i.deltas_um[1]);
    let base = sc.contact_input();
    let (k12, k50) = (k_at(sc, d0)?, k_at(sc, d1)?);
    let mut rows = vec![
        row(case, 0, 100.0 * (d1 - d0) / d0),
        row(case, 1, 100.0 * (k50 - k12) / k12),
    ];
    for ef in sweep::FIG5_EF_PA {
        let (a, b) = (
            sweep::k_total(&base, d0, ef)?,
            sweep::k_total(&base, d1, ef)?,
        );
        rows.push(info(
            &format!("k rise 12 -> 50 um at E_f = {ef:e} Pa"),
            100.0 * (b - a) / a,
            "%",
        ));
    }
    Ok(rows)
}

/// Fig 5: every curve rises with δ (the smallest step is positive).
fn fig5_monotone_in_delta(case: &Case, sc: &Scenario) -> Result<Vec<Computed>, CaseError> {
    let curves = sweep::fig5(&sc.contact_input())?;
    Ok(curves
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let min_step = c
                .points
                .windows(2)
                .map(|w| w[1].1 - w[0].1)
                .fold(f64::INFINITY, f64::min);
            condition(case, i, min_step, min_step > 0.0)
        })
        .collect())
}

/// Fig 6: beyond `inputs.saturated_from` × E_b the curves no longer move
/// (less than half Table 2's last digit up to `inputs.up_to` × E_b).
fn fig6_saturation_in_ef(case: &Case, sc: &Scenario) -> Result<Vec<Computed>, CaseError> {
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct In {
        deltas_um: Vec<f64>,
        saturated_from: f64,
        up_to: f64,
    }
    let i: In = inputs(case)?;
    let base = sc.contact_input();
    let eb = base.bond.youngs_modulus_pa;
    let mut rows = Vec::new();
    for (n, &d) in i.deltas_um.iter().enumerate() {
        let k100 = sweep::k_total(&base, d, i.saturated_from * eb)?;
        let k1e4 = sweep::k_total(&base, d, i.up_to * eb)?;
        let diff = k1e4 - k100;
        rows.push(condition(
            case,
            n,
            diff,
            diff.abs() < crate::calibrate::TABLE2_HALF_ULP,
        ));
    }
    for &d in &i.deltas_um {
        let k1 = sweep::k_total(&base, d, eb)?;
        let k100 = sweep::k_total(&base, d, i.saturated_from * eb)?;
        rows.push(info(
            &format!("k(100 E_b) - k(E_b) at delta = {d} um"),
            k100 - k1,
            "N/m",
        ));
    }
    Ok(rows)
}

/// Table 4: F(3.8 mm) of each run, and two uncalibrated runs for the record.
fn table4_marshall_force(case: &Case, sc: &Scenario) -> Result<Vec<Computed>, CaseError> {
    let i: Runs = inputs(case)?;
    let f = marshall_forces(sc, &i.runs)?;
    let mut rows: Vec<Computed> = f
        .iter()
        .enumerate()
        .map(|(n, s)| row(case, n, f38(s)))
        .collect();
    let no_film = &i.runs[..1];
    let t2 = marshall_forces(&table2_marshall(sc), no_film)?;
    rows.push(info(
        "no film, with Table 2's element stiffness (modulus: table2)",
        f38(&t2[0]),
        "kN",
    ));
    let mut raw = sc.clone();
    raw.marshall.modulus_factor = sc.matrix.mastic_factor;
    let m2 = marshall_forces(&raw, no_film)?;
    rows.push(info(
        "no film, eqn (1) x mastic factor 2 (uncalibrated paper inputs)",
        f38(&m2[0]),
        "kN",
    ));
    Ok(rows)
}

/// Table 3: tangential angles of the runs and of the physical point;
/// `inputs.paper_numbers[0]` is the paper's α1 for the implied slope.
fn table3_tangent_angles(case: &Case, sc: &Scenario) -> Result<Vec<Computed>, CaseError> {
    let i: Runs = inputs(case)?;
    let f = marshall_forces(sc, &i.runs)?;
    let p = sc.marshall.physical_point;
    let alpha1 = i.paper_numbers[0];
    Ok(vec![
        row(case, 0, f[0].tangent_angle_deg),
        row(case, 1, f[1].tangent_angle_deg),
        row(case, 2, libm::atan(p[1] / p[0]).to_degrees()),
        info(
            &format!("slope implied by alpha_1 = {alpha1} deg: tan({alpha1} deg) (kN/mm)"),
            libm::tan(alpha1.to_radians()),
            "kN/mm",
        ),
        info(
            "model stage-II slope, no film (kN/mm)",
            f[0].stage2_slope_kn_per_mm,
            "kN/mm",
        ),
    ])
}

/// §5.2/§6 percentages: film effects on F(3.8 mm) and the physical point;
/// `inputs.paper_numbers` = the text's DE and physical forces (kN).
fn text_marshall_percentages(case: &Case, sc: &Scenario) -> Result<Vec<Computed>, CaseError> {
    let i: Runs = inputs(case)?;
    let f = marshall_forces(sc, &i.runs)?;
    let (f0, f4, f50, f50s) = (f38(&f[0]), f38(&f[1]), f38(&f[2]), f38(&f[3]));
    let phys = sc.marshall.physical_point[1];
    let (de, ph) = (i.paper_numbers[0], i.paper_numbers[1]);
    Ok(vec![
        row(case, 0, 100.0 * (f4 - f0) / f0),
        row(case, 1, 100.0 * (f50 - f0) / f0),
        row(case, 2, 100.0 * (f0 - phys) / f0),
        row(case, 3, f0),
        info(
            "(F50 - F0)/F0 at E_f = 4e8 Pa",
            100.0 * (f50s - f0) / f0,
            "%",
        ),
        info(
            &format!("paper's own numbers: ({de} - {ph})/{de}"),
            100.0 * (de - ph) / de,
            "%",
        ),
    ])
}

/// A claim the paper gives no data for: its values, nothing computed.
fn not_computable(case: &Case, _: &Scenario) -> Result<Vec<Computed>, CaseError> {
    Ok(case
        .paper
        .iter()
        .map(|p| Computed {
            label: p.label.clone(),
            paper: p.value,
            computed: None,
            unit: p.unit.clone(),
            pass: false,
            informational: false,
        })
        .collect())
}

/// Evaluate `case` on scenario `sc` (the canonical one for the paper cases)
/// with the case's own evaluator, and decide the verdict.
///
/// # Errors
///
/// `CaseError` when the case file cannot be read or parsed, has no evaluator, or its model run fails.
pub fn evaluate(case: &Case, sc: &Scenario) -> Result<Outcome, CaseError> {
    let eval = evaluator(&case.id).ok_or_else(|| CaseError::Unknown(case.id.clone()))?;
    let computed = eval(case, sc)?;
    let all = computed.iter().filter(|c| !c.informational).all(|c| c.pass);
    let verdict = match (&case.tolerance, all, case.calibrated) {
        (Tolerance::NotComputable { .. }, _, _) => Verdict::NotComputable,
        (_, true, false) => Verdict::Reproduced,
        (_, true, true) => Verdict::ReproducedWithCalibration,
        (_, false, _) => Verdict::NotReproducible,
    };
    Ok(Outcome {
        id: case.id.clone(),
        computed,
        verdict,
    })
}
