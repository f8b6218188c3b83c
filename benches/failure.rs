//! Bench (not a test): failure (issue 14, an extension) — what a Marshall
//! curve with element failure costs.
//!
//! * the paper's specimen, brittle and 10-tooth softening, each with both
//!   event rules (`failure.events`: most_critical, all_over): the curve's
//!   own time (network built before the clock starts) and the whole run;
//! * with `-- --corotational`: the paper's specimen on the co-rotational
//!   path (`marshall.geometry: corotational`), brittle and softening, without
//!   and with stone contacts (`failure.stone_contact`);
//! * with `-- --graded`: the 1 mm graded preset (`scenarios/graded-ac16.yaml`,
//!   ~2 × 10^4 particles), brittle, both rules;
//! * with `-- --large`: the canonical specimen scaled to 10^4 and 10^5
//!   particles (constant density, the paper's elements per node), brittle,
//!   all_over, to `failure.max_displacement_mm` = 1 mm (10^5: the cost of
//!   that first millimetre, over which the peak has passed at 10^4).
//!
//! Each case runs in its own process (its own peak memory) under a time
//! limit (`--limit S`, default 900 s); one that does not finish is reported
//! as such. Run: `cargo bench --bench failure [-- --corotational] [-- --graded] [-- --large]`.

mod common;

use asphalt_dem::pipeline;
use asphalt_dem::scenario::Scenario;
use serde_json::{Value, json};
use std::time::{Duration, Instant};

/// One case in this process: a JSON object on stdout's last line.
fn case(name: &str, sets: &[String]) -> Value {
    let sc = if name.starts_with("graded") {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/graded-ac16.yaml");
        Scenario::load(Some(&path), sets).expect("preset")
    } else if let Some(n) = name.strip_prefix("scaled-") {
        let n: usize = n.split('-').next().unwrap_or("0").parse().expect("size");
        let mut base: Vec<String> = common::scaled_sets(n);
        base.extend(sets.iter().cloned());
        Scenario::from_yaml("bench", "", &base).expect("scenario")
    } else {
        Scenario::from_yaml("bench", "", sets).expect("scenario")
    };
    let t0 = Instant::now();
    let (sp, built) = pipeline::specimen_and_network(&sc).expect("network");
    let t_network = t0.elapsed().as_secs_f64();
    let elements = built.stats.elements;
    let t0 = Instant::now();
    let o = pipeline::simulate_on(&sc, built).expect("marshall");
    let t_curve = t0.elapsed().as_secs_f64();
    let f = o.summary.failure.as_ref().expect("failure on");
    json!({
        "case": name,
        "particles": sp.radii.len(),
        "elements": elements,
        "unknowns": o.summary.solver.unknowns,
        "solver": o.summary.solver.kind,
        "setups": o.summary.solver.setups,
        "events": f.events,
        "broken": f.broken_elements,
        "stability_kn": f.stability_kn,
        "flow_mm": f.flow_mm,
        "end_reason": f.end_reason,
        "overlap_mm": f.overlap_at_end_mm,
        "solves": o.summary.solver.solves,
        "iterations": o.summary.solver.iterations,
        // Seconds of the curve in assembly, factorisation or hierarchy
        // (re)builds and matrix updates, and the solves themselves.
        "assembly_s": o.curve.timing[0],
        "setup_s": o.curve.timing[1],
        "solve_s": o.curve.timing[2],
        "network_s": t_network,
        "curve_s": t_curve,
        "peak_mib": common::peak_rss_mib(),
    })
}

