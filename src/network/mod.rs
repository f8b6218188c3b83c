//! The structural network (paper §2.1, Fig 2d, Eqn 5): a Delaunay
//! tetrahedralisation of the particle centres, a deterministic selection of
//! its edges as connection elements, a rigidity check, and per-element data.
//!
//! | file | what |
//! |---|---|
//! | [`delaunay`] | Bowyer–Watson on exact predicates, plain or weighted |
//! | [`power`] | the exact power test of the weighted (regular) triangulation |
//! | [`modulus`] | extension: the network's affine and uniaxial Young's modulus |
//! | [`select`] | which Delaunay edges become connection elements |
//! | [`element`] (in `solver`) | per-element geometry (n, L, gap) and stiffness k_n |
//! | [`rigidity`] | the six-zero-mode check, floppy nodes by id |
//! | [`stats`] | counts and distributions |

pub mod delaunay;
pub mod modulus;
pub mod power;
pub mod rigidity;
pub mod select;
pub mod stats;

/// The connection element (Eqn 5) is the solver's bar kernel ([`crate::solver::element`]):
/// the network builds them, the solver assembles them.
pub use crate::solver::element::{self, Element};

use serde::{Deserialize, Serialize};

/// How elements are chosen from the Delaunay edges.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Selection {
    /// Each node's `min_per_node` shortest edges, then the globally shortest
    /// until `target_elements` (paper: 4812 for 1012 nodes).
    TargetCount,
    /// Every Delaunay edge.
    AllDelaunay,
    /// Each node's `min_per_node` shortest edges (by gap), then every edge whose
    /// surface gap is at most `max_gap_mm` (for the polydisperse packing).
    GapCutoff,
}

/// How each element's stiffness k_n is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StiffnessRule {
    /// Every element gets the canonical two-particle k_total (the paper's approach).
    Uniform,
    /// Each element's own gap and the mean of its two radii in the
    /// equal-radius two-particle model (eqns 16–23), the gap floored at `min_gap_mm`.
    GapDependent,
    /// Extension (issue 13): each element from its own two particles —
    /// unequal radii, each particle's film (eqn 3 per particle with
    /// `film.per_particle`), its gap floored at `min_gap_mm`
    /// ([`crate::contact::pair`]).
    TwoParticle,
}

/// Which triangulation gives the candidate edges.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Triangulation {
    /// Delaunay of the particle centres (the paper, §2.1).
    #[default]
    Delaunay,
    /// Extension (issue 13): the weighted (regular, power) Delaunay of the
    /// spheres, dual of their power diagram: neighbours face each other.
    Weighted,
}

/// Film thickness of each particle under [`StiffnessRule::TwoParticle`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Films {
    /// Every particle has the scenario's film (`film.thickness_um`, or eqn 3 at the mean diameter).
    Uniform,
    /// Each particle's own film by eqn (3), δ = B D^m with its diameter D.
    PerParticle(crate::material::FilmLaw),
}

/// Scenario section `network`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkConfig {
    /// Selection rule.
    pub selection: Selection,
    /// Number of elements for `target_count` (paper: 4812).
    pub target_elements: usize,
    /// Shortest edges every node keeps.
    pub min_per_node: usize,
    /// Largest surface gap kept by `gap_cutoff`, mm.
    pub max_gap_mm: f64,
    /// Stiffness rule.
    pub stiffness: StiffnessRule,
    /// Smallest gap used by `gap_dependent` and `two_particle`, mm.
    pub min_gap_mm: f64,
    /// Triangulation of the candidate edges (default: `delaunay`, the paper's).
    #[serde(default)]
    pub triangulation: Triangulation,
}

/// A network ready for assembly.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Network {
    /// Node positions, m.
    pub nodes: Vec<[f64; 3]>,
    /// Node radii, m.
    pub radii: Vec<f64>,
    /// Connection elements.
    pub elements: Vec<Element>,
}

