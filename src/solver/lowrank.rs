//! A factorised matrix plus a few rank-one changes (Sherman–Morrison–Woodbury):
//! K = K₀ + Σ_e Δk_e g_e g_eᵀ = K₀ + G C Gᵀ, solved with the factor of K₀ as
//!
//! ```text
//!   y = K₀⁻¹ r,   Z = K₀⁻¹ G,   (C⁻¹ + Gᵀ Z) w = Gᵀ y,   x = y − Z w.
//! ```
//!
//! Each column z_e = K₀⁻¹ g_e is one solve, made once while the element
//! stays in the set; the capacitance matrix is m × m (m changed elements).
//! A needed column is solved in one block with those of the changes the
//! caller expects next, kept as spares (at most 64, the oldest dropped) until
//! they are needed; a new factorisation starts a new `LowRank`.
//! The failure path ([`crate::marshall::run`]) damages one element per event,
//! so an event costs two triangular solves instead of an assembly and a
//! factorisation; the caller refactorises when m reaches its limit and checks
//! every corrected solution's residual through the elements.

/// A sparse vector: (index, value) pairs.
pub type Entries = Vec<(usize, f64)>;

/// One rank-one change: its key (an element id), the sparse vector g
/// (equation, value) and Δk.
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    /// Identifies the change across calls (its z is kept while it stays).
    pub key: usize,
    /// The sparse vector g (equation number, value).
    pub g: Entries,
    /// Δk (any sign, nonzero).
    pub dk: f64,
}

/// The kept columns z_e = K₀⁻¹ g_e, and spare columns of elements not
/// (yet) changed that were solved in the same block as a needed one.
#[derive(Debug, Clone, Default)]
pub struct LowRank {
    changes: Vec<Change>,
    z: Vec<Vec<f64>>,
    spare: Vec<Spare>,
}

/// A column solved ahead for a likely change: its key, g and z = K₀⁻¹ g.
#[derive(Debug, Clone)]
struct Spare {
    key: usize,
    g: Entries,
    z: Vec<f64>,
}

