//! One interface for the SPD solves of every path: the sparse Cholesky
//! ([`super::cholesky`]) or conjugate gradients preconditioned by smoothed
//! aggregation ([`super::pcg`], [`super::amg`]), chosen by the scenario's
//! `solver` section.
//!
//! `kind: auto` takes the iterative solve from [`AUTO_ITERATIVE_MIN_UNKNOWNS`]
//! unknowns on — a fixed size, never a timing, so a scenario always takes the
//! same path and gives the same numbers (docs/performance.md has the
//! measurements behind the switch). Below it the direct solve is faster and
//! the paper-size results are those of the direct solver. A small-strain
//! curve with element failure switches later
//! ([`FAILURE_AUTO_ITERATIVE_MIN_UNKNOWNS`], `crate::marshall::curve_solver`).
//!
//! The iterative solver keeps its hierarchy when the matrix changes
//! ([`LinearSolver::refactor`]: a new tangent, new stiffnesses, a new contact
//! set) and rebuilds it only when a solve needs more than
//! [`REBUILD_FACTOR`] times the iterations it needed when it was built —
//! a decision on iteration counts, so still deterministic.
//!
//! On a curve with element failure the iterative solves also deflate, from
//! the hierarchy's first rebuild on, a few approximate lowest eigenvectors of
//! the damaged network, refined after each solve from its first search
//! directions ([`super::deflation`]).

use super::amg::{self, Amg, NearNull, Permutation};
use super::cholesky::SpdSolver;
use super::deflation::Deflation;
use super::sparse::Csr;
use super::{SolveError, pcg};
use serde::{Deserialize, Serialize};

/// From this many unknowns on, `kind: auto` solves iteratively.
pub const AUTO_ITERATIVE_MIN_UNKNOWNS: usize = 60_000;
/// The same for the small-strain Marshall and indirect tensile curves with
/// element failure ([`SolverConfig::for_failure`]): the sequentially linear
/// curve needs about one solve per event, which the direct solver does with
/// low-rank corrections of one factorisation (`crate::solver::lowrank`) and
/// the iterative one with a new PCG solve each. Counted as the switch counts
/// (every dof but the pinned ones). Measured (docs/performance.md, brittle):
/// the 1 mm graded specimen (60 486 free unknowns), 2636 events in 96 s
/// direct against more than 900 s iterative; the scaled 5 × 10^4 specimen
/// (150 000 counted, 148 464 free), 81 events in 89 s against 198 s.
pub const FAILURE_AUTO_ITERATIVE_MIN_UNKNOWNS: usize = 160_000;
/// Default relative residual of the iterative solve (the one at which the
/// Marshall force agrees with the direct solve to 1e-9; docs/performance.md).
pub const DEFAULT_RTOL: f64 = 1e-10;
/// Default iteration limit of one solve.
pub const DEFAULT_MAX_ITERATIONS: usize = 500;
/// A reused hierarchy is rebuilt when a solve takes more than this many
/// times (plus 5, and at least [`MIN_REUSE_LIMIT`]) the iterations of the
/// first non-trivial solve after the build.
pub const REBUILD_FACTOR: usize = 2;
/// Iterations a reused hierarchy may always take before it is rebuilt.
pub const MIN_REUSE_LIMIT: usize = 20;
/// Vectors the iterative solves of a curve with failure deflate
/// ([`super::deflation`]): the damaged specimen's global low-energy modes,
/// which the hierarchy does not represent. Measured on the paper's specimen
/// (brittle, `all_over`, `solver.kind: iterative`, docs/performance.md): with
/// 20 vectors refined by [`DEFLATION_DIRECTIONS`] directions a solve from the
/// first rebuild on (and the strength filter of `super::amg::STRENGTH_THETA`)
/// the curve's 609 solves take 36 085 iterations instead of 70 687.
pub const FAILURE_DEFLATION_VECTORS: usize = 20;
/// Search directions of each solve kept to refine the deflation vectors.
pub const DEFLATION_DIRECTIONS: usize = 10;

/// Which linear solver (scenario `solver.kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SolverKind {
    /// Direct below [`AUTO_ITERATIVE_MIN_UNKNOWNS`] unknowns (a small-strain
    /// curve with failure: [`FAILURE_AUTO_ITERATIVE_MIN_UNKNOWNS`]), iterative from there.
    #[default]
    Auto,
    /// Sparse Cholesky (faer).
    Direct,
    /// Conjugate gradients with smoothed-aggregation AMG.
    Iterative,
}

