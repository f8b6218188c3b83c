//! A uniform cell list for overlap queries between spheres.

#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_possible_wrap,
    reason = "cell coordinates are clamped to [0, dims) before their casts, and the grid is bounded by the lattice and memory checks"
)]

/// Spheres binned into cubic cells of side `h` (≥ the largest diameter).
///
/// The grid is dense (a vector of cells) when it has at most [`DENSE_CELLS`]
/// cells, and sparse (a hash map of the occupied cells) beyond: a few
/// particles in a very large cylinder then need memory for the particles
/// only. Both answer every query alike.
pub struct Cells {
    h: f64,
    lo: [f64; 3],
    dims: [usize; 3],
    heads: Store,
}

/// Largest grid stored densely (~100 MB of empty cells).
pub const DENSE_CELLS: usize = 1 << 22;

/// A cell's spheres: id and centre (the centre stored inline, so a query
/// reads one contiguous list instead of looking each centre up).
type Cell = Vec<(u32, [f64; 3])>;

enum Store {
    Dense(Vec<Cell>),
    Sparse(std::collections::HashMap<[usize; 3], Cell>),
}

/// Position of cell `c` in a dense grid of `dims` cells.
fn dense_index(dims: [usize; 3], c: [usize; 3]) -> usize {
    (c[2] * dims[1] + c[1]) * dims[0] + c[0]
}

/// Cells of the grid covering [lo, hi] with side `h` (saturating).
pub fn cell_count(lo: [f64; 3], hi: [f64; 3], h: f64) -> f64 {
    (0..3)
        .map(|a| (((hi[a] - lo[a]) / h).ceil()).max(1.0))
        .product()
}

impl Cells {
    /// A grid covering the box [lo, hi] with cells of side `h`.
    pub fn new(lo: [f64; 3], hi: [f64; 3], h: f64) -> Self {
        let mut dims = [1usize; 3];
        for a in 0..3 {
            dims[a] = (((hi[a] - lo[a]) / h).ceil() as usize).max(1);
        }
        let heads = if cell_count(lo, hi, h) <= DENSE_CELLS as f64 {
            Store::Dense(vec![Vec::new(); dims[0] * dims[1] * dims[2]])
        } else {
            Store::Sparse(std::collections::HashMap::new())
        };
        Self { h, lo, dims, heads }
    }

    fn cell(&self, c: [usize; 3]) -> &[(u32, [f64; 3])] {
        match &self.heads {
            Store::Dense(v) => &v[dense_index(self.dims, c)],
            Store::Sparse(m) => m.get(&c).map(Vec::as_slice).unwrap_or(&[]),
        }
    }

    fn cell_mut(&mut self, c: [usize; 3]) -> &mut Cell {
        match &mut self.heads {
            Store::Dense(v) => &mut v[dense_index(self.dims, c)],
            Store::Sparse(m) => m.entry(c).or_default(),
        }
    }

    fn coord(&self, p: [f64; 3]) -> [usize; 3] {
        let mut c = [0usize; 3];
        for a in 0..3 {
            let v = ((p[a] - self.lo[a]) / self.h).floor();
            c[a] = (v.max(0.0) as usize).min(self.dims[a] - 1);
        }
        c
    }

    /// Add sphere `id` at `p`.
    pub fn insert(&mut self, id: u32, p: [f64; 3]) {
        let c = self.coord(p);
        self.cell_mut(c).push((id, p));
    }

    /// Remove sphere `id` that was inserted at `p`.
    pub fn remove(&mut self, id: u32, p: [f64; 3]) {
        let c = self.coord(p);
        let cell = self.cell_mut(c);
        if let Some(k) = cell.iter().position(|x| x.0 == id) {
            cell.swap_remove(k);
        }
    }

    /// Call `f(id, centre)` for every sphere in the 27 cells around `p`; stop
    /// early (and return true) when `f` returns true.
    pub fn any_near(&self, p: [f64; 3], mut f: impl FnMut(u32, [f64; 3]) -> bool) -> bool {
        let c = self.coord(p);
        for dz in -1i64..=1 {
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let q = [c[0] as i64 + dx, c[1] as i64 + dy, c[2] as i64 + dz];
                    if (0..3).any(|a| q[a] < 0 || q[a] >= self.dims[a] as i64) {
                        continue;
                    }
                    for &(id, c) in self.cell([q[0] as usize, q[1] as usize, q[2] as usize]) {
                        if f(id, c) {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::{Cells, DENSE_CELLS, cell_count};

    #[test]
    fn dense_and_sparse_grids_answer_alike() {
        let pts = [[0.1, 0.2, 0.3], [0.15, 0.2, 0.3], [0.9, 0.9, 0.9]];
        // Side 0.1 → 1000 cells (dense); side 1e-3 over a 1 m box → 1e9 cells (sparse).
        for (h, dense) in [(0.1, true), (1e-3, false)] {
            let mut c = Cells::new([0.0; 3], [1.0; 3], h);
            assert_eq!(
                cell_count([0.0; 3], [1.0; 3], h) <= DENSE_CELLS as f64,
                dense
            );
            for (i, p) in pts.iter().enumerate() {
                c.insert(i as u32, *p);
            }
            let near = |c: &Cells, p| {
                let mut ids = Vec::new();
                c.any_near(p, |id, _| {
                    ids.push(id);
                    false
                });
                ids.sort_unstable();
                ids
            };
            if dense {
                assert_eq!(near(&c, pts[0]), vec![0, 1]);
            }
            assert_eq!(near(&c, pts[2]), vec![2]);
            c.remove(2, pts[2]);
            assert!(near(&c, pts[2]).is_empty());
        }
    }
}
