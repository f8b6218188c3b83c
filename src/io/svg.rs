//! Line charts as SVG (plotters' SVG backend; no system fonts are read:
//! plotters' naive text layout is used and text is left to the browser).

use super::IoError;
use plotters::prelude::*;

/// One named curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub name: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
}

/// A chart description.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Title at the top.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// The curves.
    pub series: Vec<Series>,
    /// Isolated marked points (x, y), drawn as crosses.
    pub markers: Vec<(f64, f64)>,
    /// Legend label of the markers.
    pub marker_label: String,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn bounds(c: &Chart) -> (f64, f64, f64, f64) {
    let pts = c
        .series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .chain(c.markers.iter().copied());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x1.is_nan() || x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let pad = if y1 > y0 {
        0.05 * (y1 - y0)
    } else {
        0.05 * y0.abs().max(1.0)
    };
    (x0, x1, y0 - pad, y1 + pad)
}

/// Draw `chart` to an SVG string (900 × 560 px).
///
/// # Errors
///
/// `IoError` when a file cannot be written or read, the output directory is unusable, or a plot cannot be drawn.
pub fn line_chart(name: &str, chart: &Chart) -> Result<String, IoError> {
    let perr = |e: String| IoError::Plot {
        name: name.to_owned(),
        message: e,
    };
    let bad_point = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .chain(chart.markers.iter())
        .find(|(x, y)| !(x.is_finite() && y.is_finite()));
    if let Some((x, y)) = bad_point {
        return Err(perr(format!(
            "a point ({}, {}) is not finite",
            super::fmt_num(*x),
            super::fmt_num(*y)
        )));
    }
    let (x0, x1, y0, y1) = bounds(chart);
    // Axis ticks are computed from the bounds: non-finite or absurd values
    // (1e308, inf) would make plotters loop; the caller validates its inputs,
    // this is the last line of defence.
    let sane = |a: f64, b: f64| {
        a.is_finite() && b.is_finite() && a.abs() <= 1e15 && b.abs() <= 1e15 && b > a
    };
    if !(sane(x0, x1) && sane(y0, y1)) || (chart.log_x && x0 <= 0.0) {
        return Err(perr(format!(
            "axis range x [{}, {}], y [{}, {}] is not finite or not plottable",
            super::fmt_num(x0),
            super::fmt_num(x1),
            super::fmt_num(y0),
            super::fmt_num(y1)
        )));
    }
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| perr(e.to_string()))?;
        let mut b = ChartBuilder::on(&root);
        b.caption(&chart.title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(86);
        macro_rules! draw {
            ($cc:expr) => {{
                let mut cc = $cc;
                cc.configure_mesh()
                    .x_desc(chart.x_label.as_str())
                    .y_desc(chart.y_label.as_str())
                    .y_label_formatter(&|v| {
                        if (y1 - y0).abs() < 1e3 {
                            format!("{v:.2}")
                        } else {
                            format!("{v:.3e}")
                        }
                    })
                    .x_label_formatter(&|v| {
                        if chart.log_x {
                            format!("{v:.0e}")
                        } else {
                            format!("{v}")
                        }
                    })
                    .draw()
                    .map_err(|e| perr(e.to_string()))?;
                for (i, s) in chart.series.iter().enumerate() {
                    let col = PALETTE[i % PALETTE.len()];
                    cc.draw_series(LineSeries::new(
                        s.points.iter().copied(),
                        col.stroke_width(2),
                    ))
                    .map_err(|e| perr(e.to_string()))?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                    });
                }
                if !chart.markers.is_empty() {
                    cc.draw_series(
                        chart
                            .markers
                            .iter()
                            .map(|&(x, y)| Cross::new((x, y), 7, BLACK.stroke_width(2))),
                    )
                    .map_err(|e| perr(e.to_string()))?
                    .label(chart.marker_label.as_str())
                    .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(2)));
                }
                cc.configure_series_labels()
                    .background_style(WHITE.mix(0.9))
                    .border_style(BLACK)
                    .position(SeriesLabelPosition::LowerRight)
                    .draw()
                    .map_err(|e| perr(e.to_string()))?;
            }};
        }
        if chart.log_x {
            draw!(
                b.build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                    .map_err(|e| perr(e.to_string()))?
            );
        } else {
            draw!(
                b.build_cartesian_2d(x0..x1, y0..y1)
                    .map_err(|e| perr(e.to_string()))?
            );
        }
        root.present().map_err(|e| perr(e.to_string()))?;
    }
    Ok(out)
}
