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
///
/// A cell is one cache line holding its first [`INLINE`] spheres (id and
/// centre) in place; more go to a list of its own in a side pool. The
/// mean-size packing has 0.7 spheres a cell on average, so a query of the
/// dense grid reads at most 27 lines, in 9 runs of 3 adjacent ones: the
/// Monte Carlo sweeps of that packing are bound by these memory reads
/// (docs/performance.md).
pub struct Cells {
    h: f64,
    lo: [f64; 3],
    dims: [usize; 3],
    heads: Store,
    /// Spill lists of the cells with more than [`INLINE`] spheres.
    pool: Vec<Vec<(u32, [f64; 3])>>,
    /// Pool entries free for reuse.
    free: Vec<u32>,
}

/// Largest grid stored densely (128 MiB of empty cells).
pub const DENSE_CELLS: usize = 1 << 21;

/// Spheres a cell holds in place; more go to its spill list.
pub const INLINE: usize = 2;

/// No spill list.
const NONE: u32 = u32::MAX;

/// A cell's first spheres: ids and centres in place, so a query reads one
/// cache line per cell.
#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Cell {
    len: u32,
    ids: [u32; INLINE],
    /// Its pool entry, or [`NONE`].
    spill: u32,
    at: [[f64; 3]; INLINE],
}

impl Default for Cell {
    fn default() -> Self {
        Self {
            len: 0,
            ids: [0; INLINE],
            spill: NONE,
            at: [[0.0; 3]; INLINE],
        }
    }
}

/// Bytes of one stored cell of the dense grid (the memory check of the packing).
pub const CELL_BYTES: usize = std::mem::size_of::<Cell>();

