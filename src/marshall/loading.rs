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
use serde::{Deserialize, Serialize};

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
    strips(nodes, radius, band, band_mm, f64::INFINITY)
}

/// [`heads`] limited to |x| ≤ `half_width` (m): the loading strips of the
/// indirect tensile test (EN 12697-23), flat and `2 half_width` wide, bonded
/// to the nodes of the band under them.
///
/// # Errors
///
/// `MarshallError::NoNodes` when a strip finds no node.
pub fn strips(
    nodes: &[[f64; 3]],
    radius: f64,
    band: f64,
    band_mm: f64,
    half_width: f64,
) -> Result<Heads, MarshallError> {
    let top: Vec<u32> = (0..nodes.len())
        .filter(|&i| nodes[i][2] >= radius - band && nodes[i][0].abs() <= half_width)
        .map(|i| i as u32)
        .collect();
    let bottom: Vec<u32> = (0..nodes.len())
        .filter(|&i| nodes[i][2] <= -radius + band && nodes[i][0].abs() <= half_width)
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

/// How a particle in contact moves with a rigid head.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeadContact {
    /// Rough steel: a particle in contact moves with its head (all three
    /// displacement components tied).
    #[default]
    NoSlip,
    /// Frictionless: only the displacement along the head's normal at the
    /// particle is tied; it slides freely along the head (the engines' walls).
    Frictionless,
}

/// Rigid curved heads (option `rigid_heads`): the particles each head may touch.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidHeads {
    /// Candidates of the upper (moving) head.
    pub top: Vec<Candidate>,
    /// Candidates of the lower (fixed) head.
    pub bottom: Vec<Candidate>,
    /// Tangential behaviour of the contacts.
    pub contact: HeadContact,
    /// Inner radius of the heads, m.
    pub radius: f64,
    /// z of each head's axis (upper, lower) at u = 0, m (the axes are parallel
    /// to the specimen's, y, through x = 0).
    pub centre_z: [f64; 2],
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

    /// Frictionless heads leave the specimen free to translate along their
    /// axis (y: every contact normal lies in the x–z plane). The one dof
    /// (3·node + 1) that removes that mode: y of the node nearest the
    /// specimen's centre that no head can touch. Its reaction is zero (the
    /// mode does no work under the elements' and the heads' forces), so the
    /// curve does not depend on the choice. `None` for no-slip heads (they
    /// hold all three components) or when every node is a candidate.
    pub fn axial_pin(&self, nodes: &[[f64; 3]]) -> Option<usize> {
        if self.contact == HeadContact::NoSlip {
            return None;
        }
        let mut candidate = vec![false; nodes.len()];
        for c in self.top.iter().chain(&self.bottom) {
            candidate[c.node as usize] = true;
        }
        let r2 = |p: &[f64; 3]| p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        (0..nodes.len())
            .filter(|&i| !candidate[i])
            .min_by(|&a, &b| r2(&nodes[a]).total_cmp(&r2(&nodes[b])))
            .map(|i| 3 * i + 1)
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
    /// Tangential behaviour of the contacts.
    pub contact: HeadContact,
}

/// Candidates of the two rigid heads and their seating.
///
/// A particle of centre (x, y, z) and radius r lies under the upper head
/// when z > 0 and its polar angle about the specimen axis (y), measured from
/// +z, is at most the half angle (the lower head: from −z). Seating (the
/// start of the paper's stage I, Fig 8): each head, its axis on the specimen's
/// at first, is brought along z with the specimen rigid to the
/// `seat_contacts`-th particle it reaches. The upper head reaches a particle
/// at the approach d where its surface meets the particle's,
/// √(x² + (z + d)²) = R_h − r, i.e. d = √((R_h − r)² − x²) − z (the lower
/// head: d = √((R_h − r)² − x²) + z; a particle with |x| ≥ R_h − r is never
/// reached and is no candidate). d < 0 when particles stand out of the
/// mould's cylinder: the head then seats further out. With the head's axis
/// at z_c = ∓d_s, each candidate's normal is n = (x, 0, z − z_c)/ρ_c and its
/// gap g = R_h − r − ρ_c, ρ_c = √(x² + (z − z_c)²): exact at seating (the
/// earlier linearised gap g₀ − d_s |n_z| was off by ≈ d_s² n_x²/(2ρ), 0.4 mm
/// on the default specimen, where d_s ≈ −5.8 mm). The particles reached by
/// then touch the head stress-free (gap 0: the specimen's surface
/// irregularity is taken up at seating); u = 0 is this state.
///
/// # Errors
///
/// `MarshallError` when the heads find no nodes or cannot seat, the contact set does not settle, a solve fails, or the curve is not finite.
pub fn rigid_heads(
    nodes: &[[f64; 3]],
    radii: &[f64],
    g: &HeadGeometry,
) -> Result<RigidHeads, MarshallError> {
    let side = |sign: f64, head: &'static str| -> Result<(Vec<Candidate>, f64), MarshallError> {
        // (approach d, node)
        let mut c: Vec<(f64, u32)> = Vec::new();
        for (i, p) in nodes.iter().enumerate() {
            let rho = p[0].hypot(p[2]);
            if rho == 0.0 || sign * p[2] <= 0.0 {
                continue;
            }
            if (sign * p[2] / rho).acos() > g.half_angle {
                continue;
            }
            let reach = g.radius - radii[i];
            if reach <= p[0].abs() {
                continue;
            }
            let d = (reach * reach - p[0] * p[0]).sqrt() - sign * p[2];
            c.push((d, i as u32));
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
        let zc = -sign * d_s;
        let cands = c
            .into_iter()
            .filter_map(|(d, node)| {
                let p = nodes[node as usize];
                let rho_c = p[0].hypot(p[2] - zc);
                // A particle on the seated axis has no normal (and is no
                // candidate: it lies a head radius away from the head).
                if rho_c <= 0.0 {
                    return None;
                }
                let gap = if d <= d_s {
                    0.0
                } else {
                    // Positive (reached later); rounding must not seat it.
                    (g.radius - radii[node as usize] - rho_c).max(f64::MIN_POSITIVE)
                };
                Some(Candidate {
                    node,
                    normal: [p[0] / rho_c, 0.0, (p[2] - zc) / rho_c],
                    gap,
                })
            })
            .collect();
        Ok((cands, zc))
    };
    let (top, zt) = side(1.0, "top")?;
    let (bottom, zb) = side(-1.0, "bottom")?;
    Ok(RigidHeads {
        top,
        bottom,
        contact: g.contact,
        radius: g.radius,
        centre_z: [zt, zb],
    })
}
