//! Stone-on-stone contact (extension beyond the paper, issue 14): when the
//! surfaces of two particles meet — their gap minus the films between them
//! closes — a unilateral contact engages between them, bonded or not.
//!
//! **Law: linear**, the stiffness of the PFC linear contact model's
//! deformability method (Itasca PFC, "linear model": k_n = A E*/L) with the
//! particle modulus: k_s = E_p π r_min² / (R_i + R_j), r_min the smaller
//! radius (≈ 1.7e8 N/m between two 7.1 mm granite particles, 2300 × the
//! Table 2 element). Small strain: the normal is the initial centre line n,
//! the gap g = g₀ − s + n·(u_j − u_i) (s = the films' thickness), the force
//! f = k_s g when the contact is active (compression: f < 0) and 0 otherwise.
//! A contact engages when g < 0 and leaves when it would pull (f > 0).
//!
//! **Search**: candidates are the pairs whose initial gap minus the films is
//! at most `failure.contact_margin_mm`, found with a uniform cell list
//! (O(N), [`crate::specimen::cells`]); after every solve the same search on
//! the current positions adds any other pair that has closed (active) and
//! the state is solved again, so the margin changes only the work, not the
//! result (beyond round-off).

#![allow(
    clippy::cast_possible_truncation,
    reason = "particle ids are u32: specimens are validated below 2^31 particles"
)]

use crate::specimen::cells::Cells;

/// One candidate contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stone {
    /// First particle.
    pub i: u32,
    /// Second particle.
    pub j: u32,
    /// Unit normal from i to j (initial centre line).
    pub normal: [f64; 3],
    /// Initial centre distance, m.
    pub length: f64,
    /// Initial gap minus the films, m (the closure at which it engages).
    pub gap: f64,
    /// Contact stiffness k_s, N/m.
    pub k: f64,
}

impl Stone {
    /// As a connection element (the solver assembles it with k = k_s while
    /// active, 0 otherwise).
    pub fn element(&self) -> crate::solver::element::Element {
        crate::solver::element::Element {
            i: self.i,
            j: self.j,
            normal: self.normal,
            length: self.length,
            gap: self.gap,
            k_n: self.k,
        }
    }

    /// Gap under the displacements `u` (3 per node), m: g₀ − s + n·(u_j − u_i).
    pub fn gap_at(&self, u: &[f64]) -> f64 {
        let (i, j) = (3 * self.i as usize, 3 * self.j as usize);
        self.gap
            + (0..3)
                .map(|a| self.normal[a] * (u[j + a] - u[i + a]))
                .sum::<f64>()
    }
}

