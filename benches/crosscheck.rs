//! Bench (not a test): our co-rotational solve against LAMMPS and YADE on the
//! same load case (upper head −1e-5 m) for the default specimen and scaled
//! 10^4- and 10^5-node specimens (10^5 when `CROSSCHECK_BENCH_1E5=1`); ours
//! with the direct solve (up to 10^4 nodes; about a minute there) and with the
//! iterative one (PCG + smoothed aggregation); prints wall times, the forces'
//! relative difference and LAMMPS' time over ours (iterative), all measured
//! in the same run. Needs `lmp` and `yade`. Run: `cargo bench --bench crosscheck`.
//! `-- --curve [--write]`: instead, the whole loading curve to 3.8 mm in
//! both engines (three element laws); `--write` stores docs/crosscheck-curve.json.
//! `-- --mpi`: instead, LAMMPS under `mpirun -np 1` and `-np 2` at 10^4
//! nodes (10^5 with `CROSSCHECK_BENCH_1E5=1`) against ours.
//! `-- --heads [--write]`: instead, frictionless rigid heads against both
//! engines (issue 15 item 4, src/crosscheck/heads.rs); `--write` stores
//! docs/crosscheck-heads.json.
//! `-- --graded`: instead, the graded preset (`scenarios/graded-ac16.yaml`,
//! 1 mm cut-off, extension of issue 13) against LAMMPS, with its agreement.

mod common;

use asphalt_dem::crosscheck::{default_case, ours_with, run_lammps, run_yade};
use asphalt_dem::solver::{SolverConfig, SolverKind};
use std::time::Duration;

