//! Deflation of the lowest eigenmodes from the preconditioned conjugate
//! gradients of a damaged network ([`super::linear`], failure runs).
//!
//! Broken elements split the specimen into parts that hang together by a few
//! intact elements. Their relative motions are global modes of low energy
//! (hundreds of nodes each, stiffness ~1e-5 of the largest); neither the
//! rigid-body near-null space of the multigrid hierarchy ([`super::amg`]) nor
//! its smoother represents them, so each solve spends most of its iterations
//! on them (docs/performance.md has the spectrum of the paper's specimen).
//! With W a basis of approximations to the lowest eigenvectors (Ritz vectors
//! refined after each solve from its first search directions, [`recycle`]),
//! Q = W E⁻¹ Wᵀ,
//! E = Wᵀ A W and P = I − A Q, the preconditioner becomes the balancing one
//!
//! M_BNN⁻¹ = Pᵀ M⁻¹ P + Q
//!
//! (Tang, Nabben, Vuik & Erlangga 2009, J. Sci. Comput. 39(3):340–370, the
//! "BNN" variant), which is symmetric positive definite for any W of full
//! rank, so conjugate gradients keeps its guarantees, restarts included.

use super::sparse::{Csr, dot};

/// The deflation space of one matrix.
pub struct Deflation {
    w: Vec<Vec<f64>>,
    aw: Vec<Vec<f64>>,
    /// E⁻¹, k × k row-major.
    e_inv: Vec<f64>,
}

impl Deflation {
    /// The deflation of `a` by the columns `w`; `None` when there are none or
    /// E = Wᵀ A W is not positive definite (dependent columns).
    pub fn new(a: &Csr, w: &[Vec<f64>]) -> Option<Self> {
        let k = w.len();
        if k == 0 {
            return None;
        }
        let aw: Vec<Vec<f64>> = w
            .iter()
            .map(|v| {
                let mut y = vec![0.0; a.rows];
                a.mul_vec(v, &mut y);
                y
            })
            .collect();
        let mut e = vec![0.0; k * k];
        for i in 0..k {
            for j in 0..=i {
                let v = 0.5 * (dot(&w[i], &aw[j]) + dot(&w[j], &aw[i]));
                e[i * k + j] = v;
                e[j * k + i] = v;
            }
        }
        let e_inv = spd_inverse(&mut e, k)?;
        Some(Self {
            w: w.to_vec(),
            aw,
            e_inv,
        })
    }

    /// The basis W.
    pub fn w(&self) -> &[Vec<f64>] {
        &self.w
    }

    /// Its images A W.
    pub fn aw(&self) -> &[Vec<f64>] {
        &self.aw
    }

    /// z = M_BNN⁻¹ r with the preconditioner `m` (module doc): c = E⁻¹ Wᵀ r,
    /// y = M⁻¹ (r − A W c), z = y − W E⁻¹ (A W)ᵀ y + W c.
    pub fn apply(&self, r: &[f64], m: &dyn Fn(&[f64]) -> Vec<f64>) -> Vec<f64> {
        let c = self.coarse(&self.w, r);
        let mut s = r.to_vec();
        for (aw, ci) in self.aw.iter().zip(&c) {
            s.iter_mut().zip(aw).for_each(|(s, a)| *s -= ci * a);
        }
        let mut y = m(&s);
        let d = self.coarse(&self.aw, &y);
        for (w, (di, ci)) in self.w.iter().zip(d.iter().zip(&c)) {
            let f = ci - di;
            y.iter_mut().zip(w).for_each(|(y, w)| *y += f * w);
        }
        y
    }

    /// E⁻¹ Vᵀ x.
    fn coarse(&self, v: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
        let k = self.w.len();
        let t: Vec<f64> = v.iter().map(|c| dot(c, x)).collect();
        (0..k)
            .map(|i| (0..k).map(|j| self.e_inv[i * k + j] * t[j]).sum())
            .collect()
    }
}

/// The inverse of the SPD k × k matrix `m` (row-major; overwritten by its
/// Cholesky factor); `None` when a pivot is not positive.
fn spd_inverse(m: &mut [f64], k: usize) -> Option<Vec<f64>> {
    for j in 0..k {
        let mut d = m[j * k + j];
        for p in 0..j {
            d -= m[j * k + p] * m[j * k + p];
        }
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        let l = d.sqrt();
        m[j * k + j] = l;
        for i in j + 1..k {
            let mut v = m[i * k + j];
            for p in 0..j {
                v -= m[i * k + p] * m[j * k + p];
            }
            m[i * k + j] = v / l;
        }
    }
    let mut out = vec![0.0; k * k];
    let mut x = vec![0.0; k];
    for c in 0..k {
        for i in 0..k {
            let mut v = if i == c { 1.0 } else { 0.0 };
            for p in 0..i {
                v -= m[i * k + p] * x[p];
            }
            x[i] = v / m[i * k + i];
        }
        for i in (0..k).rev() {
            let mut v = x[i];
            for p in i + 1..k {
                v -= m[p * k + i] * x[p];
            }
            x[i] = v / m[i * k + i];
        }
        for i in 0..k {
            out[i * k + c] = x[i];
        }
    }
    Some(out)
}