/// Pairs (i < j) whose gap minus `films` is at most `margin` at the positions
/// `nodes` (+ `u`, 3 per node, when given).
pub fn pairs_within(
    nodes: &[[f64; 3]],
    radii: &[f64],
    u: Option<&[f64]>,
    films: f64,
    margin: f64,
) -> Vec<(u32, u32, f64, [f64; 3], f64)> {
    let pos: Vec<[f64; 3]> = nodes
        .iter()
        .enumerate()
        .map(|(k, p)| match u {
            Some(u) => [p[0] + u[3 * k], p[1] + u[3 * k + 1], p[2] + u[3 * k + 2]],
            None => *p,
        })
        .collect();
    if pos.is_empty() {
        return Vec::new();
    }
    let r_max = radii.iter().fold(0.0_f64, |m, r| m.max(*r));
    let h = (2.0 * r_max + films + margin).max(f64::MIN_POSITIVE);
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in &pos {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let mut cells = Cells::new(lo, hi, h);
    for (k, p) in pos.iter().enumerate() {
        cells.insert(k as u32, *p);
    }
    let mut out = Vec::new();
    for (k, p) in pos.iter().enumerate() {
        cells.any_near(*p, |m, q| {
            if (m as usize) > k {
                let d = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
                let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                let gap = len - radii[k] - radii[m as usize] - films;
                if gap <= margin && len > 0.0 {
                    out.push((k as u32, m, len, [d[0] / len, d[1] / len, d[2] / len], gap));
                }
            }
            false
        });
    }
    out.sort_by_key(|t| (t.0, t.1));
    out
}

/// The contact between particles `i` < `j` (initial geometry).
pub fn stone(nodes: &[[f64; 3]], radii: &[f64], i: u32, j: u32, films: f64, modulus: f64) -> Stone {
    let (p, q) = (nodes[i as usize], nodes[j as usize]);
    let d = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
    let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let (ri, rj) = (radii[i as usize], radii[j as usize]);
    let r = ri.min(rj);
    Stone {
        i,
        j,
        normal: [d[0] / length, d[1] / length, d[2] / length],
        length,
        gap: length - ri - rj - films,
        k: modulus * std::f64::consts::PI * r * r / (ri + rj),
    }
}

/// The candidate contacts of a specimen: pairs within `margin` (m) of
/// touching through `films` (m), with the linear stiffness of `modulus` (Pa).
pub fn candidates(
    nodes: &[[f64; 3]],
    radii: &[f64],
    films: f64,
    margin: f64,
    modulus: f64,
) -> Vec<Stone> {
    pairs_within(nodes, radii, None, films, margin)
        .into_iter()
        .map(|(i, j, ..)| stone(nodes, radii, i, j, films, modulus))
        .collect()
}

/// Every pair (i < j) whose small-strain gap g₀ − s + n·(u_j − u_i) under
/// `u` is at most `margin`, exactly: g ≥ g₀ − s − |u_i| − |u_j|, so a search
/// of the initial positions with each radius grown by |u_i| + margin/2
/// finds them all; the gap then decides.
pub fn closable(
    nodes: &[[f64; 3]],
    radii: &[f64],
    u: &[f64],
    films: f64,
    margin: f64,
    modulus: f64,
) -> Vec<Stone> {
    let grown: Vec<f64> = radii
        .iter()
        .enumerate()
        .map(|(k, r)| {
            r + 0.5 * (films + margin)
                + (u[3 * k].powi(2) + u[3 * k + 1].powi(2) + u[3 * k + 2].powi(2)).sqrt()
        })
        .collect();
    pairs_within(nodes, &grown, None, 0.0, 0.0)
        .into_iter()
        .map(|(i, j, ..)| stone(nodes, radii, i, j, films, modulus))
        .filter(|c| c.gap_at(u) <= margin)
        .collect()
}

/// Largest overlap (−g, m; 0 if none) of any two particles at the
/// displacements `u` (small-strain gap, every pair: [`closable`]).
pub fn largest_overlap(
    nodes: &[[f64; 3]],
    radii: &[f64],
    u: &[f64],
    films: f64,
    modulus: f64,
) -> f64 {
    closable(nodes, radii, u, films, 0.0, modulus)
        .iter()
        .map(|c| -c.gap_at(u))
        .fold(0.0, f64::max)
}

/// Largest distance any node has moved from `reference` to `u` (3 per node), m:
/// a search is due when it reaches half the candidate margin.
pub fn largest_move(u: &[f64], reference: &[f64]) -> f64 {
    u.chunks(3)
        .zip(reference.chunks(3))
        .map(|(a, b)| {
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
        })
        .fold(0.0_f64, f64::max)
}

/// Largest overlap (−g, m; 0 if none) of any two particles at the current
/// positions `nodes` + `u`: g = |x_j − x_i| − R_i − R_j − s, every pair
/// (the co-rotational path's gap, [`Current`]).
pub fn largest_current_overlap(nodes: &[[f64; 3]], radii: &[f64], u: &[f64], films: f64) -> f64 {
    pairs_within(nodes, radii, Some(u), films, 0.0)
        .iter()
        .map(|t| -t.4)
        .fold(0.0, f64::max)
}

/// The stone contacts of the co-rotational path (large displacement): the
/// candidates and the linear law of the module doc with the gap of the
/// current positions, g = |x_j + u_j − x_i − u_i| − (R_i + R_j + s), and the
/// force f = k_s g along the current centre line while active — a
/// compression-only spring of rest length R_i + R_j + s
/// ([`Current::spring`]), which the co-rotational solve takes as it takes a
/// connection element (with its geometric stiffness).
///
/// The search is the one of the module doc on the current positions: every
/// pair outside the candidates had a gap above the margin m at the state of
/// the last search, and a centre distance changes by at most the sum of the
/// two displacements since, so while no node has moved m/2 none can have met.
#[derive(Debug, Clone)]
pub struct Current {
    /// Candidates, sorted by (i, j).
    pub stones: Vec<Stone>,
    /// Which are active.
    pub active: Vec<bool>,
    /// The displacements of the last search.
    reference: Vec<f64>,
    films: f64,
    margin: f64,
    modulus: f64,
}

impl Current {
    /// The candidates of the undeformed specimen ([`candidates`]), none active.
    pub fn new(nodes: &[[f64; 3]], radii: &[f64], films: f64, margin: f64, modulus: f64) -> Self {
        let stones = candidates(nodes, radii, films, margin, modulus);
        Self {
            active: vec![false; stones.len()],
            stones,
            reference: vec![0.0; 3 * nodes.len()],
            films,
            margin,
            modulus,
        }
    }

    /// Current gap of candidate `k` under `u`, m.
    pub fn gap(&self, nodes: &[[f64; 3]], k: usize, u: &[f64]) -> f64 {
        let c = &self.stones[k];
        crate::solver::corotational::geometry(nodes, u, &c.element()).1 - (c.length - c.gap)
    }

    /// Candidate `k` as a co-rotational spring: rest length R_i + R_j + s,
    /// stiffness k_s while active and 0 otherwise (so the matrix keeps its
    /// pattern while the active set changes).
    pub fn spring(&self, k: usize) -> crate::solver::element::Element {
        let c = &self.stones[k];
        crate::solver::element::Element {
            length: c.length - c.gap,
            gap: 0.0,
            k_n: if self.active[k] { c.k } else { 0.0 },
            ..c.element()
        }
    }

    /// Every candidate as a spring ([`Current::spring`]).
    pub fn springs(&self) -> impl Iterator<Item = crate::solver::element::Element> + '_ {
        (0..self.stones.len()).map(|k| self.spring(k))
    }

    /// Active candidates.
    pub fn n_active(&self) -> u32 {
        self.active.iter().filter(|a| **a).count() as u32
    }

    /// Keep the candidates complete at `u` (the struct doc): when a node has
    /// moved m/2 since the last search, search again and add the pairs
    /// within m that are missing, active if closed (g < −`tol`). Returns
    /// (any added — the matrix pattern changes —, any added closed — the
    /// state must be solved again).
    pub fn refresh(
        &mut self,
        nodes: &[[f64; 3]],
        radii: &[f64],
        u: &[f64],
        tol: f64,
    ) -> (bool, bool) {
        if 2.0 * largest_move(u, &self.reference) < self.margin {
            return (false, false);
        }
        let (mut added, mut closed) = (false, false);
        for (i, j, .., g) in pairs_within(nodes, radii, Some(u), self.films, self.margin) {
            let Err(at) = self.stones.binary_search_by_key(&(i, j), |o| (o.i, o.j)) else {
                continue;
            };
            self.stones
                .insert(at, stone(nodes, radii, i, j, self.films, self.modulus));
            self.active.insert(at, g < -tol);
            added = true;
            closed |= g < -tol;
        }
        self.reference = u.to_vec();
        (added, closed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_current_gap_is_blind_to_a_rigid_rotation() {
        // Two particles (r = 1 mm) 2.1 mm apart along x, turned rigidly by
        // 60° about y: the current gap stays 0.1 mm (1e-12); the small-strain
        // gap g₀ + n·(u_j − u_i) reads a closure of L (1 − cos 60°) = 1.05 mm,
        // an overlap of 0.95 mm that is not there.
        let nodes = [[0.0, 0.0, 0.0], [2.1e-3, 0.0, 0.0]];
        let radii = [1e-3, 1e-3];
        let c = Current::new(&nodes, &radii, 0.0, 0.5e-3, 3e10);
        assert_eq!(c.stones.len(), 1);
        let t = std::f64::consts::PI / 3.0;
        let u = [
            0.0,
            0.0,
            0.0,
            2.1e-3 * (t.cos() - 1.0),
            0.0,
            -2.1e-3 * t.sin(),
        ];
        assert!((c.gap(&nodes, 0, &u) - 0.1e-3).abs() < 1e-15);
        assert!((c.stones[0].gap_at(&u) + 0.95e-3).abs() < 1e-15);
        assert!((largest_current_overlap(&nodes, &radii, &u, 0.0)).abs() < 1e-15);
    }
}
