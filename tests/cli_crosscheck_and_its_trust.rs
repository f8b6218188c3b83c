//! The eighth new-user trial (2026-12-25, a researcher running failure to
//! the limit, the indirect tensile test and the engine checks). What it
//! found, one test each:
//!
//! * a failure curve run to the limit (`failure.stop_fraction: 0`) that fell
//!   below 0.3 of its running maximum and rose again took the later, larger
//!   force as its peak without a word: it now says so, with the peak before
//!   the drop;
//! * `crosscheck --failure --u-mm 2` ignored `--u-mm`: refused now; every
//!   mode's provenance records the same five options;
//! * the one-step `crosscheck` passed on a scenario with a failure law or
//!   rigid heads without saying that its step holds neither; and it called a
//!   200-particle specimen changed by `--set` by the canonical scenario's
//!   name;
//! * the engines' folders were written outside the run's output set: an
//!   engine that failed left its decks beside the previous run's rows, and a
//!   run with one engine left the other engine's folders of an earlier run;
//!   they are staged now and follow the set (`crosscheck::stage`);
//! * `its` refused a shorter stroke (`marshall.max_displacement_mm`) because
//!   of the Marshall stage-II window, which it does not read;
//! * `calibrate --marshall`'s refusal of a failure law and the strip width's
//!   range did not say where the value came from or what the bound was.
//!
//! Sketch:
//!
//! ```text
//!   marshall (200 particles, brittle, stone contacts, stop_fraction 0) ──► NOTE: … takes the largest force …
//!   crosscheck --failure --u-mm 2                ──► exit 2
//!   crosscheck (an `lmp` that exits 1)           ──► exit 1; old set kept; crosscheck.failed/
//!   one_step_note(failure.law = brittle)         ──► "leaves out failure.law: brittle"
//!   its --set marshall.max_displacement_mm=0.3   ──► exit 0
//! ```
mod common;

use asphalt_dem::scenario::Scenario;
use common::run_cli as run;

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("asphalt-dem-trial8-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn small_args(cmd: &str, out: &std::path::Path, extra: &[&str]) -> Vec<String> {
    let mut args = vec![
        cmd.to_owned(),
        "--out".to_owned(),
        out.to_str().unwrap().to_owned(),
    ];
    for s in common::small_failure_sets(extra) {
        args.extend(["--set".to_owned(), s]);
    }
    args
}