/// Scenario section `solver`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverConfig {
    /// Which solver.
    pub kind: SolverKind,
    /// Relative residual ‖b − Ax‖/‖b‖ of the iterative solve, in (0, 1e-3].
    pub rtol: f64,
    /// Most iterations of one iterative solve, in [1, 100000].
    pub max_iterations: usize,
    /// From this many unknowns on, `kind: auto` solves iteratively (not a
    /// scenario key: [`AUTO_ITERATIVE_MIN_UNKNOWNS`], or
    /// [`FAILURE_AUTO_ITERATIVE_MIN_UNKNOWNS`] for a small-strain curve with
    /// failure, `crate::marshall::curve_solver`).
    #[serde(skip, default = "default_auto_min_unknowns")]
    pub auto_min_unknowns: usize,
    /// Lowest-eigenvector estimates deflated from the iterative solves and
    /// refined by each ([`super::deflation`]); 0 for none. Not a scenario
    /// key: [`FAILURE_DEFLATION_VECTORS`] on a curve with failure
    /// ([`SolverConfig::for_failure`]), 0 elsewhere.
    #[serde(skip)]
    pub deflation: usize,
}

fn default_auto_min_unknowns() -> usize {
    AUTO_ITERATIVE_MIN_UNKNOWNS
}

impl Default for SolverConfig {
    fn default() -> Self {
        Self {
            kind: SolverKind::Auto,
            rtol: DEFAULT_RTOL,
            max_iterations: DEFAULT_MAX_ITERATIONS,
            auto_min_unknowns: AUTO_ITERATIVE_MIN_UNKNOWNS,
            deflation: 0,
        }
    }
}

impl SolverConfig {
    /// Whether a system of `n` unknowns is solved iteratively.
    pub fn iterative_for(&self, n: usize) -> bool {
        match self.kind {
            SolverKind::Auto => n >= self.auto_min_unknowns,
            SolverKind::Direct => false,
            SolverKind::Iterative => true,
        }
    }

    /// The configuration of the solves of a run with element failure:
    /// `auto` switches at [`FAILURE_AUTO_ITERATIVE_MIN_UNKNOWNS`], and the
    /// iterative solves deflate [`FAILURE_DEFLATION_VECTORS`] vectors.
    #[must_use]
    pub fn for_failure(self) -> Self {
        Self {
            auto_min_unknowns: FAILURE_AUTO_ITERATIVE_MIN_UNKNOWNS,
            deflation: FAILURE_DEFLATION_VECTORS,
            ..self
        }
    }

    /// Check the ranges.
    ///
    /// # Errors
    ///
    /// A `RangeError` naming `solver.rtol` or `solver.max_iterations`.
    pub fn validate(&self) -> Result<(), crate::material::RangeError> {
        if !(self.rtol > 0.0 && self.rtol <= 1e-3) {
            return Err(crate::material::RangeError::new(
                "solver.rtol",
                self.rtol,
                "(0, 1e-3]",
            ));
        }
        if !(1..=100_000).contains(&self.max_iterations) {
            return Err(crate::material::RangeError::new(
                "solver.max_iterations",
                self.max_iterations as f64,
                "[1, 100000]",
            ));
        }
        Ok(())
    }
}

/// What the solves of a run did (`summary.json` → `solver`).
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct SolveStats {
    /// "direct" or "iterative" (the last system's; empty before any).
    pub kind: &'static str,
    /// Unknowns of the largest system.
    pub unknowns: usize,
    /// Factorisations (direct) or hierarchy builds (iterative).
    pub setups: usize,
    /// Solves.
    pub solves: usize,
    /// Iterations over all solves (iterative; 0 for direct).
    pub iterations: usize,
    /// Most iterations of one solve.
    pub max_iterations: usize,
    /// Largest final true relative residual of a solve (iterative; `null` for direct).
    pub residual: Option<f64>,
}

impl SolveStats {
    /// Add another run's figures.
    pub fn merge(&mut self, o: &SolveStats) {
        if o.kind.is_empty() {
            return;
        }
        self.kind = o.kind;
        self.unknowns = self.unknowns.max(o.unknowns);
        self.setups += o.setups;
        self.solves += o.solves;
        self.iterations += o.iterations;
        self.max_iterations = self.max_iterations.max(o.max_iterations);
        self.residual = match (self.residual, o.residual) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        };
    }
}

