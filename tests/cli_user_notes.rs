//! What the CLI tells a user about what it built and what to compare with
//! (third new-user trial, 2026-12-24): a packing that misses its target
//! volume fraction says so and why; `validate` prints the counts of what it
//! built; a duplicate key names the lines of both entries; `deck` writes this
//! solver's answer beside the deck; curve.svg shows the paper's physical
//! test point only for the paper's mix and conditions.
//!
//! Sketch of the fill note (a polydisperse packing of a small mould):
//!
//! ```text
//!   target 0.35 ──► sizes drawn per fraction (whole particles) ──► 0.3461 whole spheres
//!                   containment: centres ──► parts outside the mould ──► 0.2782 inside
//! ```
mod common;

use common::run_cli as run;

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("asphalt-dem-notes-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A small graded mould (stones of 4–22.4 mm in 50 × 30 mm): 0.35 asked.
const SMALL_GRADED: [&str; 10] = [
    "--set",
    "gradation.cutoff_mm=4",
    "--set",
    "specimen.volume_fraction=target",
    "--set",
    "specimen.target_volume_fraction=0.35",
    "--set",
    "specimen.diameter_mm=50",
    "--set",
    "specimen.height_mm=30",
];

#[test]
fn a_packing_that_misses_its_target_fraction_says_so_and_why() {
    let preset = common::root().join("scenarios/graded-ac16.yaml");
    let preset = preset.to_str().unwrap();
    let d = tmpdir("fill");
    let mut args = vec!["specimen", "--scenario", preset];
    args.extend(SMALL_GRADED);
    args.extend(["--set", "specimen.containment=centres", "--out"]);
    args.push(d.to_str().unwrap());
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let note = out
        .lines()
        .find(|l| l.starts_with("NOTE: the packing fills"))
        .unwrap_or_else(|| panic!("no fill note in: {out}"));
    assert!(
        note.contains("specimen.target_volume_fraction = 0.35"),
        "{note}"
    );
    assert!(note.contains("particles cross the mould"), "{note}");
    assert!(note.contains("containment: whole"), "{note}");
    // The note's fill is the packing block's.
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("specimen.json")).unwrap()).unwrap();
    let inside = j["packing"]["sieve"]["volume_fraction_inside"]
        .as_f64()
        .unwrap();
    assert!(
        note.contains(&format!("fills {inside:.4} of the mould")),
        "{note} / {inside}"
    );
    assert!(inside < 0.35 * 0.99, "{inside}");
    std::fs::remove_dir_all(&d).unwrap();
    // The preset's own 1 mm packing meets its mix-derived target within 1 %:
    // no note (checked by validate, which also prints what it built).
    let (code, out, err) = run(&["validate", "--scenario", preset]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("NOTE"), "{out}");
    let checked = out
        .lines()
        .find(|l| l.starts_with("# checked: "))
        .unwrap_or_else(|| panic!("no counts in: {out}"));
    assert!(
        checked.contains(" particles (volume fraction 0.55"),
        "{checked}"
    );
    assert!(
        checked.contains(" elements, coordination mean "),
        "{checked}"
    );
}

#[test]
fn validate_prints_what_it_built_and_the_fill_note_as_comments() {
    let (code, out, err) = run(&["validate"]);
    assert_eq!(code, 0, "{err}");
    // The paper's specimen: 1012 particles, 4812 elements (Table 4's network).
    assert!(
        out.contains("# checked: 1012 particles (volume fraction "),
        "{out}"
    );
    assert!(out.contains(", 4812 elements, "), "{out}");
    let preset = common::root().join("scenarios/graded-ac16.yaml");
    let mut args = vec!["validate", "--scenario", preset.to_str().unwrap()];
    args.extend(SMALL_GRADED);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.lines()
            .any(|l| l.starts_with("# NOTE: the packing fills ") && l.contains("whole spheres")),
        "{out}"
    );
}

