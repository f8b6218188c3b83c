//! Sparse symmetric positive definite solves with faer's supernodal Cholesky.
//!
//! Fill-reducing ordering: approximate minimum degree (faer's default); for
//! systems of more than [`ND_MIN_UNKNOWNS`] unknowns nested dissection by
//! METIS ([`super::metis`]) and by level structures ([`super::ordering`])
//! are analysed too and the ordering with the smallest factor is kept (the
//! strategy of CHOLMOD, which tries METIS after AMD). Measured factors are in
//! docs/performance.md ("Fill-reducing ordering").

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    LltRef, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat};
use faer::{Conj, Par, Side};

/// Above this many unknowns nested dissection is tried besides AMD.
pub const ND_MIN_UNKNOWNS: usize = 20_000;

/// Which fill-reducing ordering a factorisation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ordering {
    /// Approximate minimum degree.
    Amd,
    /// Nested dissection by level structures.
    NestedDissection,
    /// Nested dissection by METIS ([`super::metis`]).
    Metis,
}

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
    /// The eigen-solve of the rigidity check did not converge.
    #[error(
        "the rigidity check's eigen-solve (LOBPCG) did not converge: eigen-residual {} of max K_ii after {iterations} iterations (needs {}); the network is probably nearly a mechanism: allowed: a denser specimen or more elements per node (network.min_per_node, network.target_elements), or solver.kind = direct",
        crate::numfmt::fmt_num(*residual_ratio),
        crate::numfmt::fmt_num(*tol_ratio)
    )]
    EigenNotConverged {
        /// Iterations done.
        iterations: usize,
        /// Largest ‖K x − θ x‖ / max K_ii.
        residual_ratio: f64,
        /// The bound asked for, / max K_ii.
        tol_ratio: f64,
    },
    /// The co-rotational Newton solve used its iterations without reaching
    /// its tolerance (nor the rounding floor near it).
    #[error(
        "Newton did not converge: largest residual {} N after {iterations} iterations (needs {} N)",
        crate::numfmt::fmt_num(*residual),
        crate::numfmt::fmt_num(*tol)
    )]
    NewtonNotConverged {
        /// Iterations done.
        iterations: usize,
        /// Largest free-dof residual at the end, N.
        residual: f64,
        /// The tolerance asked for, N.
        tol: f64,
    },
    /// The iterative solve did not reach its tolerance.
    #[error(
        "the iterative solve did not converge: relative residual {} after {iterations} iterations (solver.rtol = {}); allowed: more iterations (solver.max_iterations, at most 100000), a looser solver.rtol (at most 1e-3), or solver.kind = direct",
        crate::numfmt::fmt_num(*residual),
        crate::numfmt::fmt_num(*rtol)
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// True relative residual ‖b − Ax‖/‖b‖ at the end.
        residual: f64,
        /// The tolerance asked for.
        rtol: f64,
    },
}

/// A factorised SPD matrix; the symbolic part can be reused for a new
/// matrix of the same pattern.
pub struct SpdSolver {
    n: usize,
    symbolic: SymbolicCholesky<usize>,
    ordering: Ordering,
    values: Vec<f64>,
    matrix: SparseColMat<usize, f64>,
    /// The triplets' (row, column) sequence of `matrix` and its sort order,
    /// so a refactorisation with the same sequence (the stepping loop's new
    /// stiffnesses) fills the values without sorting again.
    pattern: Pattern,
    solve_scratch: std::cell::RefCell<MemBuffer>,
}

/// The (row, column) sequence of a matrix's triplets and faer's order of
/// their values (duplicates summed the same way as from the triplets).
struct Pattern {
    pairs: Vec<(u32, u32)>,
    argsort: Argsort<usize>,
}

impl Pattern {
    fn same(&self, lower: &[(usize, usize, f64)]) -> bool {
        self.pairs.len() == lower.len()
            && self
                .pairs
                .iter()
                .zip(lower)
                .all(|(&(r, c), &(lr, lc, _))| r as usize == lr && c as usize == lc)
    }
}

#[allow(
    clippy::cast_possible_truncation,
    reason = "equation numbers of a direct solve: the memory check refuses systems anywhere near 2^32 unknowns"
)]
fn build(
    n: usize,
    lower: &[(usize, usize, f64)],
) -> Result<(SparseColMat<usize, f64>, Pattern), SolveError> {
    let idx: Vec<Pair<usize, usize>> = lower
        .iter()
        .map(|&(row, col, _)| Pair { row, col })
        .collect();
    let (symbolic, argsort) =
        SymbolicSparseColMat::try_new_from_indices(n, n, &idx).map_err(faer_err)?;
    let pairs = idx.iter().map(|p| (p.row as u32, p.col as u32)).collect();
    let matrix = fill(symbolic, &argsort, lower)?;
    Ok((matrix, Pattern { pairs, argsort }))
}

/// The matrix of structure `symbolic` with the triplets' values, in the
/// order `argsort` gives (duplicates summed as from the triplets).
fn fill(
    symbolic: SymbolicSparseColMat<usize>,
    argsort: &Argsort<usize>,
    lower: &[(usize, usize, f64)],
) -> Result<SparseColMat<usize, f64>, SolveError> {
    let values: Vec<f64> = lower.iter().map(|t| t.2).collect();
    SparseColMat::new_from_argsort(symbolic, argsort, &values).map_err(faer_err)
}

fn faer_err(e: impl std::fmt::Debug) -> SolveError {
    SolveError::Faer(format!("{e:?}"))
}

