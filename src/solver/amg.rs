//! Smoothed-aggregation algebraic multigrid (Vaněk, Mandel & Brezina 1996)
//! for the network stiffness, used as the preconditioner of [`super::pcg`].
//!
//! The standard choice for 3D elasticity-like systems, on nodal blocks:
//!
//! * **near-null space** B: the six rigid-body modes of the free nodes
//!   ([`rigid_body_modes`]: three translations, three rotations about the
//!   centroid), restricted to each node's free dofs;
//! * **aggregation** of the strong node graph (a coupling counts unless it
//!   is below [`STRENGTH_THETA`] of the strongest at either block)
//!   in three passes (Vaněk et al. §3: roots with all neighbours free take
//!   them; leftovers join a neighbouring aggregate; the rest form their own),
//!   roots visited in a fixed scattered order, aggregates numbered by their
//!   lowest block;
//! * **tentative prolongator** T: per aggregate the thin QR B_agg = Q R
//!   (modified Gram–Schmidt twice; a column that is dependent to 1e-10 is
//!   dropped, so coarse blocks hold ≤ 6 dofs), T = blockdiag(Q), coarse B = R;
//! * **smoothed prolongator** P = (I − ω D⁻¹ A) T, ω = 4/(3 ρ(D⁻¹A)), ρ by
//!   20 power iterations;
//! * **Galerkin** coarse operator A_c = Pᵀ A P (symmetrised against rounding),
//!   down to at most [`MAX_COARSE`] unknowns, then a sparse Cholesky (faer);
//! * **V-cycle** with one forward Gauss–Seidel sweep before the coarse
//!   correction and one backward sweep (its adjoint) after it (ℓ1 hybrid
//!   across fixed row chunks, [`GsChunks`]): a symmetric positive definite
//!   preconditioner, as conjugate gradients needs.
//!
//! The products and sweeps run on fixed row chunks in parallel
//! ([`super::par`]); every other loop is sequential in a fixed order, so the
//! preconditioner and every solve are bit-identical for any thread count.

#![allow(
    clippy::cast_possible_truncation,
    reason = "block and column indices are u32: the memory check refuses systems anywhere near 2^32 unknowns"
)]

use super::SolveError;
use super::cholesky::SpdSolver;
use super::sparse::{Csr, dot};

/// Unknowns at or below which the hierarchy stops and the level is factorised.
pub const MAX_COARSE: usize = 1000;
/// Most levels.
pub const MAX_LEVELS: usize = 12;
/// Columns of the near-null space (rigid-body modes of 3D).
pub const MODES: usize = 6;

/// A near-null space: `MODES` values per row, rows grouped into nodal blocks.
#[derive(Debug, Clone, PartialEq)]
pub struct NearNull {
    /// Block b holds rows `block_ptr[b]..block_ptr[b + 1]` (consecutive).
    pub block_ptr: Vec<usize>,
    /// Row-major, `MODES` per row.
    pub modes: Vec<f64>,
}

