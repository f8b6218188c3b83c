//! Compressed sparse row matrices for the iterative solver ([`super::amg`],
//! [`super::pcg`]): built from the lower-triangle triplets of
//! [`super::assemble`], products and transposes for the Galerkin coarse
//! operators; products on fixed row chunks in parallel ([`super::par`]),
//! everything else sequential in a fixed order (bit-reproducible for any
//! thread count).

#![allow(
    clippy::cast_possible_truncation,
    reason = "column indices are u32: the memory check refuses systems anywhere near 2^32 unknowns"
)]

/// A square or rectangular sparse matrix in CSR form, columns sorted in each row.
#[derive(Debug, Clone, PartialEq)]
pub struct Csr {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Row pointers (`rows + 1`).
    pub ptr: Vec<usize>,
    /// Column of each entry.
    pub col: Vec<u32>,
    /// Value of each entry.
    pub val: Vec<f64>,
}

impl Csr {
    /// The full symmetric n × n matrix of lower-triangle triplets (row ≥ col;
    /// duplicates summed in triplet order).
    pub fn from_lower(n: usize, lower: &[(usize, usize, f64)]) -> Self {
        let mut count = vec![0usize; n + 1];
        for &(r, c, _) in lower {
            count[r + 1] += 1;
            if r != c {
                count[c + 1] += 1;
            }
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let total = count[n];
        let mut next = count.clone();
        let mut col = vec![0u32; total];
        let mut val = vec![0.0; total];
        for &(r, c, v) in lower {
            col[next[r]] = c as u32;
            val[next[r]] = v;
            next[r] += 1;
            if r != c {
                col[next[c]] = r as u32;
                val[next[c]] = v;
                next[c] += 1;
            }
        }
        Self::compress(n, n, &count, col, val)
    }

    /// Rows given as unsorted (column, value) runs in `ptr` → sorted, duplicates
    /// summed in their order of appearance (a stable sort keeps it fixed).
    fn compress(rows: usize, cols: usize, ptr: &[usize], col: Vec<u32>, val: Vec<f64>) -> Self {
        let mut out_ptr = Vec::with_capacity(rows + 1);
        out_ptr.push(0);
        let mut out_col = Vec::with_capacity(col.len());
        let mut out_val = Vec::with_capacity(col.len());
        let mut idx: Vec<usize> = Vec::new();
        for r in 0..rows {
            idx.clear();
            idx.extend(ptr[r]..ptr[r + 1]);
            idx.sort_by_key(|&k| col[k]);
            let start = out_col.len();
            for &k in &idx {
                if out_col.len() > start && out_col[out_col.len() - 1] == col[k] {
                    let last = out_val.len() - 1;
                    out_val[last] += val[k];
                } else {
                    out_col.push(col[k]);
                    out_val.push(val[k]);
                }
            }
            out_ptr.push(out_col.len());
        }
        Self {
            rows,
            cols,
            ptr: out_ptr,
            col: out_col,
            val: out_val,
        }
    }

    /// Stored entries.
    pub fn nnz(&self) -> usize {
        self.col.len()
    }

    /// y = A x (rows in parallel chunks, [`super::par`]; each row's sum in
    /// entry order, so the result does not depend on the thread count).
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        let parts = super::par::chunks_by_work(&self.ptr);
        super::par::for_parts(&mut y[..self.rows], parts, |rows, out| {
            for (r, yr) in rows.zip(out.iter_mut()) {
                let mut s = 0.0;
                for k in self.ptr[r]..self.ptr[r + 1] {
                    s += self.val[k] * x[self.col[k] as usize];
                }
                *yr = s;
            }
        });
    }

