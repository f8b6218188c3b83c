//! What a generated specimen is (extension, issue 13): its sieve analysis
//! against the target curve, its size histogram, and how much of the mould
//! its particles fill.
//!
//! * **Sieve analysis.** A sphere of diameter D passes a sieve of opening d
//!   when D < d. The model holds the aggregate above the smallest size drawn
//!   d_min (the rest is in the mastic), so the generated curve is
//!   p(d_min) + (100 − p(d_min)) · m(D < d)/m_total on every sieve above
//!   d_min, with p the target curve: the two agree at d_min by construction,
//!   and their difference above it measures the packing.
//! * **Filled fraction.** The volume of the particles that lies inside the
//!   cylinder, over the cylinder's volume: a sphere wholly inside counts whole;
//!   one crossing the surface counts by slices along the axis, each slice the
//!   lens of two discs (the sphere's section and the cylinder's), integrated
//!   by 64-point Gauss–Legendre on each of 8 pieces (within 4e-8 of an adaptive
//!   quadrature at the tangency kinks, 3e-13 elsewhere).

use super::{Cylinder, Specimen};
use crate::material::Gradation;
use serde::Serialize;
use std::f64::consts::PI;

/// One sieve of the analysis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SieveRow {
    /// Opening, mm.
    pub sieve_mm: f64,
    /// Target mass passing, %.
    pub target_percent: f64,
    /// Generated mass passing, %.
    pub generated_percent: f64,
    /// Particles between this sieve and the previous one.
    pub particles: usize,
}

/// The whole analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Analysis {
    /// Smallest size drawn, mm.
    pub smallest_mm: f64,
    /// Sieves above `smallest_mm`.
    pub rows: Vec<SieveRow>,
    /// Largest |generated − target| over the rows, percentage points.
    pub worst_difference_points: f64,
    /// Particles.
    pub particles: usize,
    /// Particle volume over cylinder volume, whole spheres counted.
    pub volume_fraction_whole_spheres: f64,
    /// Particle volume inside the cylinder over its volume.
    pub volume_fraction_inside: f64,
    /// Particles not wholly inside the cylinder.
    pub particles_crossing_mould: usize,
    /// Largest distance a particle reaches beyond the cylinder surface, mm (0 when none).
    pub largest_protrusion_mm: f64,
}

/// Sieve analysis of `sp` against `g` above `smallest_mm`.
pub fn analysis(sp: &Specimen, g: &Gradation, smallest_mm: f64) -> Analysis {
    let d_mm: Vec<f64> = sp.radii.iter().map(|r| 2e3 * r).collect();
    let mass: Vec<f64> = d_mm.iter().map(|d| d * d * d).collect();
    let total: f64 = mass.iter().sum();
    let p0 = g.passing_at(smallest_mm);
    let mut rows = Vec::new();
    let mut prev = smallest_mm;
    for (&s, &target) in g.sieves_mm.iter().zip(&g.passing_percent) {
        if s <= smallest_mm {
            continue;
        }
        let below: f64 = d_mm
            .iter()
            .zip(&mass)
            .filter(|(d, _)| **d < s)
            .map(|(_, m)| m)
            .sum();
        let particles = d_mm.iter().filter(|d| **d < s && **d >= prev).count();
        let generated = if total > 0.0 {
            p0 + (100.0 - p0) * below / total
        } else {
            p0
        };
        rows.push(SieveRow {
            sieve_mm: s,
            target_percent: target,
            generated_percent: generated,
            particles,
        });
        prev = s;
    }
    let worst = rows
        .iter()
        .map(|r| (r.generated_percent - r.target_percent).abs())
        .fold(0.0, f64::max);
    let f = fill(sp.cylinder, &sp.centres, &sp.radii);
    Analysis {
        smallest_mm,
        rows,
        worst_difference_points: worst,
        particles: sp.radii.len(),
        volume_fraction_whole_spheres: sp.volume_fraction(),
        volume_fraction_inside: f.inside,
        particles_crossing_mould: f.crossing,
        largest_protrusion_mm: 1e3 * f.protrusion,
    }
}

/// How particles fill the mould.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fill {
    /// Particle volume inside the cylinder over its volume.
    pub inside: f64,
    /// Particles not wholly inside the cylinder.
    pub crossing: usize,
    /// Largest distance a particle reaches beyond the cylinder surface, m (0 when none).
    pub protrusion: f64,
}

