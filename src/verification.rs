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

/// The three verdicts a paper number can get.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Computed from stated inputs within the tolerance.
    Reproduced,
    /// Within the tolerance, but only with a declared calibration or assumption.
    ReproducedWithCalibration,
    /// Outside the tolerance; the case's `reason` says why.
    NotReproducible,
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
            Tolerance::Condition { .. } => return false,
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
}

/// One computed value against the paper's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Computed {
    /// Same label as the paper value (or an informational one).
    pub label: String,
    /// The paper value, if any.
    pub paper: Option<f64>,
    /// Our value.
    pub computed: f64,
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
    /// File problems.
    #[error("verification case {path}: {message}")]
    File {
        /// Path.
        path: String,
        /// Cause.
        message: String,
    },
    /// No evaluator for this id.
    #[error("verification case `{0}` has no evaluator")]
    Unknown(String),
    /// The model failed.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// The Marshall run failed.
    #[error("Marshall run failed: {0}")]
    Marshall(String),
}

/// Read one case file.
pub fn load_case(path: &Path) -> Result<Case, CaseError> {
    let ferr = |m: String| CaseError::File {
        path: path.display().to_string(),
        message: m,
    };
    let text = std::fs::read_to_string(path).map_err(|e| ferr(e.to_string()))?;
    let case: Case = serde_yaml::from_str(&text).map_err(|e| ferr(e.to_string()))?;
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or_default();
    if case.id != stem {
        return Err(ferr(format!("id `{}` differs from the file name", case.id)));
    }
    if case.verdict == Verdict::NotReproducible && case.reason.is_none() {
        return Err(ferr("a not_reproducible verdict needs a reason".into()));
    }
    Ok(case)
}

/// Read every `*.yaml` case in `dir`, sorted by id.
pub fn load_all(dir: &Path) -> Result<Vec<Case>, CaseError> {
    let ferr = |m: String| CaseError::File {
        path: dir.display().to_string(),
        message: m,
    };
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| ferr(e.to_string()))?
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
        computed,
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
        computed: measure,
        unit: p.unit.clone(),
        pass: holds,
        informational: false,
    }
}

