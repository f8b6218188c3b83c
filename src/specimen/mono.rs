//! The "average particle size" packing (paper §5.2): n spheres of the mean
//! diameter D, no two centres closer than D.
//!
//! Algorithm (deterministic): take the sites of a face-centred cubic lattice
//! with nearest-neighbour distance D that are admissible in the cylinder;
//! choose n of them at random (partial Fisher–Yates, stream `LatticeChoice`);
//! then randomise by `mc_sweeps` sweeps of hard-sphere Monte Carlo moves
//! (stream `MonteCarlo`): each particle in turn tries a uniform displacement
//! in a cube of half-width s, accepted when it stays admissible and no closer
//! than D to any other; s adapts after each sweep toward 30–50 % acceptance.
//! The density (≈ 37 % for the paper's 1012 spheres of 7.1 mm) is well below
//! hard-sphere freezing (49 %), so the result is a random, liquid-like packing.
//!
//! **Numbering.** Up to [`SPATIAL_ORDER_MIN_PARTICLES`] particles (the paper's
//! specimen and every one the tests pin) the particles are numbered in draw
//! order, so a sweep visits them at random places. Above it they are numbered
//! in the lattice's scan order (z, y, x), so a sweep walks through space and
//! finds the cells it queries in the cache (docs/performance.md: 10^5
//! particles in about half the time). Both are valid Metropolis sweeps (a
//! fixed visiting order), from the same draws; the resulting packings differ.

#![allow(
    clippy::cast_possible_truncation,
    reason = "node, element and tetrahedron ids are u32: specimens are validated below 2^31 particles and the memory check refuses networks anywhere near 2^32 entries; lattice counts are bounded by MAX_LATTICE_SITES; u64 draws index a usize range on 64-bit targets"
)]

use super::cells::Cells;
use super::rng::{Random, Stream};
use super::{Cylinder, RANDOM_CLOSE_PACKING, Specimen, SpecimenConfig, SpecimenError};

/// Call `f` on every FCC site with nearest-neighbour distance `d` admissible
/// for radius `d/2`, in a fixed order (z, then y, then x, then the basis),
/// storing nothing.
pub fn each_lattice_site(
    cyl: Cylinder,
    d: f64,
    c: super::Containment,
    mut f: impl FnMut([f64; 3]),
) {
    let a = d * std::f64::consts::SQRT_2 * (1.0 + 1e-9);
    let (lo, hi) = cyl.centre_box(0.5 * d, c);
    let basis = [
        [0.0, 0.0, 0.0],
        [0.5, 0.5, 0.0],
        [0.5, 0.0, 0.5],
        [0.0, 0.5, 0.5],
    ];
    let n = |a0: f64, a1: f64| ((a1 - a0) / a).ceil() as i64 + 1;
    for k in 0..n(lo[2], hi[2]) {
        for j in 0..n(lo[1], hi[1]) {
            for i in 0..n(lo[0], hi[0]) {
                for b in basis {
                    let p = [
                        lo[0] + (i as f64 + b[0]) * a,
                        lo[1] + (j as f64 + b[1]) * a,
                        lo[2] + (k as f64 + b[2]) * a,
                    ];
                    if cyl.admits(p, 0.5 * d, c) {
                        f(p);
                    }
                }
            }
        }
    }
}

/// Above this many particles they are numbered in the lattice's scan order,
/// not in draw order (module doc, Numbering): where the cell list outgrows
/// the processor's level-2 cache (64 B a cell, 1.8 cells a particle:
/// 2.3 MB at 2 × 10^4 particles).
pub const SPATIAL_ORDER_MIN_PARTICLES: usize = 20_000;