/// The 1 mm graded preset against LAMMPS (minutes of LAMMPS' time).
fn graded() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/graded-ac16.yaml");
    let sc = asphalt_dem::scenario::Scenario::load(Some(&path), &[]).expect("preset");
    let case = default_case(&sc).expect("case");
    let (f_ours, u_ours, t_ours) = ours_with(&case, &sc.solver).expect("ours");
    let dir = std::env::temp_dir().join("asphalt-dem-bench-cc-graded");
    let l = run_lammps(&case, &dir, 1, Duration::from_secs(3600)).expect("lammps");
    let c = asphalt_dem::crosscheck::compare(
        "lammps",
        "graded-1mm",
        &case,
        &(f_ours, u_ours, t_ours),
        &l,
        asphalt_dem::crosscheck::LAMMPS_TOL,
        &dir,
    );
    println!(
        "| case | nodes | elements | ours s | LAMMPS s | ours F N | LAMMPS F N | rel F | rel u | converged | pass |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    println!(
        "| graded-ac16 1 mm | {} | {} | {t_ours:.2} | {:.1} | {:.15e} | {:.15e} | {:.1e} | {:.1e} | {} | {} |",
        case.network.nodes.len(),
        case.network.elements.len(),
        l.seconds,
        c.ours_force,
        c.engine_force,
        c.rel_force,
        c.rel_displacement,
        c.converged,
        c.pass
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// LAMMPS under `mpirun -np 1` and `-np 2` at 10^4 (and 10^5 with
/// `CROSSCHECK_BENCH_1E5=1`) nodes against ours (issue 15, item 5).
fn mpi() {
    println!(
        "| nodes | elements | ours s | LAMMPS np=1 s | LAMMPS np=2 s | np=1 / ours | np=2 / ours | rel F ours vs np=1 | rel F np=1 vs np=2 |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut sizes = vec![10_000usize];
    if std::env::var("CROSSCHECK_BENCH_1E5").is_ok_and(|v| v == "1") {
        sizes.push(100_000);
    }
    for n in sizes {
        let sc = common::scaled(n);
        let case = default_case(&sc).expect("case");
        let (f_ours, _, t_ours) = ours_with(&case, &sc.solver).expect("ours");
        let dir = std::env::temp_dir().join(format!("asphalt-dem-bench-mpi-{n}"));
        let l1 = run_lammps(&case, &dir, 1, Duration::from_secs(3600)).expect("lammps np1");
        let l2 = run_lammps(&case, &dir, 2, Duration::from_secs(3600)).expect("lammps np2");
        println!(
            "| {n} | {} | {t_ours:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.1e} | {:.1e} |",
            case.network.elements.len(),
            l1.seconds,
            l2.seconds,
            l1.seconds / t_ours,
            l2.seconds / t_ours,
            ((f_ours - l1.force_top) / l1.force_top).abs(),
            ((l2.force_top - l1.force_top) / l1.force_top).abs()
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// The whole loading curve (issue 15): the paper's specimen in 10
/// increments to 3.8 mm — rate-independent elements, the gap-dependent
/// secant curve with a 50 µm film, the hereditary curve — in LAMMPS (np 1
/// and 2) and YADE; `--write` stores the rows in docs/crosscheck-curve.json
/// (the report's curve section).
fn curve(write: bool) {
    use asphalt_dem::crosscheck::{
        LAMMPS_CURVE_TOL, YADE_CURVE_TOL, compare_curve, curve_check, run_lammps_curve,
        run_yade_curve,
    };
    let cases: [(&str, &[&str]); 3] = [
        (
            "rate-independent (table2, secant)",
            &["marshall.modulus=table2", "marshall.formulation=secant"],
        ),
        (
            "gap-dependent secant, 50 um film",
            &[
                "network.stiffness=gap_dependent",
                "film.thickness_um=50",
                "marshall.formulation=secant",
            ],
        ),
        (
            "hereditary (canonical modulus)",
            &["marshall.formulation=hereditary"],
        ),
    ];
    println!(
        "| case | engine | increments | u mm | worst rel F | rel u (last) | converged | required | pass | engine s | ours s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let mut rows = Vec::new();
    for (name, sets) in cases {
        let sets: Vec<String> = sets.iter().map(|s| (*s).to_owned()).collect();
        let sc = asphalt_dem::scenario::Scenario::from_yaml("bench", "", &sets).expect("scenario");
        let cc = curve_check(&sc, 10, 3.8).expect("ours");
        let dir = std::env::temp_dir().join("asphalt-dem-bench-curve");
        let mut runs = Vec::new();
        for np in [1usize, 2] {
            let t0 = std::time::Instant::now();
            let e = run_lammps_curve(
                &cc,
                &dir.join(format!("lammps{np}")),
                np,
                Duration::from_secs(3600),
            )
            .expect("lammps");
            runs.push((
                compare_curve(&format!("lammps np={np}"), name, &cc, &e, LAMMPS_CURVE_TOL),
                t0.elapsed().as_secs_f64(),
            ));
        }
        let t0 = std::time::Instant::now();
        let e = run_yade_curve(&cc, &dir.join("yade"), Duration::from_secs(3600)).expect("yade");
        runs.push((
            compare_curve("yade", name, &cc, &e, YADE_CURVE_TOL),
            t0.elapsed().as_secs_f64(),
        ));
        for (c, t) in runs {
            println!(
                "| {name} | {} {} | {} | {} | {:.2e} | {:.2e} | {} | {:e} | {} | {t:.1} | {:.2} |",
                c.engine,
                c.version,
                c.points,
                c.u_mm,
                c.worst_rel_force,
                c.rel_displacement,
                c.converged,
                c.tolerance,
                c.pass,
                cc.seconds
            );
            rows.push(c);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
    if write {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/crosscheck-curve.json");
        std::fs::write(&path, serde_json::to_string_pretty(&rows).expect("json")).expect("write");
        println!("wrote {}", path.display());
    }
}

/// Frictionless rigid heads in both engines, three wall stiffnesses each.
fn heads(write: bool) {
    use asphalt_dem::crosscheck::heads::{self, heads_check, heads_rows_text, run_heads};
    let sets: Vec<String> = heads::SPECIMEN.iter().map(|s| (*s).to_owned()).collect();
    let sc = asphalt_dem::scenario::Scenario::from_yaml("bench", "", &sets).expect("scenario");
    let dir = std::env::temp_dir().join("asphalt-dem-bench-heads");
    let mut rows = Vec::new();
    for (engine, increments) in [
        ("lammps", &heads::INCREMENTS_MM[..]),
        ("yade", &heads::YADE_INCREMENTS_MM[..]),
    ] {
        let hc = heads_check(&sc, increments, heads::STEP_MM).expect("ours");
        println!(
            "specimen: {} particles, {} elements; ours {:.3} s",
            hc.deck.case.network.nodes.len(),
            hc.deck.case.network.elements.len(),
            hc.seconds
        );
        let c = run_heads(engine, &hc, &dir, Duration::from_secs(7200)).expect("engine");
        println!("{}engine wall time {:.1} s", heads_rows_text(&c), c.seconds);
        rows.push(c);
    }
    let _ = std::fs::remove_dir_all(&dir);
    if write {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/crosscheck-heads.json");
        std::fs::write(&path, serde_json::to_string_pretty(&rows).expect("json")).expect("write");
        println!("wrote {}", path.display());
    }
}

fn main() {
    if std::env::args().any(|a| a == "--heads") {
        heads(std::env::args().any(|a| a == "--write"));
        return;
    }
    if std::env::args().any(|a| a == "--curve") {
        curve(std::env::args().any(|a| a == "--write"));
        return;
    }
    if std::env::args().any(|a| a == "--graded") {
        graded();
        return;
    }
    if std::env::args().any(|a| a == "--mpi") {
        mpi();
        return;
    }
    println!(
        "| nodes | elements | ours direct s | ours iterative s | LAMMPS s | YADE s | LAMMPS / ours (iterative) | YADE / ours | |F_ours − F_LAMMPS|/F |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut sizes = vec![1012usize, 10_000];
    if std::env::var("CROSSCHECK_BENCH_1E5").is_ok_and(|v| v == "1") {
        sizes.push(100_000);
    }
    let cfg = |kind| SolverConfig {
        kind,
        ..SolverConfig::default()
    };
    for n in sizes {
        let sc = common::scaled(n);
        let case = default_case(&sc).expect("case");
        let t_direct = if n <= 10_000 {
            Some(ours_with(&case, &cfg(SolverKind::Direct)).expect("ours").2)
        } else {
            None
        };
        let (f_ours, _, t_ours) = ours_with(&case, &cfg(SolverKind::Iterative)).expect("ours");
        let dir = std::env::temp_dir().join(format!("asphalt-dem-bench-cc-{n}"));
        let l =
            run_lammps(&case, &dir.join("lammps"), 1, Duration::from_secs(1800)).expect("lammps");
        // YADE's damped relaxation to 1e-9 unbalanced force is slow beyond 10^3
        // nodes; CROSSCHECK_BENCH_YADE_MAX_NODES (default 2000) bounds where it runs.
        let ymax: usize = std::env::var("CROSSCHECK_BENCH_YADE_MAX_NODES")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(2000);
        let y = if n <= ymax {
            Some(run_yade(&case, &dir.join("yade"), Duration::from_secs(1800)).expect("yade"))
        } else {
            None
        };
        println!(
            "| {n} | {} | {} | {t_ours:.3} | {:.3} | {} | {:.2} | {} | {:.1e} |",
            case.network.elements.len(),
            t_direct.map_or_else(|| "not run".into(), |t| format!("{t:.3}")),
            l.seconds,
            y.as_ref()
                .map(|y| format!("{:.3}", y.seconds))
                .unwrap_or_else(|| "not run".into()),
            l.seconds / t_ours,
            y.as_ref()
                .map(|y| format!("{:.1}", y.seconds / t_ours))
                .unwrap_or_else(|| "—".into()),
            ((f_ours - l.force_top) / l.force_top).abs()
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
