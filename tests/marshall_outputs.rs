//! `asphalt-dem marshall` writes curve.csv, summary.json, curve.svg and
//! displacement.vtk, byte-identical across runs; a seed ensemble reports mean,
//! sd and 95 % interval; bad input exits 2 with the key named and nothing
//! written.
//!
//! Threads: faer is built without its `rayon` feature (no rayon in
//! Cargo.lock) and called with `Par::Seq` (src/solver/cholesky.rs); the only
//! threads are those of src/solver/par.rs: the iterative solver's fixed-chunk
//! products and sweeps, whose outputs do not depend on the thread count
//! (`tests/solver_iterative_agrees.rs::outputs_do_not_depend_on_the_thread_count`),
//! and the failure path's element passes above 4096 items, compared with
//! their sequential loops bit for bit by the unit tests of src/solver/par.rs;
//! `threads_only_in_the_fixed_chunk_module` keeps it so. Across CPUs the bytes differ in
//! the last bits of the forces (faer's run-time SIMD dispatch, docs/model.md
//! "Determinism"); on one machine they are identical, as tested here.
mod common;

use std::process::Command;

fn run(args: &[&str]) -> std::process::Output {
    Command::new(common::bin()).args(args).output().unwrap()
}

#[test]
fn marshall_outputs_are_complete_and_deterministic() {
    let base = std::env::temp_dir().join(format!("asphalt-dem-marshall-{}", std::process::id()));
    let names = ["curve.csv", "summary.json", "curve.svg", "displacement.vtk"];
    let mut all = Vec::new();
    for k in 0..2 {
        let d = base.join(format!("r{k}"));
        let o = run(&["marshall", "--out", d.to_str().unwrap()]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        all.push(
            names
                .iter()
                .map(|n| std::fs::read(d.join(n)).unwrap())
                .collect::<Vec<_>>(),
        );
    }
    assert_eq!(all[0], all[1]);
    let csv = String::from_utf8(all[0][0].clone()).unwrap();
    assert!(csv.starts_with("t_s,displacement_mm,force_kn"));
    assert_eq!(csv.lines().count(), 1 + 191);
    let s: serde_json::Value = serde_json::from_slice(&all[0][1]).unwrap();
    assert!((s["force_at_3_8mm_kn"].as_f64().unwrap() - 10.99).abs() < 0.005);
    let svg = String::from_utf8(all[0][2].clone()).unwrap();
    assert!(
        svg.contains("displacement (mm)")
            && svg.contains("force (kN)")
            && svg.contains("physical test")
    );
    let vtk = String::from_utf8(all[0][3].clone()).unwrap();
    assert!(vtk.contains("VECTORS displacement double"));
    std::fs::remove_dir_all(&base).unwrap();
}

#[test]
fn seed_ensemble_reports_statistics() {
    let d = std::env::temp_dir().join(format!("asphalt-dem-ens-{}", std::process::id()));
    let o = run(&["marshall", "--seeds", "3", "--out", d.to_str().unwrap()]);
    assert!(o.status.success());
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("ensemble.json")).unwrap()).unwrap();
    let f = &v[0];
    assert_eq!(f["name"], "force_at_3_8mm_kn");
    assert_eq!(f["values"].as_array().unwrap().len(), 3);
    assert!(f["ci95_low"].as_f64().unwrap() < f["mean"].as_f64().unwrap());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_marshall_input() {
    for (set, needle) in [
        ("marshall.band_mm=0.001", "no nodes under the"),
        ("marshall.rate_mm_per_min=0", "marshall.rate_mm_per_min"),
        (
            "marshall.max_displacement_mm=60",
            "cannot pass the specimen's centre",
        ),
        (
            "marshall.boundary=glued_plates",
            "unknown variant `glued_plates`",
        ),
        (
            "marshall.boundary=rigid_heads marshall.seat_contacts=1",
            "marshall.seat_contacts",
        ),
        (
            "marshall.boundary=rigid_heads marshall.head_half_angle_deg=0",
            "marshall.head_half_angle_deg",
        ),
        (
            "marshall.boundary=rigid_heads marshall.head_radius_mm=40",
            "marshall.head_radius_mm",
        ),
        (
            "marshall.boundary=rigid_heads marshall.seat_contacts=500",
            "only",
        ),
        (
            "marshall.boundary=rigid_heads marshall.geometry=corotational",
            "marshall.geometry",
        ),
        ("marshall.steps=0", "marshall.steps"),
    ] {
        let d = std::env::temp_dir().join(format!(
            "asphalt-dem-mbad-{}-{}",
            std::process::id(),
            set.len()
        ));
        let mut args = vec!["marshall"];
        for kv in set.split(' ') {
            args.extend(["--set", kv]);
        }
        args.extend(["--out", d.to_str().unwrap()]);
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{set}: {err}");
        assert!(err.contains(needle), "{set}: {err}");
        assert!(!d.exists());
    }
}

/// No parallelism can enter unnoticed: should rayon (faer's `rayon` feature)
/// or a thread appear outside src/solver/par.rs (whose thread-count half is
/// in tests/solver_iterative_agrees.rs), the determinism tests need one.
#[test]
fn threads_only_in_the_fixed_chunk_module() {
    let lock = std::fs::read_to_string(common::root().join("Cargo.lock")).unwrap();
    assert!(
        !lock.contains("name = \"rayon\""),
        "rayon is in Cargo.lock: test the outputs at several thread counts"
    );
    let mut stack = vec![common::root().join("src")];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") && !p.ends_with("solver/par.rs") {
                let text = std::fs::read_to_string(&p).unwrap();
                for needle in ["thread::spawn", "thread::scope", "rayon::", "Par::rayon"] {
                    assert!(
                        !text.contains(needle),
                        "{} uses {needle}: test the outputs at several thread counts",
                        p.display()
                    );
                }
            }
        }
    }
}