#[allow(
    clippy::large_enum_variant,
    reason = "one solver per system: its size does not matter, a box would only add an indirection"
)]
enum Inner {
    Direct(SpdSolver),
    Iterative {
        /// Reverse Cuthill–McKee order of the unknowns (locality).
        perm: Permutation,
        /// The rigid-body modes in the order of `perm` (for a rebuild).
        near_null: NearNull,
        /// The hierarchy; its fine matrix is the system's while `pending` is `None`.
        amg: Amg,
        /// A newer matrix (order of `perm`) than the hierarchy's, solved with
        /// the kept hierarchy until that stops converging fast.
        pending: Option<Csr>,
        /// Iterations of the first non-trivial solve with the current hierarchy.
        baseline: Option<usize>,
        /// Approximate lowest eigenvectors (order of `perm`) deflated from the
        /// solves ([`super::deflation`]), refined after each solve from its
        /// first search directions; empty unless `cfg.deflation` > 0 and the
        /// hierarchy has been rebuilt once.
        deflation: Vec<Vec<f64>>,
    },
}

/// A factorised or preconditioned SPD system.
pub struct LinearSolver {
    inner: Inner,
    cfg: SolverConfig,
    stats: SolveStats,
}

impl LinearSolver {
    /// Set up K (n × n, lower-triangle triplets) with the solver `cfg` picks;
    /// `near_null` gives the rigid-body modes when it is iterative.
    ///
    /// # Errors
    ///
    /// `SolveError` when the matrix is not positive definite or faer fails.
    pub fn new(
        n: usize,
        lower: &[(usize, usize, f64)],
        cfg: &SolverConfig,
        near_null: impl FnOnce() -> NearNull,
    ) -> Result<Self, SolveError> {
        if cfg.iterative_for(n) {
            return Self::iterative(n, Csr::from_lower(n, lower), cfg, near_null);
        }
        Ok(Self {
            inner: Inner::Direct(SpdSolver::new(n, lower)?),
            cfg: *cfg,
            stats: SolveStats {
                kind: "direct",
                unknowns: n,
                setups: 1,
                ..SolveStats::default()
            },
        })
    }

    /// [`LinearSolver::new`] taking the triplets: on the iterative path they
    /// are freed once the matrix is built, before its hierarchy (at 10^6
    /// nodes 2.4 GB of the peak).
    ///
    /// # Errors
    ///
    /// As [`LinearSolver::new`].
    pub fn from_triplets(
        n: usize,
        lower: super::Triplets,
        cfg: &SolverConfig,
        near_null: impl FnOnce() -> NearNull,
    ) -> Result<Self, SolveError> {
        if cfg.iterative_for(n) {
            let a = Csr::from_lower(n, &lower);
            drop(lower);
            Self::iterative(n, a, cfg, near_null)
        } else {
            Self::new(n, &lower, cfg, near_null)
        }
    }

    /// The iterative solver of the matrix `a` (n × n, both triangles).
    fn iterative(
        n: usize,
        a: Csr,
        cfg: &SolverConfig,
        near_null: impl FnOnce() -> NearNull,
    ) -> Result<Self, SolveError> {
        let stats = SolveStats {
            unknowns: n,
            setups: 1,
            kind: "iterative",
            ..SolveStats::default()
        };
        let (perm, near_null, amg) = amg::ordered(a, &near_null())?;
        Ok(Self {
            inner: Inner::Iterative {
                perm,
                near_null,
                amg,
                pending: None,
                baseline: None,
                deflation: Vec::new(),
            },
            cfg: *cfg,
            stats,
        })
    }

    /// Replace the matrix by one of the same size (direct: refactorise with
    /// the symbolic analysis reused; iterative: keep the hierarchy).
    ///
    /// # Errors
    ///
    /// `SolveError` when the matrix is not positive definite or faer fails.
    pub fn refactor(&mut self, lower: &[(usize, usize, f64)]) -> Result<(), SolveError> {
        match &mut self.inner {
            Inner::Direct(s) => {
                self.stats.setups += 1;
                s.refactor(lower)
            }
            Inner::Iterative { perm, pending, .. } => {
                *pending = Some(perm.matrix(&Csr::from_lower(self.stats.unknowns, lower)));
                Ok(())
            }
        }
    }

