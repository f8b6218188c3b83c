//! Issue 10, items 1–9: every input gets a right answer or a clear error
//! (exit 2, the key named with its allowed range, numbers in a few digits),
//! never NaN or inf in an output, never a hang or an out-of-memory abort;
//! every command validates the whole scenario. One test per defect, named
//! after what it guards. Each run has a time limit (a hang is a failure).
mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

fn run_env(args: &[&str], env: &[(&str, &str)]) -> Run {
    let mut cmd = Command::new(common::bin());
    cmd.args(args).stdout(Stdio::piped()).stderr(Stdio::piped());
    for (k, v) in env {
        cmd.env(k, v);
    }
    let mut child = cmd.spawn().unwrap();
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("{args:?} did not finish in 120 s (a hang)");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let o = child.wait_with_output().unwrap();
    Run {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
    }
}

fn run(args: &[&str]) -> Run {
    run_env(args, &[])
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("asphalt-dem-rel-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Exit 2, every word of `words` in the message, nothing on stdout, and no
/// output directory created.
fn rejects(args: &[&str], words: &[&str], out: Option<&Path>) -> Run {
    let r = run(args);
    assert_eq!(r.code, 2, "{args:?}: exit {} stderr {}", r.code, r.stderr);
    for w in words {
        assert!(r.stderr.contains(w), "{args:?}: `{w}` not in: {}", r.stderr);
    }
    assert!(r.stdout.is_empty(), "{args:?} printed {}", r.stdout);
    if let Some(o) = out {
        assert!(!o.exists(), "{args:?} created {}", o.display());
    }
    // Numbers in messages have a few digits, never f64's full expansion.
    assert!(
        !r.stderr.contains("00000000000"),
        "{args:?}: long number in {}",
        r.stderr
    );
    r
}

fn no_non_finite_in(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let text = std::fs::read_to_string(&p).unwrap_or_default();
        assert!(
            asphalt_dem::io::non_finite_word(&text).is_none(),
            "{} holds a non-finite number",
            p.display()
        );
    }
}

#[test]
fn overflowing_shift_at_minus_135_c_is_an_error_naming_the_temperature() {
    let d = tmpdir("t135");
    rejects(
        &[
            "marshall",
            "--set",
            "matrix.temperature_c=-135",
            "--out",
            d.to_str().unwrap(),
        ],
        &["matrix.temperature_c = -135", "allowed range", "log10 a_T"],
        Some(&d),
    );
}

#[test]
fn huge_particle_modulus_is_an_error_for_every_command() {
    let d = tmpdir("e308");
    let set = "particle.youngs_modulus_pa=1e308";
    for args in [
        vec!["stiffness", "--set", set],
        vec!["calibrate", "--set", set],
        vec!["sweep", "--set", set, "--out", d.to_str().unwrap()],
        vec!["deck", "lammps", "--set", set, "--out", d.to_str().unwrap()],
        vec!["specimen", "--set", set, "--out", d.to_str().unwrap()],
        vec!["marshall", "--set", set, "--out", d.to_str().unwrap()],
    ] {
        rejects(
            &args,
            &["particle.youngs_modulus_pa = 1e308", "[1, 1e13]"],
            Some(&d),
        );
    }
    rejects(
        &["marshall", "--set", "marshall.modulus_factor=1e308"],
        &["marshall.modulus_factor = 1e308"],
        None,
    );
}

#[test]
fn non_finite_plotted_point_is_rejected_not_a_hang() {
    for v in ["[3.8,.inf]", "[3.8,1.79e308]", "[.nan,9.5]"] {
        let d = tmpdir("pp");
        let set = format!("marshall.physical_point={v}");
        rejects(
            &["marshall", "--set", &set, "--out", d.to_str().unwrap()],
            &["marshall.physical_point["],
            Some(&d),
        );
    }
}

#[test]
fn runs_too_large_for_memory_are_errors_naming_key_and_estimate() {
    let d = tmpdir("oom");
    let r = rejects(
        &[
            "marshall",
            "--set",
            "marshall.steps=1000000000",
            "--out",
            d.to_str().unwrap(),
        ],
        &[
            "marshall.steps = 1000000000",
            "would need at least",
            "available",
        ],
        Some(&d),
    );
    assert!(r.stderr.contains("GB"), "{}", r.stderr);
    // A few particles in a huge cylinder: the lattice is scanned, not stored
    // (it took 12.9 GB at 40 m): a right answer in little memory …
    let big = tmpdir("big");
    let r = run(&[
        "specimen",
        "--set",
        "specimen.diameter_mm=10000",
        "--out",
        big.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    no_non_finite_in(&big);
    std::fs::remove_dir_all(&big).unwrap();
    // … and a scan beyond 1e9 lattice sites is refused before it starts.
    rejects(
        &[
            "specimen",
            "--set",
            "specimen.diameter_mm=100000",
            "--out",
            d.to_str().unwrap(),
        ],
        &["specimen.diameter_mm = 100000", "at most 1e9 sites"],
        Some(&d),
    );
    // The same run passes on a (pretend) machine with enough memory: the
    // check is an estimate against what is available, not a fixed cap.
    let small = run_env(
        &["validate", "--set", "marshall.steps=1000000000"],
        &[("ASPHALT_DEM_MEMORY_BYTES", "1e15")],
    );
    assert_eq!(small.code, 0, "{}", small.stderr);
    // And the canonical run fails on a machine that has too little.
    let tiny = run_env(
        &["marshall", "--out", d.to_str().unwrap()],
        &[("ASPHALT_DEM_MEMORY_BYTES", "1e6")],
    );
    assert_eq!(tiny.code, 2, "{}", tiny.stderr);
    assert!(
        tiny.stderr.contains("would need at least"),
        "{}",
        tiny.stderr
    );
    assert!(!d.join("curve.csv").exists());
}

#[test]
fn input_errors_exit_2_and_name_the_key() {
    let d = tmpdir("codes");
    rejects(
        &[
            "deck",
            "lammps",
            "--set",
            "specimen.particles=2",
            "--out",
            d.to_str().unwrap(),
        ],
        &["specimen.particles = 2"],
        Some(&d),
    );
    rejects(&["deck", "gromacs"], &["gromacs"], None);
    rejects(&["marshall", "--seeds", "0"], &["--seeds"], None);
}

#[test]
fn type_errors_name_key_and_line() {
    rejects(
        &["stiffness", "--set", "particle.youngs_modulus_pa=abc"],
        &[
            "particle.youngs_modulus_pa",
            "invalid type",
            "--set particle.youngs_modulus_pa=abc",
        ],
        None,
    );
    let d = tmpdir("typed");
    std::fs::create_dir_all(&d).unwrap();
    let f = d.join("s.yaml");
    std::fs::write(
        &f,
        "name: t\n# a comment\nparticle:\n  poisson_ratio: 0.25\n  youngs_modulus_pa: abc\n",
    )
    .unwrap();
    rejects(
        &["stiffness", "--scenario", f.to_str().unwrap()],
        &[
            "s.yaml line 5",
            "particle.youngs_modulus_pa",
            "invalid type",
        ],
        None,
    );
    std::fs::write(&f, "specimen:\n  bogus: 1\n").unwrap();
    rejects(
        &["stiffness", "--scenario", f.to_str().unwrap()],
        &["specimen", "unknown field `bogus`", "expected one of"],
        None,
    );
    std::fs::remove_dir_all(&d).unwrap();
    // What a key takes, in the scenario's words, not the Rust type's.
    for (set, words) in [
        ("failure=3", "expected a mapping of keys"),
        ("failure.law=3", "expected one of the key's named values"),
    ] {
        let r = rejects(&["validate", "--set", set], &[words], None);
        assert!(
            !r.stderr.contains("Config") && !r.stderr.contains("Value::Tagged"),
            "{}",
            r.stderr
        );
    }
}

#[test]
fn blamed_keys_are_the_real_ones() {
    rejects(
        &["marshall", "--set", "specimen.diameter_mm=0"],
        &["specimen.diameter_mm = 0"],
        None,
    );
    let r = rejects(
        &["specimen", "--set", "specimen.diameter_mm=1e308"],
        &["specimen.diameter_mm = 1e308", "(0, 1e5] mm"],
        None,
    );
    assert!(!r.stderr.contains("[4, 0]"), "{}", r.stderr);
    rejects(
        &[
            "stiffness",
            "--set",
            "gradation.passing_percent=[0,0,0,0,0,0,0,0,0,0,0]",
        ],
        &["gradation.passing_percent["],
        None,
    );
}

#[test]
fn parser_limits_fail_fast() {
    let d = tmpdir("limits");
    std::fs::create_dir_all(&d).unwrap();
    let nested = d.join("nested.yaml");
    std::fs::write(&nested, "name: ".to_owned() + &"[".repeat(200_000)).unwrap();
    let t0 = Instant::now();
    rejects(
        &["stiffness", "--scenario", nested.to_str().unwrap()],
        &["nests", "at most 32"],
        None,
    );
    assert!(
        t0.elapsed() < Duration::from_secs(20),
        "took {:?}",
        t0.elapsed()
    );
    rejects(
        &["stiffness", "--scenario", "/dev/zero"],
        &["larger than 1048576 bytes"],
        None,
    );
    let tagged = d.join("tag.yaml");
    std::fs::write(&tagged, "film:\n  thickness_um: !Foo 4\n").unwrap();
    rejects(
        &["stiffness", "--scenario", tagged.to_str().unwrap()],
        &["film.thickness_um", "tag `!Foo`"],
        None,
    );
    rejects(
        &["stiffness", "--set", "film.thickness_um=!Foo 4"],
        &["tag"],
        None,
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn set_with_a_mapping_merges_like_a_file() {
    let a = run(&["validate", "--set", "film={thickness_um: 4}"]);
    assert_eq!(a.code, 0, "{}", a.stderr);
    let b = run(&["validate", "--set", "film.thickness_um=4"]);
    assert_eq!(a.stdout, b.stdout);
    assert!(a.stdout.contains("thickness_um: 4"), "{}", a.stdout);
}

#[test]
fn every_command_validates_the_whole_scenario() {
    let d = tmpdir("whole");
    for set in [
        "specimen.height_mm=-1",
        "marshall.rate_mm_per_min=0",
        "network.min_per_node=1",
    ] {
        let key = set.split('=').next().unwrap();
        for args in [
            vec!["stiffness", "--set", set],
            vec!["calibrate", "--set", set],
            vec!["validate", "--set", set],
            vec!["sweep", "--set", set, "--out", d.to_str().unwrap()],
            vec!["deck", "yade", "--set", set, "--out", d.to_str().unwrap()],
        ] {
            rejects(&args, &[key], Some(&d));
        }
    }
}

/// Both `validate` and `marshall` (into `out`) reject the `--set`s `sets`
/// with every word of `words`.
fn validate_and_marshall_reject(sets: &[&str], words: &[&str], out: &Path) {
    for cmd in ["validate", "marshall"] {
        let mut args = vec![cmd];
        for s in sets {
            args.extend(["--set", s]);
        }
        if cmd == "marshall" {
            args.extend(["--out", out.to_str().unwrap()]);
        }
        rejects(&args, words, Some(out));
    }
}

#[test]
fn a_failure_key_is_checked_whatever_the_law() {
    // A value the law does not use (teeth with brittle, G_f or σ_t with the
    // law off) is still out of its range: docs/scenario.md gives each
    // key's range, and validate would otherwise print it as usable.
    let d = tmpdir("failure-keys");
    for (sets, key, range) in [
        (
            vec!["failure.law=brittle", "failure.teeth=0"],
            "failure.teeth",
            "[2, 1000]",
        ),
        (
            vec!["failure.law=brittle", "failure.fracture_energy_j_per_m2=-5"],
            "failure.fracture_energy_j_per_m2",
            "[1e-6, 1e7]",
        ),
        (
            vec!["failure.tensile_strength_pa=-1"],
            "failure.tensile_strength_pa",
            "[1, 1e10]",
        ),
        (
            vec!["failure.stop_fraction=5"],
            "failure.stop_fraction",
            "[0, 0.99]",
        ),
        (
            vec!["failure.residual_fraction=2"],
            "failure.residual_fraction",
            "[1e-12, 1e-2]",
        ),
        (
            vec!["failure.strength_weibull_modulus=0.5"],
            "failure.strength_weibull_modulus",
            "[1, 100]",
        ),
    ] {
        validate_and_marshall_reject(&sets, &[key, range, "set by --set"], &d);
    }
    // With the law off the curve's end is marshall's alone: a longer
    // marshall run is not measured against failure.max_displacement_mm.
    let r = run(&[
        "validate",
        "--set",
        "marshall.max_displacement_mm=12",
        "--set",
        "marshall.steps=600",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
}

#[test]
fn validate_rejects_what_the_run_would_reject() {
    // Rules that need the packed specimen and its network (found by a new
    // user: validate used to pass them and marshall then exit 2), and
    // switches that would do nothing or cannot hold.
    let d = tmpdir("validate-run");
    for (sets, words) in [
        (
            vec!["specimen.particles=200"],
            vec!["network.target_elements", "allowed range"],
        ),
        (
            vec![
                "failure.law=linear_softening",
                "failure.fracture_energy_j_per_m2=1e-6",
            ],
            vec!["failure.fracture_energy_j_per_m2", ">="],
        ),
        (
            vec!["failure.stone_contact=true"],
            vec!["failure.stone_contact", "failure.law"],
        ),
    ] {
        validate_and_marshall_reject(&sets, &words, &d);
    }
    // The extension sections it leaves out while off are shown as comments.
    let v = run(&["validate"]);
    assert_eq!(v.code, 0, "{}", v.stderr);
    for line in [
        "# failure:",
        "#   law: none",
        "# its:",
        "#   temperature_c: 15.0",
    ] {
        assert!(v.stdout.contains(line), "`{line}` not in: {}", v.stdout);
    }
    let on = run(&["validate", "--set", "failure.law=brittle"]);
    assert!(on.stdout.contains("\nfailure:\n") && !on.stdout.contains("# failure:"));
}

#[test]
fn range_errors_say_where_the_value_came_from() {
    // The README's promise: the key, with its file line or its --set.
    let d = tmpdir("range-origin");
    std::fs::create_dir_all(&d).unwrap();
    for (name, text, line) in [
        ("block.yaml", "particle:\n  poisson_ratio: 0.5\n", "line 2"),
        ("flow.yaml", "particle: {poisson_ratio: 0.5}\n", "line 1"),
        (
            "wrapped.yaml",
            "particle: {youngs_modulus_pa: 3e10,\n  poisson_ratio: 0.5}\n",
            "line 2",
        ),
    ] {
        let f = d.join(name);
        std::fs::write(&f, text).unwrap();
        let r = rejects(
            &["validate", "--scenario", f.to_str().unwrap()],
            &["particle.poisson_ratio", "allowed range", line],
            None,
        );
        assert!(r.stderr.contains(name), "{name}: {}", r.stderr);
    }
    // A comment that names the key is not the key.
    let f = d.join("comments.yaml");
    std::fs::write(
        &f,
        "particle:  # was poisson_ratio: 0.3\n  # poisson_ratio: 0.2\n  poisson_ratio: 0.5\n",
    )
    .unwrap();
    rejects(
        &["validate", "--scenario", f.to_str().unwrap()],
        &["comments.yaml line 3"],
        None,
    );
    rejects(
        &["validate", "--set", "particle.poisson_ratio=0.5"],
        &[
            "particle.poisson_ratio",
            "set by --set particle.poisson_ratio)",
        ],
        None,
    );
    // A --set of the parent mapping is blamed only when it holds the key.
    let f = d.join("modulus.yaml");
    std::fs::write(&f, "particle:\n  youngs_modulus_pa: -1\n").unwrap();
    rejects(
        &[
            "validate",
            "--scenario",
            f.to_str().unwrap(),
            "--set",
            "particle={poisson_ratio: 0.2}",
        ],
        &["particle.youngs_modulus_pa", "modulus.yaml line 2"],
        None,
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn cold_run_is_not_the_hot_answer() {
    // −70 °C used to give the 60 °C force (10.99 kN) through cancellation.
    let d = tmpdir("cold");
    let r = run(&[
        "marshall",
        "--set",
        "matrix.temperature_c=-70",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    let f = s["force_at_3_8mm_kn"].as_f64().unwrap();
    assert!(f < 1.0, "F(3.8 mm) at -70 C = {f} kN");
    no_non_finite_in(&d);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn outputs_carry_their_provenance_and_validate_prints_the_resolved_scenario() {
    let d = tmpdir("prov");
    let r = run(&[
        "sweep",
        "--set",
        "film.thickness_um=12",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let p: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("sweep.provenance.json")).unwrap())
            .unwrap();
    assert_eq!(p["version"], env!("CARGO_PKG_VERSION"));
    assert!(p["commit"].as_str().is_some_and(|c| !c.is_empty()));
    assert_eq!(p["scenario"]["film"]["thickness_um"], 12.0);
    assert_eq!(p["seed"], 2014);
    // The resolved scenario re-runs: validate prints it, and it parses back equal.
    let v = run(&["validate", "--set", "film.thickness_um=12"]);
    assert_eq!(v.code, 0);
    let f = d.join("resolved.yaml");
    std::fs::write(&f, &v.stdout).unwrap();
    let again = run(&["validate", "--scenario", f.to_str().unwrap()]);
    assert_eq!(again.stdout, v.stdout);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn derived_quantities_blame_the_key_that_makes_them() {
    // Each used to blame a key the user never set (or none), or print an empty range.
    for (args, words) in [
        (
            vec!["marshall", "--set", "marshall.modulus_factor=1e6"],
            vec!["marshall.modulus_factor = 1e6", "[1.67224e-6, 217391]"],
        ),
        (
            vec!["calibrate", "--set", "film.youngs_modulus_pa=1"],
            vec!["film.youngs_modulus_pa = 1", "Table 2 can be fitted"],
        ),
        (
            vec!["stiffness", "--set", "particle.diameter_mm=1e-300"],
            vec!["particle.diameter_mm = 1e-300"],
        ),
        (
            vec![
                "validate",
                "--set",
                "network.stiffness=gap_dependent",
                "--set",
                "network.min_gap_mm=1e300",
            ],
            vec!["network.min_gap_mm = 1e300"],
        ),
        (
            vec![
                "stiffness",
                "--set",
                "film.thickness_um=null",
                "--set",
                "film.law.b=1e308",
            ],
            vec!["film.law.b = 1e308"],
        ),
        (
            vec!["validate", "--set", "interface.gap_mm=1e-300"],
            vec!["interface.gap_mm = 1e-300"],
        ),
        (
            vec!["sweep", "--set", "interface.gap_mm=0.01"],
            vec!["interface.gap_mm = 0.01", "films of up to 50 um"],
        ),
        (
            vec![
                "deck",
                "yade",
                "--set",
                "specimen.packing=polydisperse",
                "--set",
                "network.selection=gap_cutoff",
                "--set",
                "specimen.target_volume_fraction=0.001",
            ],
            vec![
                "specimen.target_volume_fraction = 0.001",
                "at least 4 particles",
            ],
        ),
        (
            vec!["validate", "--set", "particle.diameter_mm=1000"],
            vec!["specimen.particles = 1012", "at least 4 must fit"],
        ),
        (
            vec![
                "marshall",
                "--set",
                "marshall.boundary=rigid_heads",
                "--set",
                "marshall.head_half_angle_deg=1e-300",
            ],
            vec!["only 0 particles", "a wider marshall.head_half_angle_deg"],
        ),
        (
            vec![
                "validate",
                "--set",
                "marshall.boundary=rigid_heads",
                "--set",
                "marshall.geometry=corotational",
            ],
            vec!["marshall.geometry = corotational"],
        ),
        (
            vec![
                "validate",
                "--set",
                "specimen.packing=polydisperse",
                "--set",
                "specimen.min_diameter_mm=0.1",
            ],
            vec![
                "specimen.min_diameter_mm = 0.1",
                "gradation.cutoff_mm = 1 mm",
            ],
        ),
        (
            vec!["validate", "--set", "specimen.mc_sweeps=100000000000"],
            vec!["specimen.mc_sweeps = 1e11", "[0, 1e5]"],
        ),
        (
            vec!["validate", "--set", "specimen.max_attempts=1000000000000"],
            vec!["specimen.max_attempts = 1e12", "[1, 1e7]"],
        ),
        (
            vec!["stiffness", "--set", "matrix.binder.terms[5].alpha=0.5"],
            vec!["terms[5]", "the list has 2 items"],
        ),
    ] {
        let r = rejects(&args, &words, None);
        assert!(
            !r.stderr.contains("[4, 0]") && !r.stderr.contains("= NaN"),
            "{args:?}: {}",
            r.stderr
        );
    }
    // Indexed keys set one item of a list.
    let v = run(&["validate", "--set", "matrix.binder.terms[0].alpha=0.5"]);
    assert_eq!(v.code, 0, "{}", v.stderr);
    assert!(v.stdout.contains("alpha: 0.5"), "{}", v.stdout);
    // validate checks what marshall would need (memory), and --seeds needs 2 for statistics.
    rejects(
        &["validate", "--set", "marshall.steps=1000000000"],
        &["marshall.steps", "would need at least"],
        None,
    );
    rejects(&["marshall", "--seeds", "1"], &["--seeds"], None);
}

/// `args` with the 200-particle specimen's settings (`common::small_failure_sets`).
fn small<'a>(args: &[&'a str], sets: &'a [String]) -> Vec<&'a str> {
    let mut v = args.to_vec();
    for s in sets {
        v.extend(["--set", s.as_str()]);
    }
    v
}

#[test]
fn its_errors_name_the_key_that_gave_the_value() {
    // The its command puts the strips, the rate and the test temperature
    // in place of marshall's keys: an error on them names the its key and
    // where it came from; a refusal found once the strips are in place is
    // located too.
    let sets = common::small_failure_sets(&[]);
    let d = tmpdir("its-keys");
    let out = d.to_str().unwrap();
    rejects(
        &small(
            &["its", "--set", "its.strip_width_mm=0.01", "--out", out],
            &sets,
        ),
        &[
            "its.strip_width_mm = 0.01",
            "(set by --set its.strip_width_mm)",
        ],
        Some(&d),
    );
    rejects(
        &small(
            &[
                "its",
                "--set",
                "marshall.geometry=corotational",
                "--out",
                out,
            ],
            &sets,
        ),
        &["marshall.geometry", "(set by --set marshall.geometry)"],
        Some(&d),
    );
    let file = std::env::temp_dir().join(format!("asphalt-dem-its-{}.yaml", std::process::id()));
    std::fs::write(
        &file,
        "failure:\n  law: brittle\nmarshall:\n  geometry: corotational\n",
    )
    .unwrap();
    rejects(
        &["its", "--scenario", file.to_str().unwrap(), "--out", out],
        &["marshall.geometry", "line 4)"],
        Some(&d),
    );
    let _ = std::fs::remove_file(&file);
}

#[test]
fn its_says_when_its_strength_is_a_lower_bound_and_records_what_it_ran() {
    // 25 °C with the relaxation form: the curve reaches
    // failure.max_displacement_mm before the force drops (measured
    // 2026-12-24: P = 0.2317 kN at 5.92 mm), so P is only the largest
    // force seen. The provenance keeps the scenario as given and what the
    // test put in place of its keys.
    let sets =
        common::small_failure_sets(&["readings.prony_form=relaxation", "its.temperature_c=25"]);
    let d = tmpdir("its-bound");
    let r = run(&small(&["its", "--out", d.to_str().unwrap()], &sets));
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("the ITS is a lower bound"),
        "{}",
        r.stdout
    );
    let read = |name: &str| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(d.join(name)).unwrap()).unwrap()
    };
    let its = &read("summary.json")["its"];
    assert_eq!(its["post_peak_drop"], false);
    let prov = read("its.provenance.json");
    assert_eq!(prov["its"]["temperature_c"], 25.0);
    assert_eq!(prov["its"]["strip_width_mm"], 12.7);
    assert_eq!(prov["as_run"]["marshall"]["boundary"], "strips");
    assert_eq!(prov["as_run"]["matrix_temperature_c"], 25.0);
    assert_eq!(prov["scenario"]["marshall"]["boundary"], "bands");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_ensemble_names_its_seeds() {
    let d = tmpdir("ens-seeds");
    let out = d.to_str().unwrap();
    // A member's error names its seed (the third, 2016, snaps back).
    let soft = common::small_failure_sets(&[
        "failure.law=linear_softening",
        "failure.fracture_energy_j_per_m2=12.5",
    ]);
    rejects(
        &small(&["marshall", "--seeds", "3", "--out", out], &soft),
        &[
            "specimen seed 2016 (member 3 of 3",
            "failure.fracture_energy_j_per_m2",
        ],
        Some(&d),
    );
    // Seeds past 2^64 − 1 are refused, not wrapped to 0, 1, ...
    let last = common::small_failure_sets(&["specimen.seed=18446744073709551615"]);
    rejects(
        &small(&["marshall", "--seeds", "3", "--out", out], &last),
        &[
            "specimen.seed",
            "[0, 18446744073709551613]",
            "must not wrap",
        ],
        Some(&d),
    );
    // Seed 0 reaches failure.max_displacement_mm before its force drops
    // (measured 2026-12-24: flow 8.72 mm): said, and flagged per member.
    let zero = common::small_failure_sets(&["specimen.seed=0"]);
    let r = run(&small(&["marshall", "--seeds", "2", "--out", out], &zero));
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("seeds: 2 (0 .. 1)"), "{}", r.stdout);
    assert!(
        r.stdout.contains("NOTE: seed(s) 0: NO drop"),
        "{}",
        r.stdout
    );
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("ensemble.json")).unwrap()).unwrap();
    let stability = v
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == "stability_kn")
        .unwrap();
    assert_eq!(stability["seeds"], serde_json::json!([0, 1]));
    assert_eq!(
        stability["post_peak_drop"],
        serde_json::json!([false, true])
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn errors_found_after_reading_say_where_the_value_came_from() {
    // A second new-user trial: the film check, the network's element count
    // and the packing's checks named their key but not where its value
    // came from, unlike the scenario's own range errors.
    let d = tmpdir("after-read");
    std::fs::create_dir_all(&d).unwrap();
    let f = d.join("film.yaml");
    std::fs::write(&f, "name: thick film\nfilm:\n  thickness_um: 700\n").unwrap();
    let out = d.join("out");
    for cmd in ["stiffness", "validate"] {
        rejects(
            &[cmd, "--scenario", f.to_str().unwrap()],
            &[
                "film.thickness_um = 700",
                "leaves no interface gap",
                "film.yaml line 3)",
            ],
            None,
        );
    }
    rejects(
        &[
            "marshall",
            "--set",
            "specimen.particles=200",
            "--out",
            out.to_str().unwrap(),
        ],
        &[
            "network.target_elements = 4812",
            "(the built-in canonical value)",
        ],
        Some(&out),
    );
    // A sieve curve must pass 100 % at its largest sieve (fractions typed
    // for percentages used to pass, renormalised without a word).
    rejects(
        &[
            "specimen",
            "--set",
            "gradation.passing_percent=[0.07,0.11,0.17,0.25,0.34,0.42,0.52,0.61,0.73,0.89,1.0]",
            "--out",
            out.to_str().unwrap(),
        ],
        &[
            "gradation.passing_percent[10] = 1",
            "100 % at the largest sieve",
            "(set by --set gradation.passing_percent)",
        ],
        Some(&out),
    );
    std::fs::remove_dir_all(&d).unwrap();
}
