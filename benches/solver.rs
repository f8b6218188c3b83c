//! Bench (not a test): the linear solvers on the Marshall `bands` system of
//! the scaled specimen — direct (faer Cholesky, up to `DIRECT_MAX` unknowns)
//! against conjugate gradients with smoothed aggregation — setup and solve
//! seconds, iterations, residual, agreement, hierarchy; and the rigidity
//! check (direct or spectral, as `solver.kind: auto` picks; skipped with
//! `SKIP_RIGIDITY=1`). The network is built without its rigidity check
//! (timed separately here). Run: `cargo bench --bench solver -- N [N …]`.

mod common;

use asphalt_dem::network::rigidity;
use asphalt_dem::solver::amg::{self, rigid_body_modes};
use asphalt_dem::solver::sparse::{Csr, norm};
use asphalt_dem::solver::{SpdSolver, pcg};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let sizes: Vec<usize> = args[1..]
        .iter()
        .filter(|a| !a.starts_with("--"))
        .filter_map(|a| a.parse().ok())
        .collect();
    let direct_max = std::env::var("DIRECT_MAX")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100_000usize);
    let skip_rigidity = std::env::var("SKIP_RIGIDITY").is_ok_and(|v| v == "1");
    for n in sizes {
        let sc = common::scaled(n);
        let (sp, els, [t_pack, t_del, t_sel], _) = common::specimen_and_elements(&sc);
        println!(
            "n={n} packing {t_pack:.2}s delaunay+selection {:.2}s elements={}",
            t_del + t_sel,
            els.len()
        );
        if !skip_rigidity {
            let t0 = Instant::now();
            let rig = rigidity::check(&sp.centres, &els).expect("rigid");
            println!(
                "  rigidity {:.2}s ratio {:.3e} iterations {:?} residual {:?}",
                t0.elapsed().as_secs_f64(),
                rig.lambda_min_ratio,
                rig.iterations,
                rig.eigen_residual_ratio
            );
        }
        let (dofs, lower, b, _) = common::bands_system(&sc, &sp.centres, &els);
        let t0 = Instant::now();
        let a0 = Csr::from_lower(dofs.n_free, &lower);
        let t_csr = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let nn = rigid_body_modes(&dofs.eq, dofs.n_free, &sp.centres);
        let (perm, _, hierarchy) = amg::ordered(a0, &nn).expect("amg");
        let t_setup = t0.elapsed().as_secs_f64();
        let a = hierarchy.fine();
        let pb = perm.forward(&b);
        let t0 = Instant::now();
        let sol = pcg::solve(a, &|r| hierarchy.apply(r), &pb, None, 1e-10, 500).expect("pcg");
        let t_solve = t0.elapsed().as_secs_f64();
        println!(
            "  unknowns={} nnz={} levels={:?} oc={:.2} csr {t_csr:.3}s setup (order + hierarchy) {t_setup:.3}s solve {t_solve:.3}s it={} res={:.2e} rss={:.0}MiB",
            dofs.n_free,
            a.nnz(),
            hierarchy.sizes(),
            hierarchy.operator_complexity(),
            sol.iterations,
            sol.residual,
            common::peak_rss_mib()
        );
        let t0 = Instant::now();
        let mut y = vec![0.0; dofs.n_free];
        for _ in 0..10 {
            a.mul_vec(&pb, &mut y);
        }
        let t_mv = t0.elapsed().as_secs_f64() / 10.0;
        let t0 = Instant::now();
        for _ in 0..5 {
            y = hierarchy.apply(&pb);
        }
        let t_vc = t0.elapsed().as_secs_f64() / 5.0;
        println!(
            "  spmv {t_mv:.4}s  v-cycle {t_vc:.4}s ({:.1} spmv)",
            t_vc / t_mv
        );
        if dofs.n_free <= direct_max {
            let t0 = Instant::now();
            let s = SpdSolver::new(dofs.n_free, &lower).expect("chol");
            let t_f = t0.elapsed().as_secs_f64();
            let t0 = Instant::now();
            let x = s.solve(&b);
            let t_s = t0.elapsed().as_secs_f64();
            let xi = perm.backward(&sol.x);
            let d: Vec<f64> = x.iter().zip(&xi).map(|(a, b)| a - b).collect();
            println!(
                "  direct factor {t_f:.3}s solve {t_s:.3}s |x_it - x_dir|/|x_dir| = {:.2e}",
                norm(&d) / norm(&x)
            );
        }
    }
}
