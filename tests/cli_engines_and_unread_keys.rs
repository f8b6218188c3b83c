//! The sixth new-user trial (2026-12-24): a pavement engineer's own mix and
//! the engine cross-checks. What it found, one test each:
//!
//! * `crosscheck --engine all` with YADE missing ran LAMMPS first and left
//!   its folder before failing on YADE, and named only one missing program:
//!   now every program the run needs (`lmp`, `mpirun` with `--mpi` N > 1,
//!   `yade`) is looked for first, all missing ones named, exit 2, nothing
//!   written; `--mpi` with `--engine yade` (which has no MPI run) is refused;
//! * `matrix.mastic_factor` and `matrix.particle_volume_fraction` were taken
//!   and changed no curve, without a word: a run now says which key does;
//! * `calibrate --marshall` on a scenario with a failure law fitted past the
//!   peak and ended on a range error of a key the user never set: it now
//!   refuses the failure law by name;
//! * a wrong type spoke Rust (`expected usize`), and some errors did not say
//!   where the value came from;
//! * Fig 5 drew Table 2's points over any particle pair.
//!
//! Sketch:
//!
//! ```text
//!   PATH=<empty> crosscheck --engine all --mpi 2 ──► exit 2: `lmp`, `mpirun`, `yade` named; no --out
//!   stiffness --set matrix.mastic_factor=5     ──► NOTE: … not read … marshall.modulus_factor
//!   calibrate --marshall --set failure.law=brittle ──► exit 2: failure.law … none
//! ```
mod common;

use common::run_cli as run;

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("asphalt-dem-trial6-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn missing_engines_are_all_named_before_any_work() {
    let empty = tmp("empty-path");
    std::fs::create_dir_all(&empty).unwrap();
    let out = tmp("cc-out");
    let o = std::process::Command::new(common::bin())
        .args(["crosscheck", "--engine", "all", "--mpi", "2", "--out"])
        .arg(&out)
        .env("PATH", &empty)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for program in ["`lmp`", "`mpirun`", "`yade`"] {
        assert!(err.contains(program), "{program} not named: {err}");
    }
    assert!(!out.exists(), "nothing is written: {}", out.display());

    let (code, _, err) = run(&[
        "crosscheck",
        "--engine",
        "yade",
        "--mpi",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--mpi") && err.contains("--engine lammps"),
        "{err}"
    );
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&empty);
}

#[test]
fn keys_no_curve_reads_say_so() {
    let (code, out, err) = run(&["stiffness", "--set", "matrix.mastic_factor=5"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("NOTE: matrix.mastic_factor = 5 is read by no command")
            && out.contains("marshall.modulus_factor"),
        "{out}"
    );
    let (code, out, err) = run(&["validate", "--set", "matrix.particle_volume_fraction=0.6"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("NOTE: matrix.particle_volume_fraction = 0.6 is not read")
            && out.contains("specimen.target_volume_fraction"),
        "{out}"
    );
    // At their canonical values nothing is said.
    let (_, out, _) = run(&["stiffness"]);
    assert!(
        !out.contains("is not read") && !out.contains("read by no command"),
        "{out}"
    );
}

#[test]
fn the_marshall_calibration_refuses_a_failure_law() {
    let (code, out, err) = run(&[
        "calibrate",
        "--marshall",
        "--target-kn",
        "7.2",
        "--set",
        "failure.law=brittle",
    ]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("failure.law = brittle") && err.contains("failure.law=none"),
        "{err}"
    );
    assert!(!err.contains("modulus_factor ="), "{err}");
}

#[test]
fn a_wrong_type_and_a_derived_error_speak_the_scenario() {
    let (code, _, err) = run(&["validate", "--set", "marshall.steps=1e3"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("marshall.steps") && err.contains("a whole number") && !err.contains("usize"),
        "{err}"
    );
    let (code, _, err) = run(&["validate", "--set", "failure.stone_contact=yes"]);
    assert_eq!(code, 2);
    assert!(err.contains("true or false"), "{err}");
    // Errors found on the built specimen say where their key was set.
    let (code, _, err) = run(&["validate", "--set", "marshall.band_mm=0.01"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("marshall.band_mm = 0.01") && err.contains("(set by --set marshall.band_mm)"),
        "{err}"
    );
    let (code, _, err) = run(&["validate", "--set", "marshall.stage2_window_mm=[1,5]"]);
    assert_eq!(code, 2);
    assert!(err.contains("= (1, 3.8] mm"), "{err}");
}

#[test]
fn fig5_marks_table2_only_for_the_papers_pair() {
    for (set, marked) in [
        ("particle.diameter_mm=7.1", true),
        ("particle.diameter_mm=8", false),
    ] {
        let d = tmp(&format!("sweep-{marked}"));
        let (code, _, err) = run(&["sweep", "--set", set, "--out", d.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        let svg = std::fs::read_to_string(d.join("fig5_k_vs_delta.svg")).unwrap();
        assert_eq!(svg.contains("Table 2 (paper)"), marked, "{set}");
        let _ = std::fs::remove_dir_all(&d);
    }
}

/// The check that every number written is finite looks at numbers, not at
/// the user's own text: a scenario named "Inf mix" (in JSON strings, the VTK
/// title, SVG labels) is written, where it was refused as an `Inf` number
/// (found by the review of this trial's change).
#[test]
fn a_name_that_spells_inf_is_not_a_number() {
    let d = tmp("inf-name");
    let mut args = vec![
        "specimen".to_owned(),
        "--out".to_owned(),
        d.to_str().unwrap().to_owned(),
        "--set".to_owned(),
        "name=Inf mix NaN".to_owned(),
    ];
    args.extend(
        common::small_failure_sets(&[])
            .into_iter()
            .filter(|s| s.starts_with("specimen.") || s.starts_with("network."))
            .flat_map(|s| ["--set".to_owned(), s]),
    );
    let (code, _, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let json = std::fs::read_to_string(d.join("specimen.json")).unwrap();
    assert!(json.contains("Inf mix NaN"), "{json:.200}");
    let _ = std::fs::remove_dir_all(&d);
}
