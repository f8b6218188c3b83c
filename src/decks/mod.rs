//! Engine decks describing the same network and load case: LAMMPS (a data
//! file and an input script) and YADE (a Python script and a JSON network). Decks carry only
//! numbers (written with 17 significant digits) and integer ids; no text from
//! a scenario is ever written into them, so a scenario cannot inject commands
//! (the YADE deck is Python).

pub mod lammps;
pub mod yade;

use crate::network::Network;

/// The load case every code solves: the upper-head nodes displaced by
/// (0, 0, −u), the lower-head nodes held, all other nodes free.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCase {
    /// The network (element k_n and initial lengths are the springs).
    pub network: Network,
    /// Upper-head node ids.
    pub top: Vec<u32>,
    /// Lower-head node ids.
    pub bottom: Vec<u32>,
    /// Head displacement, m (downwards).
    pub u: f64,
    /// Nodes whose lateral (x, y) motion our direct solver holds, for lattices
    /// that are mechanisms laterally (the engines' minimisers need no such
    /// constraint: no lateral force arises). Empty for real networks.
    pub rollers: Vec<u32>,
    /// Optional homogeneous deformation imposed on further nodes, which are
    /// then held: displacement u = H x with the displacement gradient H.
    pub affine: Option<([[f64; 3]; 3], Vec<u32>)>,
}

/// Frictionless rigid heads in an engine (issue 15): the network with the
/// heads' candidates as `case.top` / `case.bottom` (nothing held), the
/// heads' geometry at u = 0, the wall stiffness and the increments.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadsDeck {
    /// The network; `top` / `bottom` are the candidates of each head.
    pub case: LoadCase,
    /// The heads at seating (exact geometry, [`crate::marshall::loading::rigid_heads`]).
    pub heads: crate::marshall::loading::RigidHeads,
    /// Penalty stiffness of each particle–head contact, N/m.
    pub k_wall: f64,
    /// Upper-head displacement after each increment, m (downwards).
    pub increments: Vec<f64>,
    /// Node positions each increment starts from, m (our small-strain
    /// solution there; empty: from the previous increment's state).
    pub starts: Vec<Vec<[f64; 3]>>,
    /// Force-norm tolerance of each increment's minimisation, N (LAMMPS).
    pub force_tolerance: Vec<f64>,
}

impl HeadsDeck {
    /// Per candidate (node, head 0/1): the contact offset o ≤ 0 by which the
    /// contact distance differs from the particle's radius — for a particle
    /// seated stress-free (its surface irregularity, taken up at seating) its
    /// exact gap R_h − r − ρ_c ≤ 0 at seating (gap 0 in our model), 0 for
    /// the others. The engine's contact closes when R_h − ρ_c(u) < r + o.
    pub fn offsets(&self) -> Vec<(u32, usize, f64)> {
        let net = &self.case.network;
        let h = &self.heads;
        [&h.top, &h.bottom]
            .into_iter()
            .enumerate()
            .flat_map(|(head, cs)| {
                cs.iter().map(move |c| {
                    let p = net.nodes[c.node as usize];
                    let exact =
                        h.radius - net.radii[c.node as usize] - p[0].hypot(p[2] - h.centre_z[head]);
                    let o = if c.gap == 0.0 { exact.min(0.0) } else { 0.0 };
                    (c.node, head, o)
                })
            })
            .collect()
    }
}

/// The files of an engine's deck (`asphalt-dem deck <engine>`); empty for an unknown engine.
pub fn file_names(engine: &str) -> &'static [&'static str] {
    match engine {
        "lammps" => &["network.data", "in.network"],
        "yade" => &["network.json", "run.py"],
        _ => &[],
    }
}

/// 17 significant digits.
pub(crate) fn f(x: f64) -> String {
    crate::io::f17(x)
}