/// The six rigid-body modes of the free dofs `eq` (3 per node, as
/// [`super::Dofs`]) of nodes at `coords`: translations along x, y, z and
/// rotations e_c × (x − x̄)/ℓ about the centroid x̄ (ℓ the largest distance
/// from it, so all six columns have comparable size).
pub fn rigid_body_modes(eq: &[Option<usize>], n_free: usize, coords: &[[f64; 3]]) -> NearNull {
    let n = coords.len().max(1) as f64;
    let mut cen = [0.0; 3];
    for p in coords {
        for a in 0..3 {
            cen[a] += p[a] / n;
        }
    }
    let ell = coords
        .iter()
        .map(|p| {
            ((p[0] - cen[0]).powi(2) + (p[1] - cen[1]).powi(2) + (p[2] - cen[2]).powi(2)).sqrt()
        })
        .fold(0.0_f64, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut modes = vec![0.0; n_free * MODES];
    let mut block_ptr = vec![0];
    for (node, p) in coords.iter().enumerate() {
        let x = [
            (p[0] - cen[0]) / ell,
            (p[1] - cen[1]) / ell,
            (p[2] - cen[2]) / ell,
        ];
        let mut any = false;
        for a in 0..3 {
            if let Some(q) = eq[3 * node + a] {
                any = true;
                let row = &mut modes[q * MODES..(q + 1) * MODES];
                row[a] = 1.0;
                // (e_c × x)_a for c = 0, 1, 2.
                let rot = match a {
                    0 => [0.0, x[2], -x[1]],
                    1 => [-x[2], 0.0, x[0]],
                    _ => [x[1], -x[0], 0.0],
                };
                row[3..6].copy_from_slice(&rot);
            }
        }
        if any {
            let last = block_ptr[block_ptr.len() - 1];
            let count = (0..3).filter(|&a| eq[3 * node + a].is_some()).count();
            block_ptr.push(last + count);
        }
    }
    NearNull { block_ptr, modes }
}

impl NearNull {
    /// Express the rows of the nodes that have a frame (`frames[node]`, as
    /// [`super::assembly::assemble_framed`]) in that frame: rows q = Q m.
    /// A node with a prescribed dof keeps its rows.
    pub fn rotate(&mut self, eq: &[Option<usize>], frames: &[Option<super::assembly::Frame>]) {
        for (node, f) in frames.iter().enumerate() {
            let Some(q) = f else { continue };
            let rows: Vec<usize> = (0..3).filter_map(|a| eq[3 * node + a]).collect();
            if rows.len() < 3 {
                continue;
            }
            let old: Vec<[f64; MODES]> = rows
                .iter()
                .map(|&r| {
                    let mut m = [0.0; MODES];
                    m.copy_from_slice(&self.modes[r * MODES..(r + 1) * MODES]);
                    m
                })
                .collect();
            for (a, &r) in rows.iter().enumerate() {
                for m in 0..MODES {
                    self.modes[r * MODES + m] = (0..3).map(|b| q[a][b] * old[b][m]).sum();
                }
            }
        }
    }
}

struct Level {
    a: Csr,
    /// The Gauss–Seidel chunks and their ℓ1 inverse diagonal
    /// 1/(a_ii + Σ |a_ij| over j in other chunks) ([`gauss_seidel`]).
    gs: GsChunks,
    /// Prolongator to this level from the next coarser one, and its transpose.
    p: Csr,
    r: Csr,
}

/// A smoothed-aggregation hierarchy.
pub struct Amg {
    levels: Vec<Level>,
    /// The factorised coarsest matrix (`None` for an empty system).
    coarse: Option<SpdSolver>,
    /// The coarsest matrix (the fine one when there is one level).
    coarse_matrix: Csr,
    /// Unknowns per level, fine first (the coarsest included).
    sizes: Vec<usize>,
    /// Σ nnz over levels / nnz of the fine matrix.
    operator_complexity: f64,
}

impl std::fmt::Debug for Amg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Amg")
            .field("sizes", &self.sizes)
            .field("operator_complexity", &self.operator_complexity)
            .finish()
    }
}

fn inverse_diagonal(a: &Csr) -> Result<Vec<f64>, SolveError> {
    a.diagonal()
        .into_iter()
        .enumerate()
        .map(|(i, d)| {
            if d > 0.0 && d.is_finite() {
                Ok(1.0 / d)
            } else {
                Err(SolveError::NotPositiveDefinite {
                    pivot: i,
                    n: a.rows,
                })
            }
        })
        .collect()
}

/// A symmetric permutation of a blocked system: `new_of_old[old] = new`
/// row, `old_of_new[new] = old` row.
#[derive(Debug, Clone, PartialEq)]
pub struct Permutation {
    /// Old row of each new row.
    pub old_of_new: Vec<usize>,
    /// New row of each old row.
    pub new_of_old: Vec<usize>,
}

impl Permutation {
    /// Reverse Cuthill–McKee order of the strong block graph of `a`
    /// ([`block_graph`]; each block kept
    /// whole and in its internal order): neighbours stay close in memory,
    /// which the sparse products and sweeps of a large system need (the
    /// specimen's own node order has no such locality). Components in order
    /// of their lowest-degree block (ties: lowest index); breadth first,
    /// neighbours by (degree, index). Deterministic.
    pub fn reverse_cuthill_mckee(a: &Csr, nn: &NearNull) -> Self {
        let nb = nn.block_ptr.len() - 1;
        let blk = row_blocks(&nn.block_ptr, a.rows);
        let (gp, adj) = block_graph(a, &nn.block_ptr, &blk);
        let degree = |b: usize| gp[b + 1] - gp[b];
        let mut starts: Vec<usize> = (0..nb).collect();
        starts.sort_by_key(|&b| (degree(b), b));
        let mut seen = vec![false; nb];
        let mut order = Vec::with_capacity(nb);
        let mut nbrs: Vec<usize> = Vec::new();
        for &s0 in &starts {
            if seen[s0] {
                continue;
            }
            seen[s0] = true;
            let head = order.len();
            order.push(s0);
            let mut q = head;
            while q < order.len() {
                let b = order[q];
                q += 1;
                nbrs.clear();
                nbrs.extend(
                    adj[gp[b]..gp[b + 1]]
                        .iter()
                        .map(|&c| c as usize)
                        .filter(|&c| !seen[c]),
                );
                nbrs.sort_by_key(|&c| (degree(c), c));
                for &c in &nbrs {
                    seen[c] = true;
                    order.push(c);
                }
            }
        }
        order.reverse();
        let mut old_of_new = Vec::with_capacity(a.rows);
        for &b in &order {
            old_of_new.extend(nn.block_ptr[b]..nn.block_ptr[b + 1]);
        }
        let mut new_of_old = vec![0; a.rows];
        for (new, &old) in old_of_new.iter().enumerate() {
            new_of_old[old] = new;
        }
        Self {
            old_of_new,
            new_of_old,
        }
    }

