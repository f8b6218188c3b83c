//! Bench (not a test): our co-rotational solve against LAMMPS and YADE on the
//! same load case (upper head −1e-5 m) for the default specimen and scaled
//! 10^4- and 10^5-node specimens (10^5 when `CROSSCHECK_BENCH_1E5=1`); ours
//! with the direct solve (up to 10^4 nodes; about a minute there) and with the
//! iterative one (PCG + smoothed aggregation); prints wall times, the forces'
//! relative difference and LAMMPS' time over ours (iterative), all measured
//! in the same run. Needs `lmp` and `yade`. Run: `cargo bench --bench crosscheck`.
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

fn main() {
    if std::env::args().any(|a| a == "--graded") {
        graded();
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
