//! `specimen.json`: nodes (id, x, y, z, radius) and elements (id, i, j,
//! length, gap, k_n) in SI units, with the statistics and rigidity certificate.

use crate::network::{Built, rigidity::RigidityReport, stats::Stats};
use serde::Serialize;

#[derive(Serialize)]
struct Node {
    id: usize,
    x: f64,
    y: f64,
    z: f64,
    radius: f64,
}

#[derive(Serialize)]
struct Elem {
    id: usize,
    i: u32,
    j: u32,
    length: f64,
    gap: f64,
    k_n: f64,
}

#[derive(Serialize)]
struct Units {
    length: &'static str,
    k_n: &'static str,
}

#[derive(Serialize)]
struct Doc<'a> {
    format: &'static str,
    scenario: &'a str,
    units: Units,
    stats: &'a Stats,
    rigidity: &'a RigidityReport,
    #[serde(skip_serializing_if = "Option::is_none")]
    packing: Option<&'a serde_json::Value>,
    nodes: Vec<Node>,
    elements: Vec<Elem>,
}

/// The JSON text.
pub fn specimen_json(scenario: &str, b: &Built) -> String {
    specimen_json_with(scenario, b, None)
}

/// The JSON text with a graded specimen's `packing` block (extension, issue 13).
pub fn specimen_json_with(
    scenario: &str,
    b: &Built,
    packing: Option<&serde_json::Value>,
) -> String {
    let net = &b.network;
    let doc = Doc {
        format: "asphalt-dem specimen v1",
        scenario,
        units: Units {
            length: "m",
            k_n: "N/m",
        },
        stats: &b.stats,
        rigidity: &b.rigidity,
        packing,
        nodes: net
            .nodes
            .iter()
            .zip(&net.radii)
            .enumerate()
            .map(|(id, (p, r))| Node {
                id,
                x: p[0],
                y: p[1],
                z: p[2],
                radius: *r,
            })
            .collect(),
        elements: net
            .elements
            .iter()
            .enumerate()
            .map(|(id, e)| Elem {
                id,
                i: e.i,
                j: e.j,
                length: e.length,
                gap: e.gap,
                k_n: e.k_n,
            })
            .collect(),
    };
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}

/// Text summary of the statistics.
pub fn stats_text(s: &Stats) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "nodes {}, elements {} (of {} Delaunay edges, {} tetrahedra)",
        s.nodes, s.elements, s.delaunay_edges, s.tetrahedra
    );
    let _ = writeln!(
        o,
        "coordination: mean {:.3}, min {}, max {}",
        s.coordination_mean, s.coordination_min, s.coordination_max
    );
    let _ = writeln!(
        o,
        "length (mm): min {:.4}, mean {:.4}, max {:.4}",
        s.length.min * 1e3,
        s.length.mean * 1e3,
        s.length.max * 1e3
    );
    let _ = writeln!(
        o,
        "gap (mm):    min {:.4}, mean {:.4}, max {:.4}",
        s.gap.min * 1e3,
        s.gap.mean * 1e3,
        s.gap.max * 1e3
    );
    let _ = writeln!(
        o,
        "k_n (N/m):   min {:.6e}, mean {:.6e}, max {:.6e}",
        s.k_n.min, s.k_n.mean, s.k_n.max
    );
    let _ = writeln!(o, "volume fraction of particles: {:.4}", s.volume_fraction);
    let _ = writeln!(
        o,
        "rigidity: {} zero-energy modes (lambda_min/max K_ii = {:.3e})",
        s.zero_modes, s.rigidity_lambda_min_ratio
    );
    o
}
