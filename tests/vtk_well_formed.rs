//! The VTK file of the default specimen is well formed: a legacy ASCII
//! unstructured grid whose sections have the announced sizes, every number
//! parses, cells are lines (type 3) between existing points, and the data
//! equal specimen.json's. (ParaView opens this format directly.)
#![allow(
    clippy::float_cmp,
    reason = "exact equalities are what these checks assert (bit-identical results)"
)]
mod common;

use std::process::Command;

#[test]
fn vtk_parses_back_and_matches_json() {
    let d = std::env::temp_dir().join(format!("asphalt-dem-vtk-{}", std::process::id()));
    let o = Command::new(common::bin())
        .args(["specimen", "--out", d.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = std::fs::read_to_string(d.join("specimen.vtk")).unwrap();
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("specimen.json")).unwrap()).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("# vtk DataFile Version 3.0"));
    lines.next();
    assert_eq!(lines.next(), Some("ASCII"));
    assert_eq!(lines.next(), Some("DATASET UNSTRUCTURED_GRID"));
    let hdr: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
    assert_eq!(hdr[0], "POINTS");
    let np: usize = hdr[1].parse().unwrap();
    assert_eq!(np, json["nodes"].as_array().unwrap().len());
    for k in 0..np {
        let v: Vec<f64> = lines
            .next()
            .unwrap()
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(v.len(), 3);
        assert_eq!(v[0], json["nodes"][k]["x"].as_f64().unwrap());
        assert_eq!(v[2], json["nodes"][k]["z"].as_f64().unwrap());
    }
    let hdr: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
    assert_eq!(hdr[0], "CELLS");
    let nc: usize = hdr[1].parse().unwrap();
    assert_eq!(hdr[2].parse::<usize>().unwrap(), 3 * nc);
    for k in 0..nc {
        let v: Vec<usize> = lines
            .next()
            .unwrap()
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(v[0], 2);
        assert!(v[1] < np && v[2] < np);
        assert_eq!(v[1] as u64, json["elements"][k]["i"].as_u64().unwrap());
    }
    assert_eq!(lines.next().unwrap(), format!("CELL_TYPES {nc}"));
    for _ in 0..nc {
        assert_eq!(lines.next(), Some("3"));
    }
    assert_eq!(lines.next().unwrap(), format!("POINT_DATA {np}"));
    assert_eq!(lines.next(), Some("SCALARS radius double 1"));
    assert_eq!(lines.next(), Some("LOOKUP_TABLE default"));
    for _ in 0..np {
        lines.next().unwrap().parse::<f64>().unwrap();
    }
    assert_eq!(lines.next().unwrap(), format!("CELL_DATA {nc}"));
    for name in ["k_n", "length", "gap"] {
        assert_eq!(lines.next().unwrap(), format!("SCALARS {name} double 1"));
        assert_eq!(lines.next(), Some("LOOKUP_TABLE default"));
        for k in 0..nc {
            let v: f64 = lines.next().unwrap().parse().unwrap();
            assert_eq!(v, json["elements"][k][name].as_f64().unwrap());
        }
    }
    assert_eq!(lines.next(), None);
    std::fs::remove_dir_all(&d).unwrap();
}
