//! Cross-check with LAMMPS (Debian's `lammps`, "29 Sep 2021 - Update 2"):
//! the same network and load case (upper head −1e-5 m, lower head held),
//! solved by LAMMPS' energy minimisation (hftn, force tolerance) and by our
//! co-rotational Newton solve. Requirements: relative agreement ≤ 1e-6 in the
//! upper-head force and in the node displacements, LAMMPS converged on its
//! force tolerance; the same deck under `mpirun -np 2` agrees with the serial
//! run to 1e-9. Cases: the default Marshall specimen (1012 nodes, 4812
//! elements), an FCC nearest-neighbour lattice (3 × 3 × 3 cells), and the
//! graded preset at a 5.6 mm cut-off (extension, issue 13).
//!
//! When `lmp` is missing the tests say so and pass, unless REQUIRE_ENGINES=1
//! (set by .ci/run), where a missing engine fails.
mod common;

use asphalt_dem::crosscheck::{self, compare, default_case, ours, run_lammps};
use asphalt_dem::scenario::Scenario;
use std::time::Duration;

fn dir(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("asphalt-dem-lammps-{name}-{}", std::process::id()))
}

#[test]
fn lammps_agrees_on_the_default_specimen_and_under_mpi() {
    if !common::engine_available("lmp", "lammps") {
        return;
    }
    let case = default_case(&Scenario::canonical()).unwrap();
    let o = ours(&case).unwrap();
    let d = dir("default");
    let r1 = run_lammps(&case, &d, 1, Duration::from_secs(600)).unwrap();
    let c = compare(
        "lammps",
        "default",
        &case,
        &o,
        &r1,
        crosscheck::LAMMPS_TOL,
        &d,
    );
    eprintln!(
        "default specimen: ours {} N, lammps {} N, rel F {:e}, rel u {:e}",
        c.ours_force, c.engine_force, c.rel_force, c.rel_displacement
    );
    assert!(c.converged, "LAMMPS did not stop on its force tolerance");
    assert!(c.pass, "{c:?}");
    assert!(
        ((r1.force_top + r1.force_bottom) / r1.force_top).abs() < 1e-9,
        "heads out of balance"
    );
    if crosscheck::which("mpirun").is_some() {
        let r2 = run_lammps(&case, &d, 2, Duration::from_secs(600)).unwrap();
        let rel = ((r2.force_top - r1.force_top) / r1.force_top).abs();
        eprintln!("mpirun -np 2 vs serial: rel {rel:e}");
        assert!(rel <= 1e-9, "MPI run differs by {rel:e}");
    } else if std::env::var("REQUIRE_ENGINES").as_deref() == Ok("1") {
        panic!("REQUIRE_ENGINES=1 but mpirun is not installed");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn lammps_agrees_on_an_fcc_lattice() {
    if !common::engine_available("lmp", "lammps") {
        return;
    }
    let case = crosscheck::standard_fcc();
    let o = ours(&case).unwrap();
    let d = dir("fcc");
    let r = run_lammps(&case, &d, 1, Duration::from_secs(600)).unwrap();
    let c = compare("lammps", "fcc", &case, &o, &r, crosscheck::LAMMPS_TOL, &d);
    eprintln!(
        "fcc: ours {} N, lammps {} N, rel F {:e}, rel u {:e}",
        c.ours_force, c.engine_force, c.rel_force, c.rel_displacement
    );
    assert!(c.pass, "{c:?}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn missing_engine_is_a_clear_error() {
    assert!(crosscheck::which("lmp-definitely-not-installed").is_none());
    let e = crosscheck::CrossError::Missing {
        engine: "lammps",
        program: "lmp".into(),
    };
    let m = e.to_string();
    assert!(m.contains("lammps") && m.contains("apt-get install"), "{m}");
}

/// The CLI's `crosscheck --json`: standard output is the rows' JSON alone
/// (what docs/crosscheck.json is made from: `… --json > docs/crosscheck.json`,
/// which the report reads), and the same rows are written to --out with the
/// provenance, which records the mode's options.
#[test]
fn the_cli_prints_json_alone_and_writes_its_rows_with_the_provenance() {
    if !common::engine_available("lmp", "lammps") {
        return;
    }
    let d = dir("cli-json");
    let _ = std::fs::remove_dir_all(&d);
    let mut args: Vec<String> = ["crosscheck", "--engine", "lammps", "--json", "--out"]
        .map(str::to_owned)
        .to_vec();
    args.push(d.to_str().unwrap().to_owned());
    for s in [
        "specimen.particles=200",
        "specimen.diameter_mm=50",
        "specimen.height_mm=30",
        "network.target_elements=950",
    ] {
        args.extend(["--set".to_owned(), s.to_owned()]);
    }
    let (code, out, err) = common::run_cli(&args);
    assert_eq!(code, 0, "{err}");
    let printed: Vec<crosscheck::Comparison> =
        serde_json::from_str(&out).unwrap_or_else(|e| panic!("stdout is not the rows: {e}: {out}"));
    assert_eq!(printed.len(), 3, "three cases, serial");
    assert!(printed.iter().all(|r| r.pass));
    let written: Vec<crosscheck::Comparison> =
        serde_json::from_slice(&std::fs::read(d.join("crosscheck.json")).unwrap()).unwrap();
    assert_eq!(written, printed);
    let prov: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("crosscheck.provenance.json")).unwrap())
            .unwrap();
    assert_eq!(prov["crosscheck"]["engine"], "lammps", "{prov}");
    // The same five options in every mode.
    for key in ["engine", "mpi", "points", "u_mm", "failure"] {
        assert!(prov["crosscheck"].get(key).is_some(), "{key}: {prov}");
    }
    assert!(
        err.contains("wrote"),
        "the written files are listed on stderr: {err}"
    );
    // The engines' folders follow the set (crosscheck::stage): a folder of
    // an engine this run does not use and an earlier failed run's evidence
    // go when the next run commits; the rows' logs are where they say.
    let stale = d.join("yade-case0");
    asphalt_dem::io::write_set(
        &stale,
        "crosscheck-yade",
        &[("run.py".into(), b"old".to_vec())],
    )
    .unwrap();
    asphalt_dem::io::write_set(
        &d.join("crosscheck.failed/lammps-case0"),
        "crosscheck-lammps",
        &[("in.network".into(), b"old".to_vec())],
    )
    .unwrap();
    let (code, _, err) = common::run_cli(&args);
    assert_eq!(code, 0, "{err}");
    assert!(
        !stale.exists(),
        "another engine's folder of the old run stays"
    );
    assert!(!d.join("crosscheck.failed").exists());
    let rows: Vec<crosscheck::Comparison> =
        serde_json::from_slice(&std::fs::read(d.join("crosscheck.json")).unwrap()).unwrap();
    for r in &rows {
        assert!(std::path::Path::new(&r.log).is_file(), "{}", r.log);
    }
    let names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(
        !names.iter().any(|n| n.contains(".engines-")),
        "a staging folder is left: {names:?}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn lammps_and_ours_reproduce_columns_in_series() {
    // Simple cubic lattice 4 × 4 columns, 6 layers: F = 16 k u / 5 exactly.
    let (case, exact) = crosscheck::standard_columns();
    let o = ours(&case).unwrap();
    assert!(
        ((o.0 - exact) / exact).abs() < 1e-10,
        "ours {} vs {exact}",
        o.0
    );
    if !common::engine_available("lmp", "lammps") {
        return;
    }
    let d = dir("cubic");
    let r = run_lammps(&case, &d, 1, Duration::from_secs(600)).unwrap();
    eprintln!(
        "columns: exact {exact} N, ours {} N, lammps {} N",
        o.0, r.force_top
    );
    assert!(r.converged);
    assert!(((r.force_top - exact) / exact).abs() < crosscheck::LAMMPS_TOL);
    std::fs::remove_dir_all(&d).unwrap();
}

/// A graded specimen (extension, issue 13: weighted Delaunay, unequal-radius
/// elements, the deck carrying each particle's diameter): the preset with a
/// 5.6 mm cut-off (487 particles). The 1 mm preset itself (21 684 particles)
/// takes LAMMPS minutes: `cargo bench --bench crosscheck -- --graded`.
#[test]
fn lammps_agrees_on_a_graded_specimen() {
    if !common::engine_available("lmp", "lammps") {
        return;
    }
    let preset = common::root().join("scenarios/graded-ac16.yaml");
    let (name, sets) = ("graded-5.6mm", vec!["gradation.cutoff_mm=5.6".to_owned()]);
    let sc = Scenario::load(Some(&preset), &sets).unwrap();
    let case = default_case(&sc).unwrap();
    let t0 = std::time::Instant::now();
    let o = ours(&case).unwrap();
    let t_ours = t0.elapsed().as_secs_f64();
    let d = dir(name);
    let t0 = std::time::Instant::now();
    let r = run_lammps(&case, &d, 1, Duration::from_secs(1800)).unwrap();
    let t_lammps = t0.elapsed().as_secs_f64();
    let c = compare("lammps", name, &case, &o, &r, crosscheck::LAMMPS_TOL, &d);
    eprintln!(
        "{name}: {} nodes, {} elements: ours {} N ({t_ours:.1} s), lammps {} N ({t_lammps:.1} s), rel F {:e}, rel u {:e}",
        case.network.nodes.len(),
        case.network.elements.len(),
        c.ours_force,
        c.engine_force,
        c.rel_force,
        c.rel_displacement
    );
    assert!(c.converged, "LAMMPS did not stop on its force tolerance");
    assert!(c.pass, "{c:?}");
    let data = std::fs::read_to_string(d.join("network.data")).unwrap();
    assert!(
        data.contains("Atoms # hybrid"),
        "the deck carries the diameters"
    );
    std::fs::remove_dir_all(&d).unwrap();
}
