//! 3D Delaunay tetrahedralisation by incremental Bowyer–Watson insertion on
//! exact predicates (`robust`: Shewchuk's adaptive orient3d and insphere).
//!
//! * Hull handling: one symbolic vertex at infinity ([`INF`]); each hull face
//!   (a, b, c) carries a "ghost" tetrahedron (a, b, c, ∞). A point conflicts
//!   with a finite tetrahedron when it lies strictly inside its circumsphere,
//!   with a ghost when it lies strictly beyond the hull face, and — if
//!   coplanar with the face — when it lies inside the face's circumcircle,
//!   decided exactly by the circumsphere of the finite neighbour (its
//!   intersection with the face plane is that circle). No finite
//!   super-tetrahedron, so the hull is exact.
//! * Cavity repair: a boundary face that would give a new tetrahedron of
//!   non-positive orientation (possible only for degenerate input) pulls its
//!   outer neighbour into the cavity, so the mesh stays valid.
//! * Order: points are inserted along a 3D Hilbert curve (deterministic), and
//!   each point is located by a visibility walk from the last new tetrahedron.
//!
//! The result is unique for points in general position; tests certify it by
//! brute force (empty circumspheres, convex hull closure) and against an
//! independent implementation.

#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::float_cmp,
    reason = "point and tetrahedron ids are u32 (specimens are validated below 2^31 particles; the memory check refuses networks near 2^32 tetrahedra); Hilbert coordinates are clamped to [0, 2^BITS) before their cast; duplicate points are exactly equal coordinates"
)]

use super::power;
use robust::{Coord3D, insphere, orient3d};

/// The symbolic vertex at infinity.
pub const INF: u32 = u32::MAX;
const NONE: u32 = u32::MAX;

/// A tetrahedron: vertices (positively oriented; a ghost has `INF` in slot 3)
/// and the neighbour across the face opposite each vertex.
#[derive(Debug, Clone, Copy)]
struct Tet {
    v: [u32; 4],
    n: [u32; 4],
    alive: bool,
}

/// Why a triangulation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DelaunayError {
    /// Fewer than 4 points, or all coplanar.
    #[error(
        "the {0} points do not span 3D space (fewer than 4 or all coplanar): no tetrahedralisation"
    )]
    Degenerate(usize),
    /// Two points coincide.
    #[error("points {0} and {1} coincide")]
    Duplicate(usize, usize),
    /// The cavity of a point was not a topological ball (degenerate input).
    #[error("cavity of point {0} is not a ball: degenerate configuration")]
    Inconsistent(usize),
    /// A coordinate is not finite.
    #[error("point {0} has a non-finite coordinate")]
    NotFinite(usize),
    /// Weighted triangulation: a sphere's power cell is empty (it lies
    /// inside others, so the spheres overlap): it would be no vertex.
    #[error(
        "particle {0} has no power cell (it lies inside other particles: the packing overlaps), so the weighted triangulation has no vertex for it"
    )]
    Hidden(usize),
    /// Weighted triangulation: a radius is negative or not finite, or the
    /// radii do not match the points.
    #[error("radius of particle {0} is negative, not finite, or missing")]
    BadRadius(usize),
}

/// A Delaunay tetrahedralisation of a point set.
#[derive(Debug, Clone)]
pub struct Delaunay {
    /// Finite tetrahedra (positively oriented), in a deterministic order.
    pub tets: Vec<[u32; 4]>,
    /// Hull triangles, oriented with the outward normal by the right-hand rule.
    pub hull: Vec<[u32; 3]>,
}