/// Bytes of one occupied cell of the sparse grid: its key and cell (padded
/// to the cell's alignment), the map's control byte, at the map's largest
/// load of 7/8.
pub const SPARSE_CELL_BYTES: usize = (std::mem::size_of::<([usize; 3], Cell)>() + 1) * 8 / 7;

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
            Store::Dense(vec![Cell::default(); dims[0] * dims[1] * dims[2]])
        } else {
            Store::Sparse(std::collections::HashMap::new())
        };
        Self {
            h,
            lo,
            dims,
            heads,
            pool: Vec::new(),
            free: Vec::new(),
        }
    }

    /// The cell of `p`, clamped to the grid. (The cast truncates toward
    /// zero and saturates, so it is the floor of a non-negative value and 0
    /// for a negative one or NaN, without a call to `floor`.)
    fn coord(&self, p: [f64; 3]) -> [usize; 3] {
        let mut c = [0usize; 3];
        for a in 0..3 {
            c[a] = (((p[a] - self.lo[a]) / self.h) as usize).min(self.dims[a] - 1);
        }
        c
    }

    /// The cells around `c` along each axis, clamped to the grid: (first, last).
    fn around(&self, c: [usize; 3]) -> [(usize, usize); 3] {
        let mut r = [(0, 0); 3];
        for a in 0..3 {
            r[a] = (c[a].saturating_sub(1), (c[a] + 1).min(self.dims[a] - 1));
        }
        r
    }

    /// Add sphere `id` at `p`.
    pub fn insert(&mut self, id: u32, p: [f64; 3]) {
        let c = self.coord(p);
        let cell = match &mut self.heads {
            Store::Dense(v) => &mut v[dense_index(self.dims, c)],
            Store::Sparse(m) => m.entry(c).or_default(),
        };
        let k = cell.len as usize;
        cell.len += 1;
        if k < INLINE {
            cell.ids[k] = id;
            cell.at[k] = p;
            return;
        }
        if cell.spill == NONE {
            cell.spill = self.free.pop().unwrap_or_else(|| {
                self.pool.push(Vec::new());
                (self.pool.len() - 1) as u32
            });
        }
        self.pool[cell.spill as usize].push((id, p));
    }

    /// Remove sphere `id` that was inserted at `p` (the cell's last sphere
    /// takes its place; nothing when it is not there).
    pub fn remove(&mut self, id: u32, p: [f64; 3]) {
        let c = self.coord(p);
        let cell = match &mut self.heads {
            Store::Dense(v) => &mut v[dense_index(self.dims, c)],
            Store::Sparse(m) => match m.get_mut(&c) {
                Some(cell) => cell,
                None => return,
            },
        };
        let n = cell.len as usize;
        let spill = (cell.spill != NONE).then(|| &mut self.pool[cell.spill as usize]);
        let Some(k) = cell.ids[..n.min(INLINE)]
            .iter()
            .position(|&x| x == id)
            .or_else(|| {
                spill
                    .as_ref()
                    .and_then(|s| s.iter().position(|x| x.0 == id))
                    .map(|s| s + INLINE)
            })
        else {
            return;
        };
        cell.len -= 1;
        match spill {
            Some(list) => {
                let last = list.pop().unwrap_or((id, p));
                if k < INLINE {
                    (cell.ids[k], cell.at[k]) = last;
                } else if k - INLINE < list.len() {
                    list[k - INLINE] = last;
                }
                if list.is_empty() {
                    self.free.push(cell.spill);
                    cell.spill = NONE;
                }
            }
            None => {
                cell.ids[k] = cell.ids[n - 1];
                cell.at[k] = cell.at[n - 1];
            }
        }
        // A sparse grid keeps only occupied cells (its memory follows the
        // particles, not the sweeps' paths).
        if cell.len == 0
            && let Store::Sparse(m) = &mut self.heads
        {
            m.remove(&c);
        }
    }

    /// `f` on each sphere of `cell`; true when `f` returned true (and stopped there).
    fn any_in(&self, cell: &Cell, f: &mut impl FnMut(u32, [f64; 3]) -> bool) -> bool {
        for k in 0..(cell.len as usize).min(INLINE) {
            if f(cell.ids[k], cell.at[k]) {
                return true;
            }
        }
        cell.spill != NONE
            && self.pool[cell.spill as usize]
                .iter()
                .any(|&(id, c)| f(id, c))
    }

    /// Call `f(id, centre)` for every sphere in the 27 cells around `p` (in
    /// no promised order); stop early (and return true) when `f` returns
    /// true.
    pub fn any_near(&self, p: [f64; 3], mut f: impl FnMut(u32, [f64; 3]) -> bool) -> bool {
        let [(x0, x1), (y0, y1), (z0, z1)] = self.around(self.coord(p));
        for z in z0..=z1 {
            for y in y0..=y1 {
                match &self.heads {
                    Store::Dense(v) => {
                        let row = dense_index(self.dims, [0, y, z]);
                        for cell in &v[row + x0..=row + x1] {
                            if self.any_in(cell, &mut f) {
                                return true;
                            }
                        }
                    }
                    Store::Sparse(m) => {
                        for x in x0..=x1 {
                            if let Some(cell) = m.get(&[x, y, z])
                                && self.any_in(cell, &mut f)
                            {
                                return true;
                            }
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
    use super::{Cells, DENSE_CELLS, INLINE, cell_count};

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

    #[test]
    fn a_full_cell_spills_and_removes_in_any_order() {
        // 2 * INLINE + 1 spheres in one cell: the first INLINE in place, the rest spilled.
        let n = 2 * INLINE as u32 + 1;
        let mut c = Cells::new([0.0; 3], [1.0; 3], 1.0);
        let at = |i: u32| [0.01 * f64::from(i), 0.5, 0.5];
        for i in 0..n {
            c.insert(i, at(i));
        }
        let ids = |c: &Cells| {
            let mut v = Vec::new();
            c.any_near([0.5; 3], |id, p| {
                assert_eq!(
                    p.map(f64::to_bits),
                    at(id).map(f64::to_bits),
                    "a centre moved with its id"
                );
                v.push(id);
                false
            });
            v.sort_unstable();
            v
        };
        assert_eq!(ids(&c), (0..n).collect::<Vec<_>>());
        // Remove one in place, one spilled, the last, then one absent.
        for gone in [1, INLINE as u32 + 1, n - 1, 1000] {
            c.remove(gone, at(gone));
        }
        let left: Vec<u32> = (0..n)
            .filter(|i| ![1, INLINE as u32 + 1, n - 1].contains(i))
            .collect();
        assert_eq!(ids(&c), left);
        // An early stop reports true.
        assert!(c.any_near([0.5; 3], |id, _| id == 0));
        assert!(!c.any_near([0.5; 3], |id, _| id == 1));
        // INLINE spheres are left, so the pool entry is free; more reuse it.
        assert_eq!((left.len(), c.free.len()), (INLINE, 1));
        for again in [5, 6, 7] {
            c.insert(again, at(again));
        }
        assert_eq!(ids(&c), vec![0, 2, 5, 6, 7]);
        assert!(c.free.is_empty());
        assert_eq!(c.pool.len(), 1, "one pool entry, reused");
    }

    #[test]
    fn a_sparse_grid_forgets_empty_cells() {
        let mut c = Cells::new([0.0; 3], [1.0; 3], 1e-3);
        c.insert(0, [0.5; 3]);
        c.insert(1, [0.25; 3]);
        c.remove(0, [0.5; 3]);
        let super::Store::Sparse(m) = &c.heads else {
            panic!("a sparse grid");
        };
        assert_eq!(m.len(), 1);
        assert!(!c.any_near([0.5; 3], |_, _| true));
        assert!(c.any_near([0.25; 3], |id, _| id == 1));
    }
}
