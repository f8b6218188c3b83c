//! A uniform cell list for overlap queries between spheres.

/// Spheres binned into cubic cells of side `h` (≥ the largest diameter).
pub struct Cells {
    h: f64,
    lo: [f64; 3],
    dims: [usize; 3],
    heads: Vec<Vec<u32>>,
}

impl Cells {
    /// A grid covering the box [lo, hi] with cells of side `h`.
    pub fn new(lo: [f64; 3], hi: [f64; 3], h: f64) -> Self {
        let mut dims = [1usize; 3];
        for a in 0..3 {
            dims[a] = (((hi[a] - lo[a]) / h).ceil() as usize).max(1);
        }
        Self {
            h,
            lo,
            dims,
            heads: vec![Vec::new(); dims[0] * dims[1] * dims[2]],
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

    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Add sphere `id` at `p`.
    pub fn insert(&mut self, id: u32, p: [f64; 3]) {
        let i = self.index(self.coord(p));
        self.heads[i].push(id);
    }

    /// Remove sphere `id` that was inserted at `p`.
    pub fn remove(&mut self, id: u32, p: [f64; 3]) {
        let i = self.index(self.coord(p));
        if let Some(k) = self.heads[i].iter().position(|&x| x == id) {
            self.heads[i].swap_remove(k);
        }
    }

    /// Call `f(id)` for every sphere in the 27 cells around `p`; stop early when `f` returns false.
    pub fn any_near(&self, p: [f64; 3], mut f: impl FnMut(u32) -> bool) -> bool {
        let c = self.coord(p);
        for dz in -1i64..=1 {
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let q = [c[0] as i64 + dx, c[1] as i64 + dy, c[2] as i64 + dz];
                    if (0..3).any(|a| q[a] < 0 || q[a] >= self.dims[a] as i64) {
                        continue;
                    }
                    let i = self.index([q[0] as usize, q[1] as usize, q[2] as usize]);
                    for &id in &self.heads[i] {
                        if f(id) {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }
}