fn c3(p: [f64; 3]) -> Coord3D<f64> {
    Coord3D {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// Shewchuk's orient3d: > 0 when d lies on the side of plane (a, b, c) that
/// makes (a, b, c, d) positively oriented.
fn orient(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> f64 {
    orient3d(c3(a), c3(b), c3(c), c3(d))
}

/// Hilbert index of a point on a 2^21 grid per axis (Skilling's algorithm).
fn hilbert_key(p: [f64; 3], lo: [f64; 3], scale: f64) -> u64 {
    const BITS: u32 = 21;
    let mut x = [0u32; 3];
    for a in 0..3 {
        let v = ((p[a] - lo[a]) * scale).floor();
        x[a] = v.clamp(0.0, ((1u32 << BITS) - 1) as f64) as u32;
    }
    // Inverse undo excess work (axes to transpose).
    let m = 1u32 << (BITS - 1);
    let mut q = m;
    while q > 1 {
        let pmask = q - 1;
        for i in 0..3 {
            if x[i] & q != 0 {
                x[0] ^= pmask;
            } else {
                let t = (x[0] ^ x[i]) & pmask;
                x[0] ^= t;
                x[i] ^= t;
            }
        }
        q >>= 1;
    }
    for i in 1..3 {
        x[i] ^= x[i - 1];
    }
    let mut t = 0;
    q = m;
    while q > 1 {
        if x[2] & q != 0 {
            t ^= q - 1;
        }
        q >>= 1;
    }
    for xi in &mut x {
        *xi ^= t;
    }
    // Interleave the transposed bits into one key.
    let mut key = 0u64;
    for b in (0..BITS).rev() {
        for xi in &x {
            key = (key << 1) | u64::from((xi >> b) & 1);
        }
    }
    key
}

/// Insertion order along a Hilbert curve (ties by index).
fn hilbert_order(pts: &[[f64; 3]]) -> Vec<usize> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in pts {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let ext = (0..3)
        .map(|a| hi[a] - lo[a])
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let scale = ((1u64 << 21) - 1) as f64 / ext;
    let mut keyed: Vec<(u64, usize)> = pts
        .iter()
        .enumerate()
        .map(|(i, p)| (hilbert_key(*p, lo, scale), i))
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

struct Builder<'a> {
    p: &'a [[f64; 3]],
    /// Radii for the weighted (power) triangulation; `None`: plain Delaunay.
    radii: Option<&'a [f64]>,
    t: Vec<Tet>,
    free: Vec<u32>,
    last: u32,
    // Scratch (reused across insertions).
    mark: Vec<u32>,
    stamp: u32,
}

impl<'a> Builder<'a> {
    fn pt(&self, v: u32) -> [f64; 3] {
        self.p[v as usize]
    }

    fn is_ghost(&self, t: u32) -> bool {
        self.t[t as usize].v[3] == INF
    }

    fn alloc(&mut self, tet: Tet) -> u32 {
        if let Some(i) = self.free.pop() {
            self.t[i as usize] = tet;
            i
        } else {
            self.t.push(tet);
            self.mark.push(0);
            (self.t.len() - 1) as u32
        }
    }

    /// Orientation of tet `t` with vertex slot `i` replaced by point `q`.
    fn orient_replaced(&self, t: u32, i: usize, q: [f64; 3]) -> f64 {
        let v = self.t[t as usize].v;
        let mut pts = [[0.0; 3]; 4];
        for k in 0..4 {
            pts[k] = if k == i { q } else { self.pt(v[k]) };
        }
        orient(pts[0], pts[1], pts[2], pts[3])
    }

    /// Does point `q` (of radius `qr` when weighted) conflict with tet `t`?
    fn conflict(&self, t: u32, q: [f64; 3], qr: f64) -> bool {
        let v = self.t[t as usize].v;
        if v[3] != INF {
            if let Some(r) = self.radii {
                let tp = [self.pt(v[0]), self.pt(v[1]), self.pt(v[2]), self.pt(v[3])];
                let rt = [
                    r[v[0] as usize],
                    r[v[1] as usize],
                    r[v[2] as usize],
                    r[v[3] as usize],
                ];
                return power::power_test(tp, rt, q, qr) == std::cmp::Ordering::Greater;
            }
            insphere(
                c3(self.pt(v[0])),
                c3(self.pt(v[1])),
                c3(self.pt(v[2])),
                c3(self.pt(v[3])),
                c3(q),
            ) > 0.0
        } else {
            let o = orient(self.pt(v[0]), self.pt(v[1]), self.pt(v[2]), q);
            if o > 0.0 {
                true
            } else if o < 0.0 {
                false
            } else {
                // Coplanar with the hull face: inside its circumcircle iff
                // inside the finite neighbour's circumsphere.
                let nb = self.t[t as usize].n[3];
                self.conflict(nb, q, qr)
            }
        }
    }

    /// Visibility walk from `self.last` to a tet in conflict with `q`.
    fn locate(&self, q: [f64; 3], qr: f64, qi: usize) -> Result<u32, DelaunayError> {
        let mut cur = self.last;
        let mut steps = 0usize;
        'walk: loop {
            steps += 1;
            if self.is_ghost(cur) || steps > 4 * self.t.len() + 16 {
                break;
            }
            let v = self.t[cur as usize].v;
            for k in 0..4 {
                if self.pt(v[k]) == q {
                    return Err(DelaunayError::Duplicate(v[k] as usize, qi));
                }
            }
            let start = steps % 4;
            for s in 0..4 {
                let i = (start + s) % 4;
                if self.orient_replaced(cur, i, q) < 0.0 {
                    cur = self.t[cur as usize].n[i];
                    continue 'walk;
                }
            }
            break;
        }
        if self.conflict(cur, q, qr) {
            return Ok(cur);
        }
        if self.radii.is_some()
            && !self.is_ghost(cur)
            && (0..4).all(|i| self.orient_replaced(cur, i, q) >= 0.0)
        {
            // Weighted: the tetrahedron containing q does not conflict, so
            // q's lifted point lies above the lower hull: its power cell is
            // empty (it lies inside other spheres).
            return Err(DelaunayError::Hidden(qi));
        }
        // Fallback (degenerate input only; the walk hit its step cap).
        if self.radii.is_some() {
            // Weighted: only the tetrahedron containing q (or a ghost that
            // sees it) decides; a non-conflicting container means q is hidden.
            for (i, t) in self.t.iter().enumerate() {
                let i = i as u32;
                if !t.alive {
                    continue;
                }
                if self.is_ghost(i) {
                    if self.conflict(i, q, qr) {
                        return Ok(i);
                    }
                } else if (0..4).all(|k| self.orient_replaced(i, k, q) >= 0.0) {
                    return if self.conflict(i, q, qr) {
                        Ok(i)
                    } else {
                        Err(DelaunayError::Hidden(qi))
                    };
                }
            }
            return Err(DelaunayError::Hidden(qi));
        }
        // Plain: scan for any conflicting tet.
        for (i, t) in self.t.iter().enumerate() {
            if t.alive && self.conflict(i as u32, q, qr) {
                return Ok(i as u32);
            }
        }
        Err(DelaunayError::Duplicate(usize::MAX, qi))
    }

    fn insert(&mut self, qi: usize) -> Result<(), DelaunayError> {
        let q = self.p[qi];
        let qr = self.radii.map_or(0.0, |r| r[qi]);
        let start = self.locate(q, qr, qi)?;
        self.stamp += 1;
        let stamp = self.stamp;
        let mut cavity = vec![start];
        self.mark[start as usize] = stamp;
        let mut k = 0;
        loop {
            // Grow by conflict.
            while k < cavity.len() {
                let t = cavity[k];
                k += 1;
                for i in 0..4 {
                    let nb = self.t[t as usize].n[i];
                    if self.mark[nb as usize] != stamp && self.conflict(nb, q, qr) {
                        self.mark[nb as usize] = stamp;
                        cavity.push(nb);
                    }
                }
            }
            // Repair: every boundary face must see q on its inner side.
            let mut grew = false;
            for idx in 0..cavity.len() {
                let t = cavity[idx];
                for i in 0..4 {
                    let nb = self.t[t as usize].n[i];
                    if self.mark[nb as usize] == stamp {
                        continue;
                    }
                    let v = self.t[t as usize].v;
                    let new_is_finite = v[i] == INF || v[3] != INF;
                    if new_is_finite && self.orient_replaced(t, i, q) <= 0.0 {
                        self.mark[nb as usize] = stamp;
                        cavity.push(nb);
                        grew = true;
                    }
                }
            }
            if !grew {
                break;
            }
        }
        // New tets on the cavity boundary.
        let mut created: Vec<u32> = Vec::new();
        let mut faces: Vec<(u32, u32, u32, u32)> = Vec::new(); // (min, max, tet, slot)
        for idx in 0..cavity.len() {
            let t = cavity[idx];
            for i in 0..4 {
                let nb = self.t[t as usize].n[i];
                if self.mark[nb as usize] == stamp {
                    continue;
                }
                // Replacing one vertex by q keeps the orientation; INF, when
                // present, stays in slot 3 (or is the vertex replaced).
                let mut v = self.t[t as usize].v;
                v[i] = qi as u32;
                let mut n = [NONE; 4];
                let qslot = v
                    .iter()
                    .position(|&x| x == qi as u32)
                    .expect("q in new tet");
                n[qslot] = nb;
                let nt = self.alloc(Tet { v, n, alive: true });
                // Point the outer neighbour back at the new tet.
                let nbt = &mut self.t[nb as usize];
                for s in 0..4 {
                    if nbt.n[s] == t {
                        nbt.n[s] = nt;
                    }
                }
                created.push(nt);
                // The three faces containing q: keyed by the edge opposite q in that face.
                for s in 0..4 {
                    if s == qslot {
                        continue;
                    }
                    // Face opposite slot s contains q and the two other vertices.
                    let others: Vec<u32> = (0..4)
                        .filter(|&m| m != s && m != qslot)
                        .map(|m| v[m])
                        .collect();
                    let (a, b) = (others[0].min(others[1]), others[0].max(others[1]));
                    faces.push((a, b, nt, s as u32));
                }
            }
        }
        faces.sort_unstable();
        for w in faces.chunks(2) {
            if w.len() != 2 || w[0].0 != w[1].0 || w[0].1 != w[1].1 {
                return Err(DelaunayError::Inconsistent(qi));
            }
            let (t0, s0, t1, s1) = (w[0].2, w[0].3, w[1].2, w[1].3);
            self.t[t0 as usize].n[s0 as usize] = t1;
            self.t[t1 as usize].n[s1 as usize] = t0;
        }
        for &t in &cavity {
            self.t[t as usize].alive = false;
            self.free.push(t);
        }
        if let Some(&f) = created.iter().find(|&&c| !self.is_ghost(c)) {
            self.last = f;
        }
        Ok(())
    }
}

/// Triangulate `pts` (plain Delaunay of the centres).
///
/// # Errors
///
/// `DelaunayError` when the points are degenerate, coincide, or are not finite.
pub fn triangulate(pts: &[[f64; 3]]) -> Result<Delaunay, DelaunayError> {
    build(pts, None)
}

/// The weighted (regular, power) Delaunay triangulation of spheres: the
/// dual of their power diagram ([`power`](super::power) test instead of
/// insphere). For equal radii every predicate has the sign of the plain one,
/// so the result is [`triangulate`]'s, tetrahedron for tetrahedron.
///
/// # Errors
///
/// `DelaunayError` as [`triangulate`], and [`DelaunayError::Hidden`] when a
/// sphere has an empty power cell (overlapping spheres).
pub fn triangulate_weighted(pts: &[[f64; 3]], radii: &[f64]) -> Result<Delaunay, DelaunayError> {
    if radii.len() != pts.len() {
        return Err(DelaunayError::BadRadius(radii.len().min(pts.len())));
    }
    if let Some(i) = radii.iter().position(|r| !(r.is_finite() && *r >= 0.0)) {
        return Err(DelaunayError::BadRadius(i));
    }
    build(pts, Some(radii))
}

fn build(pts: &[[f64; 3]], radii: Option<&[f64]>) -> Result<Delaunay, DelaunayError> {
    for (i, p) in pts.iter().enumerate() {
        if p.iter().any(|x| !x.is_finite()) {
            return Err(DelaunayError::NotFinite(i));
        }
    }
    let order = hilbert_order(pts);
    if order.len() < 4 {
        return Err(DelaunayError::Degenerate(pts.len()));
    }
    // First tetrahedron: the first three non-collinear, then the first non-coplanar point.
    let a = order[0];
    let mut b = None;
    for &i in &order[1..] {
        if pts[i] != pts[a] {
            b = Some(i);
            break;
        }
    }
    let b = b.ok_or(DelaunayError::Degenerate(pts.len()))?;
    let mut c = None;
    for &i in &order[1..] {
        if i == b {
            continue;
        }
        let (u, v) = (sub(pts[b], pts[a]), sub(pts[i], pts[a]));
        let cr = cross(u, v);
        if cr != [0.0, 0.0, 0.0] {
            c = Some(i);
            break;
        }
    }
    let c = c.ok_or(DelaunayError::Degenerate(pts.len()))?;
    let mut d = None;
    for &i in &order[1..] {
        if i != b && i != c && orient(pts[a], pts[b], pts[c], pts[i]) != 0.0 {
            d = Some(i);
            break;
        }
    }
    let d = d.ok_or(DelaunayError::Degenerate(pts.len()))?;
    let (mut v0, mut v1) = (a as u32, b as u32);
    if orient(pts[a], pts[b], pts[c], pts[d]) < 0.0 {
        std::mem::swap(&mut v0, &mut v1);
    }
    let (v2, v3) = (c as u32, d as u32);
    // Tet 0 finite; tets 1..4 ghosts across its faces.
    let fin = [v0, v1, v2, v3];
    let mut t = vec![Tet {
        v: fin,
        n: [1, 2, 3, 4],
        alive: true,
    }];
    for i in 0..4 {
        // Ghost across the face opposite slot i: INF must lie on the side
        // opposite fin[i], so slot i := INF followed by an odd permutation that
        // brings INF to slot 3.
        let mut v = fin;
        v[i] = INF;
        if i == 3 {
            v.swap(0, 1);
        } else {
            v.swap(i, 3);
        }
        t.push(Tet {
            v,
            n: [NONE; 4],
            alive: true,
        });
    }
    // Ghost-ghost adjacency: ghosts i and j share the edge fin \ {fin[i], fin[j]} and INF.
    for gi in 0..4 {
        let g = 1 + gi;
        let v = t[g].v;
        for s in 0..3 {
            // The face opposite slot s of ghost g contains INF and the other two finite vertices.
            let missing = v[s];
            if missing == INF {
                continue;
            }
            let gj = fin
                .iter()
                .position(|&x| x == missing)
                .expect("vertex of first tet");
            t[g].n[s] = (1 + gj) as u32;
        }
        t[g].n[3] = 0;
    }
    let mut bld = Builder {
        p: pts,
        radii,
        mark: vec![0; t.len()],
        t,
        free: Vec::new(),
        last: 0,
        stamp: 0,
    };
    for &i in &order {
        if i == a || i == b || i == c || i == d {
            continue;
        }
        bld.insert(i)?;
    }
    let mut tets = Vec::new();
    let mut hull = Vec::new();
    for tt in &bld.t {
        if !tt.alive {
            continue;
        }
        if tt.v[3] == INF {
            // (a, b, c, ∞) positive: ∞ lies on the side that makes (a, b, c, x) positive,
            // i.e. outward; the outward normal by the right-hand rule is (a, c, b).
            hull.push([tt.v[0], tt.v[2], tt.v[1]]);
        } else {
            tets.push(tt.v);
        }
    }
    if radii.is_some() {
        // A later sphere can hide an earlier one (its star swallowed by a cavity).
        let mut seen = vec![false; pts.len()];
        for t in &tets {
            for &v in t {
                seen[v as usize] = true;
            }
        }
        if let Some(i) = seen.iter().position(|s| !s) {
            return Err(DelaunayError::Hidden(i));
        }
    }
    Ok(Delaunay { tets, hull })
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

impl Delaunay {
    /// The unique edges (i < j), sorted.
    pub fn edges(&self) -> Vec<(u32, u32)> {
        let mut e = Vec::with_capacity(self.tets.len() * 6);
        for t in &self.tets {
            for a in 0..4 {
                for b in a + 1..4 {
                    let (i, j) = (t[a].min(t[b]), t[a].max(t[b]));
                    e.push((i, j));
                }
            }
        }
        e.sort_unstable();
        e.dedup();
        e
    }
}
