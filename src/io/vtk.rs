//! Legacy VTK (ASCII, version 3.0) writer for a network: particles as points
//! with their radius (and optional displacement), elements as lines with
//! their stiffness, length and gap. ParaView opens it directly (File → Open;
//! apply a Glyph filter with "radius" as scale for spheres). Numbers are
//! written with 17 significant digits.

use crate::network::Network;

/// The VTK text of `net`; `displacement` (3 per node, m) adds a vector
/// field, `damage` (one per element) the elements' damage ω.
pub fn network_vtk(
    title: &str,
    net: &Network,
    displacement: Option<&[[f64; 3]]>,
    damage: Option<&[f64]>,
) -> String {
    use std::fmt::Write;
    let f = super::f17;
    let mut s = String::new();
    let safe: String = title
        .chars()
        .filter(|c| c.is_ascii_graphic() || *c == ' ')
        .take(200)
        .collect();
    let _ = writeln!(s, "# vtk DataFile Version 3.0");
    let _ = writeln!(s, "{safe}");
    let _ = writeln!(s, "ASCII");
    let _ = writeln!(s, "DATASET UNSTRUCTURED_GRID");
    let _ = writeln!(s, "POINTS {} double", net.nodes.len());
    for p in &net.nodes {
        let _ = writeln!(s, "{} {} {}", f(p[0]), f(p[1]), f(p[2]));
    }
    let m = net.elements.len();
    let _ = writeln!(s, "CELLS {} {}", m, 3 * m);
    for e in &net.elements {
        let _ = writeln!(s, "2 {} {}", e.i, e.j);
    }
    let _ = writeln!(s, "CELL_TYPES {m}");
    for _ in 0..m {
        let _ = writeln!(s, "3");
    }
    let _ = writeln!(s, "POINT_DATA {}", net.nodes.len());
    let _ = writeln!(s, "SCALARS radius double 1");
    let _ = writeln!(s, "LOOKUP_TABLE default");
    for r in &net.radii {
        let _ = writeln!(s, "{}", f(*r));
    }
    if let Some(u) = displacement {
        let _ = writeln!(s, "VECTORS displacement double");
        for d in u {
            let _ = writeln!(s, "{} {} {}", f(d[0]), f(d[1]), f(d[2]));
        }
    }
    let _ = writeln!(s, "CELL_DATA {m}");
    for (name, get) in [
        (
            "k_n",
            (|e: &crate::network::Element| e.k_n) as fn(&crate::network::Element) -> f64,
        ),
        ("length", |e| e.length),
        ("gap", |e| e.gap),
    ] {
        let _ = writeln!(s, "SCALARS {name} double 1");
        let _ = writeln!(s, "LOOKUP_TABLE default");
        for e in &net.elements {
            let _ = writeln!(s, "{}", f(get(e)));
        }
    }
    if let Some(w) = damage {
        let _ = writeln!(s, "SCALARS damage double 1");
        let _ = writeln!(s, "LOOKUP_TABLE default");
        for v in w {
            let _ = writeln!(s, "{}", f(*v));
        }
    }
    s
}
