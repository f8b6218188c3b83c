//! The loading heads (EN 12697-34 / ASTM D6927: breaking heads of inner
//! radius 50.8 mm, i.e. the specimen's own radius). Option `bands` (the
//! paper-like default, §6: "maximum values are exceeded at the zones that
//! interact with steel plates"): nodes with z ≥ R − band are driven by the
//! upper head, nodes with z ≤ −R + band are held by the lower one. All three
//! components of those nodes are prescribed (bonded heads), which also removes
//! the rigid-body modes. Default band: one particle diameter.
//!
//! Option `rigid_heads`: two rigid cylindrical heads of inner radius
//! `head_radius_mm`, each an arc of ±`head_half_angle_deg` about the vertical,
//! in unilateral contact with the boundary particles: a particle touches a
//! head when its gap closes and leaves it when the head would have to pull it.
//! While in contact it moves with the head (rough steel, no slip), so the
//! contact zone grows during loading as in the paper's stage I ("adapting the
//! specimen to the form of the metal plates", Fig 8). See [`rigid_heads`] for
//! the seating and [`super::run`] for the active-set solve.

#![allow(
    clippy::cast_possible_truncation,
    reason = "node, element and tetrahedron ids are u32: specimens are validated below 2^31 particles and the memory check refuses networks anywhere near 2^32 entries"
)]

use super::MarshallError;

/// Nodes under the heads.
#[derive(Debug, Clone, PartialEq)]
pub struct Heads {
    /// Driven by the upper head (displacement (0, 0, −u)).
    pub top: Vec<u32>,
    /// Held by the lower head.
    pub bottom: Vec<u32>,
}

/// Select the head nodes of a specimen of radius `radius` (m) with band depth `band` (m).
///
/// # Errors
///
/// `MarshallError` when the heads find no nodes or cannot seat, the contact set does not settle, a solve fails, or the curve is not finite.
pub fn heads(
    nodes: &[[f64; 3]],
    radius: f64,
    band: f64,
    band_mm: f64,
) -> Result<Heads, MarshallError> {
    let top: Vec<u32> = (0..nodes.len())
        .filter(|&i| nodes[i][2] >= radius - band)
        .map(|i| i as u32)
        .collect();
    let bottom: Vec<u32> = (0..nodes.len())
        .filter(|&i| nodes[i][2] <= -radius + band)
        .map(|i| i as u32)
        .collect();
    if top.is_empty() {
        return Err(MarshallError::NoNodes {
            band_mm,
            head: "top",
        });
    }
    if bottom.is_empty() {
        return Err(MarshallError::NoNodes {
            band_mm,
            head: "bottom",
        });
    }
    Ok(Heads { top, bottom })
}

/// One boundary particle that a rigid head may touch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// Node (particle) index.
    pub node: u32,
    /// Outward unit normal of the head surface at the particle, (x, 0, z)/ρ.
    pub normal: [f64; 3],
    /// Gap between the particle surface and the seated head at u = 0, m
    /// (0 for the particles in contact at seating).
    pub gap: f64,
}

/// Rigid curved heads (option `rigid_heads`): the particles each head may touch.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidHeads {
    /// Candidates of the upper (moving) head.
    pub top: Vec<Candidate>,
    /// Candidates of the lower (fixed) head.
    pub bottom: Vec<Candidate>,
}

impl RigidHeads {
    /// The nodes in contact at seating (gap 0), as a [`Heads`].
    pub fn seated(&self) -> Heads {
        let pick = |c: &[Candidate]| -> Vec<u32> {
            c.iter().filter(|c| c.gap == 0.0).map(|c| c.node).collect()
        };
        Heads {
            top: pick(&self.top),
            bottom: pick(&self.bottom),
        }
    }
}

/// Geometry of the rigid heads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadGeometry {
    /// Inner radius of the heads, m (EN 12697-34: 50.8 mm).
    pub radius: f64,
    /// Half of the angle each head's arc subtends, rad.
    pub half_angle: f64,
    /// Particles each head touches at seating.
    pub seat_contacts: usize,
}

/// Candidates of the two rigid heads and their seating.
///
/// A particle of centre (x, y, z) and radius r at ρ = √(x² + z²) from the
/// specimen axis (y) lies under the upper head when z > 0 and its polar angle
/// from +z is at most the half angle (the lower head: from −z). Its gap to the
/// head surface is g = R_h − ρ − r, closed by a head approach d at the rate
/// |n_z|, so the head reaches it at d = g/|n_z|. Seating (the start of the
/// paper's stage I, Fig 8): each head is brought, with the specimen rigid, to
/// the `seat_contacts`-th particle it reaches; the particles reached by then
/// touch it stress-free (the specimen's surface irregularity is taken up at
/// seating), the others keep the gap g − d_s |n_z| > 0. u = 0 is this state.
///
/// # Errors
///
/// `MarshallError` when the heads find no nodes or cannot seat, the contact set does not settle, a solve fails, or the curve is not finite.
pub fn rigid_heads(
    nodes: &[[f64; 3]],
    radii: &[f64],
    g: &HeadGeometry,
) -> Result<RigidHeads, MarshallError> {
    let side = |sign: f64, head: &'static str| -> Result<Vec<Candidate>, MarshallError> {
        let mut c: Vec<(f64, Candidate)> = Vec::new();
        for (i, p) in nodes.iter().enumerate() {
            let rho = p[0].hypot(p[2]);
            if rho == 0.0 || sign * p[2] <= 0.0 {
                continue;
            }
            let n = [p[0] / rho, 0.0, p[2] / rho];
            if (sign * n[2]).acos() > g.half_angle {
                continue;
            }
            let gap = g.radius - rho - radii[i];
            c.push((
                gap / n[2].abs(),
                Candidate {
                    node: i as u32,
                    normal: n,
                    gap,
                },
            ));
        }
        if c.len() < g.seat_contacts {
            return Err(MarshallError::Seating {
                head,
                found: c.len(),
                needed: g.seat_contacts,
            });
        }
        let mut approach: Vec<f64> = c.iter().map(|x| x.0).collect();
        approach.sort_by(f64::total_cmp);
        let d_s = approach[g.seat_contacts - 1];
        Ok(c.into_iter()
            .map(|(d, mut k)| {
                k.gap = if d <= d_s {
                    0.0
                } else {
                    k.gap - d_s * k.normal[2].abs()
                };
                k
            })
            .collect())
    };
    Ok(RigidHeads {
        top: side(1.0, "top")?,
        bottom: side(-1.0, "bottom")?,
    })
}
