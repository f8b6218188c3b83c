//! Sparse symmetric positive definite solves with faer's supernodal Cholesky.

use faer::Side;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};

/// Why a system could not be solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// The matrix is not positive definite (a mechanism or a floating part).
    #[error(
        "stiffness matrix is not positive definite (pivot {pivot} of {n}): the network has a mechanism or a floating part"
    )]
    NotPositiveDefinite {
        /// Pivot index (in faer's fill-reducing order).
        pivot: usize,
        /// Matrix size.
        n: usize,
    },
    /// faer could not build the matrix or its factorisation.
    #[error("sparse factorisation failed: {0}")]
    Faer(String),
}

/// A factorised SPD matrix; the symbolic part can be reused for a new
/// matrix of the same pattern.
pub struct SpdSolver {
    n: usize,
    symbolic: SymbolicLlt<usize>,
    llt: Llt<usize, f64>,
    matrix: SparseColMat<usize, f64>,
}

fn build(n: usize, lower: &[(usize, usize, f64)]) -> Result<SparseColMat<usize, f64>, SolveError> {
    let t: Vec<Triplet<usize, usize, f64>> = lower
        .iter()
        .map(|&(r, c, v)| Triplet::new(r, c, v))
        .collect();
    SparseColMat::try_new_from_triplets(n, n, &t).map_err(|e| SolveError::Faer(format!("{e:?}")))
}

impl SpdSolver {
    /// Factorise the n × n matrix given by its lower-triangle triplets (duplicates are summed).
    pub fn new(n: usize, lower: &[(usize, usize, f64)]) -> Result<Self, SolveError> {
        let matrix = build(n, lower)?;
        let symbolic = SymbolicLlt::try_new(matrix.symbolic(), Side::Lower)
            .map_err(|e| SolveError::Faer(format!("{e:?}")))?;
        let llt = factor(&symbolic, &matrix, n)?;
        Ok(Self {
            n,
            symbolic,
            llt,
            matrix,
        })
    }

    /// Refactorise a matrix with the same pattern, reusing the symbolic analysis.
    pub fn refactor(&mut self, lower: &[(usize, usize, f64)]) -> Result<(), SolveError> {
        let matrix = build(self.n, lower)?;
        self.llt = factor(&self.symbolic, &matrix, self.n)?;
        self.matrix = matrix;
        Ok(())
    }

    /// Size.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Solve K x = b.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        use faer::linalg::solvers::Solve;
        let mut x = faer::Mat::<f64>::from_fn(self.n, 1, |i, _| b[i]);
        self.llt.solve_in_place(x.as_mut());
        (0..self.n).map(|i| x[(i, 0)]).collect()
    }

    /// y = K x (from the stored lower triangle).
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n];
        let m = self.matrix.as_ref();
        for c in 0..self.n {
            let rows = m.row_idx_of_col_raw(c);
            let vals = m.val_of_col(c);
            for (&r, &v) in rows.iter().zip(vals.iter()) {
                y[r] += v * x[c];
                if r != c {
                    y[c] += v * x[r];
                }
            }
        }
        y
    }

    /// Largest diagonal entry.
    pub fn max_diagonal(&self) -> f64 {
        let m = self.matrix.as_ref();
        let mut d: f64 = 0.0;
        for c in 0..self.n {
            for (&r, &v) in m.row_idx_of_col_raw(c).iter().zip(m.val_of_col(c).iter()) {
                if r == c {
                    d = d.max(v);
                }
            }
        }
        d
    }
}

fn factor(
    symbolic: &SymbolicLlt<usize>,
    m: &SparseColMat<usize, f64>,
    n: usize,
) -> Result<Llt<usize, f64>, SolveError> {
    Llt::try_new_with_symbolic(symbolic.clone(), m.as_ref(), Side::Lower).map_err(|e| match e {
        faer::sparse::linalg::LltError::Numeric(
            faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index },
        ) => SolveError::NotPositiveDefinite { pivot: index, n },
        #[allow(unreachable_patterns)]
        other => SolveError::Faer(format!("{other:?}")),
    })
}