    /// P A Pᵀ.
    pub fn matrix(&self, a: &Csr) -> Csr {
        let mut ptr = Vec::with_capacity(a.rows + 1);
        ptr.push(0);
        let mut col = Vec::with_capacity(a.nnz());
        let mut val = Vec::with_capacity(a.nnz());
        let mut row: Vec<(u32, f64)> = Vec::new();
        for &old in &self.old_of_new {
            row.clear();
            row.extend(
                (a.ptr[old]..a.ptr[old + 1])
                    .map(|k| (self.new_of_old[a.col[k] as usize] as u32, a.val[k])),
            );
            row.sort_unstable_by_key(|e| e.0);
            for &(c, v) in &row {
                col.push(c);
                val.push(v);
            }
            ptr.push(col.len());
        }
        Csr {
            rows: a.rows,
            cols: a.cols,
            ptr,
            col,
            val,
        }
    }

    /// The near-null space in the new order (blocks in their new order).
    pub fn near_null(&self, nn: &NearNull) -> NearNull {
        let mut modes = Vec::with_capacity(nn.modes.len());
        for &old in &self.old_of_new {
            modes.extend_from_slice(&nn.modes[old * MODES..(old + 1) * MODES]);
        }
        // Block sizes in the new order: walk the new rows, a block starts
        // where the old row is the first of its old block.
        let blk = row_blocks(&nn.block_ptr, self.old_of_new.len());
        let mut block_ptr = vec![0];
        for (new, &old) in self.old_of_new.iter().enumerate() {
            if new > 0 && blk[old] != blk[self.old_of_new[new - 1]] {
                block_ptr.push(new);
            }
        }
        if !self.old_of_new.is_empty() {
            block_ptr.push(self.old_of_new.len());
        }
        NearNull { block_ptr, modes }
    }

    /// v in the new order.
    pub fn forward(&self, v: &[f64]) -> Vec<f64> {
        self.old_of_new.iter().map(|&o| v[o]).collect()
    }

    /// v back in the old order.
    pub fn backward(&self, v: &[f64]) -> Vec<f64> {
        self.new_of_old.iter().map(|&n| v[n]).collect()
    }
}

/// Block of each row.
fn row_blocks(block_ptr: &[usize], n: usize) -> Vec<u32> {
    let mut b = vec![0u32; n];
    for k in 0..block_ptr.len() - 1 {
        for r in block_ptr[k]..block_ptr[k + 1] {
            b[r] = k as u32;
        }
    }
    b
}

/// Couplings weaker than this fraction of the strongest coupling at either
/// of their two blocks do not join aggregates ([`block_graph`]).
///
/// Set between the two stiffness scales a network can hold: its intact
/// elements and the broken elements of a failure run, which keep
/// `failure.residual_fraction` (1e-6 by default) of their stiffness. Left in
/// (θ = 0), a broken coupling puts the two sides of a crack into one
/// aggregate, so the coarse space lacks the rigid motion of a part held only
/// by broken elements (docs/performance.md). An intact coupling this weak
/// only moves an aggregate border: the preconditioner stays a valid one. With
/// `failure.residual_fraction` above θ the filter keeps the broken couplings
/// too. Applied on every level (a coarse operator's fill entries below θ are
/// dropped as well) and in the reverse Cuthill–McKee order.
pub const STRENGTH_THETA: f64 = 1e-4;

