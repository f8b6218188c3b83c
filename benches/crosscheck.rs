//! Bench (not a test): our co-rotational solve against LAMMPS and YADE on the
//! same load case (upper head −1e-5 m) for the default specimen and a scaled
//! 10^4-node specimen; prints wall times and ratios. Needs `lmp` and `yade`.
//! Run: `cargo bench --bench crosscheck`.

mod common;

use asphalt_dem::crosscheck::{default_case, ours, run_lammps, run_yade};
use std::time::Duration;

fn main() {
    println!(
        "| nodes | elements | asphalt-dem s | LAMMPS s | YADE s | LAMMPS / ours | YADE / ours |"
    );
    println!("|---|---|---|---|---|---|---|");
    for n in [1012usize, 10_000] {
        let sc = common::scaled(n);
        let case = default_case(&sc).expect("case");
        let (_, _, t_ours) = ours(&case).expect("ours");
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
            "| {n} | {} | {t_ours:.3} | {:.3} | {} | {:.1} | {} |",
            case.network.elements.len(),
            l.seconds,
            y.as_ref()
                .map(|y| format!("{:.3}", y.seconds))
                .unwrap_or_else(|| "not run".into()),
            l.seconds / t_ours,
            y.as_ref()
                .map(|y| format!("{:.1}", y.seconds / t_ours))
                .unwrap_or_else(|| "—".into())
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
