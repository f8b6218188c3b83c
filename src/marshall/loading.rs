//! The loading heads (EN 12697-34 / ASTM D6927: breaking heads of inner
//! radius 50.8 mm, i.e. the specimen's own radius). Option `bands` (the
//! paper-like default, §6: "maximum values are exceeded at the zones that
//! interact with steel plates"): nodes with z ≥ R − band are driven by the
//! upper head, nodes with z ≤ −R + band are held by the lower one. All three
//! components of those nodes are prescribed (bonded heads), which also removes
//! the rigid-body modes. Default band: one particle diameter.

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
