//! A factorised matrix plus a few rank-one changes (Sherman–Morrison–Woodbury):
//! K = K₀ + Σ_e Δk_e g_e g_eᵀ = K₀ + G C Gᵀ, solved with the factor of K₀ as
//!
//! ```text
//!   y = K₀⁻¹ r,   Z = K₀⁻¹ G,   (C⁻¹ + Gᵀ Z) w = Gᵀ y,   x = y − Z w.
//! ```
//!
//! Each column z_e = K₀⁻¹ g_e is one solve, made once while the element
//! stays in the set; the capacitance matrix is m × m (m changed elements).
//! The failure path ([`crate::marshall::run`]) damages one element per event,
//! so an event costs two triangular solves instead of an assembly and a
//! factorisation; the caller refactorises when m reaches its limit and checks
//! every corrected solution's residual through the elements.

/// One rank-one change: its key (an element id), the sparse vector g
/// (equation, value) and Δk.
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    /// Identifies the change across calls (its z is kept while it stays).
    pub key: usize,
    /// The sparse vector g (equation number, value).
    pub g: Vec<(usize, f64)>,
    /// Δk (any sign, nonzero).
    pub dk: f64,
}

/// The kept columns z_e = K₀⁻¹ g_e.
#[derive(Debug, Clone, Default)]
pub struct LowRank {
    changes: Vec<Change>,
    z: Vec<Vec<f64>>,
}

impl LowRank {
    /// No change.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of changes held.
    pub fn len(&self) -> usize {
        self.changes.len()
    }

    /// Whether no change is held.
    pub fn is_empty(&self) -> bool {
        self.changes.is_empty()
    }

    /// The columns z_e = K₀⁻¹ g_e, in the order of the changes.
    pub fn columns(&self) -> &[Vec<f64>] {
        &self.z
    }

    /// Replace the set of changes; `solve0` solves with K₀ (called for the
    /// changes not held before).
    ///
    /// # Errors
    ///
    /// The error of `solve0`.
    pub fn set<E>(
        &mut self,
        changes: Vec<Change>,
        n: usize,
        mut solve0: impl FnMut(&[f64]) -> Result<Vec<f64>, E>,
    ) -> Result<(), E> {
        let mut z = Vec::with_capacity(changes.len());
        for c in &changes {
            let kept = self
                .changes
                .iter()
                .position(|o| o.key == c.key && o.g == c.g)
                .map(|i| std::mem::take(&mut self.z[i]));
            match kept {
                Some(col) if !col.is_empty() => z.push(col),
                _ => {
                    let mut g = vec![0.0; n];
                    for &(q, v) in &c.g {
                        g[q] += v;
                    }
                    z.push(solve0(&g)?);
                }
            }
        }
        self.changes = changes;
        self.z = z;
        Ok(())
    }

    /// K₀⁻¹ r from a known y₀ = K₀⁻¹ r₀ when r − r₀ = Σ γ_e g_e exactly
    /// (only the changed elements' loads moved, e.g. the damaged elements'
    /// history forces between two events): y₀ + Σ γ_e z_e; `None` when the
    /// difference is not in their span (to 1e-13 of its largest entry).
    pub fn in_span(&self, r: &[f64], r0: &[f64], y0: &[f64]) -> Option<Vec<f64>> {
        #[allow(clippy::float_cmp, reason = "which entries moved at all")]
        let d: Vec<(usize, f64)> = r
            .iter()
            .zip(r0)
            .enumerate()
            .filter(|(_, (a, b))| a != b)
            .map(|(q, (a, b))| (q, a - b))
            .collect();
        if d.is_empty() {
            return Some(y0.to_vec());
        }
        let touched: std::collections::BTreeSet<usize> = d.iter().map(|&(q, _)| q).collect();
        let cols: Vec<usize> = (0..self.changes.len())
            .filter(|&c| self.changes[c].g.iter().any(|(q, _)| touched.contains(q)))
            .collect();
        let m = cols.len();
        if m == 0 {
            return None;
        }
        let dot = |a: &[(usize, f64)], b: &[(usize, f64)]| -> f64 {
            a.iter()
                .map(|&(q, v)| {
                    v * b
                        .iter()
                        .filter(|(p, _)| *p == q)
                        .map(|(_, w)| w)
                        .sum::<f64>()
                })
                .sum()
        };
        let mut a: Vec<Vec<f64>> = cols
            .iter()
            .map(|&i| {
                cols.iter()
                    .map(|&j| dot(&self.changes[i].g, &self.changes[j].g))
                    .collect()
            })
            .collect();
        let mut gamma: Vec<f64> = cols.iter().map(|&i| dot(&self.changes[i].g, &d)).collect();
        dense_solve(&mut a, &mut gamma)?;
        // Exact: d − Σ γ g vanishes on every entry.
        let mut res: std::collections::BTreeMap<usize, f64> = d.iter().copied().collect();
        for (&i, &gm) in cols.iter().zip(&gamma) {
            for &(q, v) in &self.changes[i].g {
                *res.entry(q).or_insert(0.0) -= gm * v;
            }
        }
        let big = d.iter().fold(0.0_f64, |m, &(_, v)| m.max(v.abs()));
        if res.values().any(|v| v.abs() > 1e-13 * big) {
            return None;
        }
        let mut y = y0.to_vec();
        for (&i, &gm) in cols.iter().zip(&gamma) {
            for (yi, zi) in y.iter_mut().zip(&self.z[i]) {
                *yi += gm * zi;
            }
        }
        Some(y)
    }

