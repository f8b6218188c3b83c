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
    Scenario::from_yaml("bench", "", &scaled_sets(n)).expect("scenario")
}

/// The `--set`s of [`scaled`].
pub fn scaled_sets(n: usize) -> Vec<String> {
    let scale = (n as f64 / 1012.0).cbrt();
    vec![
        format!("specimen.particles={n}"),
        format!("specimen.diameter_mm={}", 101.6 * scale),
        format!("specimen.height_mm={}", 63.5 * scale),
        format!(
            "network.target_elements={}",
            (4812.0 / 1012.0 * n as f64).round() as usize
        ),
    ]
}

/// The machine, as a bench reports it: CPU model and cores (/proc/cpuinfo), memory.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = cpu
        .lines()
        .find_map(|l| l.strip_prefix("model name"))
        .map(|v| v.trim_start_matches([' ', '\t', ':']).to_owned())
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = cpu.lines().filter(|l| l.starts_with("processor")).count();
    let mem = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|m| {
            m.lines()
                .find(|l| l.starts_with("MemTotal:"))
                .and_then(|l| {
                    l.split_whitespace()
                        .nth(1)
                        .and_then(|v| v.parse::<f64>().ok())
                })
        })
        .map_or(0.0, |kb| kb / 1024.0 / 1024.0);
    format!("{model}, {cores} cores, {mem:.0} GiB")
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

/// Specimen, elements, [packing, Delaunay, selection] seconds, tetrahedra.
pub type SpecimenElements = (
    asphalt_dem::specimen::Specimen,
    Vec<asphalt_dem::network::Element>,
    [f64; 3],
    usize,
);

/// The scenario's specimen and its selected elements (unit k_n), without the
/// rigidity check, with the seconds of the packing and of Delaunay plus
/// selection (the network and solver benches time the rest themselves).
pub fn specimen_and_elements(sc: &Scenario) -> SpecimenElements {
    use asphalt_dem::network::{Element, delaunay, select};
    let t0 = std::time::Instant::now();
    let sp = asphalt_dem::specimen::build(
        &sc.specimen,
        sc.particle_diameter_mm() * 1e-3,
        &sc.gradation,
    )
    .expect("packing");
    let t_pack = t0.elapsed().as_secs_f64();
    let t1 = std::time::Instant::now();
    let tri = delaunay::triangulate(&sp.centres).expect("delaunay");
    let t_del = t1.elapsed().as_secs_f64();
    let edges = tri.edges();
    let t2 = std::time::Instant::now();
    let pairs = select::select(&sc.network, &sp.centres, &sp.radii, &edges).expect("select");
    let els = pairs
        .iter()
        .map(|&(i, j)| Element::new(i, j, &sp.centres, &sp.radii, 1.0))
        .collect();
    let t_sel = t2.elapsed().as_secs_f64();
    (sp, els, [t_pack, t_del, t_sel], tri.tets.len())
}

/// Free-dof numbering, lower-triangle triplets, right-hand side and head nodes.
pub type BandsSystem = (
    asphalt_dem::solver::Dofs,
    asphalt_dem::solver::Triplets,
    Vec<f64>,
    asphalt_dem::marshall::loading::Heads,
);

/// The Marshall `bands` system of `elements` as `marshall::run` solves it:
/// every dof but those of the head nodes free; the lower-triangle triplets of
/// K; the right-hand side of the upper head at −1 m (b = Σ K_fp over the top
/// z dofs, the unit field of `run`); the head nodes.
pub fn bands_system(
    sc: &Scenario,
    nodes: &[[f64; 3]],
    elements: &[asphalt_dem::network::Element],
) -> BandsSystem {
    let radius = 0.5e-3 * sc.specimen.diameter_mm;
    let band = sc.marshall.band_mm;
    let hd =
        asphalt_dem::marshall::loading::heads(nodes, radius, band * 1e-3, band).expect("heads");
    let mut fixed = vec![false; 3 * nodes.len()];
    for &i in hd.top.iter().chain(&hd.bottom) {
        for a in 0..3 {
            fixed[3 * i as usize + a] = true;
        }
    }
    let dofs = asphalt_dem::solver::Dofs::new(&fixed);
    let (lower, coupling) = asphalt_dem::solver::assemble(elements, &dofs);
    let mut top = vec![false; 3 * nodes.len()];
    for &i in &hd.top {
        top[3 * i as usize + 2] = true;
    }
    let mut rhs = vec![0.0; dofs.n_free];
    for &(q, d, v) in &coupling {
        if top[d] {
            rhs[q] += v;
        }
    }
    (dofs, lower, rhs, hd)
}
