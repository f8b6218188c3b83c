//! Polydisperse packing: particle sizes drawn from the sieve curve, placed
//! without overlap up to a target volume fraction.
//!
//! Sizes (stream `Sizes`): the target particle volume φ·V_cyl is shared among
//! the sieve fractions ≥ the smallest size in proportion to their mass
//! percentages (equal density for all sizes); within a fraction, diameters
//! are uniform between its two sieves, drawn until the fraction's volume is
//! reached. Placement (stream `Placement`): largest first, random sequential
//! addition — up to `max_attempts` uniform trial centres per particle; the
//! first admissible one without overlap is kept. When a particle finds no
//! place the packing fails, reporting the fraction reached.

#![allow(
    clippy::cast_possible_truncation,
    reason = "node, element and tetrahedron ids are u32: specimens are validated below 2^31 particles and the memory check refuses networks anywhere near 2^32 entries"
)]

use super::cells::Cells;
use super::rng::{Random, Stream};
use super::{Cylinder, Specimen, SpecimenConfig, SpecimenError};
use crate::material::Gradation;

/// The smallest size drawn is not below the gradation's cut-off.
///
/// # Errors
///
/// `SpecimenError` naming `specimen.min_diameter_mm`.
pub fn check_min_diameter(cfg: &SpecimenConfig, g: &Gradation) -> Result<(), SpecimenError> {
    if let Some(d) = cfg.min_diameter_mm {
        if d < g.cutoff_mm {
            return Err(crate::material::RangeError::new(
                "specimen.min_diameter_mm",
                d,
                format!(
                    "[gradation.cutoff_mm = {} mm, largest sieve) (or lower gradation.cutoff_mm too)",
                    crate::numfmt::fmt_num(g.cutoff_mm)
                ),
            )
            .into());
        }
    }
    Ok(())
}

/// The smallest diameter drawn, mm: `min_diameter_mm`, or the gradation's cut-off.
pub fn smallest_mm(cfg: &SpecimenConfig, g: &Gradation) -> f64 {
    cfg.min_diameter_mm.unwrap_or(g.cutoff_mm).max(g.cutoff_mm)
}

/// The sieve fractions the packing draws from, as (lower mm, upper mm, mass %):
/// every fraction with mass above the smallest diameter, its lower sieve
/// raised to that diameter.
pub fn size_fractions(cfg: &SpecimenConfig, g: &Gradation) -> Vec<(f64, f64, f64)> {
    let dmin = smallest_mm(cfg, g);
    let mut fr = Vec::new();
    for i in 1..g.sieves_mm.len().min(g.passing_percent.len()) {
        let (lo, hi) = (g.sieves_mm[i - 1], g.sieves_mm[i]);
        let w = g.passing_percent[i] - g.passing_percent[i - 1];
        if hi > dmin && w > 0.0 {
            fr.push((lo.max(dmin), hi, w));
        }
    }
    fr
}

/// Draw the diameters (m), largest first.
///
/// # Errors
///
/// `SpecimenError` when a value is out of range or the packing cannot reach what is asked.
pub fn draw_sizes(
    cfg: &SpecimenConfig,
    cyl: Cylinder,
    g: &Gradation,
) -> Result<Vec<f64>, SpecimenError> {
    check_min_diameter(cfg, g)?;
    let dmin = smallest_mm(cfg, g);
    let fr = size_fractions(cfg, g);
    let total_w: f64 = fr.iter().map(|f| f.2).sum();
    if fr.is_empty() || total_w <= 0.0 {
        return Err(crate::material::RangeError::new(
            "specimen.min_diameter_mm",
            dmin,
            "below the largest sieve with mass retained",
        )
        .into());
    }
    let target = cfg.target_volume_fraction * cyl.volume();
    let mut rng = Random::new(cfg.seed, Stream::Sizes);
    let mut sizes = Vec::new();
    for (lo, hi, w) in fr {
        let want = target * w / total_w;
        let mut have = 0.0;
        while have < want {
            let d = 1e-3 * rng.range(lo, hi);
            let v = std::f64::consts::PI / 6.0 * d * d * d;
            // Keep the last particle only if it brings the fraction closer to its share.
            if have + v - want > want - have {
                break;
            }
            have += v;
            sizes.push(d);
        }
    }
    if sizes.len() < 4 {
        return Err(crate::material::RangeError::new(
            "specimen.target_volume_fraction",
            cfg.target_volume_fraction,
            format!(
                "a fraction that gives at least 4 particles in this cylinder (it gives {})",
                sizes.len()
            ),
        )
        .into());
    }
    // Largest first; equal sizes keep their draw order (stable sort).
    sizes.sort_by(|a, b| b.total_cmp(a));
    Ok(sizes)
}

/// Build the polydisperse packing.
///
/// # Errors
///
/// `SpecimenError` when a value is out of range or the packing cannot reach what is asked.
pub fn pack(cfg: &SpecimenConfig, cyl: Cylinder, g: &Gradation) -> Result<Specimen, SpecimenError> {
    let sizes = draw_sizes(cfg, cyl, g)?;
    let dmax = sizes.first().copied().unwrap_or(0.0);
    let (lo, hi) = cyl.centre_box(0.0, super::Containment::Centres);
    let mut cells = Cells::new(lo, hi, dmax.max(1e-9));
    let mut rng = Random::new(cfg.seed, Stream::Placement);
    let mut centres: Vec<[f64; 3]> = Vec::with_capacity(sizes.len());
    let mut radii: Vec<f64> = Vec::with_capacity(sizes.len());
    let mut placed_volume = 0.0;
    let bar = (sizes.len() > 100_000)
        .then(|| crate::progress::bar(sizes.len() as u64, "particles placed"));
    for (k, &d) in sizes.iter().enumerate() {
        if let Some(b) = &bar {
            b.inc(1);
        }
        let r = 0.5 * d;
        let (blo, bhi) = cyl.centre_box(r, cfg.containment);
        let mut ok = None;
        for _ in 0..cfg.max_attempts {
            let p = [
                rng.range(blo[0], bhi[0]),
                rng.range(blo[1], bhi[1]),
                rng.range(blo[2], bhi[2]),
            ];
            if !cyl.admits(p, r, cfg.containment) {
                continue;
            }
            let clash = cells.any_near(p, |j, q| {
                let s = r + radii[j as usize];
                (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2) < s * s
            });
            if !clash {
                ok = Some(p);
                break;
            }
        }
        match ok {
            Some(p) => {
                cells.insert(centres.len() as u32, p);
                centres.push(p);
                radii.push(r);
                placed_volume += std::f64::consts::PI / 6.0 * d * d * d;
            }
            None => {
                return Err(SpecimenError::Unreachable {
                    field: "specimen.target_volume_fraction",
                    value: crate::numfmt::fmt_num(cfg.target_volume_fraction),
                    why: format!(
                        "random sequential addition reached {:.4} ({} of {} particles placed; particle {} of {:.3} mm found no place in {} attempts{})",
                        placed_volume / cyl.volume(),
                        k,
                        sizes.len(),
                        k,
                        d * 1e3,
                        cfg.max_attempts,
                        if cfg.max_attempts < super::MAX_ATTEMPTS {
                            format!(
                                "; a larger specimen.max_attempts (up to {}) may reach it",
                                super::MAX_ATTEMPTS
                            )
                        } else {
                            String::new()
                        }
                    ),
                });
            }
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    Ok(Specimen {
        cylinder: cyl,
        centres,
        radii,
    })
}
