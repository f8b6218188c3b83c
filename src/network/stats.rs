//! Statistics of a network: counts, coordination, length and gap distributions.

#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "histogram bins: a value in [min, max] maps to 0..=10 before the cast"
)]

use super::Network;
use serde::Serialize;

/// Summary of a distribution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Distribution {
    /// Smallest value.
    pub min: f64,
    /// Mean.
    pub mean: f64,
    /// Largest value.
    pub max: f64,
    /// Ten equal-width bins from min to max: counts.
    pub histogram: Vec<usize>,
}

fn distribution(v: &[f64]) -> Distribution {
    let min = v.iter().cloned().fold(f64::INFINITY, f64::min);
    let max = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
    let mut histogram = vec![0usize; 10];
    for &x in v {
        let b = if max > min {
            (((x - min) / (max - min)) * 10.0) as usize
        } else {
            0
        };
        histogram[b.min(9)] += 1;
    }
    Distribution {
        min,
        mean,
        max,
        histogram,
    }
}

/// Network statistics (lengths and gaps in m).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stats {
    /// Nodes.
    pub nodes: usize,
    /// Connection elements.
    pub elements: usize,
    /// Delaunay tetrahedra.
    pub tetrahedra: usize,
    /// Delaunay edges before selection.
    pub delaunay_edges: usize,
    /// Mean coordination number (2 · elements / nodes).
    pub coordination_mean: f64,
    /// Smallest coordination number.
    pub coordination_min: usize,
    /// Largest coordination number.
    pub coordination_max: usize,
    /// Element lengths, m.
    pub length: Distribution,
    /// Surface gaps L − Ri − Rj, m.
    pub gap: Distribution,
    /// Element stiffness k_n, N/m.
    pub k_n: Distribution,
    /// Particle volume fraction of the cylinder.
    pub volume_fraction: f64,
    /// λ_min / max K_ii of the rigidity check.
    pub rigidity_lambda_min_ratio: f64,
    /// Zero-energy modes (6 = rigid).
    pub zero_modes: usize,
}

/// Elements per node (coordination numbers) of `n_nodes` nodes.
pub fn degrees(n_nodes: usize, elements: &[super::Element]) -> Vec<usize> {
    let mut deg = vec![0usize; n_nodes];
    for e in elements {
        deg[e.i as usize] += 1;
        deg[e.j as usize] += 1;
    }
    deg
}

/// Compute the statistics.
pub fn stats(
    net: &Network,
    tetrahedra: usize,
    delaunay_edges: usize,
    volume_fraction: f64,
    rig: &super::rigidity::RigidityReport,
) -> Stats {
    let deg = degrees(net.nodes.len(), &net.elements);
    let l: Vec<f64> = net.elements.iter().map(|e| e.length).collect();
    let g: Vec<f64> = net.elements.iter().map(|e| e.gap).collect();
    let k: Vec<f64> = net.elements.iter().map(|e| e.k_n).collect();
    Stats {
        nodes: net.nodes.len(),
        elements: net.elements.len(),
        tetrahedra,
        delaunay_edges,
        coordination_mean: 2.0 * net.elements.len() as f64 / net.nodes.len().max(1) as f64,
        coordination_min: deg.iter().cloned().min().unwrap_or(0),
        coordination_max: deg.iter().cloned().max().unwrap_or(0),
        length: distribution(&l),
        gap: distribution(&g),
        k_n: distribution(&k),
        volume_fraction,
        rigidity_lambda_min_ratio: rig.lambda_min_ratio,
        zero_modes: rig.zero_modes,
    }
}
