//! Helpers shared by the bench binaries (`mod common;`).
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "small test sizes and ids, far below the target types' ranges; non-negative by construction in this test"
)]
#![allow(dead_code)]

use asphalt_dem::scenario::Scenario;

/// Peak resident memory of this process, MiB (Linux /proc).
pub fn peak_rss_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmHWM:")).map(|l| {
                l.split_whitespace()
                    .nth(1)
                    .unwrap_or("0")
                    .parse::<f64>()
                    .unwrap_or(0.0)
            })
        })
        .unwrap_or(0.0)
        / 1024.0
}

/// The canonical specimen scaled to `n` particles at constant density, with
/// the paper's 4812/1012 elements per node.
pub fn scaled(n: usize) -> Scenario {
    let scale = (n as f64 / 1012.0).cbrt();
    let sets = vec![
        format!("specimen.particles={n}"),
        format!("specimen.diameter_mm={}", 101.6 * scale),
        format!("specimen.height_mm={}", 63.5 * scale),
        format!(
            "network.target_elements={}",
            (4812.0 / 1012.0 * n as f64).round() as usize
        ),
    ];
    Scenario::from_yaml("bench", "", &sets).expect("scenario")
}

/// Run this bench binary once per size (`--size N`) so each size's peak
/// memory is its own; print each child's table row.
pub fn run_each_size(sizes: &[usize]) {
    let exe = std::env::current_exe().expect("exe");
    for n in sizes {
        let o = std::process::Command::new(&exe)
            .args(["--size", &n.to_string()])
            .output()
            .expect("run");
        print!("{}", String::from_utf8_lossy(&o.stdout));
        if !o.status.success() {
            eprintln!("size {n} failed: {}", String::from_utf8_lossy(&o.stderr));
        }
    }
}
