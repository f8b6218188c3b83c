//! One connection element of the network (paper §2.1, Eqns 4, 5): the two
//! node ids, the unit normal n from i to j, the length L, the surface gap
//! L − Ri − Rj and the normal stiffness k_n. Its 3D stiffness blocks are
//! k_n n nᵀ (Eqn 5 rotated into the global frame).

use serde::Serialize;

/// A connection element.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Element {
    /// First node.
    pub i: u32,
    /// Second node.
    pub j: u32,
    /// Unit vector from i to j.
    pub normal: [f64; 3],
    /// Centre distance L_ij, m.
    pub length: f64,
    /// Surface gap L − Ri − Rj, m (≥ 0 for non-overlapping particles).
    pub gap: f64,
    /// Normal stiffness k_n, N/m.
    pub k_n: f64,
}

impl Element {
    /// Geometry of the element between nodes i and j.
    pub fn new(i: u32, j: u32, nodes: &[[f64; 3]], radii: &[f64], k_n: f64) -> Self {
        let (a, b) = (nodes[i as usize], nodes[j as usize]);
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        Self {
            i,
            j,
            normal: [d[0] / length, d[1] / length, d[2] / length],
            length,
            gap: length - radii[i as usize] - radii[j as usize],
            k_n,
        }
    }

    /// Eqn (5) in 3D: the 3 × 3 block k_n n nᵀ (K_ii = K_jj = +block, K_ij = −block).
    pub fn block(&self) -> [[f64; 3]; 3] {
        let n = self.normal;
        let mut b = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                b[r][c] = self.k_n * n[r] * n[c];
            }
        }
        b
    }

    /// Small-strain elongation u_n = (U_j − U_i)·n (Eqn 9) under the nodal
    /// displacements `u` (3 per node).
    pub fn elongation(&self, u: &[f64]) -> f64 {
        let (i, j) = (3 * self.i as usize, 3 * self.j as usize);
        (0..3).map(|a| self.normal[a] * (u[j + a] - u[i + a])).sum()
    }
}

/// Internal (resisting) force vector of element tensions `f`: node i gets
/// −f n, node j +f n (3 per node); a held node's reaction equals it.
pub fn resisting(els: &[Element], f: &[f64], n_nodes: usize) -> Vec<f64> {
    let mut r = vec![0.0; 3 * n_nodes];
    for (e, &fe) in els.iter().zip(f) {
        for a in 0..3 {
            r[3 * e.i as usize + a] -= fe * e.normal[a];
            r[3 * e.j as usize + a] += fe * e.normal[a];
        }
    }
    r
}
