//! What Young's modulus the network has (extension beyond the paper, issue 13).
//!
//! * **Affine (Voigt) estimate** for central springs: if every element
//!   stretches with a uniform strain ε, the stored energy is
//!   ½ Σ k (ℓ n·ε·n)², so C_ijkl = (1/V) Σ k ℓ² n_i n_j n_k n_l. For an
//!   isotropic distribution of directions ⟨n₁⁴⟩ = 1/5 and λ = μ =
//!   Σ k ℓ² / (15 V), hence E_aff = Σ k ℓ² / (6 V), ν = 1/4 (the Cauchy
//!   relation of central-force networks). An upper bound: the real
//!   displacement field relaxes non-affinely, and the boundary has fewer bonds.
//! * **Numerical uniaxial compression** of the same network: the nodes within
//!   `band` of either end face (y = ±H/2) are held at u_y = −ε y, free
//!   sideways (frictionless platens; two nodes also hold x, z against the
//!   rigid-body modes), every other node free. E = (F/A)/ε with F the axial
//!   force on the upper platen and A = π R² the cylinder's cross-section.
//!   The problem is linear, so one solve with ε = 1e-4 gives E.

use super::{Element, Network};
use crate::solver::{Dofs, LinearSolver, SolveError, SolverConfig, amg, assemble};

use serde::Serialize;

/// The strain of the numerical compression (the problem is linear).
pub const STRAIN: f64 = 1e-4;

/// Both estimates, with what they were computed on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Modulus {
    /// Affine (Voigt) estimate Σ k ℓ² / (6 V), Pa.
    pub affine_pa: f64,
    /// Uniaxial compression modulus, Pa.
    pub uniaxial_pa: f64,
    /// Lateral strain over axial strain in the compression (mid-height nodes),
    /// the network's Poisson ratio.
    pub poisson_ratio: f64,
    /// Nodes held by each platen (upper, lower).
    pub platen_nodes: [usize; 2],
    /// Depth of the platen band, m.
    pub band_m: f64,
}

/// E_aff = Σ k ℓ² / (6 V), Pa, for volume `v` (m³).
pub fn affine(elements: &[Element], v: f64) -> f64 {
    elements
        .iter()
        .map(|e| e.k_n * e.length * e.length)
        .sum::<f64>()
        / (6.0 * v)
}

/// Why the uniaxial compression could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModulusError {
    /// A platen holds no node, or the two platens share nodes.
    #[error(
        "the uniaxial compression needs nodes within {band_mm} mm of each end face and none in both: found {top} at the top, {bottom} at the bottom, {shared} in both (a specimen taller than twice the platen depth, with particles at both ends)"
    )]
    Platens {
        /// Platen depth, mm.
        band_mm: f64,
        /// Nodes of the upper platen.
        top: usize,
        /// Nodes of the lower platen.
        bottom: usize,
        /// Nodes in both.
        shared: usize,
    },
    /// The solve failed (a mechanism, or no convergence).
    #[error(transparent)]
    Solve(#[from] SolveError),
}

impl ModulusError {
    /// Is this the user's input (exit code 2)?
    pub fn is_input(&self) -> bool {
        matches!(self, ModulusError::Platens { .. })
    }
}

/// Both estimates for the network in the cylinder of radius `radius` and
/// height `height` (m), platens `band` (m) deep.
///
/// # Errors
///
/// `ModulusError` when a platen holds no node or the platens overlap, or
/// the compressed network is singular or its solve does not converge.
pub fn modulus(
    net: &Network,
    radius: f64,
    height: f64,
    band: f64,
    solver: &SolverConfig,
) -> Result<Modulus, ModulusError> {
    let n = net.nodes.len();
    let area = std::f64::consts::PI * radius * radius;
    let affine_pa = affine(&net.elements, area * height);
    let on_top = |i: usize| net.nodes[i][1] >= 0.5 * height - band;
    let on_bottom = |i: usize| net.nodes[i][1] <= -0.5 * height + band;
    let top: Vec<usize> = (0..n).filter(|&i| on_top(i)).collect();
    let bottom: Vec<usize> = (0..n).filter(|&i| on_bottom(i)).collect();
    let shared = top.iter().filter(|&&i| on_bottom(i)).count();
    if top.is_empty() || bottom.is_empty() || shared > 0 {
        return Err(ModulusError::Platens {
            band_mm: band * 1e3,
            top: top.len(),
            bottom: bottom.len(),
            shared,
        });
    }
    let mut fixed = vec![false; 3 * n];
    let mut x = vec![0.0; 3 * n];
    for &i in top.iter().chain(&bottom) {
        fixed[3 * i + 1] = true;
        x[3 * i + 1] = -STRAIN * net.nodes[i][1];
    }
    // Rigid-body modes left by frictionless platens: translation in x and z
    // (hold node a) and rotation about y (hold node b, the platen node
    // farthest from a across the axis, in the direction that rotation
    // would move it: b − a ⟂ y, so ω × (b − a) is (ω Δz, −ω Δx)).
    let a = top[0];
    let pa = net.nodes[a];
    let b = top
        .iter()
        .chain(&bottom)
        .copied()
        .max_by(|&i, &j| {
            let d =
                |k: usize| (net.nodes[k][0] - pa[0]).powi(2) + (net.nodes[k][2] - pa[2]).powi(2);
            d(i).total_cmp(&d(j)).then(j.cmp(&i))
        })
        .unwrap_or(a);
    let (dx, dz) = (net.nodes[b][0] - pa[0], net.nodes[b][2] - pa[2]);
    fixed[3 * a] = true;
    fixed[3 * a + 2] = true;
    fixed[3 * b + if dz.abs() >= dx.abs() { 0 } else { 2 }] = true;
    let dofs = Dofs::new(&fixed);
    let (lower, coupling) = assemble(&net.elements, &dofs);
    let mut rhs = vec![0.0; dofs.n_free];
    for &(q, d, v) in &coupling {
        rhs[q] -= v * x[d];
    }
    let mut ls = LinearSolver::new(dofs.n_free, &lower, solver, || {
        amg::rigid_body_modes(&dofs.eq, dofs.n_free, &net.nodes)
    })?;
    drop(lower);
    let xf = ls.solve(&rhs, None)?;
    for (d, eq) in dofs.eq.iter().enumerate() {
        if let Some(q) = eq {
            x[d] = xf[*q];
        }
    }
    // Axial force on the upper platen: the elements' tensions on its nodes
    // (the resisting force r; the platen pushes down with −Σ r_y).
    let tension: Vec<f64> = net
        .elements
        .iter()
        .map(|e| e.k_n * e.elongation(&x))
        .collect();
    let r = crate::solver::element::resisting(&net.elements, &tension, n);
    let force: f64 = -top.iter().map(|&i| r[3 * i + 1]).sum::<f64>();
    let uniaxial_pa = force / area / STRAIN;
    // Lateral strain from the radial displacement of the nodes near mid-height.
    let (mut num, mut den) = (0.0, 0.0);
    for (i, p) in net.nodes.iter().enumerate() {
        let rr = p[0] * p[0] + p[2] * p[2];
        if p[1].abs() < 0.25 * height && rr > 0.0 {
            num += x[3 * i] * p[0] + x[3 * i + 2] * p[2];
            den += rr;
        }
    }
    let lateral = if den > 0.0 { num / den } else { f64::NAN };
    Ok(Modulus {
        affine_pa,
        uniaxial_pa,
        poisson_ratio: lateral / STRAIN,
        platen_nodes: [top.len(), bottom.len()],
        band_m: band,
    })
}
