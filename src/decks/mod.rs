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
