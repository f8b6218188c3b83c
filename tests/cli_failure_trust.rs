//! The seventh new-user trial (2026-12-24, a researcher checking the
//! failure results and handing a deck on). What it found, one test each
//! (the stability after a drop and rise is `marshall::summary::peak_of`'s
//! unit test):
//!
//! * `its` took `marshall.rate_mm_per_min`, `marshall.strip_width_mm` and
//!   `marshall.boundary` without a word and ran with its own: it now says
//!   which `its` key it reads instead;
//! * a deck's provenance held the scenario as given (rigid heads, a failure
//!   law) and not what the deck models: it now records `as_run`;
//! * curve.svg labelled the peak line with the height-corrected stability,
//!   a force the plotted curve never reaches.
//!
//! Sketch:
//!
//! ```text
//!   its --set marshall.rate_mm_per_min=10 ──► NOTE: … not read by `its` … its.rate_mm_per_min = 50
//!   deck lammps --set marshall.boundary=rigid_heads ──► provenance as_run.boundary = "bands"
//!   marshall (h = 50.8 mm, brittle) ──► curve.svg "peak: P kN (stability S kN with the height ratio)"
//! ```
mod common;

use common::run_cli as run;

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("asphalt-dem-trial7-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn its_names_the_marshall_keys_it_does_not_read() {
    let d = tmp("its");
    let mut args = vec![
        "its".to_owned(),
        "--out".to_owned(),
        d.to_str().unwrap().to_owned(),
    ];
    args.extend(common::small_failure_args());
    for s in ["marshall.rate_mm_per_min=10", "marshall.strip_width_mm=20"] {
        args.extend(["--set".to_owned(), s.to_owned()]);
    }
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("NOTE: marshall.rate_mm_per_min = 10 is not read by `its`")
            && out.contains("its.rate_mm_per_min = 50"),
        "{out}"
    );
    assert!(
        out.contains("NOTE: marshall.strip_width_mm = 20 is not read by `its`")
            && out.contains("its.strip_width_mm = 12.7"),
        "{out}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_deck_records_what_it_models() {
    let d = tmp("deck");
    let (code, _, err) = run(&[
        "deck",
        "lammps",
        "--no-reference",
        "--set",
        "marshall.boundary=rigid_heads",
        "--set",
        "failure.law=brittle",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let p: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("deck-lammps.provenance.json")).unwrap())
            .unwrap();
    let a = &p["as_run"];
    assert_eq!(a["boundary"], "bands", "{p}");
    assert_eq!(a["failure_law"], "none", "{p}");
    assert!(a["u_m"].as_f64().is_some_and(|u| u > 0.0), "{p}");
    assert!(
        a["note"]
            .as_str()
            .is_some_and(|n| n.contains("leaves out") && n.contains("rigid_heads")),
        "{p}"
    );
    // The scenario as given stays beside it (it re-runs the same command).
    assert_eq!(p["scenario"]["marshall"]["boundary"], "rigid_heads", "{p}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_peak_line_is_labelled_with_the_force_it_reaches() {
    let d = tmp("svg");
    let (code, _, err) = run(&[
        "marshall",
        "--set",
        "failure.law=brittle",
        "--set",
        "specimen.height_mm=50.8",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("summary.json")).unwrap()).unwrap();
    let f = &s["failure"];
    let (peak, stability) = (
        f["peak_force_kn"].as_f64().unwrap(),
        f["stability_kn"].as_f64().unwrap(),
    );
    let ratio = f["height_correlation_ratio"].as_f64().unwrap();
    assert!((ratio - 1.47).abs() < 1e-12, "MS-2 at 50.8 mm: {ratio}");
    let svg = std::fs::read_to_string(d.join("curve.svg")).unwrap();
    let label = format!("peak: {peak:.4} kN (stability {stability:.4} kN with the height ratio)");
    assert!(svg.contains(&label), "{label} not in curve.svg");
    let _ = std::fs::remove_dir_all(&d);
}