/// Neighbour lists of the strong block graph (self excluded), in ascending
/// order: blocks b ≠ c are neighbours when ‖A_bc‖_F ≥ θ · max(m_b, m_c),
/// m_b = max over c of ‖A_bc‖_F and θ = [`STRENGTH_THETA`] (symmetric, as A
/// is). The classical criterion ‖A_bc‖ ≥ θ √(‖A_bb‖ ‖A_cc‖) would keep the
/// couplings of a particle whose elements are all broken (they are strong
/// against its own tiny diagonal); this one drops them, so such a particle
/// forms its own aggregate.
fn block_graph(a: &Csr, block_ptr: &[usize], blk: &[u32]) -> (Vec<usize>, Vec<u32>) {
    let nb = block_ptr.len() - 1;
    let mut mark = vec![u32::MAX; nb];
    let mut slot = vec![0usize; nb];
    let mut ptr = Vec::with_capacity(nb + 1);
    ptr.push(0);
    let mut adj = Vec::new();
    let mut norm2: Vec<f64> = Vec::new();
    let mut row: Vec<(u32, f64)> = Vec::new();
    for b in 0..nb {
        row.clear();
        for r in block_ptr[b]..block_ptr[b + 1] {
            for k in a.ptr[r]..a.ptr[r + 1] {
                let c = blk[a.col[k] as usize];
                if c as usize == b {
                    continue;
                }
                if mark[c as usize] != b as u32 {
                    mark[c as usize] = b as u32;
                    slot[c as usize] = row.len();
                    row.push((c, 0.0));
                }
                row[slot[c as usize]].1 += a.val[k] * a.val[k];
            }
        }
        row.sort_unstable_by_key(|&(c, _)| c);
        adj.extend(row.iter().map(|&(c, _)| c));
        norm2.extend(row.iter().map(|&(_, v)| v));
        ptr.push(adj.len());
    }
    // Squared norms throughout: θ² against the squared maxima.
    let strongest: Vec<f64> = (0..nb)
        .map(|b| {
            norm2[ptr[b]..ptr[b + 1]]
                .iter()
                .copied()
                .fold(0.0, f64::max)
        })
        .collect();
    let theta2 = STRENGTH_THETA * STRENGTH_THETA;
    let mut sptr = Vec::with_capacity(nb + 1);
    sptr.push(0);
    let mut sadj = Vec::with_capacity(adj.len());
    // Decided once per pair, on the row of its lower block, so the graph is
    // symmetric whatever the rounding of the two sums.
    let strong =
        |b: usize, k: usize| norm2[k] >= theta2 * strongest[b].max(strongest[adj[k] as usize]);
    for b in 0..nb {
        for k in ptr[b]..ptr[b + 1] {
            let c = adj[k] as usize;
            let keep = if b < c {
                strong(b, k)
            } else {
                let row_c = &adj[ptr[c]..ptr[c + 1]];
                row_c
                    .binary_search(&(b as u32))
                    .map_or_else(|_| strong(b, k), |i| strong(c, ptr[c] + i))
            };
            if keep {
                sadj.push(adj[k]);
            }
        }
        sptr.push(sadj.len());
    }
    (sptr, sadj)
}

/// Standard aggregation (three passes, module doc). Returns the aggregate of
/// each block and the number of aggregates.
fn aggregate(ptr: &[usize], adj: &[u32]) -> (Vec<u32>, usize) {
    const FREE: u32 = u32::MAX;
    let nb = ptr.len() - 1;
    // Roots are visited in a fixed scattered order (i · s mod nb with s
    // coprime to nb near nb/φ), not in storage order: a storage order with
    // locality (reverse Cuthill–McKee) would grow the aggregates along one
    // front and leave many small ones behind.
    let visit = scattered_order(nb);
    let mut agg = vec![FREE; nb];
    let mut next = 0u32;
    for &i in &visit {
        if agg[i] != FREE {
            continue;
        }
        let nbrs = &adj[ptr[i]..ptr[i + 1]];
        if nbrs.iter().all(|&j| agg[j as usize] == FREE) {
            agg[i] = next;
            for &j in nbrs {
                agg[j as usize] = next;
            }
            next += 1;
        }
    }
    let first = agg.clone();
    for i in 0..nb {
        if agg[i] == FREE {
            if let Some(&j) = adj[ptr[i]..ptr[i + 1]]
                .iter()
                .find(|&&j| first[j as usize] != FREE)
            {
                agg[i] = first[j as usize];
            }
        }
    }
    for i in 0..nb {
        if agg[i] == FREE {
            agg[i] = next;
            for &j in &adj[ptr[i]..ptr[i + 1]] {
                if agg[j as usize] == FREE {
                    agg[j as usize] = next;
                }
            }
            next += 1;
        }
    }
    // Renumber the aggregates by their lowest block, so the coarse unknowns
    // keep the fine order's locality.
    let mut first_block = vec![usize::MAX; next as usize];
    for (b, &g) in agg.iter().enumerate() {
        let f = &mut first_block[g as usize];
        *f = (*f).min(b);
    }
    let mut by_first: Vec<u32> = (0..next).collect();
    by_first.sort_by_key(|&g| first_block[g as usize]);
    let mut rename = vec![0u32; next as usize];
    for (new, &g) in by_first.iter().enumerate() {
        rename[g as usize] = new as u32;
    }
    for g in &mut agg {
        *g = rename[*g as usize];
    }
    (agg, next as usize)
}

