//! The virtual indirect tensile test (EN 12697-23; issue 14, an extension
//! beyond the paper): loading strips 12.7 mm wide, 50 mm/min, 15 °C by
//! default, ITS = 2P/(π D h). It shares the specimen, network, failure law,
//! loading and outputs with the Marshall test (`marshall::Boundary::Strips`).
//!
//! ```text
//!        ▄▄▄ strip (|x| <= w/2, bonded to the band's nodes), moves down
//!      /     \
//!     |   |   |   splitting crack along the loaded diameter
//!      \     /
//!        ▀▀▀ strip, held
//! ```
mod common;

use asphalt_dem::pipeline::{simulate, simulate_its};
use asphalt_dem::scenario::Scenario;

fn scenario(sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| (*s).to_owned()).collect();
    Scenario::load(None, &sets).unwrap()
}

#[test]
fn its_is_two_p_over_pi_d_h_under_the_strips() {
    let (run, o) = simulate_its(&scenario(&["failure.law=brittle"])).unwrap();
    let i = o.summary.its.as_ref().unwrap();
    let f = o.summary.failure.as_ref().unwrap();
    assert!(f.post_peak_drop, "the curve drops after its peak");
    let p = f.peak_force_kn * 1e3;
    let exact = 2.0 * p / (std::f64::consts::PI * 101.6 * 63.5);
    assert!(
        ((i.its_mpa - exact) / exact).abs() < 1e-12,
        "{} vs {exact}",
        i.its_mpa
    );
    assert_eq!(
        (i.temperature_c, i.rate_mm_per_min, i.strip_width_mm),
        (15.0, 50.0, 12.7)
    );
    assert!((run.matrix.temperature_c - 15.0).abs() < 1e-12);
    // Every strip node lies under the strip; fewer than under the Marshall bands.
    let nodes = &o.built.network.nodes;
    for &n in o.heads.top.iter().chain(&o.heads.bottom) {
        assert!(
            nodes[n as usize][0].abs() <= 6.35e-3,
            "node {n} outside the strip"
        );
    }
    let bands = simulate(&scenario(&["failure.law=brittle"])).unwrap();
    assert!(o.heads.top.len() < bands.heads.top.len());
    assert_eq!(i.strip_nodes, [o.heads.top.len(), o.heads.bottom.len()]);
}

#[test]
fn its_needs_failure_and_valid_keys() {
    let dir = std::env::temp_dir().join(format!("asphalt-dem-its-{}", std::process::id()));
    for (sets, key) in [
        (vec![], "failure.law"),
        (
            vec!["failure.law=brittle", "its.temperature_c=99"],
            "its.temperature_c",
        ),
        (
            vec!["failure.law=brittle", "its.strip_width_mm=0"],
            "its.strip_width_mm",
        ),
        (vec!["failure.law=brittle", "its.foo=1"], "its"),
    ] {
        let mut cmd = common::cli();
        cmd.args(["its", "--out", dir.to_str().unwrap()]);
        for s in &sets {
            cmd.args(["--set", s]);
        }
        let o = cmd.output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{sets:?}: {err}");
        assert!(err.contains(key), "{sets:?}: {err}");
        assert!(
            !dir.join("summary.json").exists(),
            "{sets:?}: nothing written"
        );
    }
}

#[test]
fn the_its_section_leaves_the_marshall_test_alone() {
    let base = simulate(&scenario(&[])).unwrap();
    let other = simulate(&scenario(&["its.temperature_c=5", "its.strip_width_mm=20"])).unwrap();
    assert_eq!(base.curve.f_top, other.curve.f_top);
    assert!(base.summary.its.is_none());
}
