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

/// A nodal frame: the rows are the node's local axes in global coordinates
/// (orthonormal), so its local displacement is q = Q u.
pub type Frame = [[f64; 3]; 3];

/// Lower-triangle triplets (row ≥ col) of K on the free dofs, in a fixed
/// order (element order, then block order), plus the coupling to prescribed
/// dofs as (free eq, prescribed dof, value) for right-hand sides.
pub fn assemble(elements: &[Element], dofs: &Dofs) -> (Triplets, Triplets) {
    assemble_framed(elements, dofs, &[])
}

/// [`assemble`] with some nodes' dofs in their own frame (`frames[node]`,
/// an empty slice for none): with Q_i the frame of node i (identity when
/// `None`) the element's blocks are k (Q_a n)(Q_c n)ᵀ with the sign of
/// Eqn (5), K' = Qᵀ-transformed K. An element between two global nodes gets
/// exactly [`assemble`]'s numbers.
pub fn assemble_framed(
    elements: &[Element],
    dofs: &Dofs,
    frames: &[Option<Frame>],
) -> (Triplets, Triplets) {
    let mut lower = Vec::with_capacity(elements.len() * 21);
    let mut coupling = Vec::new();
    let frame = |i: usize| frames.get(i).copied().flatten();
    for e in elements {
        let nodes = [e.i as usize, e.j as usize];
        let (fi, fj) = (frame(nodes[0]), frame(nodes[1]));
        // The element's direction in each end's frame (n itself for a global node).
        let local = |f: Option<Frame>| -> [f64; 3] {
            f.map_or(e.normal, |q| {
                [0, 1, 2].map(|r| (0..3).map(|c| q[r][c] * e.normal[c]).sum())
            })
        };
        let ends = [local(fi), local(fj)];
        let rotated = fi.is_some() || fj.is_some();
        let b = e.block();
        for (a, &na) in nodes.iter().enumerate() {
            for (c, &nc) in nodes.iter().enumerate() {
                let sign = if a == c { 1.0 } else { -1.0 };
                for r in 0..3 {
                    for s in 0..3 {
                        let (dr, ds) = (3 * na + r, 3 * nc + s);
                        let v = if rotated {
                            sign * e.k_n * ends[a][r] * ends[c][s]
                        } else {
                            sign * b[r][s]
                        };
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