fn spawn(name: &str, sets: &[String], limit: Duration) -> Value {
    let exe = std::env::current_exe().expect("exe");
    let mut cmd = std::process::Command::new(exe);
    cmd.args(["--case", name]);
    for s in sets {
        cmd.args(["--set", s]);
    }
    let t0 = Instant::now();
    let mut child = cmd
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn");
    loop {
        if let Ok(Some(_)) = child.try_wait() {
            break;
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return json!({"case": name, "error": format!("did not finish within {} s", limit.as_secs())});
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let out = child.wait_with_output().expect("output");
    let text = String::from_utf8_lossy(&out.stdout);
    let last = text.lines().last().unwrap_or("null");
    let mut v: Value = serde_json::from_str(last).unwrap_or_else(
        |_| json!({"case": name, "error": String::from_utf8_lossy(&out.stderr).trim().to_string()}),
    );
    v["wall_s"] = json!(t0.elapsed().as_secs_f64());
    v
}

fn row(v: &Value) {
    if let Some(e) = v.get("error") {
        println!(
            "| {} | — | — | — | — | — | — | — | — | — | — | — | {} |",
            v["case"].as_str().unwrap_or("?"),
            e.as_str().unwrap_or("?")
        );
        return;
    }
    println!(
        "| {} | {} | {} | {} | {} | {} | {:.4} | {:.2} | {:.1e} | {:.1} | {:.1} | {:.1} | {:.0} |",
        v["case"].as_str().unwrap_or("?"),
        v["particles"],
        v["elements"],
        v["solver"].as_str().unwrap_or("?"),
        v["events"],
        v["setups"],
        v["stability_kn"].as_f64().unwrap_or(f64::NAN),
        v["flow_mm"].as_f64().unwrap_or(f64::NAN),
        v["overlap_mm"].as_f64().unwrap_or(f64::NAN),
        v["network_s"].as_f64().unwrap_or(f64::NAN),
        v["curve_s"].as_f64().unwrap_or(f64::NAN),
        v["wall_s"].as_f64().unwrap_or(f64::NAN),
        v["peak_mib"].as_f64().unwrap_or(f64::NAN),
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    if let Some(name) = value("--case") {
        let sets: Vec<String> = args
            .windows(2)
            .filter(|w| w[0] == "--set")
            .map(|w| w[1].clone())
            .collect();
        println!("{}", case(&name, &sets));
        return;
    }
    let limit = Duration::from_secs(value("--limit").and_then(|s| s.parse().ok()).unwrap_or(900));
    let s = |v: &[&str]| -> Vec<String> { v.iter().map(|x| (*x).to_owned()).collect() };
    let mut cases: Vec<(String, Vec<String>)> = Vec::new();
    for law in ["brittle", "linear_softening"] {
        for rule in ["most_critical", "all_over"] {
            cases.push((
                format!("paper-{law}-{rule}"),
                s(&[
                    &format!("failure.law={law}"),
                    &format!("failure.events={rule}"),
                ]),
            ));
        }
    }
    if args.iter().any(|a| a == "--corotational") {
        for stones in [false, true] {
            for law in ["brittle", "linear_softening"] {
                cases.push((
                    format!(
                        "paper-{law}-most_critical-corotational{}",
                        if stones { "-stone_contacts" } else { "" }
                    ),
                    s(&[
                        &format!("failure.law={law}"),
                        "marshall.geometry=corotational",
                        &format!("failure.stone_contact={stones}"),
                    ]),
                ));
            }
        }
    }
    if args.iter().any(|a| a == "--graded") {
        for rule in ["most_critical", "all_over"] {
            cases.push((
                format!("graded-1mm-brittle-{rule}"),
                s(&["failure.law=brittle", &format!("failure.events={rule}")]),
            ));
        }
    }
    if args.iter().any(|a| a == "--large") {
        for n in [10_000, 100_000] {
            cases.push((
                format!("scaled-{n}-brittle-all_over-1mm"),
                s(&[
                    "failure.law=brittle",
                    "failure.events=all_over",
                    "failure.max_displacement_mm=1",
                    "marshall.max_displacement_mm=1",
                    "marshall.stage2_window_mm=[0.2,0.8]",
                ]),
            ));
        }
    }
    println!("machine: {}", common::machine());
    println!(
        "| case | particles | elements | solver | events | factorisations | stability kN | flow mm | overlap at the end mm | network s | curve s | whole s | peak MiB |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (name, sets) in &cases {
        let v = spawn(name, sets, limit);
        row(&v);
    }
}
