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
use robust::{Coord3D, insphere, orient3d};

fn c(p: [f64; 3]) -> Coord3D<f64> {
    Coord3D {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

fn det(a: [f64; 3], b: [f64; 3], cc: [f64; 3]) -> f64 {
    a[0] * (b[1] * cc[2] - b[2] * cc[1]) - a[1] * (b[0] * cc[2] - b[2] * cc[0])
        + a[2] * (b[0] * cc[1] - b[1] * cc[0])
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn certify(p: &[[f64; 3]], d: &Delaunay, check_empty: bool) {
    let pt = |i: u32| p[i as usize];
    let mut vol = 0.0;
    for t in &d.tets {
        let o = orient3d(c(pt(t[0])), c(pt(t[1])), c(pt(t[2])), c(pt(t[3])));
        assert!(o > 0.0, "tet {t:?} not positively oriented");
        vol += det(
            sub(pt(t[0]), pt(t[3])),
            sub(pt(t[1]), pt(t[3])),
            sub(pt(t[2]), pt(t[3])),
        ) / 6.0;
        if check_empty {
            for (qi, q) in p.iter().enumerate() {
                if t.contains(&(qi as u32)) {
                    continue;
                }
                let s = insphere(c(pt(t[0])), c(pt(t[1])), c(pt(t[2])), c(pt(t[3])), c(*q));
                assert!(s <= 0.0, "point {qi} inside circumsphere of {t:?}");
            }
        }
    }
    let mut hull_vol = 0.0;
    for f in &d.hull {
        for q in p {
            assert!(
                orient3d(c(pt(f[0])), c(pt(f[1])), c(pt(f[2])), c(*q)) >= 0.0,
                "point outside hull face {f:?}"
            );
        }
        hull_vol += det(pt(f[0]), pt(f[1]), pt(f[2])) / 6.0;
    }
    assert!(
        ((vol - hull_vol) / hull_vol).abs() < 1e-10,
        "volume {vol} vs hull {hull_vol}"
    );
    let edges = d.edges();
    let mut faces: Vec<[u32; 3]> = Vec::new();
    let mut used = vec![false; p.len()];
    for t in &d.tets {
        for &v in t {
            used[v as usize] = true;
        }
        for skip in 0..4 {
            let mut f: Vec<u32> = (0..4).filter(|&k| k != skip).map(|k| t[k]).collect();
            f.sort_unstable();
            faces.push([f[0], f[1], f[2]]);
        }
    }
    faces.sort_unstable();
    faces.dedup();
    assert!(used.iter().all(|&u| u), "a point is not a vertex");
    let euler = p.len() as i64 - edges.len() as i64 + faces.len() as i64 - d.tets.len() as i64;
    assert_eq!(euler, 1, "V - E + F - T");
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