fn info(label: &str, computed: f64, unit: &str) -> Computed {
    Computed {
        label: label.to_owned(),
        paper: None,
        computed,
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

/// Marshall summaries for (film thickness µm, film modulus Pa) pairs on one network.
fn marshall_forces(
    sc: &Scenario,
    runs: &[(f64, f64)],
) -> Result<Vec<crate::marshall::summary::Summary>, CaseError> {
    let (_, built) = crate::pipeline::specimen_and_network(sc)
        .map_err(|e| CaseError::Marshall(e.to_string()))?;
    runs.iter()
        .map(|&(d, ef)| {
            let mut s = sc.clone();
            s.film.thickness_um = Some(d);
            s.film.youngs_modulus_pa = ef;
            crate::marshall::simulate_on(&s, built.clone())
                .map(|o| o.summary)
                .map_err(|e| CaseError::Marshall(e.to_string()))
        })
        .collect()
}

/// Evaluate `case` on scenario `sc` (the canonical one for the paper cases).
pub fn evaluate(case: &Case, sc: &Scenario) -> Result<Outcome, CaseError> {
    let base = sc.contact_input();
    let k = |d_um: f64| sweep::k_total(&base, d_um, base.film.youngs_modulus_pa);
    let eb = base.bond.youngs_modulus_pa;
    let computed: Vec<Computed> = match case.id.as_str() {
        "table1_prony" => {
            let b = &sc.matrix.binder;
            let vals = [
                b.e0_pa,
                b.terms[0].alpha,
                b.terms[0].tau_s,
                b.terms[1].alpha,
                b.terms[1].tau_s,
            ];
            vals.iter()
                .enumerate()
                .map(|(i, &v)| row(case, i, v))
                .collect()
        }
        "eqn2_wlf_shift" => vec![row(case, 0, sc.matrix.wlf.shift(60.0))],
        "eqn24_mean_diameter" => vec![
            row(case, 0, sc.gradation.mean_diameter_mm()),
            row(case, 1, sc.gradation.passing_at(1.0)),
        ],
        "eqn25_matrix_thickness" => vec![row(case, 0, sc.matrix_thickness_mm())],
        "table2_film_stiffness" => crate::calibrate::TABLE2
            .iter()
            .enumerate()
            .map(|(i, &(d, _))| k(d).map(|v| row(case, i, v)))
            .collect::<Result<_, _>>()?,
        "text_film50_percent" => {
            let (k0, k50) = (k(0.0)?, k(50.0)?);
            vec![
                row(case, 0, 100.0 * (k50 - k0) / k0),
                info(
                    "(k50 - k0) / k50, the other reading of 'difference'",
                    100.0 * (k50 - k0) / k50,
                    "%",
                ),
                info(
                    "Table 2 as printed: (7.59 - 7.15) / 7.15",
                    100.0 * (7.59 - 7.15) / 7.15,
                    "%",
                ),
            ]
        }
        "text_film4_percent" => {
            let (k0, k4) = (k(0.0)?, k(4.0)?);
            vec![
                row(case, 0, 100.0 * (k4 - k0) / k0),
                info(
                    "Table 2 as printed: (7.18 - 7.15) / 7.15",
                    100.0 * (7.18 - 7.15) / 7.15,
                    "%",
                ),
            ]
        }
        "text_film12_to_50_percent" => {
            let (k12, k50) = (k(12.0)?, k(50.0)?);
            let mut rows = vec![
                row(case, 0, 100.0 * (50.0 - 12.0) / 12.0),
                row(case, 1, 100.0 * (k50 - k12) / k12),
            ];
            for ef in sweep::FIG5_EF_PA {
                let (a, b) = (
                    sweep::k_total(&base, 12.0, ef)?,
                    sweep::k_total(&base, 50.0, ef)?,
                );
                rows.push(info(
                    &format!("k rise 12 -> 50 um at E_f = {ef:e} Pa"),
                    100.0 * (b - a) / a,
                    "%",
                ));
            }
            rows
        }
        "fig5_monotone_in_delta" => {
            let curves = sweep::fig5(&base)?;
            curves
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
                .collect()
        }
        "fig6_saturation_in_ef" => {
            let mut rows = Vec::new();
            for (i, d) in sweep::FIG6_DELTA_UM.iter().enumerate() {
                let k100 = sweep::k_total(&base, *d, 100.0 * eb)?;
                let k1e4 = sweep::k_total(&base, *d, 1e4 * eb)?;
                let diff = k1e4 - k100;
                rows.push(condition(
                    case,
                    i,
                    diff,
                    diff.abs() < crate::calibrate::TABLE2_HALF_ULP,
                ));
            }
            for d in sweep::FIG6_DELTA_UM {
                let k1 = sweep::k_total(&base, d, eb)?;
                let k100 = sweep::k_total(&base, d, 100.0 * eb)?;
                rows.push(info(
                    &format!("k(100 E_b) - k(E_b) at delta = {d} um"),
                    k100 - k1,
                    "N/m",
                ));
            }
            rows
        }
        "table4_marshall_force" => {
            let f = marshall_forces(sc, &[(0.0, 4e7), (50.0, 4e6), (50.0, 4e7), (50.0, 4e8)])?;
            let mut rows: Vec<Computed> = f
                .iter()
                .enumerate()
                .map(|(i, s)| row(case, i, s.force_at_3_8mm_kn.unwrap_or(f64::NAN)))
                .collect();
            let t2 = marshall_forces(&table2_marshall(sc), &[(0.0, 4e7)])?;
            rows.push(info(
                "no film, with Table 2's element stiffness (modulus: table2)",
                t2[0].force_at_3_8mm_kn.unwrap_or(f64::NAN),
                "kN",
            ));
            let mut raw = sc.clone();
            raw.marshall.modulus_factor = sc.matrix.mastic_factor;
            let m2 = marshall_forces(&raw, &[(0.0, 4e7)])?;
            rows.push(info(
                "no film, eqn (1) x mastic factor 2 (uncalibrated paper inputs)",
                m2[0].force_at_3_8mm_kn.unwrap_or(f64::NAN),
                "kN",
            ));
            rows
        }
        "table3_tangent_angles" => {
            let f = marshall_forces(sc, &[(0.0, 4e7), (50.0, 4e7)])?;
            let p = sc.marshall.physical_point;
            vec![
                row(case, 0, f[0].tangent_angle_deg),
                row(case, 1, f[1].tangent_angle_deg),
                row(case, 2, libm::atan(p[1] / p[0]).to_degrees()),
                info(
                    "slope implied by alpha_1 = 71.92 deg: tan(71.92 deg) (kN/mm)",
                    libm::tan(71.92f64.to_radians()),
                    "kN/mm",
                ),
                info(
                    "model stage-II slope, no film (kN/mm)",
                    f[0].stage2_slope_kn_per_mm,
                    "kN/mm",
                ),
            ]
        }
        "text_marshall_percentages" => {
            let f = marshall_forces(sc, &[(0.0, 4e7), (4.0, 4e7), (50.0, 4e7), (50.0, 4e8)])?;
            let (f0, f4, f50, f50s) = (
                f[0].force_at_3_8mm_kn.unwrap_or(f64::NAN),
                f[1].force_at_3_8mm_kn.unwrap_or(f64::NAN),
                f[2].force_at_3_8mm_kn.unwrap_or(f64::NAN),
                f[3].force_at_3_8mm_kn.unwrap_or(f64::NAN),
            );
            let phys = sc.marshall.physical_point[1];
            vec![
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
                    "paper's own numbers: (10.9 - 9.5)/10.9",
                    100.0 * (10.9 - 9.5) / 10.9,
                    "%",
                ),
            ]
        }
        "fig12_physical_curve" => {
            let f = marshall_forces(sc, &[(0.0, 4e7)])?;
            vec![
                condition(case, 0, f[0].force_at_3_8mm_kn.unwrap_or(f64::NAN), false),
                condition(case, 1, f[0].secant_kn_per_mm.unwrap_or(f64::NAN), false),
            ]
        }
        other => return Err(CaseError::Unknown(other.to_owned())),
    };
    let all = computed.iter().filter(|c| !c.informational).all(|c| c.pass);
    let verdict = match (all, case.calibrated) {
        (true, false) => Verdict::Reproduced,
        (true, true) => Verdict::ReproducedWithCalibration,
        (false, _) => Verdict::NotReproducible,
    };
    Ok(Outcome {
        id: case.id.clone(),
        computed,
        verdict,
    })
}