/// 0..n visited as i · s mod n, s the integer nearest n/φ that is coprime to n.
fn scattered_order(n: usize) -> Vec<usize> {
    if n < 3 {
        return (0..n).collect();
    }
    let gcd = |mut a: usize, mut b: usize| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    // n / φ by integers: 1e9 / 1_618_033_989.
    let mut s = ((n as u128 * 1_000_000_000) / 1_618_033_989).max(1) as usize;
    while gcd(s, n) != 1 {
        s += 1;
    }
    (0..n)
        .map(|i| ((i as u128 * s as u128) % n as u128) as usize)
        .collect()
}

/// Tentative prolongator and the coarse near-null space (module doc).
fn tentative(nn: &NearNull, agg: &[u32], n_agg: usize, n: usize) -> (Csr, NearNull) {
    // Rows of each aggregate, in block order.
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); n_agg];
    for b in 0..nn.block_ptr.len() - 1 {
        members[agg[b] as usize].extend(nn.block_ptr[b]..nn.block_ptr[b + 1]);
    }
    let mut row_agg = vec![0usize; n];
    let mut row_pos = vec![0usize; n];
    let mut q_of: Vec<Vec<f64>> = Vec::with_capacity(n_agg);
    let mut width = Vec::with_capacity(n_agg);
    let mut coarse_ptr = vec![0];
    let mut coarse_modes = Vec::new();
    for (g, rows) in members.iter().enumerate() {
        let m = rows.len();
        for (pos, &r) in rows.iter().enumerate() {
            row_agg[r] = g;
            row_pos[r] = pos;
        }
        // Columns of B on the aggregate's rows.
        let mut cols: Vec<Vec<f64>> = (0..MODES)
            .map(|c| rows.iter().map(|&r| nn.modes[r * MODES + c]).collect())
            .collect();
        let mut q: Vec<Vec<f64>> = Vec::new();
        // Row k of R: the coefficients of every B column on q_k.
        let mut r_full = [[0.0; MODES]; MODES];
        for c in 0..MODES {
            let orig = dot(&cols[c], &cols[c]).sqrt();
            for _ in 0..2 {
                for (k, qk) in q.iter().enumerate() {
                    let h = dot(qk, &cols[c]);
                    r_full[k][c] += h;
                    for (v, qv) in cols[c].iter_mut().zip(qk) {
                        *v -= h * qv;
                    }
                }
            }
            let nrm = dot(&cols[c], &cols[c]).sqrt();
            if q.len() < m && nrm > 1e-10 * orig && nrm > 0.0 {
                let k = q.len();
                r_full[k][c] = nrm;
                q.push(cols[c].iter().map(|v| v / nrm).collect());
            }
        }
        let k = q.len();
        for row in r_full.iter().take(k) {
            coarse_modes.extend_from_slice(row);
        }
        coarse_ptr.push(coarse_ptr[coarse_ptr.len() - 1] + k);
        // Q row-major m × k.
        let mut qm = vec![0.0; m * k];
        for (c, qc) in q.iter().enumerate() {
            for (i, v) in qc.iter().enumerate() {
                qm[i * k + c] = *v;
            }
        }
        q_of.push(qm);
        width.push(k);
    }
    let nc = coarse_ptr[coarse_ptr.len() - 1];
    let mut ptr = Vec::with_capacity(n + 1);
    ptr.push(0);
    let mut col = Vec::new();
    let mut val = Vec::new();
    for r in 0..n {
        let (g, pos) = (row_agg[r], row_pos[r]);
        let k = width[g];
        for c in 0..k {
            col.push((coarse_ptr[g] + c) as u32);
            val.push(q_of[g][pos * k + c]);
        }
        ptr.push(col.len());
    }
    (
        Csr {
            rows: n,
            cols: nc,
            ptr,
            col,
            val,
        },
        NearNull {
            block_ptr: coarse_ptr,
            modes: coarse_modes,
        },
    )
}

