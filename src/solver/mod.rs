//! Linear algebra of the network: sparse assembly of Eqn (5) blocks and a
//! sparse supernodal Cholesky (faer) that keeps its symbolic factorisation
//! for reuse across steps, with an AMD or nested-dissection ordering
//! ([`ordering`]). faer is built without rayon and called with `Par::Seq`,
//! so every solve is sequential and bit-reproducible. [`element`] is the
//! connection element (Eqn 5) the network builds and the solver assembles; the
//! solver imports nothing from the modules above it.

pub mod assembly;
pub mod cholesky;
pub mod corotational;
pub mod element;
pub mod ordering;
pub mod viscoelastic;

pub use assembly::{Dofs, Triplets, assemble};
pub use cholesky::{SolveError, SpdSolver};
