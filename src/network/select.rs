//! Which Delaunay edges become connection elements (a documented,
//! deterministic rule; docs/model.md).
//!
//! `target_count`: sort all Delaunay edges by (length, i, j); every node keeps
//! its `min_per_node` shortest edges; then the globally shortest remaining
//! edges are added until there are `target_elements`. The long edges left out
//! are, first of all, the slivers that skim the convex hull and the long
//! diagonals of flat tetrahedra. `gap_cutoff` orders by the surface gap
//! L − Ri − Rj instead and keeps every edge up to `max_gap_mm`.

use super::{NetworkConfig, NetworkError, Selection};

fn len(p: &[[f64; 3]], (i, j): (u32, u32)) -> f64 {
    let (a, b) = (p[i as usize], p[j as usize]);
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Choose the element node pairs from the Delaunay edges (sorted output).
///
/// # Errors
///
/// `NetworkError` when the triangulation, the selection, an element stiffness or the rigidity check fails.
pub fn select(
    cfg: &NetworkConfig,
    nodes: &[[f64; 3]],
    radii: &[f64],
    edges: &[(u32, u32)],
) -> Result<Vec<(u32, u32)>, NetworkError> {
    if cfg.selection == Selection::AllDelaunay {
        return Ok(edges.to_vec());
    }
    let key = |e: (u32, u32)| -> f64 {
        let l = len(nodes, e);
        match cfg.selection {
            Selection::GapCutoff => l - radii[e.0 as usize] - radii[e.1 as usize],
            _ => l,
        }
    };
    let mut order: Vec<(f64, u32, u32)> = edges.iter().map(|&e| (key(e), e.0, e.1)).collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut keep = vec![false; order.len()];
    let mut count = vec![0usize; nodes.len()];
    // Every node's shortest edges.
    let mut per_node: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
    for (k, &(_, i, j)) in order.iter().enumerate() {
        per_node[i as usize].push(k);
        per_node[j as usize].push(k);
    }
    for list in &per_node {
        for &k in list.iter().take(cfg.min_per_node) {
            keep[k] = true;
        }
    }
    for (k, &(_, i, j)) in order.iter().enumerate() {
        if keep[k] {
            count[i as usize] += 1;
            count[j as usize] += 1;
        }
    }
    let mandatory = keep.iter().filter(|&&k| k).count();
    match cfg.selection {
        Selection::TargetCount => {
            if cfg.target_elements < mandatory || cfg.target_elements > order.len() {
                return Err(NetworkError::TargetOutOfRange {
                    target: cfg.target_elements,
                    min: mandatory,
                    max: order.len(),
                });
            }
            let mut have = mandatory;
            for k in 0..order.len() {
                if have == cfg.target_elements {
                    break;
                }
                if !keep[k] {
                    keep[k] = true;
                    have += 1;
                }
            }
        }
        Selection::GapCutoff => {
            let cut = cfg.max_gap_mm * 1e-3;
            for (k, o) in order.iter().enumerate() {
                if o.0 <= cut {
                    keep[k] = true;
                }
            }
        }
        Selection::AllDelaunay => unreachable!("handled above"),
    }
    let mut out: Vec<(u32, u32)> = order
        .iter()
        .zip(&keep)
        .filter(|(_, k)| **k)
        .map(|(o, _)| (o.1, o.2))
        .collect();
    out.sort_unstable();
    Ok(out)
}