    /// Solve K x = b (iterative: from `x0`, zero when `None`).
    ///
    /// # Errors
    ///
    /// `SolveError::NotConverged` naming the iterations and the residual.
    pub fn solve(&mut self, b: &[f64], x0: Option<&[f64]>) -> Result<Vec<f64>, SolveError> {
        self.stats.solves += 1;
        let cfg = self.cfg;
        let (perm, near_null, amg, pending, baseline, deflation) = match &mut self.inner {
            Inner::Direct(s) => return Ok(s.solve(b)),
            Inner::Iterative {
                perm,
                near_null,
                amg,
                pending,
                baseline,
                deflation,
            } => (perm, near_null, amg, pending, baseline, deflation),
        };
        let b = &perm.forward(b);
        let x0 = x0.map(|x| perm.forward(x));
        let x0 = x0.as_deref();
        // Deflation starts with the first rebuild: while the hierarchy built
        // on the undamaged network still serves, the damage has not yet made
        // the low modes that would pay for it (docs/performance.md).
        let keep_after_rebuild = if cfg.deflation > 0 {
            DEFLATION_DIRECTIONS
        } else {
            0
        };
        let keep = if self.stats.setups > 1 {
            keep_after_rebuild
        } else {
            0
        };
        let run = |amg: &Amg, w: &[Vec<f64>], a: &Csr, limit: usize, keep: usize| {
            let d = Deflation::new(a, w);
            let sol = match &d {
                Some(d) => pcg::solve_keeping(
                    a,
                    &|r| d.apply(r, &|s| amg.apply(s)),
                    b,
                    x0,
                    cfg.rtol,
                    limit,
                    keep,
                ),
                None => pcg::solve_keeping(a, &|r| amg.apply(r), b, x0, cfg.rtol, limit, keep),
            };
            sol.map(|s| (s, d))
        };
        let sol = match pending.take() {
            None => run(amg, deflation, amg.fine(), cfg.max_iterations, keep)?,
            Some(a) => {
                let limit = baseline
                    .map_or(MIN_REUSE_LIMIT, |base| REBUILD_FACTOR * base + 5)
                    .max(MIN_REUSE_LIMIT)
                    .min(cfg.max_iterations);
                match run(amg, deflation, &a, limit, keep) {
                    Ok(s) => {
                        *pending = Some(a);
                        s
                    }
                    Err(SolveError::NotConverged { .. }) => {
                        // Rebuild on the current matrix and start over.
                        *amg = Amg::new(a, near_null)?;
                        *baseline = None;
                        self.stats.setups += 1;
                        self.stats.iterations += limit;
                        run(
                            amg,
                            deflation,
                            amg.fine(),
                            cfg.max_iterations,
                            keep_after_rebuild,
                        )?
                    }
                    Err(e) => return Err(e),
                }
            }
        };
        let (sol, used) = sol;
        if cfg.deflation > 0 && !sol.directions.is_empty() {
            let (w, aw) = used
                .as_ref()
                .map_or((&[][..], &[][..]), |d| (d.w(), d.aw()));
            *deflation = super::deflation::recycle(w, aw, &sol.directions, cfg.deflation);
        }
        // A trivial solve (b = 0) sets no baseline.
        if baseline.is_none() && sol.iterations > 0 {
            *baseline = Some(sol.iterations);
        }
        self.stats.iterations += sol.iterations;
        self.stats.max_iterations = self.stats.max_iterations.max(sol.iterations);
        self.stats.residual = Some(
            self.stats
                .residual
                .map_or(sol.residual, |r| r.max(sol.residual)),
        );
        Ok(perm.backward(&sol.x))
    }

    /// Solve K X = B for several right-hand sides (direct: in one block;
    /// iterative: one after the other, from zero).
    ///
    /// # Errors
    ///
    /// As [`LinearSolver::solve`].
    pub fn solve_many(&mut self, b: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, SolveError> {
        if let Inner::Direct(s) = &self.inner {
            self.stats.solves += b.len();
            return Ok(s.solve_many(b));
        }
        b.iter().map(|c| self.solve(c, None)).collect()
    }

    /// Size.
    pub fn n(&self) -> usize {
        self.stats.unknowns
    }

    /// What the solves did so far.
    pub fn stats(&self) -> &SolveStats {
        &self.stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_switches_at_a_fixed_size_later_with_failure() {
        let auto = SolverConfig::default();
        assert!(!auto.iterative_for(AUTO_ITERATIVE_MIN_UNKNOWNS - 1));
        assert!(auto.iterative_for(AUTO_ITERATIVE_MIN_UNKNOWNS));
        let failure = auto.for_failure();
        assert!(!failure.iterative_for(FAILURE_AUTO_ITERATIVE_MIN_UNKNOWNS - 1));
        // The measured 5 × 10^4-particle specimen (3 × 50 000 counted) is direct.
        assert!(!failure.iterative_for(3 * 50_000));
        assert!(failure.iterative_for(FAILURE_AUTO_ITERATIVE_MIN_UNKNOWNS));
        // An explicit kind stays as it is.
        for kind in [SolverKind::Direct, SolverKind::Iterative] {
            let cfg = SolverConfig { kind, ..auto };
            assert_eq!(cfg.iterative_for(10), cfg.for_failure().iterative_for(10));
        }
        // Not a scenario key: a scenario's `solver` section reads and writes as before.
        let read: SolverConfig = serde_yaml::from_str("kind: auto").unwrap();
        assert_eq!(read, auto);
        assert!(
            !serde_yaml::to_string(&failure)
                .unwrap()
                .contains("auto_min")
        );
    }
}
