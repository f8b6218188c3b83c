//! Rigidity of a bar network: it must have exactly six zero-energy modes (the
//! rigid-body motions of 3D space) before any solve.
//!
//! Method: nodes with fewer than three elements cannot be held by bars and are
//! reported at once. Otherwise six degrees of freedom are fixed by the 3-2-1
//! rule — node a (nearest the centroid): x, y, z; node b (farthest from a):
//! the two axes most perpendicular to ab; node c (farthest from line ab): the
//! axis along which rotation about ab moves it most — which removes exactly
//! the rigid-body motions. The reduced stiffness (unit k_n, so geometry alone
//! decides) is then positive definite iff the network is rigid. It is
//! factorised (faer Cholesky); inverse iteration gives its smallest
//! eigenvalue λ_min. λ_min / max(K_ii) < 1e-10, or a failed factorisation,
//! means a mechanism; its mode shape (from inverse iteration on K + ε I)
//! names the nodes that move.
//!
//! Large networks (from `solver.kind`'s switch, [`crate::solver::linear`]):
//! the same 3-2-1-constrained unit-stiffness matrix K_c, but its smallest
//! eigenpair ([`SPECTRAL_PAIRS`] = 1) by LOBPCG
//! ([`crate::solver::lobpcg`]) preconditioned by smoothed-aggregation AMG
//! of K_c + 1e-8 max(K_ii) I (the shift keeps the hierarchy's coarse
//! factorisation defined when K_c is singular, i.e. for a mechanism),
//! converged to ‖K_c x − θ x‖ ≤ [`EIGEN_RESIDUAL_TOL`] · max(K_ii), a
//! hundredth of the zero threshold. A Ritz value below
//! ZERO_MODE_TOL · max(K_ii) is a zero mode beyond the six rigid-body ones;
//! the nodes of a mechanism are those that move most in it.
//! The Ritz value bounds λ_min from above (Courant–Fischer), so a
//! zero mode found is certain; that none was missed rests, as with inverse
//! iteration, on the start vector (fixed pseudo-random) having a
//! component along it. One pair decides the question (K_c is positive
//! definite iff λ_min > 0) at half the cost of two per iteration; a block
//! of two guards a little better against a start poor in the lowest mode
//! settling on the second (with one, the tests still find a floating node
//! and a hinge at 10^3 and 10^5 nodes). The block of two used before took
//! 39 iterations at 10^5 nodes against 43 for one, 9.2 s against 6.4 s
//! (docs/performance.md).

#![allow(
    clippy::cast_possible_truncation,
    reason = "node, element and tetrahedron ids are u32: specimens are validated below 2^31 particles and the memory check refuses networks anywhere near 2^32 entries"
)]

use super::Element;
use crate::solver::amg::rigid_body_modes;
use crate::solver::sparse::Csr;
use crate::solver::{Dofs, SolverConfig, SpdSolver, assemble};
use serde::Serialize;

/// Relative size of λ_min below which the network counts as a mechanism.
pub const ZERO_MODE_TOL: f64 = 1e-10;
/// Eigenpairs the spectral check of large networks computes (the smallest).
pub const SPECTRAL_PAIRS: usize = 1;
/// Largest eigen-residual ‖K_c x − θ x‖ / max(K_ii) of the spectral check.
pub const EIGEN_RESIDUAL_TOL: f64 = 1e-12;
/// Most LOBPCG iterations of the spectral check.
pub const SPECTRAL_MAX_ITERATIONS: usize = 1000;

/// A rigid network's certificate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RigidityReport {
    /// Zero-energy modes of the free network (6 when rigid).
    pub zero_modes: usize,
    /// λ_min / max(K_ii) of the 3-2-1-constrained unit-stiffness matrix.
    pub lambda_min_ratio: f64,
    /// The six constrained (node, axis) pairs.
    pub constrained: Vec<(u32, u8)>,
    /// Spectral check (large networks): the smallest Ritz value / max(K_ii)
    /// (one entry; two before 2026-12-24).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ritz_ratios: Option<Vec<f64>>,
    /// Spectral check: the largest eigen-residual / max(K_ii).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eigen_residual_ratio: Option<f64>,
    /// Spectral check: LOBPCG iterations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<usize>,
}

