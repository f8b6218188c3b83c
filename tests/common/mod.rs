//! Shared helpers of the integration tests.
#![allow(dead_code)]

use asphalt_dem::scenario::Scenario;
use asphalt_dem::verification::{self, Outcome, Verdict};
use std::path::PathBuf;

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Evaluate `verification/<id>.yaml` on the canonical scenario, assert that
/// the computed verdict equals the pinned one, and snapshot the numbers into
/// `golden/<id>.snap`.
pub fn check_case(id: &str) -> Outcome {
    let case =
        verification::load_case(&root().join("verification").join(format!("{id}.yaml"))).unwrap();
    let out = verification::evaluate(&case, &Scenario::canonical()).unwrap();
    for c in &out.computed {
        eprintln!(
            "{id}: {:<60} paper {:>12} computed {:>22.15e} {} {}",
            c.label,
            c.paper
                .map(|p| format!("{p:e}"))
                .unwrap_or_else(|| "-".into()),
            c.computed.unwrap_or(f64::NAN),
            c.unit,
            if c.informational {
                "(info)"
            } else if c.pass {
                "pass"
            } else {
                "FAIL"
            }
        );
    }
    assert_eq!(
        out.verdict, case.verdict,
        "{id}: the numbers give {:?} but the case pins {:?}",
        out.verdict, case.verdict
    );
    if case.verdict == Verdict::NotReproducible {
        assert!(case.reason.is_some());
    }
    insta::with_settings!({snapshot_path => root().join("golden"), prepend_module_to_snapshot => false, omit_expression => true}, {
        insta::assert_json_snapshot!(id, out);
    });
    out
}

/// Path of the built binary.
pub fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_asphalt-dem")
}

/// Is the engine program installed? Without it: panic under REQUIRE_ENGINES=1
/// (CI), otherwise say SKIPPED on the stderr handle itself (the harness
/// captures only the print macros, so the notice shows in a plain `cargo test`).
pub fn engine_available(program: &str, package: &str) -> bool {
    if asphalt_dem::crosscheck::which(program).is_some() {
        return true;
    }
    if std::env::var("REQUIRE_ENGINES").as_deref() == Ok("1") {
        panic!(
            "REQUIRE_ENGINES=1 but `{program}` is not installed: apt-get install -y --no-install-recommends {package}"
        );
    }
    let _ = std::io::Write::write_all(
        &mut std::io::stderr(),
        format!("SKIPPED: `{program}` not installed; this engine cross-check did not run (REQUIRE_ENGINES=1 makes it a failure)\n").as_bytes(),
    );
    false
}