/// The fill of `cyl` by spheres at `centres` with `radii` (m).
pub fn fill(cyl: Cylinder, centres: &[[f64; 3]], radii: &[f64]) -> Fill {
    let mut inside = 0.0;
    let mut crossing = 0;
    let mut protrusion: f64 = 0.0;
    for (p, &r) in centres.iter().zip(radii) {
        let rho = (p[0] * p[0] + p[2] * p[2]).sqrt();
        let out = (rho + r - cyl.radius)
            .max(p[1].abs() + r - 0.5 * cyl.height)
            .max(0.0);
        protrusion = protrusion.max(out);
        if out > 0.0 {
            crossing += 1;
            inside += volume_inside(cyl, *p, r);
        } else {
            inside += 4.0 / 3.0 * PI * r * r * r;
        }
    }
    Fill {
        inside: inside / cyl.volume(),
        crossing,
        protrusion,
    }
}

/// Area of the intersection of two discs (radii `a`, `b`, centres `d` apart).
fn lens(a: f64, b: f64, d: f64) -> f64 {
    if d >= a + b {
        return 0.0;
    }
    if d <= (a - b).abs() {
        let m = a.min(b);
        return PI * m * m;
    }
    let ca = ((d * d + a * a - b * b) / (2.0 * d * a)).clamp(-1.0, 1.0);
    let cb = ((d * d + b * b - a * a) / (2.0 * d * b)).clamp(-1.0, 1.0);
    let k = ((-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b)).max(0.0);
    a * a * ca.acos() + b * b * cb.acos() - 0.5 * k.sqrt()
}

/// Volume of the sphere (centre `p`, radius `r`) inside the cylinder.
pub fn volume_inside(cyl: Cylinder, p: [f64; 3], r: f64) -> f64 {
    let (y0, y1) = (
        (p[1] - r).max(-0.5 * cyl.height),
        (p[1] + r).min(0.5 * cyl.height),
    );
    if y1 <= y0 {
        return 0.0;
    }
    let rho = (p[0] * p[0] + p[2] * p[2]).sqrt();
    let (nodes, weights) = GAUSS_LEGENDRE_64.get_or_init(gauss_legendre_64);
    let pieces = 8;
    let h = (y1 - y0) / f64::from(pieces);
    let mut v = 0.0;
    for k in 0..pieces {
        let (a, b) = (y0 + f64::from(k) * h, y0 + f64::from(k + 1) * h);
        for (x, w) in nodes.iter().zip(weights) {
            let y = 0.5 * (a + b) + 0.5 * (b - a) * x;
            let s = (r * r - (y - p[1]).powi(2)).max(0.0).sqrt();
            v += 0.5 * (b - a) * w * lens(s, cyl.radius, rho);
        }
    }
    v
}

/// The rule, computed once.
static GAUSS_LEGENDRE_64: std::sync::OnceLock<([f64; 64], [f64; 64])> = std::sync::OnceLock::new();

/// Nodes and weights of the 64-point Gauss–Legendre rule on [−1, 1]
/// (Newton on the Legendre polynomial from Tricomi's initial guesses).
fn gauss_legendre_64() -> ([f64; 64], [f64; 64]) {
    const N: usize = 64;
    let mut x = [0.0; N];
    let mut w = [0.0; N];
    let nf = 64.0;
    for i in 0..N / 2 {
        let fi = (i + 1) as f64;
        let mut z = (PI * (fi - 0.25) / (nf + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=N {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            dp = nf * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[N - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[N - 1 - i] = wi;
    }
    (x, w)
}

#[cfg(test)]
mod tests {
    use super::{Cylinder, volume_inside};
    use std::f64::consts::PI;

    /// A sphere wholly inside counts whole; one centred on the flat end counts
    /// half; one centred on the curved surface of a wide cylinder about half.
    #[test]
    fn inside_volume_closed_cases() {
        let cyl = Cylinder {
            radius: 1.0,
            height: 2.0,
        };
        let whole = 4.0 / 3.0 * PI * 0.1f64.powi(3);
        let v = volume_inside(cyl, [0.0, 0.0, 0.0], 0.1);
        assert!((v - whole).abs() < 1e-12 * whole, "{v}");
        let v = volume_inside(cyl, [0.0, 1.0, 0.0], 0.1);
        assert!((v - 0.5 * whole).abs() < 1e-12 * whole, "{v}");
        let big = Cylinder {
            radius: 1e3,
            height: 1.0,
        };
        let v = volume_inside(big, [1e3, 0.0, 0.0], 0.1);
        // Curvature 1e-3 of the wall: within 1e-3 of a half.
        assert!((v / (0.5 * whole) - 1.0).abs() < 1e-3, "{v}");
    }
}
