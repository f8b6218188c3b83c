//! Bench (not a test): the linear solvers on the Marshall `bands` system of
//! the scaled specimen — direct (faer Cholesky, up to `DIRECT_MAX` unknowns)
//! against conjugate gradients with smoothed aggregation — setup and solve
//! seconds, iterations, residual, agreement, hierarchy; and the rigidity
//! check (direct or spectral, as `solver.kind: auto` picks). The network is
//! built without its rigidity check (timed separately here).
//! Run: `cargo bench --bench solver -- N [N …]`.

mod common;

use asphalt_dem::marshall::loading;
use asphalt_dem::network::{self, delaunay, rigidity, select};
use asphalt_dem::solver::amg::{Amg, Permutation, rigid_body_modes};
use asphalt_dem::solver::sparse::{Csr, norm};
use asphalt_dem::solver::{Dofs, SpdSolver, assemble, pcg};
use asphalt_dem::specimen;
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
        let t0 = Instant::now();
        let sp = specimen::build(
            &sc.specimen,
            sc.particle_diameter_mm() * 1e-3,
            &sc.gradation,
        )
        .expect("packing");
        let t_pack = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let tri = delaunay::triangulate(&sp.centres).expect("delaunay");
        let pairs =
            select::select(&sc.network, &sp.centres, &sp.radii, &tri.edges()).expect("select");
        let els: Vec<network::Element> = pairs
            .iter()
            .map(|&(i, j)| network::Element::new(i, j, &sp.centres, &sp.radii, 1.0))
            .collect();
        let t_net = t0.elapsed().as_secs_f64();
        println!(
            "n={n} packing {t_pack:.2}s delaunay+selection {t_net:.2}s elements={}",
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
        let radius = 0.5e-3 * sc.specimen.diameter_mm;
        let band = sc.marshall.band_mm;
        let hd = loading::heads(&sp.centres, radius, band * 1e-3, band).expect("heads");
        let mut fixed = vec![false; 3 * sp.centres.len()];
        for &i in hd.top.iter().chain(&hd.bottom) {
            for a in 0..3 {
                fixed[3 * i as usize + a] = true;
            }
        }
        let dofs = Dofs::new(&fixed);
        let (lower, coupling) = assemble(&els, &dofs);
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
        let t_csr = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let nn = rigid_body_modes(&dofs.eq, dofs.n_free, &sp.centres);
        let perm = Permutation::reverse_cuthill_mckee(&a, &nn);
        let a = perm.matrix(&a);
        let nn = perm.near_null(&nn);
        let b = perm.forward(&b);
        let t_perm = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let amg = Amg::new(a.clone(), &nn).expect("amg");
        let t_setup = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let sol = pcg::solve(&a, &|r| amg.apply(r), &b, None, 1e-10, 500).expect("pcg");
        let t_solve = t0.elapsed().as_secs_f64();
        println!(
            "  unknowns={} nnz={} levels={:?} oc={:.2} csr {t_csr:.3}s rcm {t_perm:.3}s setup {t_setup:.3}s solve {t_solve:.3}s it={} res={:.2e} rss={:.0}MiB",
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
            "  spmv {t_mv:.4}s  v-cycle {t_vc:.4}s ({:.1} spmv)",
            t_vc / t_mv
        );
        if dofs.n_free <= direct_max {
            let t0 = Instant::now();
            let s = SpdSolver::new(dofs.n_free, &lower).expect("chol");
            let t_f = t0.elapsed().as_secs_f64();
            let t0 = Instant::now();
            let x = s.solve(&perm.backward(&b));
            let x = perm.forward(&x);
            let t_s = t0.elapsed().as_secs_f64();
            let d: Vec<f64> = x.iter().zip(&sol.x).map(|(a, b)| a - b).collect();
            println!(
                "  direct factor {t_f:.3}s solve {t_s:.3}s |x_it - x_dir|/|x_dir| = {:.2e}",
                norm(&d) / norm(&x)
            );
        }
    }
}
