//! Bench (not a test): the whole default Marshall curve (190 steps) and
//! scaled specimens of 10^4 and 10^5 nodes; time of network build and of the
//! curve, with the curve's share in assembly, factorisation and solves.
//! Each size runs in its own process. Run: `cargo bench --bench marshall`.

mod common;

use asphalt_dem::marshall;
use std::time::Instant;

fn one(n: usize) {
    let sc = common::scaled(n);
    let t0 = Instant::now();
    let (_, built) = asphalt_dem::pipeline::specimen_and_network(&sc).expect("network");
    let t_net = t0.elapsed().as_secs_f64();
    // Best of 5 for the small case, one run otherwise.
    let reps = if n <= 2000 { 5 } else { 1 };
    let mut best = f64::INFINITY;
    let mut o = None;
    for _ in 0..reps {
        let t1 = Instant::now();
        let r = marshall::simulate_on(&sc, built.clone()).expect("marshall");
        best = best.min(t1.elapsed().as_secs_f64());
        o = Some(r);
    }
    let o = o.expect("run");
    let [a, f, s] = o.curve.timing;
    println!(
        "| {n} | {} | {} | {t_net:.3} | {:.4} | {:.1} % | {:.1} % | {:.1} % | {:.3} | {:.1} |",
        o.built.stats.elements,
        o.summary.steps,
        best,
        100.0 * a / best,
        100.0 * f / best,
        100.0 * s / best,
        o.summary.force_at_3_8mm_kn,
        common::peak_rss_mib()
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(k) = args.iter().position(|a| a == "--size") {
        one(args[k + 1].parse().expect("size"));
        return;
    }
    let sizes: Vec<usize> = std::env::var("MARSHALL_BENCH_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![1012, 10_000, 100_000]);
    println!(
        "| nodes | elements | steps | network build s | curve s | assembly | factorisation | solves | F(3.8 mm) kN | peak MiB |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    common::run_each_size(&sizes);
}
