//! Bench (not a test): the whole default Marshall curve (190 steps) and
//! scaled specimens of 10^4 and 10^5 nodes; time of network build and of the
//! curve, with the curve's share in assembly, factorisation and solves.
//! Each size runs in its own process. `--paths` times every solution path on
//! the default specimen (fast path, general stepping, rigid heads,
//! co-rotational) as ratios to the fast path.
//! Run: `cargo bench --bench marshall [-- --paths]`.

mod common;

use asphalt_dem::marshall::{self, Boundary, Geometry, run};
use asphalt_dem::network::Built;
use asphalt_dem::pipeline;
use asphalt_dem::scenario::Scenario;
use std::time::Instant;

/// Best wall time of `reps` runs and that run's outcome.
fn best_of(
    reps: usize,
    sc: &Scenario,
    built: &Built,
    path: Option<run::Path>,
) -> (f64, marshall::Outcome) {
    let mut best = f64::INFINITY;
    let mut o = None;
    for _ in 0..reps {
        let t1 = Instant::now();
        let r = pipeline::simulate_path(sc, built.clone(), path).expect("marshall");
        let t = t1.elapsed().as_secs_f64();
        // Keep the best run's outcome so its time shares add up to its time.
        if t < best {
            best = t;
            o = Some(r);
        }
    }
    (best, o.expect("run"))
}

fn one(n: usize) {
    let sc = common::scaled(n);
    let t0 = Instant::now();
    let (_, built) = asphalt_dem::pipeline::specimen_and_network(&sc).expect("network");
    let t_net = t0.elapsed().as_secs_f64();
    // Best of 5 for the small case, one run otherwise.
    let reps = if n <= 2000 { 5 } else { 1 };
    let (best, o) = best_of(reps, &sc, &built, None);
    let [a, f, s] = o.curve.timing;
    println!(
        "| {n} | {} | {} | {t_net:.3} | {:.4} | {:.1} % | {:.1} % | {:.1} % | {:.3} | {:.1} |",
        o.built.stats.elements,
        o.summary.steps,
        best,
        100.0 * a / best,
        100.0 * f / best,
        100.0 * s / best,
        o.summary.force_at_3_8mm_kn.unwrap_or(f64::NAN),
        common::peak_rss_mib()
    );
}

fn paths() {
    let sc = Scenario::canonical();
    let (_, built) = asphalt_dem::pipeline::specimen_and_network(&sc).expect("network");
    println!("| path | curve s | × fast path | assembly | factorisation | solves | F(3.8 mm) kN |");
    println!("|---|---|---|---|---|---|---|");
    let mut heads = sc.clone();
    heads.marshall.boundary = Boundary::RigidHeads;
    let mut co = sc.clone();
    co.marshall.geometry = Geometry::Corotational;
    let cases: [(&str, &Scenario, Option<run::Path>); 4] = [
        ("bands, fast path (`run`, default)", &sc, None),
        (
            "bands, general stepping (`run_stepping`)",
            &sc,
            Some(run::run_stepping),
        ),
        ("rigid heads (`run_stepping`, active set)", &heads, None),
        ("bands, co-rotational Newton", &co, None),
    ];
    let mut base = None;
    for (name, s, path) in cases {
        let (t, o) = best_of(5, s, &built, path);
        let b = *base.get_or_insert(t);
        let [a, f, v] = o.curve.timing;
        println!(
            "| {name} | {t:.4} | {:.1} | {:.1} % | {:.1} % | {:.1} % | {:.4} |",
            t / b,
            100.0 * a / t,
            100.0 * f / t,
            100.0 * v / t,
            o.summary.force_at_3_8mm_kn.unwrap_or(f64::NAN)
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(k) = args.iter().position(|a| a == "--size") {
        one(args[k + 1].parse().expect("size"));
        return;
    }
    if args.iter().any(|a| a == "--paths") {
        paths();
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
