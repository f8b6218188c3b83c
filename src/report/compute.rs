//! Everything the report shows, computed once: the cases' outcomes, the
//! calibrations, the figure data, the ensemble, the boundary options, and the
//! two files it includes (docs/errata.md, docs/crosscheck.json).

use super::ReportError;
use crate::marshall::summary::Summary;
use crate::marshall::{Boundary, Geometry};
use crate::pipeline::ensemble::Stat;
use crate::scenario::Scenario;
use crate::sweep;
use crate::verification::{self, Case, Outcome};
use std::path::Path;

/// One Fig 13 run: a curve with its stage-II tangent and Table 3's slope.
#[derive(Debug, Clone)]
pub struct TangentRun {
    /// Curve label.
    pub label: &'static str,
    /// Table 3's angle for it, degrees.
    pub table3_deg: f64,
    /// (mm, kN) points.
    pub points: Vec<(f64, f64)>,
    /// Stage-II slope, kN/mm.
    pub slope: f64,
    /// Intercept of the least-squares line, kN.
    pub intercept: f64,
    /// Its angle, degrees.
    pub angle_deg: f64,
}

/// One boundary/kinematics option run.
#[derive(Debug, Clone)]
pub struct OptionRun {
    /// The boundary.
    pub boundary: Boundary,
    /// The geometry.
    pub geometry: Geometry,
    /// Legend label.
    pub label: &'static str,
    /// Summary values.
    pub summary: Summary,
    /// (mm, kN) points.
    pub points: Vec<(f64, f64)>,
}

/// What the report shows.
#[derive(Debug, Clone)]
pub struct ReportData {
    /// The canonical scenario.
    pub scenario: Scenario,
    /// Every case with its outcome, sorted by id.
    pub outcomes: Vec<(Case, Outcome)>,
    /// The Table 2 calibration.
    pub calibration: crate::calibrate::Calibration,
    /// Fig 5 and Fig 6 curves.
    pub fig5: Vec<sweep::Curve>,
    /// Fig 6 curves.
    pub fig6: Vec<sweep::Curve>,
    /// Fig 12: (label, (mm, kN) points) per film thickness.
    pub fig12: Vec<(String, Vec<(f64, f64)>)>,
    /// Fig 13 runs.
    pub fig13: Vec<TangentRun>,
    /// Table 4 figure: (E_f Pa, F(3.8 mm) kN) at 50 µm.
    pub table4: Vec<(f64, f64)>,
    /// Seed ensemble statistics.
    pub ensemble: Vec<Stat>,
    /// Boundary and kinematics options.
    pub options: Vec<OptionRun>,
    /// docs/errata.md.
    pub errata: String,
    /// docs/crosscheck.json, when present.
    pub crosscheck: Option<serde_json::Value>,
    /// What modulus the paper's network has (extension, issue 13).
    pub modulus: ModulusSection,
    /// docs/graded.json (the graded bench's results), when present.
    pub graded: Option<serde_json::Value>,
    /// docs/crosscheck-curve.json (the whole-curve cross-check), when present.
    pub crosscheck_curve: Option<serde_json::Value>,
    /// docs/crosscheck-heads.json (frictionless rigid heads), when present.
    pub crosscheck_heads: Option<serde_json::Value>,
    /// Stage III and the indirect tensile test (extension, issue 14).
    pub failure: FailureSection,
}

/// Failure runs of the canonical specimen with the `failure` defaults
/// (extension, issue 14).
#[derive(Debug, Clone)]
pub struct FailureSection {
    /// Brittle, seed ensemble: stability, flow, quotient, broken elements
    /// (`marshall --seeds`) and the ITS (`its --seeds`).
    pub ensemble: Vec<Stat>,
    /// Brittle, linear softening (canonical seed).
    pub marshall: Vec<FailureRun>,
    /// The indirect tensile test (brittle): summary and points.
    pub its: (Summary, Vec<(f64, f64)>),
    /// crack.svg of the brittle Marshall run.
    pub crack_svg: String,
    /// crack.svg of the indirect tensile test.
    pub its_crack_svg: String,
    /// Where the brittle runs' broken elements lie, (Marshall, ITS).
    pub bands: [CrackBand; 2],
}

