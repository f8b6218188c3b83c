//! The failure outputs of `marshall` (issue 14 item 4, an extension beyond
//! the paper) parse back and agree with each other and with summary.json:
//! the damage series damage_000.vtk … (legacy ASCII VTK, one file per
//! frame, ParaView opens them as one time series) has the network's points
//! and lines, a displacement vector per point and a damage ω ∈ [0, 1] per
//! element, as many files as damage_frames.csv has rows (and
//! damage.vtk.series, ParaView's meta file, lists them with their times),
//! each frame's count
//! of broken elements (ω > ½: a brittle element keeps the residual fraction
//! 1e-6 of its stiffness) equal to that row's and to summary.json's
//! `broken_over_time`; crack.svg is one `<svg>` element with a line per
//! element, as many red ones as broken elements, and says that count.
//!
//! Parameters: the canonical scenario with `failure.law: brittle` (1012
//! particles, 4812 elements, σ_t = 0.5 MPa, no scatter). Exact counts.
#![allow(
    clippy::float_cmp,
    reason = "counts read back from files are compared exactly"
)]
mod common;

use std::process::Command;

/// The numbers of the `n` lines after the line starting with `head` (and
/// its `LOOKUP_TABLE` line, if it has one).
fn block(lines: &[&str], head: &str, n: usize) -> Vec<Vec<f64>> {
    let mut at = lines
        .iter()
        .position(|l| l.starts_with(head))
        .unwrap_or_else(|| panic!("no section {head}"))
        + 1;
    if lines[at].starts_with("LOOKUP_TABLE") {
        at += 1;
    }
    lines[at..at + n]
        .iter()
        .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
        .collect()
}

#[test]
fn damage_series_and_crack_pattern_parse_back() {
    let d = std::env::temp_dir().join(format!("asphalt-dem-fail-out-{}", std::process::id()));
    let o = Command::new(common::bin())
        .args([
            "marshall",
            "--set",
            "failure.law=brittle",
            "--out",
            d.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("summary.json")).unwrap()).unwrap();
    let fail = &summary["failure"];
    let series = fail["broken_over_time"].as_array().unwrap();
    let broken_end = usize::try_from(fail["broken_elements"].as_u64().unwrap()).unwrap();

    // damage_frames.csv: frame, curve_point, t_s, displacement_mm, force_kn, broken_elements, peak_step.
    let index = std::fs::read_to_string(d.join("damage_frames.csv")).unwrap();
    // Counts and indices are integers (frame, curve_point, broken_elements, peak_step).
    for l in index.lines().skip(1) {
        let cells: Vec<&str> = l.split(',').collect();
        for j in [0, 1, 5, 6] {
            assert!(cells[j].parse::<u64>().is_ok(), "column {j} of {l}");
        }
    }
    let rows: Vec<Vec<f64>> = index
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), series.len());
    assert!(rows.len() >= 2 && rows.len() <= 22);
    // One frame is the end of the peak's step (`peak_step` 1), with the
    // summary's broken_at_peak and, here, the peak force itself.
    let peak_rows: Vec<&Vec<f64>> = rows.iter().filter(|r| r[6] == 1.0).collect();
    assert_eq!(peak_rows.len(), 1);
    assert_eq!(peak_rows[0][5], fail["broken_at_peak"].as_f64().unwrap());
    assert_eq!(peak_rows[0][4], fail["peak_force_kn"].as_f64().unwrap());
    // damage.vtk.series (ParaView's file-series meta file): each frame's
    // file with its time, the t_s of the index.
    let meta: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("damage.vtk.series")).unwrap()).unwrap();
    assert_eq!(meta["file-series-version"], "1.0");
    let files = meta["files"].as_array().unwrap();
    assert_eq!(files.len(), rows.len());
    for (f, (entry, row)) in files.iter().zip(&rows).enumerate() {
        assert_eq!(entry["name"], format!("damage_{f:03}.vtk"));
        let t = entry["time"].as_f64().unwrap();
        assert!(
            (t - row[2]).abs() <= 1e-12 * t.abs().max(1.0),
            "frame {f}: {t} vs {}",
            row[2]
        );
    }

    let (mut n_points, mut n_cells) = (0, 0);
    let mut first_points = Vec::new();
    for (f, row) in rows.iter().enumerate() {
        assert_eq!(row[0], f as f64);
        let text = std::fs::read_to_string(d.join(format!("damage_{f:03}.vtk"))).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "# vtk DataFile Version 3.0");
        assert_eq!(lines[2], "ASCII");
        assert_eq!(lines[3], "DATASET UNSTRUCTURED_GRID");
        let np: usize = lines[4].split_whitespace().nth(1).unwrap().parse().unwrap();
        let cells_head: Vec<&str> = lines
            .iter()
            .find(|l| l.starts_with("CELLS "))
            .unwrap()
            .split_whitespace()
            .collect();
        let m: usize = cells_head[1].parse().unwrap();
        assert_eq!(cells_head[2].parse::<usize>().unwrap(), 3 * m);
        let points = block(&lines, "POINTS ", np);
        assert!(
            points
                .iter()
                .all(|p| p.len() == 3 && p.iter().all(|x| x.is_finite()))
        );
        if f == 0 {
            (n_points, n_cells) = (np, m);
            assert_eq!((np, m), (1012, 4812));
            first_points = points.clone();
        }
        assert_eq!((np, m), (n_points, n_cells), "frame {f}: the same network");
        assert_eq!(
            points, first_points,
            "frame {f}: the same reference positions"
        );
        for c in block(&lines, "CELLS ", m) {
            assert_eq!(c.len(), 3);
            assert_eq!(c[0], 2.0);
            assert!(c[1] < np as f64 && c[2] < np as f64);
        }
        assert!(block(&lines, "CELL_TYPES", m).iter().all(|t| t == &[3.0]));
        let u = block(&lines, "VECTORS displacement", np);
        assert!(
            u.iter()
                .all(|v| v.len() == 3 && v.iter().all(|x| x.is_finite()))
        );
        let omega: Vec<f64> = block(&lines, "SCALARS damage", m)
            .iter()
            .map(|v| v[0])
            .collect();
        assert!(omega.iter().all(|w| (0.0..=1.0).contains(w)));
        let broken = omega.iter().filter(|&&w| w > 0.5).count();
        assert_eq!(
            broken as f64, row[5],
            "frame {f}: broken ω against the index"
        );
        let s = series[f].as_array().unwrap();
        // The count is an integer in the JSON too.
        assert_eq!(
            s[2].as_u64().unwrap() as f64,
            row[5],
            "frame {f}: summary series"
        );
        assert_eq!(s[1].as_f64().unwrap(), row[3], "frame {f}: displacement");
        if f + 1 == rows.len() {
            assert_eq!(broken, broken_end, "the last frame is the end of the curve");
        }
    }

    assert!(
        !d.join(format!("damage_{:03}.vtk", rows.len())).exists(),
        "no frame beyond the index"
    );

    let svg = std::fs::read_to_string(d.join("crack.svg")).unwrap();
    assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
    assert_eq!(svg.matches("<svg").count(), 1);
    assert!(svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<line ").count(), n_cells);
    assert_eq!(svg.matches("stroke=\"#d62728\"").count(), broken_end);
    assert!(svg.contains(&format!("red: broken ({broken_end})")));
    let _ = std::fs::remove_dir_all(&d);
}

