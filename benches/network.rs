//! Bench (not a test): time and peak memory of packing, Delaunay,
//! element selection and the rigidity check for 10^3, 10^4, 10^5 particles
//! (the default mean-size specimen scaled at constant density, 4.755
//! elements per node as in the paper's 4812/1012). Each size runs in its own
//! process so its peak memory is its own. Run: `cargo bench --bench network`
//! (`-- --pack-only N`: the packing of N particles alone, with a digest of its centres).

mod common;

use asphalt_dem::network::rigidity;
use std::time::Instant;

fn one(n: usize) {
    let sc = common::scaled(n);
    let (sp, els, [t_pack, t_del, t_sel], tets) = common::specimen_and_elements(&sc);
    let t3 = Instant::now();
    let rig = rigidity::check(&sp.centres, &els).expect("rigid");
    let t_rig = t3.elapsed().as_secs_f64();
    println!(
        "| {n} | {} | {} | {pack:.3} | {del:.3} | {sel:.3} | {rig:.3} | {:.1} | {} | {:?} | {:?} |",
        tets,
        els.len(),
        common::peak_rss_mib(),
        rig.zero_modes,
        rig.iterations,
        rig.eigen_residual_ratio,
        pack = t_pack,
        del = t_del,
        sel = t_sel,
        rig = t_rig,
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(k) = args.iter().position(|a| a == "--pack-only") {
        // The packing alone, its wall and CPU time and a digest of the
        // centres (the same bits before and after a change of its code).
        let sc = common::scaled(args[k + 1].parse().expect("size"));
        let t = Instant::now();
        let sp = asphalt_dem::specimen::build(
            &sc.specimen,
            sc.particle_diameter_mm() * 1e-3,
            &sc.gradation,
        )
        .expect("packing");
        let digest = sp.centres.iter().flatten().fold(0u64, |h, x| {
            (h ^ x.to_bits()).wrapping_mul(0x0000_0100_0000_01b3)
        });
        println!(
            "packing {} particles: {:.3} s wall, digest {digest:016x}",
            sp.centres.len(),
            t.elapsed().as_secs_f64()
        );
        return;
    }
    if let Some(k) = args.iter().position(|a| a == "--size") {
        one(args[k + 1].parse().expect("size"));
        return;
    }
    println!(
        "machine: {} cores; times in s (wall), memory = peak RSS of the process",
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    );
    println!(
        "| particles | tetrahedra | elements | packing s | Delaunay s | selection s | rigidity s | peak MiB | zero modes | LOBPCG iterations | eigen-residual / max K_ii |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    common::run_each_size(&[1_000, 10_000, 100_000]);
}
