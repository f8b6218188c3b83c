//! Bad specimen and network input: a clear message naming the key and the
//! allowed range, exit code 2, nothing written.
mod common;

use std::process::Command;

#[test]
fn bad_specimen_input_exit_2_and_nothing_written() {
    let cases: &[(&[&str], &str)] = &[
        (&["specimen.diameter_mm=0"], "specimen.diameter_mm"),
        (&["specimen.height_mm=-63.5"], "specimen.height_mm"),
        (&["specimen.particles=1900"], "unreachable density"),
        (&["specimen.particles=100000"], "allowed range is [4, 1758]"),
        (&["specimen.particles=2"], "specimen.particles"),
        (
            &[
                "specimen.packing=polydisperse",
                "specimen.target_volume_fraction=0.6",
            ],
            "reached 0.5",
        ),
        (&["specimen.target_volume_fraction=0.9"], "(0, 0.7405)"),
        (
            &["gradation.passing_percent=[7,11,17,25,34,42,52,61,50,89,100]"],
            "gradation.passing_percent[8]",
        ),
        (
            &["gradation.passing_percent=[7,11,17,25,34,42,52,61,73,89,120]"],
            "[0, 100] %",
        ),
        (&["network.target_elements=100"], "allowed range is [3"),
        (&["network.min_per_node=2"], "network.min_per_node"),
        (&["specimen.packing=random"], "unknown variant `random`"),
        (&["network.bogus=1"], "unknown field `bogus`"),
    ];
    for (sets, needle) in cases {
        let d = std::env::temp_dir().join(format!(
            "asphalt-dem-bad-{}-{}",
            std::process::id(),
            needle.len()
        ));
        let _ = std::fs::remove_dir_all(&d);
        let mut c = Command::new(common::bin());
        c.args(["specimen", "--out", d.to_str().unwrap()]);
        for s in *sets {
            c.args(["--set", s]);
        }
        let o = c.output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{sets:?}: {err}");
        assert!(err.contains(needle), "{sets:?}: {err}");
        assert!(!d.exists(), "{sets:?}: output written");
    }
}

#[test]
fn mechanisms_are_reported_by_node() {
    use asphalt_dem::network::{Element, rigidity};
    // A cube frame (12 edges, 8 nodes): each node has 3 bars, yet it shears.
    let mut nodes = Vec::new();
    for i in 0..8 {
        nodes.push([(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64]);
    }
    let r = vec![0.1; 8];
    let mut el = Vec::new();
    for a in 0..8u32 {
        for b in a + 1..8u32 {
            if (a ^ b).count_ones() == 1 {
                el.push(Element::new(a, b, &nodes, &r, 1.0));
            }
        }
    }
    let e = rigidity::check(&nodes, &el).unwrap_err();
    assert!(
        matches!(e, rigidity::RigidityError::Mechanism { .. }),
        "{e}"
    );
    // Braced with the 6 face diagonals and a body diagonal it is rigid.
    for (a, b) in [(0u32, 3u32), (4, 7), (0, 5), (2, 7), (0, 6), (1, 7), (0, 7)] {
        el.push(Element::new(a, b, &nodes, &r, 1.0));
    }
    assert_eq!(rigidity::check(&nodes, &el).unwrap().zero_modes, 6);
    // A node with two bars is named.
    let el2: Vec<Element> = el
        .iter()
        .copied()
        .filter(|e| e.i != 5 && e.j != 5)
        .chain([
            Element::new(5, 1, &nodes, &r, 1.0),
            Element::new(5, 4, &nodes, &r, 1.0),
        ])
        .collect();
    match rigidity::check(&nodes, &el2).unwrap_err() {
        rigidity::RigidityError::UnderConnected { nodes } => assert_eq!(nodes, vec![5]),
        other => panic!("{other}"),
    }
}
