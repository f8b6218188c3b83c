//! The verification report: one command (`asphalt-dem report`) runs every
//! case in `verification/` and writes `REPORT.md` with its figures (SVG).
//! The text holds no dates or timings, so the same inputs give the same bytes.

use crate::io::{self, svg};
use crate::scenario::Scenario;
use crate::verification::{self, Case, Outcome, Verdict};
use std::fmt::Write;
use std::path::Path;

/// Why the report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A case failed.
    #[error(transparent)]
    Case(#[from] verification::CaseError),
    /// A figure failed.
    #[error(transparent)]
    Io(#[from] io::IoError),
    /// A model run failed.
    #[error("{0}")]
    Model(String),
}

fn verdict_name(v: Verdict) -> &'static str {
    match v {
        Verdict::Reproduced => "reproduced",
        Verdict::ReproducedWithCalibration => "reproduced with calibration",
        Verdict::NotReproducible => "not reproducible",
    }
}

/// Escape a table cell.
fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

fn num(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e4 || x.abs() < 1e-2 {
        format!("{x:.4e}")
    } else {
        format!("{x:.4}")
    }
}

/// A force–displacement chart with the paper's physical test point.
fn force_chart(title: &str, series: Vec<svg::Series>, sc: &Scenario) -> svg::Chart {
    svg::Chart {
        title: title.into(),
        x_label: "displacement (mm)".into(),
        y_label: "force (kN)".into(),
        log_x: false,
        series,
        markers: vec![(sc.marshall.physical_point[0], sc.marshall.physical_point[1])],
        marker_label: "physical test (paper): 9.5 kN at 3.8 mm".into(),
    }
}

/// The scenario spelling of a unit enum variant (e.g. `rigid_heads`).
fn serde_plain<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|j| j.as_str().map(str::to_owned))
        .unwrap_or_default()
}

fn tol_text(t: &verification::Tolerance) -> String {
    match t {
        verification::Tolerance::SignificantFigures { digits } => format!("{digits} s.f."),
        verification::Tolerance::Decimals { decimals } => format!("{decimals} decimals"),
        verification::Tolerance::Relative { rel } => format!("rel {rel:e}"),
        verification::Tolerance::Condition { description } => description.clone(),
    }
}

/// The files [`build`] returns, in its order (tests/report_is_current.rs checks this).
pub const FILE_NAMES: &[&str] = &[
    "REPORT.md",
    "fig5_k_vs_delta.svg",
    "fig6_k_vs_ef.svg",
    "fig12_marshall_curves.svg",
    "fig13_tangents.svg",
    "table4_film_modulus.svg",
    "ensemble_spread.svg",
    "boundary_options.svg",
];

