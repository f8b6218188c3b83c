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

/// A user's text (a scenario name) cut to `max` characters of letters,
/// digits, spaces and `.,:;()-+=/%`: nothing SVG would read as markup.
pub fn plain_text(text: &str, max: usize) -> String {
    text.chars()
        .filter(|c| c.is_ascii_alphanumeric() || " .,:;()-+=/%".contains(*c))
        .take(max)
        .collect()
}

/// The crack pattern: every element projected on the x–z plane (the
/// specimen's loaded face, the heads moving along z), intact ones thin grey,
/// damaged ones (`state` 1) orange, broken ones (`state` 2) thick red,
/// inside the circle of diameter `diameter` (m). 600 × 640 px, hand-written SVG.
pub fn crack_map(
    title: &str,
    nodes: &[[f64; 3]],
    pairs: &[(u32, u32)],
    state: &[u8],
    diameter: f64,
) -> String {
    use std::fmt::Write;
    let (w, h, pad) = (600.0, 640.0, 40.0);
    let scale = (w - 2.0 * pad) / diameter;
    let (cx, cy) = (0.5 * w, 0.5 * (h + 40.0));
    let px = |p: &[f64; 3]| (cx + scale * p[0], cy - scale * p[2]);
    let mut s = String::new();
    let safe = plain_text(title, 120);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="24" font-family="sans-serif" font-size="15" text-anchor="middle">{safe}</text>"#,
        0.5 * w
    );
    let _ = writeln!(
        s,
        r#"<circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}" fill="none" stroke="black" stroke-width="1"/>"#,
        0.5 * diameter * scale
    );
    let (mut damaged, mut broken) = (0, 0);
    // Intact first, then damaged, then broken on top.
    for layer in 0..3 {
        for (&(i, j), &class) in pairs.iter().zip(state) {
            if class != layer {
                continue;
            }
            let (a, b) = (px(&nodes[i as usize]), px(&nodes[j as usize]));
            let (color, width) = match class {
                0 => ("#c8c8c8", 0.4),
                1 => {
                    damaged += 1;
                    ("#ff9f1c", 1.2)
                }
                _ => {
                    broken += 1;
                    ("#d62728", 2.2)
                }
            };
            let _ = writeln!(
                s,
                r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{color}" stroke-width="{width}"/>"#,
                a.0, a.1, b.0, b.1
            );
        }
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" font-family="sans-serif" font-size="13" text-anchor="middle">x–z projection; red: broken ({broken}), orange: damaged ({damaged}), grey: intact</text>"#,
        0.5 * w,
        h - 12.0
    );
    s.push_str("</svg>\n");
    s
}