/// `n` sites drawn without replacement from the admissible lattice sites by
/// a partial Fisher–Yates shuffle on stream `pick`, in draw order (above
/// [`SPATIAL_ORDER_MIN_PARTICLES`]: in scan order), with the
/// number of sites: the same draw as shuffling the list of all sites, but holding
/// only the `n` chosen sites (two passes over the lattice, O(n) memory), so
/// a few particles in a very large cylinder need no memory for its lattice.
fn choose_sites(
    cyl: Cylinder,
    d: f64,
    c: super::Containment,
    n: usize,
    pick: &mut Random,
) -> (Vec<[f64; 3]>, usize) {
    let spatial = n > SPATIAL_ORDER_MIN_PARTICLES;
    let mut len = 0usize;
    each_lattice_site(cyl, d, c, |_| len += 1);
    if len < n {
        return (Vec::new(), len);
    }
    // Sparse Fisher–Yates: `moved[k]` is the entry now at position k where it
    // differs from k.
    let mut moved: std::collections::HashMap<usize, usize> = std::collections::HashMap::new();
    let mut chosen = Vec::with_capacity(n);
    for i in 0..n {
        let j = i + pick.below((len - i) as u64) as usize;
        let at_i = moved.get(&i).copied().unwrap_or(i);
        let at_j = moved.get(&j).copied().unwrap_or(j);
        moved.insert(i, at_j);
        moved.insert(j, at_i);
        chosen.push(at_j);
    }
    if spatial {
        // Number the chosen sites in scan order (module doc, Numbering).
        chosen.sort_unstable();
    }
    // Second pass: fetch the chosen lattice indices.
    let mut slot: std::collections::HashMap<usize, usize> =
        std::collections::HashMap::with_capacity(n);
    for (s, &k) in chosen.iter().enumerate() {
        slot.insert(k, s);
    }
    let mut sites = vec![[0.0; 3]; n];
    let mut k = 0usize;
    each_lattice_site(cyl, d, c, |p| {
        if let Some(&s) = slot.get(&k) {
            sites[s] = p;
        }
        k += 1;
    });
    (sites, len)
}