/// How concentrated the broken elements of a run are in the middle third of
/// the loaded face (|x| < D/6, the heads or strips moving along z at x = 0):
/// a splitting crack along the loaded diameter puts far more of them there
/// than the elements' own share.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CrackBand {
    /// Broken elements at the end of the run.
    pub broken: usize,
    /// Of them, with their midpoint in the middle third.
    pub broken_in_band: usize,
    /// Share of all elements with their midpoint there.
    pub all_share: f64,
}

impl CrackBand {
    /// The band of a finished failure run on `net` (specimen diameter `d`, m).
    fn of(net: &crate::network::Network, tr: &crate::failure::Trace, teeth: u16, d: f64) -> Self {
        let mid = |e: &crate::network::Element| {
            0.5 * (net.nodes[e.i as usize][0] + net.nodes[e.j as usize][0])
        };
        let inside = |e: &crate::network::Element| mid(e).abs() < d / 6.0;
        let mut band = Self::default();
        let mut all_in = 0usize;
        for (e, &st) in net.elements.iter().zip(&tr.stage) {
            all_in += usize::from(inside(e));
            if st >= teeth {
                band.broken += 1;
                band.broken_in_band += usize::from(inside(e));
            }
        }
        band.all_share = all_in as f64 / net.elements.len().max(1) as f64;
        band
    }

    /// The broken elements' share in the band over all elements' share
    /// there (1: no concentration); `None` when nothing broke.
    pub fn concentration(&self) -> Option<f64> {
        (self.broken > 0 && self.all_share > 0.0)
            .then(|| self.broken_in_band as f64 / (self.all_share * self.broken as f64))
    }
}

/// crack.svg of a run (empty without failure).
fn crack_svg_of(s: &Scenario, o: &crate::marshall::Outcome) -> String {
    o.curve
        .failure
        .as_ref()
        .map(|tr| crate::pipeline::output::crack_svg(s, o, tr))
        .unwrap_or_default()
}

