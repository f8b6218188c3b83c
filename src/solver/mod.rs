//! Linear algebra of the network: sparse assembly of Eqn (5) blocks and a
//! sparse supernodal Cholesky (faer) that keeps its symbolic factorisation
//! for reuse across steps, with an AMD or nested-dissection ordering
//! ([`metis`], [`ordering`]). faer is built without rayon and called with `Par::Seq`,
//! so every solve is sequential and bit-reproducible. [`element`] is the
//! connection element (Eqn 5) the network builds and the solver assembles; the
//! solver imports nothing from the modules above it (but the range error
//! type and the number format of its messages).
//!
//! Large systems go to conjugate gradients ([`pcg`]) preconditioned by
//! smoothed-aggregation multigrid ([`amg`]) on CSR matrices ([`sparse`]);
//! [`linear`] is the one interface every path calls and picks between them.

pub mod amg;
pub mod assembly;
pub mod cholesky;
pub mod corotational;
pub mod deflation;
pub mod element;
pub mod linear;
pub mod lobpcg;
pub mod lowrank;
pub mod metis;
pub mod ordering;
pub mod par;
pub mod pcg;
pub mod sparse;
pub mod viscoelastic;

pub use assembly::{Dofs, Frame, Triplets, assemble, assemble_framed};
pub use cholesky::{SolveError, SpdSolver};
pub use linear::{LinearSolver, SolveStats, SolverConfig, SolverKind};