/// ρ(D⁻¹A) by power iteration on the symmetric D^(−1/2) A D^(−1/2).
fn spectral_radius(a: &Csr, inv_diag: &[f64]) -> f64 {
    let n = a.rows;
    let s: Vec<f64> = inv_diag.iter().map(|d| d.sqrt()).collect();
    let mut v: Vec<f64> = (0..n)
        .map(|i| 1.0 + ((i.wrapping_mul(2_654_435_761) % 1000) as f64) / 1000.0)
        .collect();
    let mut w = vec![0.0; n];
    let mut lambda = 0.0;
    for _ in 0..20 {
        let nv = dot(&v, &v).sqrt();
        v.iter_mut().for_each(|x| *x /= nv);
        let t: Vec<f64> = v.iter().zip(&s).map(|(x, s)| x * s).collect();
        a.mul_vec(&t, &mut w);
        w.iter_mut().zip(&s).for_each(|(x, s)| *x *= s);
        lambda = dot(&v, &w);
        std::mem::swap(&mut v, &mut w);
    }
    lambda
}

/// P = T − ω D⁻¹ (A T) (the pattern of A T contains that of T).
fn smooth(a: &Csr, t: &Csr, inv_diag: &[f64], omega: f64) -> Csr {
    // A T, overwritten entry by entry with P (each entry is read once, first).
    let mut p = a.matmul(t);
    for r in 0..p.rows {
        let s = -omega * inv_diag[r];
        let mut q = t.ptr[r];
        for k in p.ptr[r]..p.ptr[r + 1] {
            let mut v = s * p.val[k];
            while q < t.ptr[r + 1] && t.col[q] < p.col[k] {
                q += 1;
            }
            if q < t.ptr[r + 1] && t.col[q] == p.col[k] {
                v += t.val[q];
            }
            p.val[k] = v;
        }
    }
    p
}

/// The system `a` with near-null space `nn` in reverse Cuthill–McKee order,
/// and its hierarchy: (the order, the near-null space in that order, the
/// hierarchy, whose fine matrix is `a` in that order).
///
/// # Errors
///
/// As [`Amg::new`].
pub fn ordered(a: Csr, nn: &NearNull) -> Result<(Permutation, NearNull, Amg), SolveError> {
    let perm = Permutation::reverse_cuthill_mckee(&a, nn);
    let pa = perm.matrix(&a);
    drop(a);
    let pnn = perm.near_null(nn);
    let amg = Amg::new(pa, &pnn)?;
    Ok((perm, pnn, amg))
}

impl Amg {
    /// Build the hierarchy of the SPD matrix `a` with near-null space `nn`.
    ///
    /// # Errors
    ///
    /// `SolveError::NotPositiveDefinite` when a diagonal entry or the coarsest
    /// factorisation is not positive (a mechanism or a floating part).
    pub fn new(a: Csr, nn: &NearNull) -> Result<Self, SolveError> {
        let fine_nnz = a.nnz().max(1) as f64;
        let mut levels = Vec::new();
        let mut sizes = vec![a.rows];
        let mut total_nnz = a.nnz() as f64;
        let mut a = a;
        let mut nn = nn.clone();
        while a.rows > MAX_COARSE && levels.len() + 1 < MAX_LEVELS {
            let inv_diag = inverse_diagonal(&a)?;
            let blk = row_blocks(&nn.block_ptr, a.rows);
            let (gp, adj) = block_graph(&a, &nn.block_ptr, &blk);
            let (agg, n_agg) = aggregate(&gp, &adj);
            let (t, coarse_nn) = tentative(&nn, &agg, n_agg, a.rows);
            if t.cols == 0 || t.cols as f64 > 0.8 * a.rows as f64 {
                break;
            }
            let rho = spectral_radius(&a, &inv_diag);
            let p = smooth(&a, &t, &inv_diag, 4.0 / (3.0 * rho));
            drop(t);
            let r = p.transpose();
            // Each temporary freed as soon as it is used: at 10^6 nodes A P
            // alone is ~2 GB, and it was alive while R A P was symmetrised.
            let ap = a.matmul(&p);
            let rap = r.matmul(&ap);
            drop(ap);
            let ac = rap.symmetrised();
            drop(rap);
            total_nnz += ac.nnz() as f64;
            sizes.push(ac.rows);
            let gs = GsChunks::new(&a, &inv_diag);
            levels.push(Level { a, gs, p, r });
            a = ac;
            nn = coarse_nn;
        }
        let coarse = if a.rows > 0 {
            Some(SpdSolver::new(a.rows, &a.lower_triplets())?)
        } else {
            None
        };
        Ok(Self {
            levels,
            coarse,
            coarse_matrix: a,
            sizes,
            operator_complexity: total_nnz / fine_nnz,
        })
    }