/// Why a network is not rigid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RigidityError {
    /// Nodes held by fewer than three elements.
    #[error(
        "network is not rigid: nodes {nodes:?} have fewer than 3 connection elements (floating or under-constrained); allowed: more elements per node (network.min_per_node, network.max_gap_mm) or a denser specimen"
    )]
    UnderConnected {
        /// Node ids.
        nodes: Vec<u32>,
    },
    /// A mechanism beyond the six rigid-body modes.
    #[error(
        "network is not rigid: it has more than 6 zero-energy modes (lambda_min/max K_ii = {}); nodes that move in the mechanism: {nodes:?}; allowed: a denser specimen (specimen.particles, specimen.diameter_mm, specimen.height_mm) or more elements per node (network.min_per_node, network.target_elements, network.max_gap_mm)",
        crate::numfmt::fmt_num(*ratio)
    )]
    Mechanism {
        /// The nodes with the largest motion in the mode.
        nodes: Vec<u32>,
        /// λ_min / max(K_ii).
        ratio: f64,
    },
    /// Too few nodes.
    #[error("network has {0} nodes: at least 4 are needed")]
    TooSmall(usize),
    /// Linear algebra failure.
    #[error("rigidity check failed: {0}")]
    Solver(#[from] crate::solver::SolveError),
}

fn d2(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

/// The 3-2-1 constrained dofs for `nodes`.
pub fn three_two_one(nodes: &[[f64; 3]]) -> Vec<(u32, u8)> {
    let n = nodes.len() as f64;
    let mut cen = [0.0; 3];
    for p in nodes {
        for a in 0..3 {
            cen[a] += p[a] / n;
        }
    }
    let argbest = |f: &dyn Fn(usize) -> f64, maximise: bool| -> usize {
        let mut best = 0;
        for i in 1..nodes.len() {
            let (v, b) = (f(i), f(best));
            if (maximise && v > b) || (!maximise && v < b) {
                best = i;
            }
        }
        best
    };
    let a = argbest(&|i| d2(nodes[i], cen), false);
    let b = argbest(&|i| d2(nodes[i], nodes[a]), true);
    let pa = nodes[a];
    let ab = [
        nodes[b][0] - pa[0],
        nodes[b][1] - pa[1],
        nodes[b][2] - pa[2],
    ];
    let l = (ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2]).sqrt();
    let u = [ab[0] / l, ab[1] / l, ab[2] / l];
    let cross = |v: [f64; 3]| {
        [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ]
    };
    let c = argbest(
        &|i| {
            let w = cross([
                nodes[i][0] - pa[0],
                nodes[i][1] - pa[1],
                nodes[i][2] - pa[2],
            ]);
            w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
        },
        true,
    );
    // b: the two axes with the smallest |u| components.
    let mut ax: Vec<u8> = vec![0, 1, 2];
    ax.sort_by(|&p, &q| u[p as usize].abs().total_cmp(&u[q as usize].abs()));
    let w = cross([
        nodes[c][0] - pa[0],
        nodes[c][1] - pa[1],
        nodes[c][2] - pa[2],
    ]);
    let cax = (0..3u8)
        .max_by(|&p, &q| w[p as usize].abs().total_cmp(&w[q as usize].abs()))
        .unwrap_or(0);
    vec![
        (a as u32, 0),
        (a as u32, 1),
        (a as u32, 2),
        (b as u32, ax[0]),
        (b as u32, ax[1]),
        (c as u32, cax),
    ]
}

fn unit_elements(elements: &[Element]) -> Vec<Element> {
    elements
        .iter()
        .map(|e| Element { k_n: 1.0, ..*e })
        .collect()
}

/// Smallest eigenvalue estimate and its vector by inverse iteration.
fn inverse_iteration(s: &SpdSolver) -> (f64, Vec<f64>) {
    let n = s.n();
    let mut x: Vec<f64> = (0..n).map(|i| 1.0 + (i % 7) as f64 / 7.0).collect();
    let norm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
    let nx = norm(&x);
    x.iter_mut().for_each(|a| *a /= nx);
    for _ in 0..60 {
        let mut y = s.solve(&x);
        let ny = norm(&y);
        if !(ny.is_finite() && ny > 0.0) {
            break;
        }
        y.iter_mut().for_each(|a| *a /= ny);
        x = y;
    }
    let kx = s.apply(&x);
    let lambda: f64 = x.iter().zip(&kx).map(|(a, b)| a * b).sum();
    (lambda, x)
}

