//! Bench helper (not a test, not a timing): export the stiffness matrix of the
//! Marshall `bands` boundary problem of a scaled specimen, as the solver sees
//! it, for evaluating external solvers (issue 12).
//!
//! The network is the canonical scenario scaled to `n` particles
//! (`common::scaled`, as the other benches). The free dofs are every dof
//! except those of the head nodes (`marshall::run`'s `setup`), the matrix is
//! `solver::assemble` of the elements with their `k_n` as built, and the
//! right-hand side is the coupling to the upper head displaced by −1 m (the
//! unit field of `run`). Writes, with `OUT` a path prefix:
//!
//! * `OUT.mtx`: K on the free dofs, MatrixMarket `coordinate real symmetric`,
//!   lower triangle, duplicates summed, 1-based;
//! * `OUT.rhs`: the right-hand side, one value a line (MatrixMarket `array`);
//! * `OUT.xyz`: the coordinates (m) of the node of each free dof triple
//!   (all three dofs of a node are free or fixed together), one node a line,
//!   in equation order: node k owns equations 3k, 3k+1, 3k+2. For the six
//!   rigid-body modes of a smoothed-aggregation preconditioner.
//!
//! Run: `cargo bench --bench export_stiffness -- N OUT`.

mod common;

use std::io::Write;

fn main() -> std::io::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    // `cargo bench` passes `--bench`; keep the positional arguments.
    let pos: Vec<&String> = args[1..].iter().filter(|a| !a.starts_with("--")).collect();
    let (Some(n), Some(out)) = (pos.first(), pos.get(1)) else {
        eprintln!("usage: export_stiffness N OUT_PREFIX");
        std::process::exit(2);
    };
    let n: usize = n.parse().expect("N: number of particles");
    let sc = common::scaled(n);
    let t0 = std::time::Instant::now();
    let (_, built) = asphalt_dem::pipeline::specimen_and_network(&sc).expect("network");
    let net = &built.network;
    eprintln!(
        "network: {} nodes, {} elements, {:.1} s",
        net.nodes.len(),
        net.elements.len(),
        t0.elapsed().as_secs_f64()
    );
    // Head nodes and system exactly as `marshall::run` solves `bands`.
    let (dofs, mut lower, rhs, hd) = common::bands_system(&sc, &net.nodes, &net.elements);
    // Sum duplicates: sort by (row, col) and merge.
    lower.sort_unstable_by_key(|&(r, c, _)| (r, c));
    let mut merged: Vec<(usize, usize, f64)> = Vec::with_capacity(lower.len() / 2);
    for (r, c, v) in lower {
        match merged.last_mut() {
            Some(last) if last.0 == r && last.1 == c => last.2 += v,
            _ => merged.push((r, c, v)),
        }
    }
    let mut w = std::io::BufWriter::new(std::fs::File::create(format!("{out}.mtx"))?);
    writeln!(w, "%%MatrixMarket matrix coordinate real symmetric")?;
    writeln!(
        w,
        "% asphalt-dem: bands stiffness, {n} particles, head nodes removed"
    )?;
    writeln!(w, "{} {} {}", dofs.n_free, dofs.n_free, merged.len())?;
    for (r, c, v) in &merged {
        writeln!(w, "{} {} {v:e}", r + 1, c + 1)?;
    }
    w.flush()?;
    let mut w = std::io::BufWriter::new(std::fs::File::create(format!("{out}.rhs"))?);
    writeln!(w, "%%MatrixMarket matrix array real general")?;
    writeln!(w, "{} 1", dofs.n_free)?;
    for v in &rhs {
        writeln!(w, "{v:e}")?;
    }
    w.flush()?;
    let mut w = std::io::BufWriter::new(std::fs::File::create(format!("{out}.xyz"))?);
    for (i, p) in net.nodes.iter().enumerate() {
        if dofs.eq[3 * i].is_some() {
            writeln!(w, "{:e} {:e} {:e}", p[0], p[1], p[2])?;
        }
    }
    w.flush()?;
    eprintln!(
        "free dofs {}, lower non-zeros {}, head nodes {} + {}",
        dofs.n_free,
        merged.len(),
        hd.top.len(),
        hd.bottom.len()
    );
    Ok(())
}