/// The small brittle specimen with stone contacts run to 3.8 mm: its force
/// falls below 0.3 of its running maximum and later rises above it (0.2999
/// kN at 3.400 mm against 0.2258 kN at 0.160 mm, 52 s on the development
/// machine). The peak the note names before the drop is a point of the
/// curve, below the peak taken.
#[test]
fn a_run_to_the_limit_says_which_peak_it_took() {
    let d = tmp("limit");
    let (code, out, err) = run(&small_args(
        "marshall",
        &d,
        &[
            "failure.stone_contact=true",
            "failure.max_displacement_mm=3.8",
            "failure.stop_fraction=0",
        ],
    ));
    assert_eq!(code, 0, "{err}");
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("summary.json")).unwrap()).unwrap();
    let peak = s["failure"]["peak_force_kn"].as_f64().unwrap();
    let head = "NOTE: failure.stop_fraction = 0 takes the largest force of the whole curve";
    let note = out
        .lines()
        .find(|l| l.starts_with(head))
        .unwrap_or_else(|| panic!("no note: {out}"));
    assert!(note.contains(&format!("({peak:.4} kN at")), "{note}");
    // "... of <F> kN at <u> mm with elements broken"
    let (_, tail) = note.split_once("stop_fraction) of ").expect(note);
    let mut words = tail.split_whitespace();
    let before: f64 = words.next().unwrap().parse().unwrap();
    let at: f64 = words.nth(2).unwrap().parse().unwrap();
    assert!(before < peak, "{note}");
    let csv = std::fs::read_to_string(d.join("curve.csv")).unwrap();
    let on_curve = csv.lines().skip(1).any(|l| {
        let v: Vec<f64> = l.split(',').filter_map(|x| x.parse().ok()).collect();
        (v[1] - at).abs() < 5e-4 && (v[2] - before).abs() < 5e-5
    });
    assert!(on_curve, "{before} kN at {at} mm is not on curve.csv");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn crosscheck_failure_refuses_an_option_it_does_not_read() {
    let d = tmp("cc-u");
    let (code, _, err) = run(&[
        "crosscheck",
        "--failure",
        "--u-mm",
        "2",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--u-mm") && err.contains("--failure"), "{err}");
    assert!(!d.exists());
}

#[test]
fn the_one_step_check_says_what_its_step_leaves_out() {
    let c = Scenario::canonical();
    assert_eq!(asphalt_dem::crosscheck::one_step_note(&c), None);
    let mut f = c.clone();
    f.failure.law = asphalt_dem::failure::Law::Brittle;
    let note = asphalt_dem::crosscheck::one_step_note(&f).expect("a note");
    assert!(
        note.contains("leaves out") && note.contains("failure.law: brittle"),
        "{note}"
    );
    assert!(note.contains("crosscheck --failure"), "{note}");
    let mut h = c.clone();
    h.marshall.boundary = asphalt_dem::marshall::Boundary::RigidHeads;
    let note = asphalt_dem::crosscheck::one_step_note(&h).expect("a note");
    assert!(note.contains("rigid_heads"), "{note}");
    // The specimen case of a changed default scenario is not called by
    // the canonical scenario's name.
    let sets = common::small_failure_sets(&[]);
    let s = Scenario::load(None, &sets).unwrap();
    let cases = asphalt_dem::crosscheck::standard_cases(&s).unwrap();
    assert_eq!(
        cases[0].0,
        format!(
            "changed default specimen ({} particles)",
            cases[0].1.network.nodes.len()
        )
    );
    assert_eq!(
        asphalt_dem::crosscheck::standard_cases(&c).unwrap()[0].0,
        "default specimen"
    );
}

#[test]
fn its_takes_a_shorter_stroke_without_a_window() {
    let d = tmp("its-short");
    let (code, _, err) = run(&small_args(
        "its",
        &d,
        &["marshall.max_displacement_mm=0.3", "marshall.steps=60"],
    ));
    assert_eq!(code, 0, "{err}");
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("summary.json")).unwrap()).unwrap();
    assert!(
        s["its"]["its_mpa"].as_f64().is_some_and(f64::is_finite),
        "{s}"
    );
    // The Marshall test still needs its window inside its stroke.
    let (code, _, err) = run(&["validate", "--set", "marshall.max_displacement_mm=0.3"]);
    assert_eq!(code, 2);
    assert!(err.contains("marshall.stage2_window_mm[0]"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn refusals_say_where_the_value_came_from_and_the_bound() {
    let (code, _, err) = run(&["calibrate", "--marshall", "--set", "failure.law=brittle"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("(set by --set failure.law)"), "{err}");
    let (code, _, err) = run(&["validate", "--set", "its.strip_width_mm=200"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("specimen diameter = 101.6] mm"), "{err}");
}

/// An engine that fails (here a stand-in `lmp` that exits 1, so no engine
/// is needed) leaves the previous set and its engines' folders as they were,
/// its own decks and log in `<out>/crosscheck.failed/` (named in the error),
/// and no staging folder.
#[test]
fn a_failing_engine_leaves_the_previous_set_and_its_evidence_apart() {
    let d = tmp("cc-fail");
    let bin = tmp("fake-bin");
    std::fs::create_dir_all(&bin).unwrap();
    let lmp = bin.join("lmp");
    std::fs::write(&lmp, "#!/bin/sh\necho 'fake lmp: failing'\nexit 1\n").unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        std::fs::set_permissions(&lmp, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    // A previous run's set and one of its engine folders.
    let old = vec![
        ("crosscheck.json".to_owned(), b"[]\n".to_vec()),
        ("crosscheck.provenance.json".to_owned(), b"{}\n".to_vec()),
    ];
    asphalt_dem::io::write_set(&d, "crosscheck", &old).unwrap();
    let folder = d.join("lammps-case0");
    asphalt_dem::io::write_set(
        &folder,
        "crosscheck-lammps",
        &[("in.network".into(), b"old".to_vec())],
    )
    .unwrap();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut args = vec![
        "crosscheck",
        "--engine",
        "lammps",
        "--out",
        d.to_str().unwrap(),
    ]
    .into_iter()
    .map(str::to_owned)
    .collect::<Vec<_>>();
    for s in common::small_failure_sets(&[]) {
        args.extend(["--set".to_owned(), s]);
    }
    let cli = || {
        std::process::Command::new(common::bin())
            .args(&args)
            .env("PATH", &path)
            .output()
            .unwrap()
    };
    // A folder of an engine folder's name that no cross-check wrote is
    // refused before the engines run (its replacement would fail after the
    // set's commit).
    let mine = d.join("lammps-case1");
    std::fs::create_dir_all(&mine).unwrap();
    let o = cli();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("is in the way") && err.contains("lammps-case1"),
        "{err}"
    );
    std::fs::remove_dir(&mine).unwrap();
    let o = cli();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let log = d.join("crosscheck.failed/lammps-case0/run-np1.log");
    assert!(err.contains(&log.display().to_string()), "{err}");
    assert!(std::fs::read_to_string(&log).unwrap().contains("fake lmp"));
    assert!(
        err.contains("the previous `crosscheck` set is unchanged"),
        "{err}"
    );
    assert_eq!(asphalt_dem::io::read_set(&d, "crosscheck").unwrap(), old);
    assert_eq!(std::fs::read(folder.join("in.network")).unwrap(), b"old");
    let names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(!names.iter().any(|n| n.contains(".engines-")), "{names:?}");
    let _ = std::fs::remove_dir_all(&d);
    let _ = std::fs::remove_dir_all(&bin);
}