fn moving_nodes(dofs: &Dofs, x: &[f64], n_nodes: usize) -> Vec<u32> {
    let mut amp = vec![0.0; n_nodes];
    for (d, e) in dofs.eq.iter().enumerate() {
        if let Some(k) = e {
            amp[d / 3] += x[*k] * x[*k];
        }
    }
    let max = amp.iter().cloned().fold(0.0, f64::max);
    let mut idx: Vec<usize> = (0..n_nodes).filter(|&i| amp[i] >= 0.01 * max).collect();
    idx.sort_by(|&a, &b| amp[b].total_cmp(&amp[a]).then(a.cmp(&b)));
    idx.truncate(20);
    idx.into_iter().map(|i| i as u32).collect()
}

/// Check that the network has exactly six zero-energy modes, with the
/// solver the default `solver` section picks for its size.
///
/// # Errors
///
/// `RigidityError` naming the nodes when the network is not rigid.
pub fn check(nodes: &[[f64; 3]], elements: &[Element]) -> Result<RigidityReport, RigidityError> {
    check_with(nodes, elements, &SolverConfig::default())
}

/// [`check`] with the solver choice of `cfg`: a node with fewer than three
/// elements is reported at once; then the spectral check (direct: inverse
/// iteration on the Cholesky factor; iterative: LOBPCG, module doc).
///
/// # Errors
///
/// `RigidityError` naming the nodes when the network is not rigid.
pub fn check_with(
    nodes: &[[f64; 3]],
    elements: &[Element],
    cfg: &SolverConfig,
) -> Result<RigidityReport, RigidityError> {
    at_least_four(nodes)?;
    let degree = super::stats::degrees(nodes.len(), elements);
    let weak: Vec<u32> = (0..nodes.len())
        .filter(|&i| degree[i] < 3)
        .map(|i| i as u32)
        .collect();
    if !weak.is_empty() {
        return Err(RigidityError::UnderConnected { nodes: weak });
    }
    spectral(nodes, elements, cfg)
}

/// A rigidity check needs four nodes.
fn at_least_four(nodes: &[[f64; 3]]) -> Result<(), RigidityError> {
    if nodes.len() < 4 {
        return Err(RigidityError::TooSmall(nodes.len()));
    }
    Ok(())
}

/// The spectral part of [`check_with`] alone (no count of elements per
/// node): the tests show it finds an under-connected node by itself.
///
/// # Errors
///
/// `RigidityError::Mechanism` naming the nodes when the network is not rigid.
pub fn spectral(
    nodes: &[[f64; 3]],
    elements: &[Element],
    cfg: &SolverConfig,
) -> Result<RigidityReport, RigidityError> {
    at_least_four(nodes)?;
    let constrained = three_two_one(nodes);
    let mut fixed = vec![false; 3 * nodes.len()];
    for &(n, a) in &constrained {
        fixed[3 * n as usize + a as usize] = true;
    }
    let dofs = Dofs::new(&fixed);
    let unit = unit_elements(elements);
    let (mut lower, _) = assemble(&unit, &dofs);
    drop(unit);
    if cfg.iterative_for(dofs.n_free) {
        return lobpcg_check(nodes, &dofs, lower, constrained);
    }
    match SpdSolver::new(dofs.n_free, &lower) {
        Ok(s) => {
            let (lambda, x) = inverse_iteration(&s);
            let ratio = lambda / s.max_diagonal();
            if ratio < ZERO_MODE_TOL {
                return Err(RigidityError::Mechanism {
                    nodes: moving_nodes(&dofs, &x, nodes.len()),
                    ratio,
                });
            }
            Ok(RigidityReport {
                zero_modes: 6,
                lambda_min_ratio: ratio,
                constrained,
                ritz_ratios: None,
                eigen_residual_ratio: None,
                iterations: None,
            })
        }
        Err(crate::solver::SolveError::NotPositiveDefinite { .. }) => {
            // Regularise to find the mode shape.
            let maxd = lower
                .iter()
                .filter(|t| t.0 == t.1)
                .map(|t| t.2)
                .fold(0.0, f64::max);
            for k in 0..dofs.n_free {
                lower.push((k, k, 1e-9 * maxd));
            }
            let s = SpdSolver::new(dofs.n_free, &lower)?;
            let (lambda, x) = inverse_iteration(&s);
            Err(RigidityError::Mechanism {
                nodes: moving_nodes(&dofs, &x, nodes.len()),
                ratio: lambda / s.max_diagonal(),
            })
        }
        Err(e) => Err(RigidityError::Solver(e)),
    }
}

