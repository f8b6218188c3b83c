//! Bench (not a test): the graded AC 16 preset (`scenarios/graded-ac16.yaml`,
//! extension, issue 13) — the cut-off table (2, 1, 0.5 mm: particles,
//! elements, volume fraction derived and reached, sieve agreement, times,
//! peak memory, F(3.8 mm)), what the weighted triangulation and the
//! two-particle elements each do to F(3.8 mm) at 1 mm, a five-seed ensemble
//! at 1 mm, and the networks' Young's modulus (affine and uniaxial) for the
//! paper's specimen and the preset. Each cut-off runs in its own process (its
//! own peak memory).
//!
//! Run: `cargo bench --bench graded` (prints the tables); with `-- --write`
//! it also writes `docs/graded.json`, which the report includes.

mod common;

use asphalt_dem::network::{StiffnessRule, Triangulation};
use asphalt_dem::pipeline;
use asphalt_dem::scenario::Scenario;
use serde_json::{Value, json};
use std::time::Instant;

const CUTOFFS: [f64; 3] = [2.0, 1.0, 0.5];
const SEEDS: usize = 5;

fn preset(sets: &[String]) -> Scenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/graded-ac16.yaml");
    Scenario::load(Some(&path), sets).expect("preset")
}

/// One cut-off, in this process: a JSON object on stdout's last line.
fn cutoff(c: f64) -> Value {
    let sc = preset(&[format!("gradation.cutoff_mm={c}")]);
    let t0 = Instant::now();
    let (sp, built) = pipeline::specimen_and_network(&sc).expect("network");
    let t_spec = t0.elapsed().as_secs_f64();
    let report = pipeline::graded::packing_report(&sc, &sp, &built).expect("graded");
    let elements = built.stats.elements;
    let t0 = Instant::now();
    let o = pipeline::simulate_on(&sc, built).expect("marshall");
    let t_marshall = t0.elapsed().as_secs_f64();
    let mut v = json!({
        "cutoff_mm": c,
        "particles": sp.radii.len(),
        "elements": elements,
        "volume_fraction_derived": sc.specimen.target_volume_fraction,
        "volume_fraction_reached": report.sieve.volume_fraction_inside,
        "sieve_worst_points": report.sieve.worst_difference_points,
        "specimen_s": t_spec,
        "marshall_s": t_marshall,
        "force_at_3_8mm_kn": o.summary.force_at_3_8mm_kn,
        "stage2_slope_kn_per_mm": o.summary.stage2_slope_kn_per_mm,
        "tangent_angle_deg": o.summary.tangent_angle_deg,
        "solver": o.summary.solver.kind,
        "peak_mib": common::peak_rss_mib(),
    });
    if (c - 1.0).abs() < 1e-12 {
        v["curve"] = json!(o.curve.points_mm_kn());
    }
    v
}

fn spawn(c: f64) -> Value {
    let exe = std::env::current_exe().expect("exe");
    let out = std::process::Command::new(exe)
        .args(["--cutoff", &c.to_string()])
        .output()
        .expect("spawn");
    let text = String::from_utf8_lossy(&out.stdout);
    let last = text.lines().last().unwrap_or("null");
    serde_json::from_str(last).unwrap_or_else(|_| {
        json!({"cutoff_mm": c, "error": String::from_utf8_lossy(&out.stderr).trim().to_string()})
    })
}

fn force(sc: &Scenario) -> (f64, usize) {
    let (_, built) = pipeline::specimen_and_network(sc).expect("network");
    let n = built.stats.elements;
    let o = pipeline::simulate_on(sc, built).expect("marshall");
    (o.summary.force_at_3_8mm_kn.unwrap_or(f64::NAN), n)
}

fn variants() -> Value {
    let mut rows = Vec::new();
    for (tri, rule, label) in [
        (
            Triangulation::Delaunay,
            StiffnessRule::Uniform,
            "Delaunay of centres, uniform k (the paper's element)",
        ),
        (
            Triangulation::Delaunay,
            StiffnessRule::TwoParticle,
            "Delaunay of centres, two-particle k",
        ),
        (
            Triangulation::Weighted,
            StiffnessRule::Uniform,
            "weighted Delaunay, uniform k",
        ),
        (
            Triangulation::Weighted,
            StiffnessRule::TwoParticle,
            "weighted Delaunay, two-particle k (the preset)",
        ),
    ] {
        let mut sc = preset(&[]);
        sc.network.triangulation = tri;
        sc.network.stiffness = rule;
        if rule == StiffnessRule::Uniform {
            // The uniform rule has one film for all: the canonical one (no film).
            sc.film.per_particle = false;
            sc.film.thickness_um = Some(0.0);
        }
        let (f, n) = force(&sc);
        println!("| {label} | {n} | {f:.4} |");
        rows.push(json!({"variant": label, "elements": n, "force_at_3_8mm_kn": f}));
    }
    Value::Array(rows)
}