/// Symbolic analysis under AMD, and for large systems under METIS's and the
/// level-structure nested dissection too; the one with the fewest factor
/// entries wins (ties: the earlier of AMD, METIS, level structures).
fn analyse(
    n: usize,
    lower: &[(usize, usize, f64)],
    m: &SparseColMat<usize, f64>,
) -> Result<(SymbolicCholesky<usize>, Ordering), SolveError> {
    let amd = factorize_symbolic_cholesky(
        m.symbolic(),
        Side::Lower,
        SymmetricOrdering::Amd,
        Default::default(),
    )
    .map_err(faer_err)?;
    if n <= ND_MIN_UNKNOWNS {
        return Ok((amd, Ordering::Amd));
    }
    let graph = super::ordering::Graph::from_lower(n, lower);
    let custom = |fwd: &[usize]| {
        let mut inv = vec![0usize; n];
        for (k, &v) in fwd.iter().enumerate() {
            inv[v] = k;
        }
        let perm = faer::perm::PermRef::new_checked(fwd, &inv, n);
        factorize_symbolic_cholesky(
            m.symbolic(),
            Side::Lower,
            SymmetricOrdering::Custom(perm),
            Default::default(),
        )
        .map_err(faer_err)
    };
    // A candidate faer cannot analyse is left out (AMD stays).
    let mut best = (amd, Ordering::Amd);
    if let Some(Ok(metis)) = super::metis::node_nd(&graph).map(|fwd| custom(&fwd)) {
        if metis.len_val() < best.0.len_val() {
            best = (metis, Ordering::Metis);
        }
    }
    if let Ok(nd) = custom(&super::ordering::nested_dissection(&graph)) {
        if nd.len_val() < best.0.len_val() {
            best = (nd, Ordering::NestedDissection);
        }
    }
    Ok(best)
}

impl SpdSolver {
    /// Factorise the n × n matrix given by its lower-triangle triplets (duplicates are summed).
    ///
    /// # Errors
    ///
    /// `SolveError` when the matrix is not positive definite (a mechanism or a floating part) or faer fails.
    pub fn new(n: usize, lower: &[(usize, usize, f64)]) -> Result<Self, SolveError> {
        let (matrix, pattern) = build(n, lower)?;
        let (symbolic, ordering) = analyse(n, lower, &matrix)?;
        let values = factor(&symbolic, &matrix, n)?;
        let scratch = MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq))
            .map_err(faer_err)?;
        Ok(Self {
            n,
            symbolic,
            ordering,
            values,
            matrix,
            pattern,
            solve_scratch: std::cell::RefCell::new(scratch),
        })
    }

    /// Refactorise a matrix with the same pattern, reusing the symbolic analysis.
    ///
    /// # Errors
    ///
    /// `SolveError` when the matrix is not positive definite (a mechanism or a floating part) or faer fails.
    pub fn refactor(&mut self, lower: &[(usize, usize, f64)]) -> Result<(), SolveError> {
        let (matrix, pattern) = if self.pattern.same(lower) {
            let symbolic = self.matrix.symbolic().to_owned().map_err(faer_err)?;
            (fill(symbolic, &self.pattern.argsort, lower)?, None)
        } else {
            let (matrix, pattern) = build(self.n, lower)?;
            (matrix, Some(pattern))
        };
        self.values = factor(&self.symbolic, &matrix, self.n)?;
        // The matrix and its pattern change together, after a successful factorisation.
        self.matrix = matrix;
        if let Some(pattern) = pattern {
            self.pattern = pattern;
        }
        Ok(())
    }

    /// Size.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The fill-reducing ordering in use.
    pub fn ordering(&self) -> Ordering {
        self.ordering
    }

    /// Entries of the Cholesky factor.
    pub fn factor_entries(&self) -> usize {
        self.symbolic.len_val()
    }

    /// Solve K x = b.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = faer::Mat::<f64>::from_fn(self.n, 1, |i, _| b[i]);
        let mut scratch = self.solve_scratch.borrow_mut();
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            x.as_mut(),
            Par::Seq,
            MemStack::new(&mut scratch),
        );
        (0..self.n).map(|i| x[(i, 0)]).collect()
    }

    /// Solve K X = B for the columns of B at once: the factor is read once
    /// for all of them (a block of 4 costs about twice one column here, on
    /// the paper's specimen). One column is [`SpdSolver::solve`] itself.
    pub fn solve_many(&self, b: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let k = b.len();
        if k <= 1 {
            return b.iter().map(|c| self.solve(c)).collect();
        }
        let mut x = faer::Mat::<f64>::from_fn(self.n, k, |i, j| b[j][i]);
        let mut scratch = MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(k, Par::Seq));
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            x.as_mut(),
            Par::Seq,
            MemStack::new(&mut scratch),
        );
        (0..k).map(|j| x.col(j).iter().copied().collect()).collect()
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
    symbolic: &SymbolicCholesky<usize>,
    m: &SparseColMat<usize, f64>,
    n: usize,
) -> Result<Vec<f64>, SolveError> {
    let mut values = Vec::new();
    values
        .try_reserve_exact(symbolic.len_val())
        .map_err(faer_err)?;
    values.resize(symbolic.len_val(), 0.0);
    let mut scratch = MemBuffer::try_new(
        symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
    )
    .map_err(faer_err)?;
    symbolic
        .factorize_numeric_llt(
            &mut values,
            m.as_ref(),
            Side::Lower,
            Default::default(),
            Par::Seq,
            MemStack::new(&mut scratch),
            Default::default(),
        )
        .map_err(|e| match e {
            faer::linalg::solvers::LltError::NonPositivePivot { index } => {
                SolveError::NotPositiveDefinite { pivot: index, n }
            }
            #[allow(unreachable_patterns)]
            other => faer_err(other),
        })?;
    Ok(values)
}