#[test]
fn a_duplicate_key_names_both_lines() {
    let d = tmpdir("dup");
    std::fs::create_dir_all(&d).unwrap();
    let f = d.join("dup.yaml");
    std::fs::write(
        &f,
        "name: x\nspecimen:\n  seed: 3\n  particles: 300\n  particles: 400\n",
    )
    .unwrap();
    let (code, out, err) = run(&["validate", "--scenario", f.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains("specimen: the key `particles` is given twice (lines 4 and 5)"),
        "{err}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_deck_carries_this_solvers_answer_for_its_load_case() {
    let d = tmpdir("deck");
    let (code, out, err) = run(&["deck", "yade", "--out", d.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("reference-yade.json")).unwrap())
            .unwrap();
    let f = r["reaction_top_z_n"].as_f64().unwrap();
    // The canonical deck's head force (docs/crosscheck.md: 3.07330424862539 N,
    // LAMMPS 3.0733042486238107), to the solver's tolerance across CPUs.
    assert!((f / 3.073_304_248_625_39 - 1.0).abs() < 1e-9, "{f}");
    assert_eq!(r["u_m"].as_f64(), Some(1e-5));
    assert_eq!(r["engine_line"], "ASPHALT_DEM_REACTION_TOP_Z");
    assert_eq!(r["tolerance_relative"].as_f64(), Some(1e-5));
    assert!(out.contains("reference (this solver"), "{out}");
    // The two decks share the default folder: each its own reference file.
    let (code, _, err) = run(&["deck", "lammps", "--out", d.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(d.join("reference-lammps.json").exists() && d.join("reference-yade.json").exists());
    std::fs::remove_dir_all(&d).unwrap();
    // --no-reference: the deck alone.
    let (code, out, err) = run(&[
        "deck",
        "lammps",
        "--no-reference",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!d.join("reference-lammps.json").exists());
    assert!(!out.contains("reference (this solver"), "{out}");
    assert!(d.join("in.network").exists());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn the_papers_physical_point_is_drawn_for_the_papers_mix_only() {
    use asphalt_dem::pipeline::output::physical_marker;
    use asphalt_dem::scenario::Scenario;
    let paper = Scenario::canonical();
    assert_eq!(
        physical_marker(&paper).as_deref(),
        Some("physical test (paper, 9.5 kN at 3.8 mm)")
    );
    let set = |kv: &str| {
        Scenario::from_yaml(
            "built-in canonical",
            asphalt_dem::scenario::CANONICAL_YAML,
            &[kv.to_owned()],
        )
        .unwrap()
    };
    // Another temperature, rate or sieve curve: the paper's measurement is not this mix's.
    for kv in [
        "matrix.temperature_c=40",
        "marshall.rate_mm_per_min=5",
        "gradation.passing_percent=[5,9,15,23,32,40,50,60,72,88,100]",
    ] {
        assert_eq!(physical_marker(&set(kv)), None, "{kv}");
    }
    // The model's own parameters keep it (same mix, another model of it).
    assert!(physical_marker(&set("film.thickness_um=12")).is_some());
    // A point the user gives is theirs, whatever the mix.
    let mut own = set("matrix.temperature_c=40");
    own.marshall.physical_point = [2.0, 3.0];
    assert_eq!(
        physical_marker(&own).as_deref(),
        Some("physical test (marshall.physical_point: 3 kN at 2 mm)")
    );
}

#[test]
fn its_into_a_marshall_folder_is_refused_before_any_work() {
    let d = tmpdir("shared");
    let dir = d.to_str().unwrap();
    let mut args = vec!["marshall"];
    let small = common::small_failure_args();
    args.extend(small.iter().map(String::as_str));
    args.extend(["--out", dir]);
    let (code, _, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let before = std::fs::read(d.join("summary.json")).unwrap();
    args[0] = "its";
    let (code, out, err) = run(&args);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(err.contains("holds the `marshall` output set"), "{err}");
    assert!(err.contains("give `its` another --out"), "{err}");
    assert_eq!(std::fs::read(d.join("summary.json")).unwrap(), before);
    assert!(!d.join("its.provenance.json").exists());
    // The specimen set shares no file with it and goes beside it.
    args[0] = "specimen";
    let (code, _, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn report_outside_the_source_tree_is_an_input_error() {
    let d = tmpdir("report");
    let (code, out, err) = run(&[
        "report",
        "--cases",
        d.join("nowhere").to_str().unwrap(),
        "--out",
        d.join("rep").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(err.contains("no verification case (*.yaml)"), "{err}");
    assert!(err.contains("run it from the repository root"), "{err}");
    assert!(!d.exists());
}

#[test]
fn a_failure_run_leads_with_stability_and_notes_an_early_peak() {
    let d = tmpdir("step");
    let dir = d.to_str().unwrap();
    let mut args = vec!["marshall"];
    let small = common::small_failure_args();
    args.extend(small.iter().map(String::as_str));
    args.extend(["--out", dir]);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[1].starts_with("stability = "), "{out}");
    assert!(lines[2].starts_with("the paper's linear measures"), "{out}");
    // Prony elements find their events at the steps' ends; this peak is at
    // step 6 of 190 (docs/model.md: 0.2489 kN here, 0.2790 from 1520 steps on).
    assert!(
        out.contains("NOTE: the peak came at step 6 of marshall.steps = 190"),
        "{out}"
    );
    // curve.svg marks the peak, not the paper's 9.5 kN point (which would
    // squash a curve that peaks at 0.25 kN).
    let svg = std::fs::read_to_string(d.join("curve.svg")).unwrap();
    assert!(
        svg.contains("peak: 0.2489 kN = stability, at 0.120 mm"),
        "{svg}"
    );
    assert!(!svg.contains("physical test"), "{svg}");
    // Without stone contacts the broken specimen's particles pass through
    // each other, and the CLI says so.
    assert!(
        out.contains("NOTE: particles overlap by up to ")
            && out.contains("failure.stone_contact: true keeps them apart"),
        "{out}"
    );
    // Rate-independent elements on bands: the step is cut at each event, no
    // step note (the overlap note stays).
    args.extend(["--set", "marshall.modulus=table2"]);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("NOTE: the peak came"), "{out}");
    assert!(out.contains("NOTE: particles overlap"), "{out}");
    // A curve cut before its force falls below stop_fraction says where it ended.
    args.extend([
        "--set",
        "failure.stop_fraction=0.001",
        "--set",
        "failure.max_displacement_mm=3.8",
    ]);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("(it ended at 0."), "{out}");
    assert!(
        out.contains("a later, higher peak is not ruled out"),
        "{out}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}
