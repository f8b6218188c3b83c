//! The report's figures (SVG) from its [`ReportData`].

use super::{ReportData, ReportError};
use crate::io::svg;
use crate::scenario::Scenario;

/// A force–displacement chart with the paper's physical test point.
pub fn force_chart(title: &str, series: Vec<svg::Series>, sc: &Scenario) -> svg::Chart {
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

/// Every figure but REPORT.md, in [`super::FILE_NAMES`] order.
///
/// # Errors
///
/// `ReportError` when a case, a model run, a figure or an included file fails.
pub fn all(d: &ReportData) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
    let charts = [
        (
            "fig5_k_vs_delta.svg",
            "fig5",
            crate::sweep::fig5_chart(&d.fig5, true),
        ),
        (
            "fig6_k_vs_ef.svg",
            "fig6",
            crate::sweep::fig6_chart(&d.fig6),
        ),
        ("fig12_marshall_curves.svg", "fig12", fig12(d)),
        ("fig13_tangents.svg", "fig13", fig13(d)),
        ("table4_film_modulus.svg", "table4", table4(d)),
        ("ensemble_spread.svg", "ensemble", ensemble(d)),
        ("boundary_options.svg", "options", options(d)),
        ("graded_curve.svg", "graded", graded(d)),
        (
            "crosscheck_curve.svg",
            "crosscheck_curve",
            crosscheck_curve(d),
        ),
        ("failure_curves.svg", "failure", failure_curves(d)),
    ];
    let mut files: Vec<(String, Vec<u8>)> = charts
        .into_iter()
        .map(|(file, name, chart)| {
            Ok((file.to_owned(), svg::line_chart(name, &chart)?.into_bytes()))
        })
        .collect::<Result<_, ReportError>>()?;
    files.push((
        "crack_pattern.svg".to_owned(),
        d.failure.crack_svg.clone().into_bytes(),
    ));
    files.push((
        "its_crack_pattern.svg".to_owned(),
        d.failure.its_crack_svg.clone().into_bytes(),
    ));
    Ok(files)
}

/// Stage III (extension, issue 14): the failure curves and the ITS curve.
fn failure_curves(d: &ReportData) -> svg::Chart {
    let mut series: Vec<svg::Series> = d
        .failure
        .marshall
        .iter()
        .map(|(label, _, pts)| svg::Series {
            name: format!("Marshall, {label}"),
            points: pts.clone(),
        })
        .collect();
    series.push(svg::Series {
        name: "indirect tensile test, brittle".into(),
        points: d.failure.its.1.clone(),
    });
    force_chart(
        "Stage III with element failure (extension; assumed strengths)",
        series,
        &d.scenario,
    )
}

/// Fig 12 equivalent: the calibrated model at four film thicknesses.
fn fig12(d: &ReportData) -> svg::Chart {
    let series = d
        .fig12
        .iter()
        .map(|(name, points)| svg::Series {
            name: name.clone(),
            points: points.clone(),
        })
        .collect();
    force_chart(
        "Fig 12 equivalent: Marshall force vs displacement",
        series,
        &d.scenario,
    )
}

/// Fig 13 equivalent: no film and 50 µm with their stage-II tangents and Table 3's slopes.
fn fig13(d: &ReportData) -> svg::Chart {
    let umax = d.scenario.marshall.max_displacement_mm;
    let mut series = Vec::new();
    for r in &d.fig13 {
        series.push(svg::Series {
            name: format!("{}: model curve", r.label),
            points: r.points.clone(),
        });
        series.push(svg::Series {
            name: format!(
                "{}: model stage-II tangent, {:.2} deg",
                r.label, r.angle_deg
            ),
            points: vec![(0.0, r.intercept), (umax, r.intercept + r.slope * umax)],
        });
        let ps = libm::tan(r.table3_deg.to_radians());
        series.push(svg::Series {
            name: format!(
                "{}: Table 3 slope {} deg (through 0)",
                r.label, r.table3_deg
            ),
            points: vec![(0.0, 0.0), (umax, ps * umax)],
        });
    }
    svg::Chart {
        title: "Fig 13 equivalent: stage-II tangents, model vs Table 3".into(),
        x_label: "displacement (mm)".into(),
        y_label: "force (kN)".into(),
        log_x: false,
        series,
        markers: vec![],
        marker_label: String::new(),
    }
}