    /// The diagonal (zero where no entry is stored).
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.rows)
            .map(|r| {
                (self.ptr[r]..self.ptr[r + 1])
                    .find(|&k| self.col[k] as usize == r)
                    .map_or(0.0, |k| self.val[k])
            })
            .collect()
    }

    /// Aᵀ.
    pub fn transpose(&self) -> Self {
        let mut count = vec![0usize; self.cols + 1];
        for &c in &self.col {
            count[c as usize + 1] += 1;
        }
        for i in 0..self.cols {
            count[i + 1] += count[i];
        }
        let mut next = count.clone();
        let mut col = vec![0u32; self.nnz()];
        let mut val = vec![0.0; self.nnz()];
        for r in 0..self.rows {
            for k in self.ptr[r]..self.ptr[r + 1] {
                let c = self.col[k] as usize;
                col[next[c]] = r as u32;
                val[next[c]] = self.val[k];
                next[c] += 1;
            }
        }
        // Rows of Aᵀ come out sorted (rows of A visited in order).
        Self {
            rows: self.cols,
            cols: self.rows,
            ptr: count,
            col,
            val,
        }
    }

    /// A B (Gustavson's row-by-row product with a dense accumulator; rows in
    /// parallel chunks, each row the same sum whichever chunk holds it).
    pub fn matmul(&self, b: &Csr) -> Self {
        let parts = super::par::chunks_by_work(&self.ptr);
        let pieces = super::par::map_parts(&parts, |rows| {
            let mut acc = vec![0.0; b.cols];
            let mut mark = vec![usize::MAX; b.cols];
            let mut len = Vec::with_capacity(rows.len());
            let mut col: Vec<u32> = Vec::new();
            let mut val = Vec::new();
            let mut row_cols: Vec<u32> = Vec::new();
            for r in rows {
                row_cols.clear();
                for k in self.ptr[r]..self.ptr[r + 1] {
                    let (a, v) = (self.col[k] as usize, self.val[k]);
                    for q in b.ptr[a]..b.ptr[a + 1] {
                        let c = b.col[q] as usize;
                        if mark[c] != r {
                            mark[c] = r;
                            acc[c] = 0.0;
                            row_cols.push(c as u32);
                        }
                        acc[c] += v * b.val[q];
                    }
                }
                row_cols.sort_unstable();
                for &c in &row_cols {
                    col.push(c);
                    val.push(acc[c as usize]);
                }
                len.push(row_cols.len());
            }
            (len, col, val)
        });
        let total: usize = pieces.iter().map(|p| p.1.len()).sum();
        let mut ptr = Vec::with_capacity(self.rows + 1);
        ptr.push(0);
        let mut col = Vec::with_capacity(total);
        let mut val = Vec::with_capacity(total);
        for (len, c, v) in pieces {
            for l in len {
                let last = ptr[ptr.len() - 1];
                ptr.push(last + l);
            }
            col.extend_from_slice(&c);
            val.extend_from_slice(&v);
        }
        Self {
            rows: self.rows,
            cols: b.cols,
            ptr,
            col,
            val,
        }
    }

    /// (A + Aᵀ)/2 of a square matrix that is symmetric up to rounding.
    pub fn symmetrised(&self) -> Self {
        let t = self.transpose();
        let mut ptr = Vec::with_capacity(self.rows + 1);
        ptr.push(0);
        let mut col = Vec::with_capacity(self.nnz());
        let mut val = Vec::with_capacity(self.nnz());
        for r in 0..self.rows {
            let (mut p, mut q) = (self.ptr[r], t.ptr[r]);
            let (pe, qe) = (self.ptr[r + 1], t.ptr[r + 1]);
            while p < pe || q < qe {
                let cp = if p < pe { self.col[p] } else { u32::MAX };
                let cq = if q < qe { t.col[q] } else { u32::MAX };
                let c = cp.min(cq);
                let mut v = 0.0;
                if cp == c {
                    v += self.val[p];
                    p += 1;
                }
                if cq == c {
                    v += t.val[q];
                    q += 1;
                }
                col.push(c);
                val.push(0.5 * v);
            }
            ptr.push(col.len());
        }
        Self {
            rows: self.rows,
            cols: self.cols,
            ptr,
            col,
            val,
        }
    }

    /// Lower-triangle triplets (row ≥ col), for the direct coarse solve.
    pub fn lower_triplets(&self) -> Vec<(usize, usize, f64)> {
        let mut t = Vec::with_capacity(self.nnz() / 2 + self.rows);
        for r in 0..self.rows {
            for k in self.ptr[r]..self.ptr[r + 1] {
                let c = self.col[k] as usize;
                if c <= r {
                    t.push((r, c, self.val[k]));
                }
            }
        }
        t
    }
}

/// Dot product in index order.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Euclidean norm.
pub fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense(m: &Csr) -> Vec<Vec<f64>> {
        let mut d = vec![vec![0.0; m.cols]; m.rows];
        for r in 0..m.rows {
            for k in m.ptr[r]..m.ptr[r + 1] {
                d[r][m.col[k] as usize] += m.val[k];
            }
        }
        d
    }

    #[test]
    fn from_lower_mirrors_and_sums() {
        let m = Csr::from_lower(
            3,
            &[
                (0, 0, 2.0),
                (1, 0, -1.0),
                (1, 1, 2.0),
                (1, 0, -0.5),
                (2, 2, 1.0),
            ],
        );
        assert_eq!(
            dense(&m),
            vec![
                vec![2.0, -1.5, 0.0],
                vec![-1.5, 2.0, 0.0],
                vec![0.0, 0.0, 1.0]
            ]
        );
        assert_eq!(m.diagonal(), vec![2.0, 2.0, 1.0]);
    }

    #[test]
    fn product_and_transpose_match_dense() {
        let a = Csr::from_lower(
            3,
            &[
                (0, 0, 4.0),
                (2, 0, 1.0),
                (1, 1, 3.0),
                (2, 1, -2.0),
                (2, 2, 5.0),
            ],
        );
        let p = Csr::compress(
            3,
            2,
            &[0, 1, 3, 4],
            vec![0, 0, 1, 1],
            vec![1.0, 0.5, 2.0, -1.0],
        );
        let ap = a.matmul(&p);
        let c = p.transpose().matmul(&ap).symmetrised();
        let (da, dp) = (dense(&a), dense(&p));
        for i in 0..2 {
            for j in 0..2 {
                let mut s = 0.0;
                for r in 0..3 {
                    for q in 0..3 {
                        s += dp[r][i] * da[r][q] * dp[q][j];
                    }
                }
                assert!((dense(&c)[i][j] - s).abs() < 1e-12);
            }
        }
        let mut y = vec![0.0; 3];
        a.mul_vec(&[1.0, 2.0, 3.0], &mut y);
        assert_eq!(y, vec![7.0, 0.0, 12.0]);
    }
}
