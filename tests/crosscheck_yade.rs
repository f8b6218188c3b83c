//! Cross-check with YADE (Debian's yade 2023.02a): the same network and load
//! case solved by YADE's damped dynamic relaxation (CohFrictMat bonds with
//! ks = 0, rest length fixed through `unp`, unbalanced force below 1e-9) and
//! by our co-rotational Newton solve. Requirement: relative agreement ≤ 1e-5
//! in the upper-head force and the node displacements, on the default
//! Marshall specimen, on an FCC lattice and on a small graded specimen (the
//! preset `scenarios/graded-ac16.yaml` with a 5.6 mm cut-off: 487 particles).
//!
//! When `yade` is missing the tests say so and pass, unless REQUIRE_ENGINES=1
//! (set by .ci/run), where a missing engine fails.
mod common;

use asphalt_dem::crosscheck::{self, compare, default_case, ours, run_yade};
use asphalt_dem::scenario::Scenario;
use std::time::Duration;

#[test]
fn yade_agrees_on_the_default_specimen_an_fcc_lattice_and_a_graded_specimen() {
    if !common::engine_available("yade", "yade") {
        return;
    }
    let graded = Scenario::load(
        Some(&common::root().join("scenarios/graded-ac16.yaml")),
        &["gradation.cutoff_mm=5.6".into()],
    )
    .unwrap();
    for (name, case) in [
        ("default", default_case(&Scenario::canonical()).unwrap()),
        ("fcc", crosscheck::standard_fcc()),
        // Extension (issue 13): 487 particles of 5.6–16 mm, weighted Delaunay, unequal elements.
        ("graded-5.6mm", default_case(&graded).unwrap()),
    ] {
        let o = ours(&case).unwrap();
        let d =
            std::env::temp_dir().join(format!("asphalt-dem-yade-{name}-{}", std::process::id()));
        let r = run_yade(&case, &d, Duration::from_secs(900)).unwrap();
        let c = compare("yade", name, &case, &o, &r, crosscheck::YADE_TOL, &d);
        eprintln!(
            "{name}: ours {} N, yade {} N, rel F {:e}, rel u {:e}",
            c.ours_force, c.engine_force, c.rel_force, c.rel_displacement
        );
        assert!(
            c.converged,
            "YADE did not reach its unbalanced-force tolerance (log {})",
            c.log
        );
        assert!(c.pass, "{c:?}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}

#[test]
fn yade_reproduces_columns_in_series() {
    let (case, exact) = crosscheck::standard_columns();
    if !common::engine_available("yade", "yade") {
        return;
    }
    let d = std::env::temp_dir().join(format!("asphalt-dem-yade-cubic-{}", std::process::id()));
    let r = run_yade(&case, &d, Duration::from_secs(900)).unwrap();
    eprintln!("columns: exact {exact} N, yade {} N", r.force_top);
    assert!(r.converged);
    assert!(((r.force_top - exact) / exact).abs() < crosscheck::YADE_TOL);
    std::fs::remove_dir_all(&d).unwrap();
}