    /// x = y − Z (C⁻¹ + Gᵀ Z)⁻¹ Gᵀ y for y = K₀⁻¹ r; `None` when the
    /// capacitance matrix is singular (the caller refactorises).
    pub fn correct(&self, mut y: Vec<f64>) -> Option<Vec<f64>> {
        let m = self.changes.len();
        if m == 0 {
            return Some(y);
        }
        let dot = |g: &[(usize, f64)], v: &[f64]| g.iter().map(|&(q, a)| a * v[q]).sum::<f64>();
        let mut s: Vec<Vec<f64>> = (0..m)
            .map(|a| {
                (0..m)
                    .map(|b| {
                        let d = if a == b {
                            1.0 / self.changes[a].dk
                        } else {
                            0.0
                        };
                        d + dot(&self.changes[a].g, &self.z[b])
                    })
                    .collect()
            })
            .collect();
        let mut w: Vec<f64> = (0..m).map(|a| dot(&self.changes[a].g, &y)).collect();
        dense_solve(&mut s, &mut w)?;
        for (b, zb) in self.z.iter().enumerate() {
            let wb = w[b];
            for (yi, zi) in y.iter_mut().zip(zb) {
                *yi -= wb * zi;
            }
        }
        y.iter().all(|v| v.is_finite()).then_some(y)
    }
}

/// Solve the small dense system A w = r in place (Gaussian elimination
/// with partial pivoting); `None` when a pivot vanishes.
pub fn dense_solve(a: &mut [Vec<f64>], r: &mut [f64]) -> Option<()> {
    let m = r.len();
    for c in 0..m {
        let p = (c..m).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        let scale = a[c..].iter().map(|row| row[c].abs()).fold(0.0, f64::max);
        if !(a[p][c].abs() > 1e-300 && scale.is_finite()) {
            return None;
        }
        a.swap(c, p);
        r.swap(c, p);
        for i in c + 1..m {
            let l = a[i][c] / a[c][c];
            if l != 0.0 {
                for j in c..m {
                    a[i][j] -= l * a[c][j];
                }
                r[i] -= l * r[c];
            }
        }
    }
    for c in (0..m).rev() {
        let s: f64 = (c + 1..m).map(|j| a[c][j] * r[j]).sum();
        r[c] = (r[c] - s) / a[c][c];
    }
    r.iter().all(|v| v.is_finite()).then_some(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn woodbury_equals_the_changed_matrix() {
        // K0 = tridiag(-1, 3, -1), 5 × 5; change a pair (0, 1) and entry 3.
        let n: usize = 5;
        let k0: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| match i.abs_diff(j) {
                        0 => 3.0,
                        1 => -1.0,
                        _ => 0.0,
                    })
                    .collect()
            })
            .collect();
        let changes = vec![
            Change {
                key: 7,
                g: vec![(0, -1.0), (1, 1.0)],
                dk: -0.9,
            },
            Change {
                key: 9,
                g: vec![(3, 1.0)],
                dk: 2.0,
            },
        ];
        let mut k = k0.clone();
        for c in &changes {
            for &(a, va) in &c.g {
                for &(b, vb) in &c.g {
                    k[a][b] += c.dk * va * vb;
                }
            }
        }
        let solve_with = |m: &[Vec<f64>], b: &[f64]| -> Result<Vec<f64>, ()> {
            let (mut a, mut r) = (m.to_vec(), b.to_vec());
            dense_solve(&mut a, &mut r).ok_or(())?;
            Ok(r)
        };
        let mut lr = LowRank::new();
        lr.set(changes, n, |b| solve_with(&k0, b)).unwrap();
        let r = [1.0, -2.0, 0.5, 3.0, 1.5];
        let x = lr.correct(solve_with(&k0, &r).unwrap()).unwrap();
        let exact = solve_with(&k, &r).unwrap();
        for i in 0..n {
            assert!((x[i] - exact[i]).abs() < 1e-13, "{i}");
        }
    }
}