fn dist2(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

/// The mean-size packing cannot pass random close packing (~64 % by volume).
///
/// # Errors
///
/// `SpecimenError::Unreachable` naming `specimen.particles`.
pub fn check_density(cfg: &SpecimenConfig, d: f64) -> Result<(), SpecimenError> {
    let n = cfg.particles;
    let cyl = cfg.cylinder();
    let fraction = n as f64 * std::f64::consts::PI / 6.0 * d * d * d / cyl.volume();
    if fraction >= RANDOM_CLOSE_PACKING {
        let max = (RANDOM_CLOSE_PACKING * cyl.volume() / (std::f64::consts::PI / 6.0 * d * d * d))
            .floor();
        let allowed = if max >= 4.0 {
            format!("allowed range is [4, {}]", crate::numfmt::fmt_num(max))
        } else {
            "allowed: smaller particles (particle.diameter_mm) or a larger cylinder (specimen.diameter_mm, height_mm): at least 4 must fit".to_owned()
        };
        return Err(SpecimenError::Unreachable {
            field: "specimen.particles",
            value: n.to_string(),
            why: format!(
                "{n} spheres of {} mm would fill {} % of the cylinder; random packings of equal spheres cannot pass ~64 %; {allowed}",
                crate::numfmt::fmt_num(d * 1e3),
                crate::numfmt::fmt_num((1000.0 * fraction).round() / 10.0),
            ),
        });
    }
    Ok(())
}

/// Build the mean-size packing.
///
/// # Errors
///
/// `SpecimenError` when a value is out of range or the packing cannot reach what is asked.
pub fn pack(cfg: &SpecimenConfig, cyl: Cylinder, d: f64) -> Result<Specimen, SpecimenError> {
    let n = cfg.particles;
    let r = 0.5 * d;
    check_density(cfg, d)?;
    let mut pick = Random::new(cfg.seed, Stream::LatticeChoice);
    let (mut sites, len) = choose_sites(cyl, d, cfg.containment, n, &mut pick);
    if len < n {
        return Err(SpecimenError::CannotFit {
            n,
            max: len,
            d_mm: d * 1e3,
            containment: cfg.containment,
        });
    }
    let (lo, hi) = cyl.centre_box(r, cfg.containment);
    let mut cells = Cells::new(lo, hi, d);
    for (i, p) in sites.iter().enumerate() {
        cells.insert(i as u32, *p);
    }
    let mut mc = Random::new(cfg.seed, Stream::MonteCarlo);
    let mut step = 0.5 * d;
    let d2 = d * d;
    // Long randomisations show progress on a terminal (hidden otherwise).
    let bar = (n as f64 * cfg.mc_sweeps as f64 > 5e7)
        .then(|| crate::progress::bar(cfg.mc_sweeps as u64, "Monte Carlo sweeps"));
    for _ in 0..cfg.mc_sweeps {
        if let Some(b) = &bar {
            b.inc(1);
        }
        let mut accepted = 0usize;
        for i in 0..n {
            let old = sites[i];
            let new = [
                old[0] + mc.range(-step, step),
                old[1] + mc.range(-step, step),
                old[2] + mc.range(-step, step),
            ];
            if !cyl.admits(new, r, cfg.containment) {
                continue;
            }
            let clash = cells.any_near(new, |j, c| j as usize != i && dist2(new, c) < d2);
            if clash {
                continue;
            }
            cells.remove(i as u32, old);
            cells.insert(i as u32, new);
            sites[i] = new;
            accepted += 1;
        }
        let rate = accepted as f64 / n as f64;
        if rate < 0.3 {
            step *= 0.8;
        } else if rate > 0.5 {
            step = (step * 1.25).min(d);
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    Ok(Specimen {
        cylinder: cyl,
        centres: sites,
        radii: vec![r; n],
    })
}

#[cfg(test)]
mod tests {
    use super::{Cylinder, Random, SPATIAL_ORDER_MIN_PARTICLES, Stream, choose_sites};
    use crate::specimen::Containment;

    /// The same draws choose the same sites whatever their numbering; above
    /// the threshold they come in the lattice's scan order.
    #[test]
    fn large_packings_number_their_sites_in_scan_order() {
        let cyl = Cylinder {
            radius: 0.5,
            height: 0.3,
        };
        let d = 0.01;
        let mut all = Vec::new();
        super::each_lattice_site(cyl, d, Containment::Whole, |p| all.push(p));
        let bits = |p: &[f64; 3]| p.map(f64::to_bits);
        let at: std::collections::HashMap<[u64; 3], usize> =
            all.iter().enumerate().map(|(k, p)| (bits(p), k)).collect();
        let scan = |p: &[f64; 3]| at[&bits(p)];
        let pick = |n: usize| {
            let mut r = Random::new(7, Stream::LatticeChoice);
            choose_sites(cyl, d, Containment::Whole, n, &mut r).0
        };
        let small: Vec<usize> = pick(SPATIAL_ORDER_MIN_PARTICLES).iter().map(scan).collect();
        assert!(
            small.windows(2).any(|w| w[0] > w[1]),
            "at the threshold: draw order"
        );
        let large: Vec<usize> = pick(SPATIAL_ORDER_MIN_PARTICLES + 1)
            .iter()
            .map(scan)
            .collect();
        assert!(
            large.windows(2).all(|w| w[0] < w[1]),
            "above it: scan order"
        );
        // The partial Fisher–Yates of the draw-order numbering, sorted: the same sites.
        let mut r = Random::new(7, Stream::LatticeChoice);
        let mut idx: Vec<usize> = (0..all.len()).collect();
        for i in 0..large.len() {
            let j = i + r.below((all.len() - i) as u64) as usize;
            idx.swap(i, j);
        }
        let mut drawn = idx[..large.len()].to_vec();
        drawn.sort_unstable();
        assert_eq!(drawn, large);
    }
}
