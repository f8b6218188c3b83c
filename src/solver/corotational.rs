//! Geometrically nonlinear (co-rotational) static solve of a bar network,
//! as the real engines compute it: each element is a spring of stiffness k_n
//! and rest length L0 (its initial length), force f = k_n (L − L0) along the
//! current direction n = (x_j − x_i)/L. Newton's method on the free nodes with
//! the consistent tangent k n nᵀ + (f/L)(I − n nᵀ) per element block, the
//! linear solver ([`super::linear`]) kept across iterations and steps: the
//! direct one reuses its symbolic factorisation, the iterative one its
//! multigrid hierarchy while it converges fast, each solve from zero (the
//! Newton correction). When compressed bars make the consistent tangent
//! indefinite (their neighbours having lost stiffness, as under failure),
//! the rest of that solve keeps only the tensile part of the geometric
//! stiffness, max(f, 0)/L (I − n nᵀ): a positive definite tangent that
//! converges to the same equilibrium, linearly instead of quadratically.

use super::element::Element;
use super::{Dofs, LinearSolver, SolveError, SolverConfig};

/// A residual that stops falling within this factor of the tolerance is the
/// forces' rounding floor: the solve stops there.
pub const STALL_FLOOR: f64 = 1e4;

/// Result of a nonlinear solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// Node displacements, m (3 per node).
    pub u: Vec<f64>,
    /// Element forces (tension > 0), N.
    pub force: Vec<f64>,
    /// Newton iterations used.
    pub iterations: usize,
    /// Final ‖residual‖∞ over the free dofs, N.
    pub residual: f64,
}

/// Current unit direction and length of an element under displacements `u`.
pub fn geometry(nodes: &[[f64; 3]], u: &[f64], e: &Element) -> ([f64; 3], f64) {
    let (i, j) = (e.i as usize, e.j as usize);
    let mut d = [0.0; 3];
    for a in 0..3 {
        d[a] = (nodes[j][a] + u[3 * j + a]) - (nodes[i][a] + u[3 * i + a]);
    }
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    ([d[0] / l, d[1] / l, d[2] / l], l)
}