/// The next deflation basis: the `k` Ritz vectors of A of lowest Ritz value
/// on span[W, P] (Saad, Yeung, Erhel & Guyomarc'h 2000, SIAM J. Sci.
/// Comput. 21(5):1909–1926, §4: the eigenvector estimates of deflated CG
/// refined by the directions of each solve), from the current basis `w`, its
/// images `aw` and the kept directions (p, A p) of the last solve, all of one
/// matrix. The images are carried through the orthonormalisation, so no
/// product with A is needed.
pub fn recycle(
    w: &[Vec<f64>],
    aw: &[Vec<f64>],
    directions: &[(Vec<f64>, Vec<f64>)],
    k: usize,
) -> Vec<Vec<f64>> {
    let mut q: Vec<Vec<f64>> = Vec::new();
    let mut aq: Vec<Vec<f64>> = Vec::new();
    let pairs = w
        .iter()
        .zip(aw)
        .chain(directions.iter().map(|(p, ap)| (p, ap)));
    for (v, av) in pairs {
        let mut v = v.clone();
        let mut av = av.clone();
        let orig = dot(&v, &v).sqrt();
        for _ in 0..2 {
            for (qk, aqk) in q.iter().zip(&aq) {
                let h = dot(qk, &v);
                v.iter_mut().zip(qk).for_each(|(x, y)| *x -= h * y);
                av.iter_mut().zip(aqk).for_each(|(x, y)| *x -= h * y);
            }
        }
        let nrm = dot(&v, &v).sqrt();
        if nrm > 1e-10 * orig && nrm > 0.0 && nrm.is_finite() {
            v.iter_mut().for_each(|x| *x /= nrm);
            av.iter_mut().for_each(|x| *x /= nrm);
            q.push(v);
            aq.push(av);
        }
    }
    let g = q.len();
    if g == 0 {
        return Vec::new();
    }
    let mut f = vec![vec![0.0; g]; g];
    for i in 0..g {
        for j in 0..=i {
            let v = 0.5 * (dot(&q[i], &aq[j]) + dot(&q[j], &aq[i]));
            f[i][j] = v;
            f[j][i] = v;
        }
    }
    let (_values, y) = super::lobpcg::jacobi_eigen(&f);
    (0..k.min(g))
        .map(|j| {
            let mut out = vec![0.0; q[0].len()];
            for (i, qi) in q.iter().enumerate() {
                let c = y[i][j];
                out.iter_mut().zip(qi).for_each(|(o, x)| *o += c * x);
            }
            out
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::pcg;

    /// The 1D Dirichlet Laplacian of n points: λ_j = 2 − 2 cos(jπ/(n+1)),
    /// v_j(i) = sin(i j π/(n+1)).
    fn laplacian(n: usize) -> Csr {
        let mut t = Vec::new();
        for i in 0..n {
            t.push((i, i, 2.0));
            if i > 0 {
                t.push((i, i - 1, -1.0));
            }
        }
        Csr::from_lower(n, &t)
    }

    fn mode(n: usize, j: usize) -> Vec<f64> {
        let h = std::f64::consts::PI / (n + 1) as f64;
        (1..=n).map(|i| (i as f64 * j as f64 * h).sin()).collect()
    }

    #[test]
    fn deflating_the_lowest_modes_cuts_the_iterations_not_the_answer() {
        let n = 200;
        let a = laplacian(n);
        let b: Vec<f64> = (0..n).map(|i| 1.0 + (i % 7) as f64).collect();
        let jacobi = |r: &[f64]| r.iter().map(|x| x / 2.0).collect::<Vec<f64>>();
        let plain = pcg::solve(&a, &jacobi, &b, None, 1e-10, 2000).unwrap();
        let w: Vec<Vec<f64>> = (1..=10).map(|j| mode(n, j)).collect();
        let d = Deflation::new(&a, &w).unwrap();
        let defl = pcg::solve(&a, &|r| d.apply(r, &jacobi), &b, None, 1e-10, 2000).unwrap();
        // Measured: 200 → 95 iterations (κ ≈ 1.6e4 → ≈ 1.3e2).
        assert!(
            defl.iterations * 3 < plain.iterations * 2,
            "{} against {}",
            defl.iterations,
            plain.iterations
        );
        for (x, y) in defl.x.iter().zip(&plain.x) {
            assert!((x - y).abs() <= 1e-7 * y.abs().max(1.0), "{x} {y}");
        }
    }

    #[test]
    fn recycling_the_directions_finds_the_lowest_mode() {
        // The Ritz vector of lowest value on span[P] of one solve is close to
        // the lowest eigenvector: its Rayleigh quotient is within 1 % of λ_1
        // and far below λ_2.
        let n = 60;
        let a = laplacian(n);
        let b: Vec<f64> = (0..n).map(|i| 1.0 + (i % 5) as f64).collect();
        let sol = pcg::solve_keeping(&a, &|r| r.to_vec(), &b, None, 1e-12, 500, 40).unwrap();
        assert_eq!(sol.directions.len(), 40.min(sol.iterations));
        let w = recycle(&[], &[], &sol.directions, 3);
        assert_eq!(w.len(), 3);
        let mut aw = vec![0.0; n];
        a.mul_vec(&w[0], &mut aw);
        let rq = dot(&w[0], &aw) / dot(&w[0], &w[0]);
        let h = std::f64::consts::PI / (n + 1) as f64;
        let (l1, l2) = (2.0 - 2.0 * h.cos(), 2.0 - 2.0 * (2.0 * h).cos());
        assert!((rq - l1).abs() < 0.01 * l1, "{rq} against λ1 = {l1}");
        assert!(rq < 0.5 * l2);
        // Dependent columns: E singular, no deflation.
        assert!(Deflation::new(&a, &[w[0].clone(), w[0].clone()]).is_none());
    }
}
