//! Preconditioned conjugate gradients (Hestenes & Stiefel 1952; Saad,
//! *Iterative Methods for Sparse Linear Systems*, 2nd ed., Alg. 9.1) for the
//! SPD network stiffness, preconditioned by [`super::amg`].
//!
//! Convergence is judged on the **true** relative residual ‖b − A x‖ / ‖b‖:
//! when the recurrence residual reaches `rtol`, the true one is computed and
//! iteration continues (from the true residual) if it is not below `rtol`.
//! A solve that does not get there within `max_iterations` is an error
//! naming both figures, never a silent result.

use super::SolveError;
use super::sparse::{Csr, dot, norm};

/// A converged solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// x.
    pub x: Vec<f64>,
    /// Iterations used.
    pub iterations: usize,
    /// Final true relative residual ‖b − A x‖ / ‖b‖ (0 for b = 0).
    pub residual: f64,
    /// The first search directions and their images, (p, A p), as many as
    /// [`solve_keeping`] was asked for (the Krylov space deflation recycles).
    pub directions: Vec<(Vec<f64>, Vec<f64>)>,
}

/// Solve A x = b from `x0` (zero when `None`) with the preconditioner `m`.
///
/// # Errors
///
/// `SolveError::NotConverged` with the iterations and the last true residual
/// when `rtol` is not reached in `max_iterations` (or b is not finite);
/// `SolveError::NotPositiveDefinite` when a search direction has pᵀ A p ≤ 0
/// or the preconditioned residual rᵀ M⁻¹ r ≤ 0.
pub fn solve(
    a: &Csr,
    m: &dyn Fn(&[f64]) -> Vec<f64>,
    b: &[f64],
    x0: Option<&[f64]>,
    rtol: f64,
    max_iterations: usize,
) -> Result<Solution, SolveError> {
    solve_keeping(a, m, b, x0, rtol, max_iterations, 0)
}

/// As [`solve`], keeping the first `keep` search directions and their images
/// in [`Solution::directions`].
///
/// # Errors
///
/// As [`solve`].
pub fn solve_keeping(
    a: &Csr,
    m: &dyn Fn(&[f64]) -> Vec<f64>,
    b: &[f64],
    x0: Option<&[f64]>,
    rtol: f64,
    max_iterations: usize,
    keep: usize,
) -> Result<Solution, SolveError> {
    let n = a.rows;
    let mut directions = Vec::new();
    let nb = norm(b);
    if !nb.is_finite() {
        return Err(SolveError::NotConverged {
            iterations: 0,
            residual: nb,
            rtol,
        });
    }
    if nb == 0.0 {
        return Ok(Solution {
            x: vec![0.0; n],
            iterations: 0,
            residual: 0.0,
            directions,
        });
    }
    let mut x = x0.map_or_else(|| vec![0.0; n], <[f64]>::to_vec);
    let mut ap = vec![0.0; n];
    let true_residual = |x: &[f64], ap: &mut [f64]| -> Vec<f64> {
        a.mul_vec(x, ap);
        b.iter().zip(ap.iter()).map(|(b, a)| b - a).collect()
    };
    let mut r = true_residual(&x, &mut ap);
    let mut rel = norm(&r) / nb;
    let mut iterations = 0;
    // A NaN residual keeps iterating into the error below.
    while rel > rtol || rel.is_nan() {
        let mut z = m(&r);
        let mut p = z.clone();
        let mut rz = dot(&r, &z);
        if !(rz > 0.0 && rz.is_finite()) {
            return Err(SolveError::NotPositiveDefinite {
                pivot: iterations,
                n,
            });
        }
        loop {
            if iterations >= max_iterations {
                let r = true_residual(&x, &mut ap);
                return Err(SolveError::NotConverged {
                    iterations,
                    residual: norm(&r) / nb,
                    rtol,
                });
            }
            a.mul_vec(&p, &mut ap);
            let pap = dot(&p, &ap);
            if !(pap > 0.0 && pap.is_finite()) {
                return Err(SolveError::NotPositiveDefinite {
                    pivot: iterations,
                    n,
                });
            }
            if directions.len() < keep {
                directions.push((p.clone(), ap.clone()));
            }
            let alpha = rz / pap;
            for i in 0..n {
                x[i] += alpha * p[i];
                r[i] -= alpha * ap[i];
            }
            iterations += 1;
            if norm(&r) / nb <= rtol {
                break;
            }
            z = m(&r);
            let rz_new = dot(&r, &z);
            if !(rz_new > 0.0 && rz_new.is_finite()) {
                return Err(SolveError::NotPositiveDefinite {
                    pivot: iterations,
                    n,
                });
            }
            let beta = rz_new / rz;
            rz = rz_new;
            for i in 0..n {
                p[i] = z[i] + beta * p[i];
            }
        }
        r = true_residual(&x, &mut ap);
        rel = norm(&r) / nb;
    }
    Ok(Solution {
        x,
        iterations,
        residual: rel,
        directions,
    })
}