impl Network {
    /// The smallest and largest particle diameter, mm ((inf, 0) without nodes).
    pub fn diameter_range_mm(&self) -> (f64, f64) {
        self.radii
            .iter()
            .fold((f64::INFINITY, 0.0), |(lo, hi), &r| {
                (lo.min(2e3 * r), hi.max(2e3 * r))
            })
    }
}

/// Why a network could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NetworkError {
    /// Triangulation failed.
    #[error(transparent)]
    Delaunay(#[from] delaunay::DelaunayError),
    /// A value out of range.
    #[error(transparent)]
    Range(#[from] crate::material::RangeError),
    /// The element stiffness failed.
    #[error(transparent)]
    Contact(#[from] crate::contact::ContactError),
    /// The requested element count is outside what the selection can give.
    #[error(
        "network.target_elements = {target}: allowed range is [{min}, {max}] ({min} = every node's network.min_per_node shortest edges, {max} = Delaunay edges)"
    )]
    TargetOutOfRange {
        /// Requested.
        target: usize,
        /// Mandatory elements.
        min: usize,
        /// Delaunay edges.
        max: usize,
    },
    /// The network is not rigid.
    #[error(transparent)]
    Rigidity(#[from] rigidity::RigidityError),
}

impl NetworkError {
    /// The scenario key the error is about, if one.
    pub fn field(&self) -> Option<&str> {
        match self {
            NetworkError::Range(r) => Some(&r.field),
            NetworkError::Contact(c) => c.field(),
            NetworkError::TargetOutOfRange { .. } => Some("network.target_elements"),
            _ => None,
        }
    }

    /// Is this the user's input (exit code 2) rather than a failure of the tool?
    pub fn is_input(&self) -> bool {
        match self {
            NetworkError::Range(_)
            | NetworkError::TargetOutOfRange { .. }
            | NetworkError::Rigidity(_) => true,
            NetworkError::Contact(c) => c.is_input(),
            // Too few or coplanar particles is the specimen's input; a
            // failed cavity is the triangulation's own failure.
            NetworkError::Delaunay(d) => !matches!(d, delaunay::DelaunayError::Inconsistent(_)),
        }
    }
}

/// A built network with its provenance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Built {
    /// The network.
    pub network: Network,
    /// Statistics.
    pub stats: stats::Stats,
    /// Rigidity certificate.
    pub rigidity: rigidity::RigidityReport,
    /// Under [`StiffnessRule::TwoParticle`]: each element's parts that do not
    /// depend on the matrix modulus (empty under the other rules), from the
    /// contact input and films `build` was given; a Marshall run on this
    /// network must use the same scenario (the pipeline always does).
    #[serde(skip)]
    pub pairs: Vec<crate::contact::pair::PairParts>,
}

/// The unequal pair of element (i, j): radii, films, gap floored at
/// `min_gap_mm` (plus the films the reading takes out of the gap).
pub fn pair_input(
    cfg: &NetworkConfig,
    base: &crate::contact::ContactInput,
    films: Films,
    r: [f64; 2],
    gap: f64,
) -> crate::contact::pair::PairInput {
    let delta_m = match films {
        Films::Uniform => [base.delta_m; 2],
        Films::PerParticle(law) => r.map(|ri| 1e-6 * law.thickness_um(2e3 * ri)),
    };
    let s = base.readings.film_gap.shrink_factor();
    let floor = cfg.min_gap_mm * 1e-3 + s * 0.5 * (delta_m[0] + delta_m[1]);
    crate::contact::pair::PairInput {
        rp_m: r,
        delta_m,
        gap0_m: gap.max(floor),
        ..crate::contact::pair::PairInput::from_equal(base)
    }
}

