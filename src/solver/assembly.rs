//! Global stiffness assembly: each element adds k_n n nᵀ to K_ii and K_jj and
//! −k_n n nᵀ to K_ij, K_ji (Eqn 5 in the global frame), on the free degrees of
//! freedom only.

use super::element::Element;

/// Map from node degrees of freedom (3 per node) to equation numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Dofs {
    /// Equation number of dof 3·node + axis, or `None` when prescribed.
    pub eq: Vec<Option<usize>>,
    /// Number of free equations.
    pub n_free: usize,
}

impl Dofs {
    /// Number the free dofs in node order; `fixed[d]` marks prescribed ones.
    pub fn new(fixed: &[bool]) -> Self {
        let mut eq = Vec::with_capacity(fixed.len());
        let mut k = 0;
        for &f in fixed {
            if f {
                eq.push(None);
            } else {
                eq.push(Some(k));
                k += 1;
            }
        }
        Self { eq, n_free: k }
    }
}

/// Sparse entries (row, column, value).
pub type Triplets = Vec<(usize, usize, f64)>;

/// Lower-triangle triplets (row ≥ col) of K on the free dofs, in a fixed
/// order (element order, then block order), plus the coupling to prescribed
/// dofs as (free eq, prescribed dof, value) for right-hand sides.
pub fn assemble(elements: &[Element], dofs: &Dofs) -> (Triplets, Triplets) {
    let mut lower = Vec::with_capacity(elements.len() * 21);
    let mut coupling = Vec::new();
    for e in elements {
        let b = e.block();
        let nodes = [e.i as usize, e.j as usize];
        for (a, &na) in nodes.iter().enumerate() {
            for (c, &nc) in nodes.iter().enumerate() {
                let sign = if a == c { 1.0 } else { -1.0 };
                for r in 0..3 {
                    for s in 0..3 {
                        let (dr, ds) = (3 * na + r, 3 * nc + s);
                        let v = sign * b[r][s];
                        match (dofs.eq[dr], dofs.eq[ds]) {
                            (Some(er), Some(es)) if er >= es => lower.push((er, es, v)),
                            (Some(er), None) => coupling.push((er, ds, v)),
                            _ => {}
                        }
                    }
                }
            }
        }
    }
    (lower, coupling)
}