    /// The fine-level matrix (the one the hierarchy was built on).
    pub fn fine(&self) -> &Csr {
        self.levels.first().map_or(&self.coarse_matrix, |l| &l.a)
    }

    /// Unknowns per level, fine first.
    pub fn sizes(&self) -> &[usize] {
        &self.sizes
    }

    /// Σ nnz(A_l) / nnz(A_0).
    pub fn operator_complexity(&self) -> f64 {
        self.operator_complexity
    }

    /// z = M⁻¹ r: one V-cycle from a zero initial guess.
    pub fn apply(&self, r: &[f64]) -> Vec<f64> {
        self.cycle(0, r)
    }

    fn cycle(&self, l: usize, b: &[f64]) -> Vec<f64> {
        let Some(lev) = self.levels.get(l) else {
            return match &self.coarse {
                Some(c) => c.solve(b),
                _ => vec![0.0; b.len()],
            };
        };
        let n = lev.a.rows;
        let mut x = vec![0.0; n];
        gauss_seidel(&lev.a, &lev.gs, b, &mut x, Sweep::Forward);
        let mut ax = vec![0.0; n];
        lev.a.mul_vec(&x, &mut ax);
        let res: Vec<f64> = b.iter().zip(&ax).map(|(b, a)| b - a).collect();
        let mut bc = vec![0.0; lev.r.rows];
        lev.r.mul_vec(&res, &mut bc);
        let xc = self.cycle(l + 1, &bc);
        lev.p.mul_vec(&xc, &mut ax);
        x.iter_mut().zip(&ax).for_each(|(x, c)| *x += c);
        gauss_seidel(&lev.a, &lev.gs, b, &mut x, Sweep::Backward);
        x
    }
}

/// Direction of a Gauss–Seidel sweep.
#[derive(Clone, Copy)]
enum Sweep {
    Forward,
    Backward,
}

/// The fixed row chunks of a level's Gauss–Seidel sweeps and the ℓ1
/// inverse diagonal: a row at a chunk's border gets the sum of its |a_ij|
/// over the other chunks added to its diagonal (the ℓ1 hybrid smoother of
/// Baker, Falgout, Kolev & Yang 2011, SIAM J. Sci. Comput. 33(5)), which keeps
/// the smoother convergent and the V-cycle positive definite whatever the
/// chunks; with one chunk it is plain Gauss–Seidel.
struct GsChunks {
    parts: Vec<std::ops::Range<usize>>,
    /// 1/a_ii (one chunk) or 1/(a_ii + ℓ1 border sum).
    inv_diag: Vec<f64>,
    /// a_ii when there are several chunks (the ℓ1 update needs it), else empty.
    diag: Vec<f64>,
}

impl GsChunks {
    fn new(a: &Csr, inv_diag: &[f64]) -> Self {
        let parts = super::par::chunks_of(&a.ptr, GS_CHUNK_WORK, GS_MAX_CHUNKS);
        if parts.len() <= 1 {
            return Self {
                parts,
                inv_diag: inv_diag.to_vec(),
                diag: Vec::new(),
            };
        }
        let diag: Vec<f64> = inv_diag.iter().map(|d| 1.0 / d).collect();
        let mut l1 = vec![0.0; a.rows];
        for part in &parts {
            for r in part.clone() {
                let mut d = diag[r];
                for k in a.ptr[r]..a.ptr[r + 1] {
                    if !part.contains(&(a.col[k] as usize)) {
                        d += a.val[k].abs();
                    }
                }
                l1[r] = 1.0 / d;
            }
        }
        Self {
            parts,
            inv_diag: l1,
            diag,
        }
    }
}

