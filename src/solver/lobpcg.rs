//! The smallest eigenpairs of a sparse SPD (or semi-definite) matrix by
//! LOBPCG, the locally optimal block preconditioned conjugate gradient
//! method (Knyazev 2001, SIAM J. Sci. Comput. 23(2):517–541), with the AMG
//! V-cycle as preconditioner: the rigidity check of large networks
//! (`crate::network::rigidity`).
//!
//! Each iteration does a Rayleigh–Ritz step on span[X, W, P] (X the block of
//! current vectors, W = M R the preconditioned residuals of the columns not
//! yet converged, P the previous directions), with the basis orthonormalised
//! by modified Gram–Schmidt twice (columns dependent to 1e-10 are dropped, the
//! usual remedy for the ill-conditioned Gram matrix of plain LOBPCG) and the
//! small projected matrix diagonalised by cyclic Jacobi. A pair counts as
//! converged when ‖A x − θ x‖ ≤ `tol` (x of unit norm).

use super::SolveError;
use super::sparse::{dot, norm};

/// Eigenpairs found.
#[derive(Debug, Clone, PartialEq)]
pub struct Eigenpairs {
    /// Ritz values θ, ascending.
    pub values: Vec<f64>,
    /// Unit Ritz vectors.
    pub vectors: Vec<Vec<f64>>,
    /// ‖A x − θ x‖ of each pair.
    pub residuals: Vec<f64>,
    /// Iterations used.
    pub iterations: usize,
    /// Preconditioner applications used.
    pub preconditioner_applications: usize,
}

/// Eigen-decomposition of a small dense symmetric matrix by cyclic Jacobi:
/// (eigenvalues ascending, eigenvectors as columns `v[row][col]`).
pub fn jacobi_eigen(a: &[Vec<f64>]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = a.len();
    let mut a: Vec<Vec<f64>> = a.to_vec();
    let mut v: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect();
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        let diag: f64 = (0..n).map(|i| a[i][i] * a[i][i]).sum();
        if off <= 1e-32 * diag || off == 0.0 {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for row in v.iter_mut() {
                    let (vp, vq) = (row[p], row[q]);
                    row[p] = c * vp - s * vq;
                    row[q] = s * vp + c * vq;
                }
            }
        }
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]).then(i.cmp(&j)));
    let values = order.iter().map(|&i| a[i][i]).collect();
    let vecs = (0..n)
        .map(|r| order.iter().map(|&c| v[r][c]).collect())
        .collect();
    (values, vecs)
}

/// Append `w` to the orthonormal `basis` (Gram–Schmidt twice) unless it is
/// dependent on it to `1e-10` of its norm.
fn push_orthonormal(basis: &mut Vec<Vec<f64>>, mut w: Vec<f64>) -> bool {
    let orig = norm(&w);
    if !(orig > 0.0 && orig.is_finite()) {
        return false;
    }
    for _ in 0..2 {
        for b in basis.iter() {
            let h = dot(b, &w);
            w.iter_mut().zip(b).for_each(|(x, y)| *x -= h * y);
        }
    }
    let nw = norm(&w);
    if nw <= 1e-10 * orig {
        return false;
    }
    w.iter_mut().for_each(|x| *x /= nw);
    basis.push(w);
    true
}