/// Build the report files (name, bytes) for the cases in `cases_dir`.
pub fn build(cases_dir: &Path) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
    let sc = Scenario::canonical();
    let cases = verification::load_all(cases_dir)?;
    let outcomes: Vec<(Case, Outcome)> = cases
        .into_iter()
        .map(|c| verification::evaluate(&c, &sc).map(|o| (c, o)))
        .collect::<Result<_, _>>()?;
    let mut md = String::new();
    let count = |v: Verdict| outcomes.iter().filter(|(_, o)| o.verdict == v).count();
    let _ = writeln!(
        md,
        "# Verification report — asphalt-dem {}",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Rimša, Kačianauskas & Sivilevičius (2014), J. Civil Eng. Manag. 20(4):570–580, against this implementation. \
         Regenerate with `cargo run --release -- report` (writes `docs/verification/`); `tests/report_is_current.rs` fails when this file is stale."
    );
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "**{} cases: {} reproduced, {} reproduced with calibration, {} not reproducible.**",
        outcomes.len(),
        count(Verdict::Reproduced),
        count(Verdict::ReproducedWithCalibration),
        count(Verdict::NotReproducible)
    );
    let _ = writeln!(md);
    let _ = writeln!(md, "## Summary");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "| case | source | value | paper | computed | tolerance | verdict | test |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
    for (c, o) in &outcomes {
        for (k, r) in o.computed.iter().enumerate() {
            let first = k == 0;
            let _ = writeln!(
                md,
                "| {} | {} | {}{} | {} | {} {} | {} | {} | {} |",
                if first { c.id.as_str() } else { "" },
                if first {
                    cell(&c.source)
                } else {
                    String::new()
                },
                cell(&r.label),
                if r.informational {
                    " *(information)*"
                } else {
                    ""
                },
                r.paper.map(num).unwrap_or_else(|| "—".into()),
                num(r.computed),
                r.unit,
                if first {
                    cell(&tol_text(&c.tolerance))
                } else {
                    String::new()
                },
                if first {
                    verdict_name(o.verdict)
                } else if r.informational {
                    ""
                } else if r.pass {
                    "within"
                } else {
                    "outside"
                },
                if first { c.test.as_str() } else { "" },
            );
        }
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "## Readings, calibrations, reasons");
    let _ = writeln!(md);
    for (c, o) in &outcomes {
        let _ = writeln!(
            md,
            "* **{}** ({}): {} — reading: {}.",
            c.id,
            verdict_name(o.verdict),
            c.requirement,
            c.reading
        );
        if let Some(r) = &c.reason {
            let _ = writeln!(md, "  Why: {r}");
        }
    }
    // Calibration.
    let base = sc.contact_input();
    let cal = crate::calibrate::table2(&base).map_err(|e| ReportError::Model(e.to_string()))?;
    let _ = writeln!(md);
    let _ = writeln!(md, "## Calibrations");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "* Table 2 (two parameters fitted to four numbers): Lg0 = {:.6} mm, Eb = {:.6e} Pa; residuals {}.",
        cal.gap0_m * 1e3,
        cal.eb_pa,
        cal.residuals
            .iter()
            .map(|r| format!("{r:+.2e}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    if let Some(f) = cal.feasible {
        let _ = writeln!(
            md,
            "  Feasible set (all four round to Table 2): Lg0 ∈ [{:.4}, {:.4}] mm, Eb ∈ [{:.4e}, {:.4e}] Pa. Predicted rather than fitted: two of the four values, and the gap 2h = {:.4} mm of eqn (25) lies inside.",
            f.gap0_min_m * 1e3,
            f.gap0_max_m * 1e3,
            f.eb_min_pa,
            f.eb_max_pa,
            2.0 * sc.matrix_thickness_mm()
        );
    }
    let _ = writeln!(
        md,
        "* Marshall test (one parameter fitted to one number): matrix modulus factor {} × eqn (1), {}. Predicted: Table 4's three film columns, Table 3, the text's percentages.",
        sc.marshall.modulus_factor, sc.marshall.modulus_provenance
    );
    // Figures.
    let f5 = crate::sweep::fig5(&base).map_err(|e| ReportError::Model(e.to_string()))?;
    let f6 = crate::sweep::fig6(&base).map_err(|e| ReportError::Model(e.to_string()))?;
    let mut files = vec![
        (
            "fig5_k_vs_delta.svg".to_owned(),
            svg::line_chart("fig5", &crate::sweep::fig5_chart(&f5))?.into_bytes(),
        ),
        (
            "fig6_k_vs_ef.svg".to_owned(),
            svg::line_chart("fig6", &crate::sweep::fig6_chart(&f6))?.into_bytes(),
        ),
    ];
    let (_, built) = crate::pipeline::specimen_and_network(&sc)
        .map_err(|e| ReportError::Model(e.to_string()))?;
    let mut series = Vec::new();
    for (label, d) in [
        ("I - no film", 0.0),
        ("II - 4 um", 4.0),
        ("III - 12 um", 12.0),
        ("IV - 50 um", 50.0),
    ] {
        let mut s = sc.clone();
        s.film.thickness_um = Some(d);
        let o = crate::marshall::simulate_on(&s, built.clone())
            .map_err(|e| ReportError::Model(e.to_string()))?;
        series.push(svg::Series {
            name: format!("{label} (E_f = 4e7 Pa)"),
            points: o.curve.points_mm_kn(),
        });
    }
    let chart = force_chart(
        "Fig 12 equivalent: Marshall force vs displacement",
        series,
        &sc,
    );
    files.push((
        "fig12_marshall_curves.svg".to_owned(),
        svg::line_chart("fig12", &chart)?.into_bytes(),
    ));
    // Fig 13 equivalent: no film and 50 um with their stage-II tangents and Table 3's slopes.
    let mut t_series = Vec::new();
    for (label, d, alpha) in [
        ("I - no film", 0.0, 71.92f64),
        ("IV - 50 um", 50.0, 73.09f64),
    ] {
        let mut s = sc.clone();
        s.film.thickness_um = Some(d);
        let o = crate::marshall::simulate_on(&s, built.clone())
            .map_err(|e| ReportError::Model(e.to_string()))?;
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
        let icpt = (sy - slope * sx) / n;
        let umax = sc.marshall.max_displacement_mm;
        t_series.push(svg::Series {
            name: format!("{label}: model curve"),
            points: pts,
        });
        t_series.push(svg::Series {
            name: format!(
                "{label}: model stage-II tangent, {:.2} deg",
                o.summary.tangent_angle_deg
            ),
            points: vec![(0.0, icpt), (umax, icpt + slope * umax)],
        });
        let ps = libm::tan(alpha.to_radians());
        t_series.push(svg::Series {
            name: format!("{label}: Table 3 slope {alpha} deg (through 0)"),
            points: vec![(0.0, 0.0), (umax, ps * umax)],
        });
    }
    let chart13 = svg::Chart {
        title: "Fig 13 equivalent: stage-II tangents, model vs Table 3".into(),
        x_label: "displacement (mm)".into(),
        y_label: "force (kN)".into(),
        log_x: false,
        series: t_series,
        markers: vec![],
        marker_label: String::new(),
    };
    files.push((
        "fig13_tangents.svg".to_owned(),
        svg::line_chart("fig13", &chart13)?.into_bytes(),
    ));
    // Film-modulus influence at 50 um (Table 4) with the paper's values.
    let mut pts = Vec::new();
    for ef in [4e6, 1e7, 4e7, 1e8, 4e8, 1e9] {
        let mut s = sc.clone();
        s.film.thickness_um = Some(50.0);
        s.film.youngs_modulus_pa = ef;
        let o = crate::marshall::simulate_on(&s, built.clone())
            .map_err(|e| ReportError::Model(e.to_string()))?;
        pts.push((ef, o.summary.force_at_3_8mm_kn.unwrap_or(f64::NAN)));
    }
    let chart4 = svg::Chart {
        title: "Table 4: Marshall force at 3.8 mm vs film modulus (50 um film)".into(),
        x_label: "film modulus E_f (Pa, log scale)".into(),
        y_label: "force at 3.8 mm (kN)".into(),
        log_x: true,
        series: vec![svg::Series {
            name: "model (calibrated at no film: 10.99 kN)".into(),
            points: pts,
        }],
        markers: vec![(4e6, 11.11), (4e7, 11.73), (4e8, 11.75)],
        marker_label: "Table 4 (paper)".into(),
    };
    files.push((
        "table4_film_modulus.svg".to_owned(),
        svg::line_chart("table4", &chart4)?.into_bytes(),
    ));
    // Seed ensemble.
    let stats = crate::marshall::ensemble::ensemble(&sc, 5, |_| {})
        .map_err(|e| ReportError::Model(e.to_string()))?;
    let f = &stats[0];
    let chart_e = svg::Chart {
        title: "Seed ensemble: force at 3.8 mm of 5 specimens (no film)".into(),
        x_label: "specimen seed".into(),
        y_label: "force at 3.8 mm (kN)".into(),
        log_x: false,
        series: vec![
            svg::Series {
                name: format!("mean {:.3} kN", f.mean),
                points: vec![
                    (sc.specimen.seed as f64, f.mean),
                    (sc.specimen.seed as f64 + 4.0, f.mean),
                ],
            },
            svg::Series {
                name: format!("95 % interval of the mean, low {:.3} kN", f.ci95_low),
                points: vec![
                    (sc.specimen.seed as f64, f.ci95_low),
                    (sc.specimen.seed as f64 + 4.0, f.ci95_low),
                ],
            },
            svg::Series {
                name: format!("95 % interval of the mean, high {:.3} kN", f.ci95_high),
                points: vec![
                    (sc.specimen.seed as f64, f.ci95_high),
                    (sc.specimen.seed as f64 + 4.0, f.ci95_high),
                ],
            },
        ],
        markers: f
            .values
            .iter()
            .enumerate()
            .map(|(k, v)| (sc.specimen.seed as f64 + k as f64, *v))
            .collect(),
        marker_label: "one specimen".into(),
    };
    files.push((
        "ensemble_spread.svg".to_owned(),
        svg::line_chart("ensemble", &chart_e)?.into_bytes(),
    ));
    let _ = writeln!(md);
    let _ = writeln!(md, "## Seed ensemble");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "| value | mean | sd | 95 % interval of the mean | per seed |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    for st in &stats {
        let _ = writeln!(
            md,
            "| {} | {:.4} | {:.4} | {:.4} – {:.4} | {} |",
            st.name,
            st.mean,
            st.sd,
            st.ci95_low,
            st.ci95_high,
            st.values
                .iter()
                .map(|v| format!("{v:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    // Boundary and kinematics options on the default specimen, same calibration.
    let _ = writeln!(md);
    let _ = writeln!(md, "## Boundary and kinematics options");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Default specimen and calibration (modulus factor {}), hereditary formulation; the calibration is defined on the first row. Informational: the paper names no head model beyond Fig 7's plates.",
        num(sc.marshall.modulus_factor)
    );
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "| boundary | geometry | F(3.8 mm) kN | stage-II slope kN/mm | α deg | head nodes at the end (top, bottom) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    let mut opt_series = Vec::new();
    for (boundary, geometry, label) in [
        (
            crate::marshall::Boundary::Bands,
            crate::marshall::Geometry::SmallStrain,
            "bands, small strain (default)",
        ),
        (
            crate::marshall::Boundary::Bands,
            crate::marshall::Geometry::Corotational,
            "bands, co-rotational",
        ),
        (
            crate::marshall::Boundary::RigidHeads,
            crate::marshall::Geometry::SmallStrain,
            "rigid heads, small strain",
        ),
    ] {
        let mut s = sc.clone();
        s.marshall.boundary = boundary;
        s.marshall.geometry = geometry;
        let o = crate::marshall::simulate_on(&s, built.clone())
            .map_err(|e| ReportError::Model(e.to_string()))?;
        let m = &o.summary;
        let _ = writeln!(
            md,
            "| {} | {} | {:.4} | {:.4} | {:.3} | {}, {} |",
            serde_plain(&boundary),
            serde_plain(&geometry),
            m.force_at_3_8mm_kn.unwrap_or(f64::NAN),
            m.stage2_slope_kn_per_mm,
            m.tangent_angle_deg,
            m.head_contacts[0],
            m.head_contacts[1]
        );
        opt_series.push(svg::Series {
            name: label.into(),
            points: o.curve.points_mm_kn(),
        });
    }
    let chart_o = force_chart(
        "Marshall curve under the boundary and kinematics options",
        opt_series,
        &sc,
    );
    files.push((
        "boundary_options.svg".to_owned(),
        svg::line_chart("options", &chart_o)?.into_bytes(),
    ));
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Rigid heads touch three particles each at seating and pick up more as the gaps close, so their curve starts softer and stiffens (a stage I, Fig 8); bands drive all nodes within one particle diameter from the start. ![options](boundary_options.svg)"
    );
    let _ = writeln!(md);
    let _ = writeln!(md, "## Figures");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "* Fig 5 equivalent, with Table 2's points: ![fig5](fig5_k_vs_delta.svg)"
    );
    let _ = writeln!(md, "* Fig 6 equivalent: ![fig6](fig6_k_vs_ef.svg)");
    let _ = writeln!(
        md,
        "* Fig 12 equivalent (calibrated model, 4 film thicknesses) with the physical point: ![fig12](fig12_marshall_curves.svg)"
    );
    let _ = writeln!(
        md,
        "* Fig 13 equivalent, stage-II tangents of the model and Table 3's slopes: ![fig13](fig13_tangents.svg)"
    );
    let _ = writeln!(
        md,
        "* Film-modulus influence (Table 4) with the paper's values: ![table4](table4_film_modulus.svg)"
    );
    let _ = writeln!(
        md,
        "* Seed-ensemble spread of the force at 3.8 mm: ![ensemble](ensemble_spread.svg)"
    );
    let _ = writeln!(md);
    let _ = writeln!(md, "## Errata");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "From [docs/errata.md](../errata.md), each with its evidence:"
    );
    let _ = writeln!(md);
    let root = cases_dir.parent().unwrap_or(Path::new("."));
    let errata = std::fs::read_to_string(root.join("docs").join("errata.md"))
        .map_err(|e| ReportError::Model(format!("docs/errata.md: {e}")))?;
    for line in errata.lines().skip_while(|l| !l.starts_with("## ")) {
        if let Some(h) = line.strip_prefix("## ") {
            let _ = writeln!(md, "### {h}");
        } else {
            let _ = writeln!(md, "{line}");
        }
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "## Cross-check with LAMMPS and YADE");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "The report does not run the engines (its bytes must not depend on what is installed); it reads the results file \
         `docs/crosscheck.json` written by `asphalt-dem crosscheck --engine all --mpi 2 --json > docs/crosscheck.json`. \
         `tests/crosscheck_lammps.rs` (required agreement 1e-6, MPI 1e-9) and `tests/crosscheck_yade.rs` (1e-5) re-run the engines on every CI run \
         with `REQUIRE_ENGINES=1`. Details: [docs/crosscheck.md](../crosscheck.md)."
    );
    let _ = writeln!(md);
    match std::fs::read_to_string(root.join("docs").join("crosscheck.json")) {
        Ok(text) => {
            let rows: serde_json::Value = serde_json::from_str(&text)
                .map_err(|e| ReportError::Model(format!("docs/crosscheck.json: {e}")))?;
            let _ = writeln!(
                md,
                "| engine | version | case | ours F_top (N) | engine F_top (N) | rel. force | rel. displacement | required | pass |"
            );
            let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
            for r in rows.as_array().map(Vec::as_slice).unwrap_or(&[]) {
                let g = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
                let _ = writeln!(
                    md,
                    "| {} | {} | {} | {:.15e} | {:.15e} | {:.2e} | {:.2e} | {:e} | {} |",
                    r["engine"].as_str().unwrap_or("?"),
                    r["version"].as_str().unwrap_or("?"),
                    r["case"].as_str().unwrap_or("?"),
                    g("ours_force"),
                    g("engine_force"),
                    g("rel_force"),
                    g("rel_displacement"),
                    g("tolerance"),
                    if r["pass"].as_bool() == Some(true) {
                        "yes"
                    } else {
                        "NO"
                    }
                );
            }
        }
        Err(_) => {
            let _ = writeln!(
                md,
                "**Not run: engine missing** — no results file `docs/crosscheck.json`; no engine agreement is claimed."
            );
        }
    }
    let _ = writeln!(md, "## Limitations");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "No tangential interaction between particles, no plasticity or stage III, rigid heads without slip and in small strain only: [docs/limitations.md](../limitations.md)."
    );
    files.insert(0, ("REPORT.md".to_owned(), md.into_bytes()));
    Ok(files)
}