/// Solve for equilibrium with the dofs marked in `prescribed` (3 per node) held at
/// the values of `u0`; free dofs start from `u0` too. Stops when the largest
/// free-dof residual is below `tol` (N), or when it no longer falls while within
/// [`STALL_FLOOR`] × `tol` (not below its previous value, from the third
/// iteration on: the rounding floor
/// of the forces, which a `tol` below it would otherwise chase for all
/// `max_iter` iterations); after `max_iter` iterations above that floor it
/// is an error.
/// `solver` carries the linear solver from one call to the next (the same
/// prescribed set each time; `None` on the first call).
///
/// # Errors
///
/// `SolveError` when the matrix is not positive definite even with the
/// tensile geometric part only (a mechanism or a floating part), faer fails,
/// an iterative solve does not converge, or Newton does not
/// (`NewtonNotConverged`, after `max_iter` iterations).
#[allow(
    clippy::too_many_arguments,
    reason = "the problem, its tolerances and the solver carried between calls"
)]
pub fn solve(
    nodes: &[[f64; 3]],
    elements: &[Element],
    prescribed: &[bool],
    u0: &[f64],
    tol: f64,
    max_iter: usize,
    cfg: &SolverConfig,
    solver: &mut Option<LinearSolver>,
) -> Result<Equilibrium, SolveError> {
    let dofs = Dofs::new(prescribed);
    let rest: Vec<f64> = elements.iter().map(|e| e.length).collect();
    let mut u = u0.to_vec();
    let mut iterations = 0;
    let mut previous = f64::INFINITY;
    // Whether the tangent keeps only the tensile part of the geometric
    // stiffness (after the consistent one lost definiteness in this solve).
    let mut tensile_only = false;
    loop {
        // Forces and residual.
        let mut r = vec![0.0; dofs.n_free];
        let mut lower = Vec::with_capacity(elements.len() * 21);
        let mut force = vec![0.0; elements.len()];
        for (k, e) in elements.iter().enumerate() {
            let (n, l) = geometry(nodes, &u, e);
            let f = e.k_n * (l - rest[k]);
            force[k] = f;
            // Resisting force: node i gets −f n, node j +f n (internal force vector).
            for (node, sign) in [(e.i, -1.0), (e.j, 1.0)] {
                for a in 0..3 {
                    if let Some(q) = dofs.eq[3 * node as usize + a] {
                        r[q] += sign * f * n[a];
                    }
                }
            }
            let g = if tensile_only { f.max(0.0) } else { f } / l;
            let mut b = [[0.0; 3]; 3];
            for p in 0..3 {
                for q in 0..3 {
                    let id = if p == q { 1.0 } else { 0.0 };
                    b[p][q] = e.k_n * n[p] * n[q] + g * (id - n[p] * n[q]);
                }
            }
            let nd = [e.i as usize, e.j as usize];
            for (x, &na) in nd.iter().enumerate() {
                for (y, &nb) in nd.iter().enumerate() {
                    let s = if x == y { 1.0 } else { -1.0 };
                    for p in 0..3 {
                        for q in 0..3 {
                            if let (Some(ep), Some(eq)) = (dofs.eq[3 * na + p], dofs.eq[3 * nb + q])
                            {
                                if ep >= eq {
                                    lower.push((ep, eq, s * b[p][q]));
                                }
                            }
                        }
                    }
                }
            }
        }
        let res = r.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let stalled = iterations >= 3 && res >= previous && res <= STALL_FLOOR * tol;
        previous = res;
        // Out of iterations within the rounding floor near the tolerance it
        // has converged as far as the forces allow; above it, it has not.
        let out = iterations >= max_iter;
        if res <= tol || stalled || dofs.n_free == 0 || (out && res <= STALL_FLOOR * tol) {
            return Ok(Equilibrium {
                u,
                force,
                iterations,
                residual: res,
            });
        }
        if out {
            return Err(SolveError::NewtonNotConverged {
                iterations,
                residual: res,
                tol,
            });
        }
        let step = match solver.as_mut() {
            Some(s) if s.n() == dofs.n_free => s.refactor(&lower),
            _ => LinearSolver::new(dofs.n_free, &lower, cfg, || {
                super::amg::rigid_body_modes(&dofs.eq, dofs.n_free, nodes)
            })
            .map(|s| *solver = Some(s)),
        }
        .and_then(|()| match solver.as_mut() {
            Some(s) => s.solve(&r, None),
            None => Ok(Vec::new()),
        });
        let dx = match step {
            Ok(dx) => dx,
            // Compressed bars made the consistent tangent indefinite (bars
            // whose neighbours have lost their stiffness, e.g. by failure),
            // found by the factorisation or by conjugate gradients: go on
            // with the tensile geometric part only, a positive definite
            // tangent of the same equilibrium (a modified Newton), from
            // the same state (no stall is read into the repeated residual).
            Err(SolveError::NotPositiveDefinite { .. }) if !tensile_only => {
                tensile_only = true;
                previous = f64::INFINITY;
                continue;
            }
            Err(e) => return Err(e),
        };
        for (d, eq) in dofs.eq.iter().enumerate() {
            if let Some(q) = eq {
                u[d] -= dx[*q];
            }
        }
        iterations += 1;
    }
}

/// z component of the element forces on each node in the current geometry
/// (tension pulls node i toward j): the head reactions are sums of these.
pub fn node_forces_z(
    nodes: &[[f64; 3]],
    u: &[f64],
    elements: &[Element],
    force: &[f64],
) -> Vec<f64> {
    let mut fz = vec![0.0; nodes.len()];
    for (e, f) in elements.iter().zip(force) {
        let (n, _) = geometry(nodes, u, e);
        fz[e.i as usize] += f * n[2];
        fz[e.j as usize] -= f * n[2];
    }
    fz
}
