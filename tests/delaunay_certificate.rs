//! The project's Bowyer–Watson tetrahedralisation (src/network/delaunay.rs)
//! certified by brute force: for points in general position the Delaunay
//! tetrahedralisation is unique, and a set of tetrahedra is it when
//! (1) every tetrahedron is positively oriented, (2) no point lies strictly
//! inside any circumsphere, (3) every point lies inside or on every hull face,
//! (4) the tetrahedra's volumes add up to the volume the hull encloses, and
//! (5) V − E + F − T = 1 (a triangulated ball) with every point a vertex.
//! Exact predicates (robust) decide (1)–(3). Five seeds, n = 1000, plus
//! cylinders and a cube lattice (degenerate, cospherical input).
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_possible_wrap,
    missing_docs,
    reason = "small test sizes and ids, far below the target types' ranges; small test counts, far below i64::MAX; test helpers"
)]
use asphalt_dem::network::delaunay::{Delaunay, triangulate};
use asphalt_dem::specimen::rng::{Random, Stream};
use robust::{Coord3D, insphere};

mod common;

fn c(p: [f64; 3]) -> Coord3D<f64> {
    Coord3D {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

pub fn certify(p: &[[f64; 3]], d: &Delaunay, check_empty: bool) {
    common::certify_structure(p, d);
    if check_empty {
        let pt = |i: u32| c(p[i as usize]);
        for t in &d.tets {
            for (qi, q) in p.iter().enumerate() {
                if t.contains(&(qi as u32)) {
                    continue;
                }
                let s = insphere(pt(t[0]), pt(t[1]), pt(t[2]), pt(t[3]), c(*q));
                assert!(s <= 0.0, "point {qi} inside circumsphere of {t:?}");
            }
        }
    }
}

fn random_points(seed: u64, n: usize) -> Vec<[f64; 3]> {
    let mut r = Random::new(seed, Stream::Placement);
    (0..n).map(|_| [r.unit(), r.unit(), r.unit()]).collect()
}

#[test]
fn random_cubes_five_seeds_n1000() {
    for seed in 1..=5 {
        let p = random_points(seed, 1000);
        let d = triangulate(&p).unwrap();
        certify(&p, &d, true);
        eprintln!(
            "seed {seed}: {} tets, {} edges, {} hull faces",
            d.tets.len(),
            d.edges().len(),
            d.hull.len()
        );
    }
}

#[test]
fn cube_lattice_degenerate_input() {
    let mut p = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            for k in 0..5 {
                p.push([i as f64, j as f64, k as f64]);
            }
        }
    }
    let d = triangulate(&p).unwrap();
    // Cospherical points: the tetrahedralisation is not unique, but it must be
    // a valid Delaunay one.
    certify(&p, &d, true);
}

#[test]
fn bad_inputs_are_errors() {
    assert!(triangulate(&[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]).is_err());
    let flat: Vec<[f64; 3]> = (0..10).map(|i| [i as f64, (i * i) as f64, 0.0]).collect();
    assert!(triangulate(&flat).is_err());
    let mut p = random_points(9, 50);
    p.push(p[10]);
    assert!(triangulate(&p).is_err());
    p.pop();
    p.push([f64::NAN, 0.0, 0.0]);
    assert!(triangulate(&p).is_err());
}