/// A curve that drops and rises again (the 200-particle specimen with
/// stone contacts: its bonds' peak 0.2258 kN at 0.16 mm, a fall to 3.6 % of
/// it, a rise to 0.2999 kN at 3.40 mm on particles whose bonds have failed):
/// the summary's peak is the one before the drop (`marshall::summary::peak_of`),
/// the later maximum is `max_after_drop_kn`, and the damage series' peak
/// frame is the summary's peak's step, not the later maximum's.
#[test]
fn the_peak_frame_is_the_summarys_peak_after_a_drop_and_rise() {
    let d = std::env::temp_dir().join(format!("asphalt-dem-fail-rise-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let mut args = vec![
        "marshall".to_owned(),
        "--out".to_owned(),
        d.to_str().unwrap().to_owned(),
    ];
    args.extend(
        common::small_failure_sets(&["failure.stone_contact=true"])
            .into_iter()
            .flat_map(|s| ["--set".to_owned(), s]),
    );
    let (code, out, err) = common::run_cli(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("the force rose again"), "{out}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("summary.json")).unwrap()).unwrap();
    let f = &summary["failure"];
    let (peak, flow) = (
        f["peak_force_kn"].as_f64().unwrap(),
        f["flow_mm"].as_f64().unwrap(),
    );
    let later = f["max_after_drop_kn"]
        .as_f64()
        .expect("a rise after the drop");
    let later_mm = f["max_after_drop_mm"].as_f64().unwrap();
    assert!(later > peak && later_mm > flow, "{f}");
    assert_eq!(summary["peak_force_kn"].as_f64(), Some(peak));
    // The peak frame: the end of the step that holds the flow (0.02 mm steps).
    let index = std::fs::read_to_string(d.join("damage_frames.csv")).unwrap();
    let peak_rows: Vec<Vec<f64>> = index
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().unwrap())
                .collect::<Vec<f64>>()
        })
        .filter(|r| r[6] == 1.0)
        .collect();
    assert_eq!(peak_rows.len(), 1, "{index}");
    let at = peak_rows[0][3];
    assert!(
        at >= flow - 1e-9 && at <= flow + 0.02 + 1e-9,
        "peak frame at {at} mm, flow {flow} mm"
    );
    let _ = std::fs::remove_dir_all(&d);
}