/// Element stiffness under [`StiffnessRule::GapDependent`]: the
/// equal-radius two-particle model at the mean of the two radii and the
/// element's own gap, floored at `min_gap_mm` (plus the film the reading
/// takes out of the gap). The network builder and the Marshall test's
/// modulus history both call it.
///
/// # Errors
///
/// `NetworkError::Contact` when the element stiffness fails.
pub fn gap_dependent_k(
    cfg: &NetworkConfig,
    base: &crate::contact::ContactInput,
    ri: f64,
    rj: f64,
    gap: f64,
) -> Result<f64, NetworkError> {
    let mut c = *base;
    c.rp_m = 0.5 * (ri + rj);
    let floor = cfg.min_gap_mm * 1e-3 + c.readings.film_gap.shrink_factor() * c.delta_m;
    c.gap0_m = gap.max(floor);
    Ok(crate::contact::element_stiffness(&c)?.k_total)
}

/// Check the section's ranges.
///
/// # Errors
///
/// `RangeError` naming the key and its allowed range.
pub fn validate(cfg: &NetworkConfig) -> Result<(), crate::material::RangeError> {
    use crate::material::RangeError;
    if cfg.min_per_node < 3 {
        return Err(RangeError::new(
            "network.min_per_node",
            cfg.min_per_node as f64,
            "[3, +inf) (a node needs 3 bars)",
        ));
    }
    crate::material::require_in(
        "network.max_gap_mm",
        cfg.max_gap_mm,
        f64::MIN_POSITIVE,
        1e3,
        "(0, 1000] mm",
    )?;
    crate::material::require_in(
        "network.min_gap_mm",
        cfg.min_gap_mm,
        1e-6,
        1e3,
        "[1e-6, 1000] mm",
    )?;
    Ok(())
}

/// Triangulate the specimen, select elements, give them stiffness, check rigidity.
///
/// # Errors
///
/// `NetworkError` when the triangulation, the selection, an element stiffness or the rigidity check fails.
pub fn build(
    sp: &crate::specimen::Specimen,
    cfg: &NetworkConfig,
    base: &crate::contact::ContactInput,
    films: Films,
    solver: &crate::solver::SolverConfig,
) -> Result<Built, NetworkError> {
    validate(cfg)?;
    let tri = match cfg.triangulation {
        Triangulation::Delaunay => delaunay::triangulate(&sp.centres)?,
        Triangulation::Weighted => delaunay::triangulate_weighted(&sp.centres, &sp.radii)?,
    };
    let edges = tri.edges();
    let selected = select::select(cfg, &sp.centres, &sp.radii, &edges)?;
    // Only their counts are needed from here on: free them before the
    // rigidity check (0.4 GB at 10^6 nodes).
    let (tets, edge_count) = (tri.tets.len(), edges.len());
    drop((tri, edges));
    let uniform_k = crate::contact::element_stiffness(base)?.k_total;
    let mut elements = Vec::with_capacity(selected.len());
    let mut pairs = Vec::new();
    for (i, j) in selected {
        let mut e = Element::new(i, j, &sp.centres, &sp.radii, 0.0);
        let r = [sp.radii[i as usize], sp.radii[j as usize]];
        e.k_n = match cfg.stiffness {
            StiffnessRule::Uniform => uniform_k,
            StiffnessRule::GapDependent => gap_dependent_k(cfg, base, r[0], r[1], e.gap)?,
            StiffnessRule::TwoParticle => {
                let input = pair_input(cfg, base, films, r, e.gap);
                let parts = crate::contact::pair::pair_parts(&input)?;
                pairs.push(parts);
                parts.k_total(base.bond)
            }
        };
        elements.push(e);
    }
    let rig = rigidity::check_with(&sp.centres, &elements, solver)?;
    let network = Network {
        nodes: sp.centres.clone(),
        radii: sp.radii.clone(),
        elements,
    };
    let st = stats::stats(&network, tets, edge_count, sp.volume_fraction(), &rig);
    Ok(Built {
        network,
        stats: st,
        rigidity: rig,
        pairs,
    })
}