/// Film-modulus influence at 50 µm (Table 4) with the paper's values.
fn table4(d: &ReportData) -> svg::Chart {
    svg::Chart {
        title: "Table 4: Marshall force at 3.8 mm vs film modulus (50 um film)".into(),
        x_label: "film modulus E_f (Pa, log scale)".into(),
        y_label: "force at 3.8 mm (kN)".into(),
        log_x: true,
        series: vec![svg::Series {
            name: "model (calibrated at no film: 10.99 kN)".into(),
            points: d.table4.clone(),
        }],
        markers: vec![(4e6, 11.11), (4e7, 11.73), (4e8, 11.75)],
        marker_label: "Table 4 (paper)".into(),
    }
}

/// The seed ensemble's F(3.8 mm): every specimen, the mean and its 95 % interval.
fn ensemble(d: &ReportData) -> svg::Chart {
    let f = &d.ensemble[0];
    let s0 = d.scenario.specimen.seed as f64;
    let line = |name: String, y: f64| svg::Series {
        name,
        points: vec![(s0, y), (s0 + 4.0, y)],
    };
    svg::Chart {
        title: "Seed ensemble: force at 3.8 mm of 5 specimens (no film)".into(),
        x_label: "specimen seed".into(),
        y_label: "force at 3.8 mm (kN)".into(),
        log_x: false,
        series: vec![
            line(format!("mean {:.3} kN", f.mean), f.mean),
            line(
                format!("95 % interval of the mean, low {:.3} kN", f.ci95_low),
                f.ci95_low,
            ),
            line(
                format!("95 % interval of the mean, high {:.3} kN", f.ci95_high),
                f.ci95_high,
            ),
        ],
        markers: f
            .values
            .iter()
            .enumerate()
            .map(|(k, v)| (s0 + k as f64, *v))
            .collect(),
        marker_label: "one specimen".into(),
    }
}

/// The Marshall curve under the boundary and kinematics options.
fn options(d: &ReportData) -> svg::Chart {
    let series = d
        .options
        .iter()
        .map(|o| svg::Series {
            name: o.label.into(),
            points: o.points.clone(),
        })
        .collect();
    force_chart(
        "Marshall curve under the boundary and kinematics options",
        series,
        &d.scenario,
    )
}

/// Extension (issue 13): the graded preset's curve (docs/graded.json) beside
/// the canonical calibrated curve without film.
fn graded(d: &ReportData) -> svg::Chart {
    let mut series = Vec::new();
    if let Some((name, points)) = d.fig12.first() {
        series.push(svg::Series {
            name: format!("paper specimen, {name}"),
            points: points.clone(),
        });
    }
    let curve = d
        .graded
        .as_ref()
        .and_then(|g| g["cutoffs"].as_array().cloned())
        .unwrap_or_default()
        .into_iter()
        .find(|r| r["curve"].is_array());
    if let Some(r) = curve {
        let points = r["curve"]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|p| Some((p[0].as_f64()?, p[1].as_f64()?)))
                    .collect()
            })
            .unwrap_or_default();
        series.push(svg::Series {
            name: "graded AC 16 preset, 1 mm cut-off (extension)".into(),
            points,
        });
    }
    force_chart(
        "Graded AC 16 specimen (extension, issue 13) and the paper's specimen",
        series,
        &d.scenario,
    )
}

/// The whole-curve cross-check (issue 15): ours and each engine's forces at
/// the increments of the first case in docs/crosscheck-curve.json.
fn crosscheck_curve(d: &ReportData) -> svg::Chart {
    let rows = d
        .crosscheck_curve
        .as_ref()
        .and_then(|v| v.as_array().cloned())
        .unwrap_or_default();
    let first = rows
        .first()
        .and_then(|r| r["case"].as_str())
        .unwrap_or("")
        .to_owned();
    let points = |r: &serde_json::Value, col: usize| -> Vec<(f64, f64)> {
        std::iter::once((0.0, 0.0))
            .chain(
                r["rows"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .filter_map(|x| Some((x[0].as_f64()?, 1e-3 * x[col].as_f64()?))),
            )
            .collect()
    };
    let mut series = Vec::new();
    for (k, r) in rows
        .iter()
        .filter(|r| r["case"].as_str() == Some(&first))
        .enumerate()
    {
        if k == 0 {
            series.push(svg::Series {
                name: "asphalt-dem (co-rotational)".into(),
                points: points(r, 1),
            });
        }
        series.push(svg::Series {
            name: r["engine"].as_str().unwrap_or("?").to_owned(),
            points: points(r, 2),
        });
    }
    svg::Chart {
        title: format!("Whole loading curve in the engines: {first}"),
        x_label: "displacement (mm)".into(),
        y_label: "force (kN)".into(),
        log_x: false,
        series,
        markers: Vec::new(),
        marker_label: String::new(),
    }
}