/// The spectral check of large networks (module doc); its tolerances are
/// fixed ([`EIGEN_RESIDUAL_TOL`], [`SPECTRAL_MAX_ITERATIONS`]), not
/// `solver.rtol`.
fn lobpcg_check(
    nodes: &[[f64; 3]],
    dofs: &Dofs,
    lower: Vec<(usize, usize, f64)>,
    constrained: Vec<(u32, u8)>,
) -> Result<RigidityReport, RigidityError> {
    let mut lower = lower;
    let mut diag = vec![0.0; dofs.n_free];
    for &(r, c, v) in &lower {
        if r == c {
            diag[r] += v;
        }
    }
    let maxd = diag.into_iter().fold(0.0, f64::max);
    if !(maxd > 0.0 && maxd.is_finite()) {
        // No element at all: every free dof is a zero mode.
        return Err(RigidityError::Mechanism {
            nodes: (0..nodes.len().min(20)).map(|i| i as u32).collect(),
            ratio: 0.0,
        });
    }
    // The shift as triplets of its own: every row gets it, also one whose
    // node has no element (and so no stored diagonal).
    let shift = 1e-8 * maxd;
    lower.extend((0..dofs.n_free).map(|q| (q, q, shift)));
    let shifted = Csr::from_lower(dofs.n_free, &lower);
    drop(lower);
    let nn = rigid_body_modes(&dofs.eq, dofs.n_free, nodes);
    let (perm, _, amg) = crate::solver::amg::ordered(shifted, &nn)?;
    // K_c x = (K_c + shift I) x − shift x with the hierarchy's own fine
    // matrix (one copy of the matrix in memory, not two).
    let k_apply = |x: &[f64], y: &mut [f64]| {
        amg.fine().mul_vec(x, y);
        y.iter_mut().zip(x).for_each(|(y, x)| *y -= shift * x);
    };
    let mut e = crate::solver::lobpcg::smallest(
        dofs.n_free,
        &k_apply,
        &|r| amg.apply(r),
        SPECTRAL_PAIRS,
        EIGEN_RESIDUAL_TOL * maxd,
        SPECTRAL_MAX_ITERATIONS,
    )
    .map_err(|err| match err {
        crate::solver::SolveError::NotConverged {
            iterations,
            residual,
            ..
        } => crate::solver::SolveError::EigenNotConverged {
            iterations,
            residual_ratio: residual / maxd,
            tol_ratio: EIGEN_RESIDUAL_TOL,
        },
        other => other,
    })?;
    for v in &mut e.vectors {
        *v = perm.backward(v);
    }
    let ratios: Vec<f64> = e.values.iter().map(|v| v / maxd).collect();
    let residual = e
        .residuals
        .iter()
        .copied()
        .fold(0.0, |m: f64, r| if r.is_nan() || r > m { r } else { m })
        / maxd;
    if ratios[0] < ZERO_MODE_TOL {
        return Err(RigidityError::Mechanism {
            nodes: moving_nodes(dofs, &e.vectors[0], nodes.len()),
            ratio: ratios[0],
        });
    }
    Ok(RigidityReport {
        zero_modes: 6,
        lambda_min_ratio: ratios[0],
        constrained,
        ritz_ratios: Some(ratios),
        eigen_residual_ratio: Some(residual),
        iterations: Some(e.iterations),
    })
}