/// The `k` smallest eigenpairs of the n × n operator `a` (y = A x) with the
/// preconditioner `m`, from a fixed pseudo-random start, to ‖A x − θ x‖ ≤ `tol`.
///
/// # Errors
///
/// `SolveError::NotConverged` (residual relative to `tol`) after `max_iterations`.
pub fn smallest(
    n: usize,
    a: &dyn Fn(&[f64], &mut [f64]),
    m: &dyn Fn(&[f64]) -> Vec<f64>,
    k: usize,
    tol: f64,
    max_iterations: usize,
) -> Result<Eigenpairs, SolveError> {
    let k = k.min(n);
    let apply = |x: &[f64]| {
        let mut y = vec![0.0; n];
        a(x, &mut y);
        y
    };
    // Start: fixed pseudo-random vectors (an LCG, so the start never changes).
    let mut state: u64 = 0x2014_0570_0580;
    let mut basis: Vec<Vec<f64>> = Vec::new();
    while basis.len() < k {
        let w: Vec<f64> = (0..n)
            .map(|_| {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                ((state >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
            })
            .collect();
        push_orthonormal(&mut basis, w);
    }
    let mut x = basis;
    let mut p: Vec<Vec<f64>> = Vec::new();
    let mut uses = 0;
    let mut iterations = 0;
    loop {
        if x.len() < k {
            // The operator or the preconditioner gave non-finite or
            // dependent vectors: no k-dimensional basis is left.
            return Err(SolveError::NotConverged {
                iterations,
                residual: f64::NAN,
                rtol: tol,
            });
        }
        // Rayleigh–Ritz on the current basis S = [X, W, P] (X alone at first).
        let ax: Vec<Vec<f64>> = x.iter().map(|v| apply(v)).collect();
        let mut small: Vec<Vec<f64>> = x
            .iter()
            .map(|xi| ax.iter().map(|aj| dot(xi, aj)).collect())
            .collect();
        // Symmetric up to rounding: use (S + Sᵀ)/2.
        for i in 0..small.len() {
            for j in i + 1..small.len() {
                let m = 0.5 * (small[i][j] + small[j][i]);
                small[i][j] = m;
                small[j][i] = m;
            }
        }
        let (theta, c) = jacobi_eigen(&small);
        let combine = |vs: &[Vec<f64>], col: usize| -> Vec<f64> {
            let mut out = vec![0.0; n];
            for (r, v) in vs.iter().enumerate() {
                let w = c[r][col];
                out.iter_mut().zip(v).for_each(|(o, x)| *o += w * x);
            }
            out
        };
        let xs: Vec<Vec<f64>> = (0..k).map(|j| combine(&x, j)).collect();
        let axs: Vec<Vec<f64>> = (0..k).map(|j| combine(&ax, j)).collect();
        // P: the part of the new X outside the old X block (rows ≥ k of S).
        let k_old = x.len().min(k);
        let newp: Vec<Vec<f64>> = if iterations == 0 {
            Vec::new()
        } else {
            (0..k)
                .map(|j| {
                    let mut out = vec![0.0; n];
                    for (r, v) in x.iter().enumerate().skip(k_old) {
                        let w = c[r][j];
                        out.iter_mut().zip(v).for_each(|(o, y)| *o += w * y);
                    }
                    out
                })
                .collect()
        };
        let res: Vec<Vec<f64>> = (0..k)
            .map(|j| {
                axs[j]
                    .iter()
                    .zip(&xs[j])
                    .map(|(a, x)| a - theta[j] * x)
                    .collect()
            })
            .collect();
        let rn: Vec<f64> = res.iter().map(|r| norm(r)).collect();
        if rn.iter().any(|r| !r.is_finite()) {
            return Err(SolveError::NotConverged {
                iterations,
                residual: f64::NAN,
                rtol: tol,
            });
        }
        if rn.iter().all(|&r| r <= tol) {
            return Ok(Eigenpairs {
                values: theta[..k].to_vec(),
                vectors: xs,
                residuals: rn,
                iterations,
                preconditioner_applications: uses,
            });
        }
        if iterations >= max_iterations {
            let worst = rn.iter().cloned().fold(0.0, f64::max);
            return Err(SolveError::NotConverged {
                iterations,
                residual: worst,
                rtol: tol,
            });
        }
        iterations += 1;
        p = if newp.is_empty() { p } else { newp };
        let mut basis: Vec<Vec<f64>> = Vec::new();
        for v in xs {
            push_orthonormal(&mut basis, v);
        }
        for (j, r) in res.into_iter().enumerate() {
            if rn[j] > tol {
                uses += 1;
                push_orthonormal(&mut basis, m(&r));
            }
        }
        for v in &p {
            push_orthonormal(&mut basis, v.clone());
        }
        x = basis;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::sparse::Csr;

    #[test]
    fn jacobi_diagonalises() {
        let a = vec![
            vec![4.0, 1.0, 0.0],
            vec![1.0, 3.0, 1.0],
            vec![0.0, 1.0, 2.0],
        ];
        let (l, v) = jacobi_eigen(&a);
        for j in 0..3 {
            for i in 0..3 {
                let av: f64 = (0..3).map(|k| a[i][k] * v[k][j]).sum();
                assert!((av - l[j] * v[i][j]).abs() < 1e-13);
            }
        }
        assert!(l[0] < l[1] && l[1] < l[2]);
    }

    #[test]
    fn path_laplacian_smallest() {
        // 1D Dirichlet Laplacian: λ_j = 2 − 2 cos(jπ/(n+1)).
        let n = 200;
        let mut t = Vec::new();
        for i in 0..n {
            t.push((i, i, 2.0));
            if i > 0 {
                t.push((i, i - 1, -1.0));
            }
        }
        let a = Csr::from_lower(n, &t);
        let d = a.diagonal();
        let e = smallest(
            n,
            &|x, y| a.mul_vec(x, y),
            &|r| r.iter().zip(&d).map(|(x, d)| x / d).collect(),
            3,
            1e-9,
            2000,
        )
        .expect("converges");
        for j in 0..3 {
            let exact = 2.0 - 2.0 * ((j + 1) as f64 * std::f64::consts::PI / (n + 1) as f64).cos();
            assert!(
                (e.values[j] - exact).abs() < 1e-12,
                "{} {}",
                e.values[j],
                exact
            );
        }
    }
}