/// One failure run: label, summary, (mm, kN) points.
pub type FailureRun = (&'static str, Summary, Vec<(f64, f64)>);

/// The failure runs the report shows.
fn failure_section(
    sc: &Scenario,
    built: &crate::network::Built,
) -> Result<FailureSection, ReportError> {
    let with = |law: crate::failure::Law| {
        let mut s = sc.clone();
        s.failure.law = law;
        s
    };
    let brittle = with(crate::failure::Law::Brittle);
    let mut ensemble: Vec<Stat> =
        crate::pipeline::ensemble::ensemble(&brittle, ENSEMBLE_SEEDS, |_| {})?
            .into_iter()
            .filter(|s| {
                [
                    "stability_kn",
                    "flow_mm",
                    "quotient_kn_per_mm",
                    "broken_elements",
                ]
                .contains(&s.name)
            })
            .collect();
    // The indirect tensile test of the same specimens (`its --seeds`).
    ensemble.extend(
        crate::pipeline::ensemble::its_ensemble(&brittle, ENSEMBLE_SEEDS, |_| {})?
            .into_iter()
            .filter(|s| s.name == "its_mpa"),
    );
    let mut marshall = Vec::new();
    let mut crack_svg = String::new();
    let d = sc.specimen.diameter_mm * 1e-3;
    let band = |o: &crate::marshall::Outcome| {
        o.curve
            .failure
            .as_ref()
            .map_or_else(CrackBand::default, |tr| {
                CrackBand::of(&o.built.network, tr, brittle.failure.teeth_count(), d)
            })
    };
    let mut marshall_band = CrackBand::default();
    let softening = with(crate::failure::Law::LinearSoftening);
    for (label, s) in [("brittle", &brittle), ("linear softening", &softening)] {
        let o = crate::pipeline::simulate_on(s, built.clone())?;
        if label == "brittle" {
            crack_svg = crack_svg_of(s, &o);
            marshall_band = band(&o);
        }
        marshall.push((label, o.summary.clone(), o.curve.points_mm_kn()));
    }
    let (its_sc, o) = crate::pipeline::simulate_its(&brittle)?;
    let its_crack_svg = crack_svg_of(&its_sc, &o);
    let its_band = band(&o);
    Ok(FailureSection {
        ensemble,
        marshall,
        its: (o.summary.clone(), o.curve.points_mm_kn()),
        crack_svg,
        its_crack_svg,
        bands: [marshall_band, its_band],
    })
}

/// What modulus the paper's network has, and what Table 4 implies
/// (extension, issue 13).
#[derive(Debug, Clone)]
pub struct ModulusSection {
    /// The uniform element stiffness of the canonical scenario (Table 2, no film), N/m.
    pub k_table2: f64,
    /// The network's affine and uniaxial moduli with that stiffness.
    pub modulus: crate::network::modulus::Modulus,
    /// F(3.8 mm) of the bands, small-strain, rate-independent run at that
    /// stiffness (`marshall.modulus: table2`, `formulation: secant`), kN.
    pub f_elastic_kn: f64,
    /// Table 4's force without film at 3.8 mm (the paper's value, an input here), kN.
    pub f_table4_kn: f64,
    /// Nodes of the network.
    pub nodes: usize,
    /// Elements of the network.
    pub elements: usize,
}

/// Table 4, no film, F at 3.8 mm (kN): the paper's number the implied
/// modulus is computed for.
pub const TABLE4_NO_FILM_KN: f64 = 10.99;

/// Fig 12's film thicknesses with their labels.
const FIG12_FILMS: [(&str, f64); 4] = [
    ("I - no film", 0.0),
    ("II - 4 um", 4.0),
    ("III - 12 um", 12.0),
    ("IV - 50 um", 50.0),
];

/// Fig 13's runs: label, film thickness µm, Table 3's angle.
const FIG13_RUNS: [(&str, f64, f64); 2] =
    [("I - no film", 0.0, 71.92), ("IV - 50 um", 50.0, 73.09)];

/// Table 4 figure's film moduli, Pa.
const TABLE4_EF_PA: [f64; 6] = [4e6, 1e7, 4e7, 1e8, 4e8, 1e9];

/// Seeds of the report's ensemble.
const ENSEMBLE_SEEDS: usize = 5;

/// Run everything the report shows for the cases in `cases_dir` (the
/// repository root is its parent: docs/ is read from there).
///
/// # Errors
///
/// `ReportError` when a case, a model run, a figure or an included file fails.
pub fn compute(cases_dir: &Path) -> Result<ReportData, ReportError> {
    let sc = Scenario::canonical();
    let outcomes = verification::load_all(cases_dir)?
        .into_iter()
        .map(|c| verification::evaluate(&c, &sc).map(|o| (c, o)))
        .collect::<Result<_, _>>()?;
    let base = sc.contact_input();
    let calibration = crate::calibrate::table2(&base)?;
    let fig5 = sweep::fig5(&base)?;
    let fig6 = sweep::fig6(&base)?;
    let (sp, built) = crate::pipeline::specimen_and_network(&sc)?;
    let run = |s: &Scenario| crate::pipeline::simulate_on(s, built.clone());
    let with_film = |d: f64| {
        let mut s = sc.clone();
        s.film.thickness_um = Some(d);
        s
    };
    let mut fig12 = Vec::new();
    for (label, d) in FIG12_FILMS {
        let o = run(&with_film(d))?;
        fig12.push((format!("{label} (E_f = 4e7 Pa)"), o.curve.points_mm_kn()));
    }
    let mut fig13 = Vec::new();
    for (label, d, alpha) in FIG13_RUNS {
        let o = run(&with_film(d))?;
        fig13.push(tangent_run(&sc, label, alpha, &o));
    }
    let mut table4 = Vec::new();
    for ef in TABLE4_EF_PA {
        let mut s = with_film(50.0);
        s.film.youngs_modulus_pa = ef;
        let o = run(&s)?;
        table4.push((ef, o.summary.force_at_3_8mm_kn.unwrap_or(f64::NAN)));
    }
    let ensemble = crate::pipeline::ensemble::ensemble(&sc, ENSEMBLE_SEEDS, |_| {})?;
    let modulus = modulus_section(&sc, &sp, &built)?;
    let mut options = Vec::new();
    for (boundary, geometry, label) in [
        (
            Boundary::Bands,
            Geometry::SmallStrain,
            "bands, small strain (default)",
        ),
        (
            Boundary::Bands,
            Geometry::Corotational,
            "bands, co-rotational",
        ),
        (
            Boundary::RigidHeads,
            Geometry::SmallStrain,
            "rigid heads, small strain",
        ),
    ] {
        let mut s = sc.clone();
        s.marshall.boundary = boundary;
        s.marshall.geometry = geometry;
        let o = run(&s)?;
        options.push(OptionRun {
            boundary,
            geometry,
            label,
            points: o.curve.points_mm_kn(),
            summary: o.summary,
        });
    }
    let docs = super::docs_dir(cases_dir);
    let errata_path = docs.join("errata.md");
    let errata = std::fs::read_to_string(&errata_path).map_err(|source| ReportError::Read {
        path: "docs/errata.md".into(),
        source,
    })?;
    let crosscheck = optional_json(&docs, "crosscheck.json")?;
    // Its rows as `crosscheck --json` writes them: a key missing or renamed
    // is an error here, not a NaN in the table.
    if let Some(v) = &crosscheck {
        serde_json::from_value::<Vec<crate::crosscheck::Comparison>>(v.clone()).map_err(
            |source| ReportError::Json {
                path: "docs/crosscheck.json".into(),
                source,
            },
        )?;
    }
    let graded = optional_json(&docs, "graded.json")?;
    let crosscheck_curve = optional_json(&docs, "crosscheck-curve.json")?;
    let crosscheck_heads = optional_json(&docs, "crosscheck-heads.json")?;
    let failure = failure_section(&sc, &built)?;
    Ok(ReportData {
        scenario: sc,
        outcomes,
        calibration,
        fig5,
        fig6,
        fig12,
        fig13,
        table4,
        ensemble,
        options,
        errata,
        crosscheck,
        modulus,
        graded,
        crosscheck_curve,
        crosscheck_heads,
        failure,
    })
}

/// A results file the report includes when it is there (docs/`name`).
fn optional_json(docs: &Path, name: &str) -> Result<Option<serde_json::Value>, ReportError> {
    match std::fs::read_to_string(docs.join(name)) {
        Ok(text) => Ok(Some(serde_json::from_str(&text).map_err(|source| {
            ReportError::Json {
                path: format!("docs/{name}"),
                source,
            }
        })?)),
        Err(_) => Ok(None),
    }
}

/// The paper network's modulus at Table 2's element stiffness and the
/// rate-independent Marshall force it gives (extension, issue 13).
fn modulus_section(
    sc: &Scenario,
    sp: &crate::specimen::Specimen,
    built: &crate::network::Built,
) -> Result<ModulusSection, ReportError> {
    let k_table2 = crate::contact::element_stiffness(&sc.contact_input())?.k_total;
    let modulus = crate::pipeline::graded::modulus(sc, sp, built)?;
    let mut elastic = sc.clone();
    elastic.marshall.modulus = crate::marshall::ModulusSource::Table2;
    elastic.marshall.formulation = crate::marshall::Formulation::Secant;
    let o = crate::pipeline::simulate_on(&elastic, built.clone())?;
    Ok(ModulusSection {
        k_table2,
        modulus,
        f_elastic_kn: o.summary.force_at_3_8mm_kn.unwrap_or(f64::NAN),
        f_table4_kn: TABLE4_NO_FILM_KN,
        nodes: built.stats.nodes,
        elements: built.stats.elements,
    })
}

/// The stage-II least-squares line of a run (its intercept from the points
/// in the window) beside Table 3's angle.
fn tangent_run(
    sc: &Scenario,
    label: &'static str,
    alpha: f64,
    o: &crate::marshall::Outcome,
) -> TangentRun {
    let pts = o.curve.points_mm_kn();
    let w = sc.marshall.stage2_window_mm;
    let inw: Vec<&(f64, f64)> = pts
        .iter()
        .filter(|p| p.0 >= w[0] - 1e-12 && p.0 <= w[1] + 1e-12)
        .collect();
    let n = inw.len() as f64;
    let (sx, sy) = (
        inw.iter().map(|p| p.0).sum::<f64>(),
        inw.iter().map(|p| p.1).sum::<f64>(),
    );
    let slope = o.summary.stage2_slope_kn_per_mm;
    TangentRun {
        label,
        table3_deg: alpha,
        intercept: (sy - slope * sx) / n,
        slope,
        angle_deg: o.summary.tangent_angle_deg,
        points: pts,
    }
}