/// Most spare columns held (the oldest go first).
pub(crate) const MAX_SPARE: usize = 64;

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

    /// Replace the set of changes. `solve0` solves K₀ Z = B for a block of
    /// columns; it is called once, for the changes whose column is neither
    /// held nor spare, together with up to `block` minus their number of
    /// `likely` ones (key, g: changes expected next, most likely first),
    /// whose columns are kept as spares. A block of several columns costs
    /// little more than one (the factor is read once), so a good guess saves
    /// the next event its solve; a column is the same whether it was solved
    /// alone or in a block, up to rounding.
    ///
    /// # Errors
    ///
    /// The error of `solve0`.
    pub fn set<E>(
        &mut self,
        changes: Vec<Change>,
        likely: &[(usize, Entries)],
        block: usize,
        n: usize,
        mut solve0: impl FnMut(&[Vec<f64>]) -> Result<Vec<Vec<f64>>, E>,
    ) -> Result<(), E> {
        let mut z: Vec<Vec<f64>> = Vec::with_capacity(changes.len());
        let mut missing = Vec::new();
        for (i, c) in changes.iter().enumerate() {
            let held = self
                .changes
                .iter()
                .position(|o| o.key == c.key && o.g == c.g)
                .map(|i| std::mem::take(&mut self.z[i]))
                .filter(|col| !col.is_empty());
            let spare = || {
                self.spare
                    .iter()
                    .position(|o| o.key == c.key && o.g == c.g)
                    .map(|i| self.spare.remove(i).z)
            };
            match held.or_else(spare) {
                Some(col) => z.push(col),
                None => {
                    z.push(Vec::new());
                    missing.push(i);
                }
            }
        }
        if !missing.is_empty() {
            let extra: Vec<&(usize, Entries)> = likely
                .iter()
                .filter(|(key, g)| {
                    !g.is_empty()
                        && !changes.iter().any(|c| c.key == *key)
                        && !self.spare.iter().any(|o| o.key == *key && o.g == *g)
                })
                .take(block.saturating_sub(missing.len()))
                .collect();
            let dense = |g: &[(usize, f64)]| {
                let mut v = vec![0.0; n];
                for &(q, a) in g {
                    v[q] += a;
                }
                v
            };
            let rhs: Vec<Vec<f64>> = missing
                .iter()
                .map(|&i| dense(&changes[i].g))
                .chain(extra.iter().map(|(_, g)| dense(g)))
                .collect();
            let cols = solve0(&rhs)?;
            assert_eq!(
                cols.len(),
                rhs.len(),
                "solve0 returns one column per right-hand side"
            );
            let mut cols = cols.into_iter();
            for (&i, col) in missing.iter().zip(&mut cols) {
                z[i] = col;
            }
            for ((key, g), col) in extra.into_iter().zip(cols) {
                self.spare.push(Spare {
                    key: *key,
                    g: g.clone(),
                    z: col,
                });
            }
            if self.spare.len() > MAX_SPARE {
                self.spare.drain(..self.spare.len() - MAX_SPARE);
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
        let z: Vec<&[f64]> = cols.iter().map(|&i| self.z[i].as_slice()).collect();
        super::par::add_columns(&mut y, &gamma, &z);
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
        // y −= w_b z_b as y += (−w_b) z_b: the same rounding.
        let minus: Vec<f64> = w.iter().map(|v| -v).collect();
        let z: Vec<&[f64]> = self.z.iter().map(Vec::as_slice).collect();
        super::par::add_columns(&mut y, &minus, &z);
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
        lr.set(changes, &[], 1, n, |b| {
            b.iter().map(|c| solve_with(&k0, c)).collect()
        })
        .unwrap();
        let r = [1.0, -2.0, 0.5, 3.0, 1.5];
        let x = lr.correct(solve_with(&k0, &r).unwrap()).unwrap();
        let exact = solve_with(&k, &r).unwrap();
        for i in 0..n {
            assert!((x[i] - exact[i]).abs() < 1e-13, "{i}");
        }
    }

    #[test]
    fn a_spare_column_saves_the_next_change_its_solve() {
        // K0 = diag(2, 3, 4, 5); the first set needs element 1's column and
        // solves element 2's with it; the second set (1 and 2) solves nothing.
        let n: usize = 4;
        let d = [2.0, 3.0, 4.0, 5.0];
        let calls = std::cell::Cell::new(0usize);
        let solve = |b: &[Vec<f64>]| -> Result<Vec<Vec<f64>>, ()> {
            calls.set(calls.get() + b.len());
            Ok(b.iter()
                .map(|c| c.iter().zip(&d).map(|(v, k)| v / k).collect())
                .collect())
        };
        let change = |key: usize, dk: f64| Change {
            key,
            g: vec![(key, 1.0), (key + 1, -1.0)],
            dk,
        };
        let likely = [(2, change(2, 0.0).g), (0, Vec::new())];
        let mut lr = LowRank::new();
        lr.set(vec![change(1, -0.5)], &likely, 4, n, solve).unwrap();
        assert_eq!(calls.get(), 2, "element 1 and the likely element 2");
        lr.set(vec![change(1, -0.7), change(2, 1.5)], &[], 4, n, solve)
            .unwrap();
        assert_eq!(calls.get(), 2, "both columns were held");
        let r = [1.0, -2.0, 0.5, 3.0];
        let y: Vec<f64> = r.iter().zip(&d).map(|(v, k)| v / k).collect();
        let x = lr.correct(y).unwrap();
        let mut k: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| if i == j { d[i] } else { 0.0 }).collect())
            .collect();
        for (key, dk) in [(1, -0.7), (2, 1.5)] {
            for &(a, va) in &change(key, dk).g {
                for &(b, vb) in &change(key, dk).g {
                    k[a][b] += dk * va * vb;
                }
            }
        }
        let mut exact = r.to_vec();
        dense_solve(&mut k, &mut exact).unwrap();
        for i in 0..n {
            assert!((x[i] - exact[i]).abs() < 1e-13, "{i}");
        }
    }
}
