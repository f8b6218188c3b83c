//! Bench (not a test): the linear solvers on the Marshall `bands` system of
//! the scaled specimen — direct (faer Cholesky) against conjugate gradients
//! with smoothed aggregation — setup and solve seconds, iterations, residual,
//! agreement, hierarchy. Run: `cargo bench --bench solver -- N [N …]`.

mod common;

use asphalt_dem::marshall::loading;
use asphalt_dem::solver::amg::{Amg, rigid_body_modes};
use asphalt_dem::solver::sparse::{Csr, norm};
use asphalt_dem::solver::{Dofs, SpdSolver, assemble, pcg};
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
        .unwrap_or(200_000usize);
    for n in sizes {
        let sc = common::scaled(n);
        let t0 = Instant::now();
        let (_, built) = asphalt_dem::pipeline::specimen_and_network(&sc).expect("network");
        let t_net = t0.elapsed().as_secs_f64();
        let net = &built.network;
        let radius = 0.5e-3 * sc.specimen.diameter_mm;
        let band = sc.marshall.band_mm;
        let hd = loading::heads(&net.nodes, radius, band * 1e-3, band).expect("heads");
        let mut fixed = vec![false; 3 * net.nodes.len()];
        for &i in hd.top.iter().chain(&hd.bottom) {
            for a in 0..3 {
                fixed[3 * i as usize + a] = true;
            }
        }
        let dofs = Dofs::new(&fixed);
        let (lower, coupling) = assemble(&net.elements, &dofs);
        let top: std::collections::HashSet<usize> =
            hd.top.iter().map(|&i| 3 * i as usize + 2).collect();
        let mut b = vec![0.0; dofs.n_free];
        for &(q, d, v) in &coupling {
            if top.contains(&d) {
                b[q] += v;
            }
        }
        let t0 = Instant::now();
        let a = Csr::from_lower(dofs.n_free, &lower);
        let nn = rigid_body_modes(&dofs.eq, dofs.n_free, &net.nodes);
        let amg = Amg::new(a.clone(), &nn).expect("amg");
        let t_setup = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let sol = pcg::solve(&a, &|r| amg.apply(r), &b, None, 1e-10, 500).expect("pcg");
        let t_solve = t0.elapsed().as_secs_f64();
        println!(
            "n={n} net {t_net:.2}s unknowns={} nnz={} levels={:?} oc={:.2} setup {t_setup:.3}s solve {t_solve:.3}s it={} res={:.2e} rss={:.0}MiB",
            dofs.n_free,
            a.nnz(),
            amg.sizes(),
            amg.operator_complexity(),
            sol.iterations,
            sol.residual,
            common::peak_rss_mib()
        );
        let t0 = Instant::now();
        let mut y = vec![0.0; dofs.n_free];
        for _ in 0..10 {
            a.mul_vec(&b, &mut y);
        }
        let t_mv = t0.elapsed().as_secs_f64() / 10.0;
        let t0 = Instant::now();
        for _ in 0..5 {
            y = amg.apply(&b);
        }
        let t_vc = t0.elapsed().as_secs_f64() / 5.0;
        println!(
            "  spmv {:.4}s  v-cycle {:.4}s ({:.1} spmv)",
            t_mv,
            t_vc,
            t_vc / t_mv
        );
        if dofs.n_free <= direct_max {
            let t0 = Instant::now();
            let s = SpdSolver::new(dofs.n_free, &lower).expect("chol");
            let t_f = t0.elapsed().as_secs_f64();
            let t0 = Instant::now();
            let x = s.solve(&b);
            let t_s = t0.elapsed().as_secs_f64();
            let d: Vec<f64> = x.iter().zip(&sol.x).map(|(a, b)| a - b).collect();
            println!(
                "  direct factor {t_f:.3}s solve {t_s:.3}s |x_it - x_dir|/|x_dir| = {:.2e}",
                norm(&d) / norm(&x)
            );
        }
    }
}