fn ensemble() -> Value {
    let sc = preset(&[]);
    let stats = pipeline::ensemble::ensemble(&sc, SEEDS, |_| {}).expect("ensemble");
    for s in &stats {
        println!(
            "| {} | {:.4} | {:.4} | [{:.4}, {:.4}] |",
            s.name, s.mean, s.sd, s.ci95_low, s.ci95_high
        );
    }
    json!(stats.iter().map(|s| json!({"name": s.name, "mean": s.mean, "sd": s.sd, "ci95": [s.ci95_low, s.ci95_high], "values": s.values})).collect::<Vec<_>>())
}

fn moduli() -> Value {
    let mut rows = Vec::new();
    for (label, sc) in [
        (
            "paper specimen (1012 equal spheres, Table 2 k, no film)",
            Scenario::canonical(),
        ),
        ("graded preset (1 mm)", preset(&[])),
    ] {
        let (sp, built) = pipeline::specimen_and_network(&sc).expect("network");
        let m = pipeline::graded::modulus(&sc, &sp, &built).expect("modulus");
        println!(
            "| {label} | {:.4e} | {:.4e} | {:.3} | {:.3} |",
            m.affine_pa,
            m.uniaxial_pa,
            m.uniaxial_pa / m.affine_pa,
            m.poisson_ratio
        );
        rows.push(json!({"specimen": label, "affine_pa": m.affine_pa, "uniaxial_pa": m.uniaxial_pa, "poisson_ratio": m.poisson_ratio, "platen_nodes": m.platen_nodes}));
    }
    Value::Array(rows)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(k) = args.iter().position(|a| a == "--cutoff") {
        let v = cutoff(args[k + 1].parse().expect("cutoff"));
        println!("{v}");
        return;
    }
    println!("## cut-off table (each in its own process)");
    println!(
        "| cut-off mm | particles | elements | phi derived | phi reached | sieve worst points | specimen s | marshall s | solver | peak MiB | F(3.8) kN | slope kN/mm | angle deg |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut table = Vec::new();
    for c in CUTOFFS {
        let v = spawn(c);
        if v.get("error").is_some() {
            println!("| {c} | failed: {} |", v["error"]);
        } else {
            println!(
                "| {c} | {} | {} | {:.4} | {:.4} | {:.3} | {:.1} | {:.1} | {} | {:.0} | {:.4} | {:.4} | {:.2} |",
                v["particles"],
                v["elements"],
                v["volume_fraction_derived"].as_f64().unwrap_or(f64::NAN),
                v["volume_fraction_reached"].as_f64().unwrap_or(f64::NAN),
                v["sieve_worst_points"].as_f64().unwrap_or(f64::NAN),
                v["specimen_s"].as_f64().unwrap_or(f64::NAN),
                v["marshall_s"].as_f64().unwrap_or(f64::NAN),
                v["solver"],
                v["peak_mib"].as_f64().unwrap_or(f64::NAN),
                v["force_at_3_8mm_kn"].as_f64().unwrap_or(f64::NAN),
                v["stage2_slope_kn_per_mm"].as_f64().unwrap_or(f64::NAN),
                v["tangent_angle_deg"].as_f64().unwrap_or(f64::NAN),
            );
        }
        table.push(v);
    }
    println!("\n## what each change does at 1 mm (seed 2014)");
    println!("| network | elements | F(3.8) kN |\n|---|---|---|");
    let var = variants();
    println!("\n## seed ensemble, 1 mm preset ({SEEDS} seeds)");
    println!("| quantity | mean | sd | 95 % interval |\n|---|---|---|---|");
    let ens = ensemble();
    println!("\n## network modulus");
    println!(
        "| specimen | affine (Voigt) Pa | uniaxial Pa | ratio | Poisson |\n|---|---|---|---|---|"
    );
    let mods = moduli();
    if args.iter().any(|a| a == "--write") {
        let doc = json!({
            "format": "asphalt-dem graded bench v1",
            "written_by": "cargo bench --bench graded -- --write",
            "cutoffs": table,
            "variants": var,
            "ensemble": ens,
            "moduli": mods,
        });
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/graded.json");
        std::fs::write(&path, serde_json::to_string_pretty(&doc).expect("json")).expect("write");
        println!("\nwrote {}", path.display());
    }
}