/// One Gauss–Seidel sweep on A x = b: forward before the coarse correction,
/// backward after it (the adjoint), so the V-cycle is symmetric. Large
/// systems sweep each fixed chunk of rows ([`super::par::chunks_of`], by stored
/// entries, at least [`GS_CHUNK_WORK`] each) on its own, reading the other
/// chunks' values from before the sweep, with the ℓ1 diagonal ([`GsChunks`]),
/// so the chunks run in parallel and the result does not depend on the thread
/// count; a system of one chunk is plain Gauss–Seidel.
fn gauss_seidel(a: &Csr, gs: &GsChunks, b: &[f64], x: &mut [f64], sweep: Sweep) {
    let parts = gs.parts.clone();
    let inv_diag = &gs.inv_diag;
    let l1 = !gs.diag.is_empty();
    let old: Vec<f64> = if parts.len() > 1 {
        x.to_vec()
    } else {
        Vec::new()
    };
    let sweep_chunk = |rows: std::ops::Range<usize>, xs: &mut [f64]| {
        let lo = rows.start;
        let hi = rows.end;
        let row = |r: usize, xs: &mut [f64]| {
            let mut s = b[r];
            for k in a.ptr[r]..a.ptr[r + 1] {
                let c = a.col[k] as usize;
                if c != r {
                    let xc = if (lo..hi).contains(&c) {
                        xs[c - lo]
                    } else {
                        old[c]
                    };
                    s -= a.val[k] * xc;
                }
            }
            // ℓ1: x_r += (b_r − (A x)_r) / (a_rr + border sum); plain: x_r = s / a_rr.
            xs[r - lo] = if l1 {
                xs[r - lo] + (s - gs.diag[r] * xs[r - lo]) * inv_diag[r]
            } else {
                s * inv_diag[r]
            };
        };
        match sweep {
            Sweep::Forward => (lo..hi).for_each(|r| row(r, xs)),
            Sweep::Backward => (lo..hi).rev().for_each(|r| row(r, xs)),
        }
    };
    super::par::for_parts(&mut x[..a.rows], parts, sweep_chunk);
}

/// Stored entries per Gauss–Seidel chunk at least (fewer, larger chunks than
/// the products: the rows at a chunk's border see Jacobi, not Gauss–Seidel).
pub const GS_CHUNK_WORK: usize = 1_000_000;
/// Most Gauss–Seidel chunks.
pub const GS_MAX_CHUNKS: usize = 4;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aggregation_covers_every_block_once() {
        // A path of 7 blocks: 0-1-2-3-4-5-6.
        let ptr = vec![0, 1, 3, 5, 7, 9, 11, 12];
        let adj = vec![1, 0, 2, 1, 3, 2, 4, 3, 5, 4, 6, 5];
        let (agg, n) = aggregate(&ptr, &adj);
        assert_eq!(agg.len(), 7);
        assert!(agg.iter().all(|&a| (a as usize) < n));
        assert_eq!(agg[0], agg[1]);
    }

    #[test]
    fn tentative_reproduces_the_near_null_space() {
        // 4 nodes, 3 dofs each, one aggregate: T R = B exactly.
        let coords = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        let eq: Vec<Option<usize>> = (0..12).map(Some).collect();
        let nn = rigid_body_modes(&eq, 12, &coords);
        let (t, c) = tentative(&nn, &[0, 0, 0, 0], 1, 12);
        assert_eq!(t.cols, 6);
        for r in 0..12 {
            for m in 0..MODES {
                let s: f64 = (t.ptr[r]..t.ptr[r + 1])
                    .map(|k| t.val[k] * c.modes[t.col[k] as usize * MODES + m])
                    .sum();
                assert!((s - nn.modes[r * MODES + m]).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn the_strong_graph_drops_broken_couplings() {
        // A chain of four one-dof blocks 0-1-2-3, springs k01 = 1, k12 = 1e-6
        // (broken), k23 = 0.5: the broken spring does not join aggregates, the
        // intact ones do, and the graph stays symmetric.
        let k = [1.0, 1e-6, 0.5];
        let mut lower = Vec::new();
        let mut diag = [0.0; 4];
        for (e, &ke) in k.iter().enumerate() {
            lower.push((e + 1, e, -ke));
            diag[e] += ke;
            diag[e + 1] += ke;
        }
        for (i, d) in diag.iter().enumerate() {
            lower.push((i, i, *d));
        }
        let a = Csr::from_lower(4, &lower);
        let block_ptr = vec![0, 1, 2, 3, 4];
        let blk = row_blocks(&block_ptr, 4);
        let (ptr, adj) = block_graph(&a, &block_ptr, &blk);
        let nbrs = |b: usize| adj[ptr[b]..ptr[b + 1]].to_vec();
        assert_eq!(nbrs(0), vec![1]);
        assert_eq!(nbrs(1), vec![0]);
        assert_eq!(nbrs(2), vec![3]);
        assert_eq!(nbrs(3), vec![2]);
    }
}
