//! Bad input through the command line: each gives a message naming the key
//! and the allowed range, exit code 2, and no output file.
mod common;

use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(common::bin()).args(args).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("asphalt-dem-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn bad_values_exit_2_naming_key_and_range() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "particle.youngs_modulus_pa=-3e10",
            "particle.youngs_modulus_pa",
            "[1, 1e13]",
        ),
        (
            "film.youngs_modulus_pa=0",
            "film.youngs_modulus_pa",
            "[1, 1e13]",
        ),
        (
            "interface.youngs_modulus_pa=-1",
            "interface.youngs_modulus_pa",
            "[1, 1e13]",
        ),
        (
            "particle.poisson_ratio=0.5",
            "particle.poisson_ratio",
            "(-1, 0.5)",
        ),
        (
            "matrix.poisson_ratio=-1",
            "matrix.poisson_ratio",
            "(-1, 0.5)",
        ),
        (
            "film.thickness_um=700",
            "film.thickness_um",
            "allowed range is [0, 668",
        ),
        (
            "particle.diameter_mm=0",
            "particle.diameter_mm",
            "[0.001, 1000] mm",
        ),
        (
            "particle.diameter_mm=-7",
            "particle.diameter_mm",
            "[0.001, 1000] mm",
        ),
        ("film.bogus=1", "unknown field `bogus`", "expected one of"),
        (
            "readings.prefactor=three_pi",
            "unknown variant `three_pi`",
            "expected one of",
        ),
        (
            "matrix.particle_volume_fraction=1.2",
            "matrix.particle_volume_fraction",
            "(0, 1)",
        ),
        (
            "gradation.passing_percent=[1,2,3]",
            "gradation.passing_percent (length)",
            "same length",
        ),
    ];
    for (set, key, range) in cases {
        for cmd in ["stiffness", "calibrate"] {
            let (code, out, err) = run(&[cmd, "--set", set]);
            assert_eq!(code, 2, "{cmd} --set {set}: exit {code}, stderr {err}");
            assert!(
                err.contains(key) && err.contains(range),
                "{cmd} --set {set}: {err}"
            );
            assert!(out.is_empty(), "{cmd} --set {set} printed {out}");
        }
    }
}

#[test]
fn bad_input_writes_no_output() {
    let d = tmpdir("bad");
    let (code, _, err) = run(&[
        "sweep",
        "--set",
        "film.youngs_modulus_pa=-4",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(!d.exists(), "output directory was created");
}

#[test]
fn malformed_yaml_and_missing_file() {
    let d = tmpdir("yaml");
    std::fs::create_dir_all(&d).unwrap();
    let f = d.join("bad.yaml");
    std::fs::write(&f, "name: [unclosed\n").unwrap();
    let (code, _, err) = run(&["stiffness", "--scenario", f.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("bad.yaml"), "{err}");
    let (code, _, err) = run(&[
        "stiffness",
        "--scenario",
        d.join("missing.yaml").to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read scenario file"), "{err}");
    let (code, _, err) = run(&["stiffness", "--set", "novalue"]);
    assert_eq!(code, 2);
    assert!(err.contains("expected KEY=VALUE"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}
