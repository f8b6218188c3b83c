//! The weighted (regular, power) Delaunay triangulation of spheres
//! (src/network/delaunay.rs `triangulate_weighted`, src/network/power.rs),
//! an extension beyond the paper (issue 13), certified:
//!
//! * structure: every tetrahedron positively oriented, the hull closed, the
//!   volumes adding up to the hull's, V − E + F − T = 1, every sphere a vertex
//!   (`common::certify_structure`);
//! * emptiness: no sphere conflicts with any tetrahedron's orthosphere — its
//!   power distance to it is never negative — decided by the exact power test
//!   against **every** sphere (brute force) on random polydisperse sets and
//!   degenerate lattices, and against every sphere near the orthosphere (a
//!   grid, float distances only to cull, with a margin) on the graded specimen;
//! * the equal-radius limit: for equal radii the weighted triangulation is the
//!   plain one, tetrahedron for tetrahedron, and the paper's network is unchanged.
//!
//! ```text
//!    plain Delaunay (centres)          weighted (power) Delaunay
//!      big ●───── small •                big ●──• small     the edge joins
//!        ╲      ╱                          │                spheres whose
//!         ● big                            ● big            power cells touch
//! ```
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    missing_docs,
    reason = "small test sizes and ids, far below the target types' ranges; grid cells of non-negative coordinates; test helpers"
)]

mod common;

use asphalt_dem::network::delaunay::{Delaunay, DelaunayError, triangulate, triangulate_weighted};
use asphalt_dem::network::power::power_test;
use asphalt_dem::scenario::Scenario;
use asphalt_dem::specimen::rng::{Random, Stream};
use std::cmp::Ordering;

/// Non-overlapping spheres in the unit cube, radii from `rmin` to `rmax`
/// (random sequential addition, largest first).
fn spheres(seed: u64, n: usize, rmin: f64, rmax: f64) -> (Vec<[f64; 3]>, Vec<f64>) {
    let mut rng = Random::new(seed, Stream::Placement);
    let mut radii: Vec<f64> = (0..n).map(|_| rng.range(rmin, rmax)).collect();
    radii.sort_by(|a, b| b.total_cmp(a));
    let (mut p, mut r) = (Vec::new(), Vec::new());
    for ri in radii {
        for _ in 0..2000 {
            let q = [rng.unit(), rng.unit(), rng.unit()];
            let free = p.iter().zip(&r).all(|(c, rc): (&[f64; 3], &f64)| {
                let d2: f64 = (0..3).map(|k| (q[k] - c[k]).powi(2)).sum();
                d2 >= (ri + rc) * (ri + rc)
            });
            if free {
                p.push(q);
                r.push(ri);
                break;
            }
        }
    }
    (p, r)
}

fn conflicts(p: &[[f64; 3]], r: &[f64], t: &[u32; 4], q: usize) -> bool {
    let tp = t.map(|v| p[v as usize]);
    let tr = t.map(|v| r[v as usize]);
    power_test(tp, tr, p[q], r[q]) == Ordering::Greater
}

/// Brute force: no sphere conflicts with any tetrahedron.
fn certify_brute(p: &[[f64; 3]], r: &[f64], d: &Delaunay) {
    common::certify_structure(p, d);
    for t in &d.tets {
        for q in 0..p.len() {
            if !t.contains(&(q as u32)) {
                assert!(!conflicts(p, r, t, q), "sphere {q} conflicts with {t:?}");
            }
        }
    }
}

/// The same emptiness on a large set: candidates from a uniform grid within
/// the orthosphere's reach (float, with a margin), decided exactly.
fn certify_grid(p: &[[f64; 3]], r: &[f64], d: &Delaunay) -> usize {
    let rmax = r.iter().copied().fold(0.0, f64::max);
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for q in p {
        for k in 0..3 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    let h = 2.0 * rmax;
    let dims: [usize; 3] = std::array::from_fn(|k| ((hi[k] - lo[k]) / h) as usize + 1);
    let cell = |x: [f64; 3]| -> [usize; 3] {
        std::array::from_fn(|k| (((x[k] - lo[k]) / h).max(0.0) as usize).min(dims[k] - 1))
    };
    let mut grid = vec![Vec::new(); dims[0] * dims[1] * dims[2]];
    for (i, q) in p.iter().enumerate() {
        let c = cell(*q);
        grid[(c[0] * dims[1] + c[1]) * dims[2] + c[2]].push(i);
    }
    let mut checked = 0;
    for t in &d.tets {
        // Orthocentre o and orthoradius² W in float: |v − o|² − r_v² = W for the 4 vertices.
        let v = t.map(|i| p[i as usize]);
        let w = t.map(|i| r[i as usize] * r[i as usize]);
        let (o, big_w) = orthosphere(v, w);
        // A sphere q can conflict only if |q − o|² < W + r_q² ≤ W + rmax².
        let reach = (big_w + rmax * rmax).max(0.0).sqrt() * (1.0 + 1e-6) + 1e-9;
        let (a, b) = (
            cell([o[0] - reach, o[1] - reach, o[2] - reach]),
            cell([o[0] + reach, o[1] + reach, o[2] + reach]),
        );
        for x in a[0]..=b[0] {
            for y in a[1]..=b[1] {
                for z in a[2]..=b[2] {
                    for &q in &grid[(x * dims[1] + y) * dims[2] + z] {
                        if !t.contains(&(q as u32)) {
                            checked += 1;
                            assert!(!conflicts(p, r, t, q), "sphere {q} conflicts with {t:?}");
                        }
                    }
                }
            }
        }
    }
    checked
}

/// Orthocentre and orthoradius² of four weighted points: 2 (v_k − v_0)·o =
/// |v_k|² − |v_0|² − w_k + w_0, solved by Cramer's rule.
fn orthosphere(v: [[f64; 3]; 4], w: [f64; 4]) -> ([f64; 3], f64) {
    let rows: [[f64; 3]; 3] =
        std::array::from_fn(|k| std::array::from_fn(|j| v[k + 1][j] - v[0][j]));
    let n2 = |x: [f64; 3]| x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    let rhs: [f64; 3] = std::array::from_fn(|k| 0.5 * (n2(rows[k]) - w[k + 1] + w[0]));
    let det3 = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let dd = det3(rows);
    let rel: [f64; 3] = std::array::from_fn(|j| {
        let mut m = rows;
        for k in 0..3 {
            m[k][j] = rhs[k];
        }
        det3(m) / dd
    });
    let o = std::array::from_fn(|j| v[0][j] + rel[j]);
    (o, n2(rel) - w[0])
}

#[test]
fn random_polydisperse_sets_brute_force() {
    for (seed, n, rmin, rmax) in [
        (1, 400, 0.005, 0.08),
        (2, 800, 0.002, 0.032),
        (3, 800, 0.01, 0.01),
    ] {
        let (p, r) = spheres(seed, n, rmin, rmax);
        let d = triangulate_weighted(&p, &r).unwrap();
        certify_brute(&p, &r, &d);
        let plain = triangulate(&p).unwrap();
        let (we, pe) = (d.edges(), plain.edges());
        let common_edges = we.iter().filter(|e| pe.binary_search(e).is_ok()).count();
        eprintln!(
            "seed {seed}: {} spheres, radii {rmin}..{rmax}: {} tets, {} power edges, {} of the {} Delaunay edges are not power edges",
            p.len(),
            d.tets.len(),
            we.len(),
            pe.len() - common_edges,
            pe.len()
        );
    }
}

/// Cospherical and co-orthospherical input: a cube lattice with equal radii,
/// with two alternating radii (a checkerboard), and with one radius per layer.
#[test]
fn lattices_degenerate_input() {
    let mut p = Vec::new();
    let mut checker = Vec::new();
    let mut layers = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            for k in 0..5 {
                p.push([f64::from(i), f64::from(j), f64::from(k)]);
                checker.push(if (i + j + k) % 2 == 0 { 0.25 } else { 0.375 });
                layers.push(0.125 * f64::from(1 + k % 3));
            }
        }
    }
    for r in [vec![0.5; p.len()], checker, layers] {
        let d = triangulate_weighted(&p, &r).unwrap();
        certify_brute(&p, &r, &d);
    }
}

#[test]
fn equal_radii_give_the_plain_triangulation() {
    for seed in 4..=6 {
        let (p, _) = spheres(seed, 600, 0.01, 0.01);
        let plain = triangulate(&p).unwrap();
        for r in [0.0, 0.01, 0.3] {
            let w = triangulate_weighted(&p, &vec![r; p.len()]).unwrap();
            assert_eq!(w.tets, plain.tets, "seed {seed}, r = {r}");
            assert_eq!(w.hull, plain.hull);
        }
    }
}

/// The paper's specimen (1012 equal spheres): `network.triangulation:
/// weighted` builds the same network as the default.
#[test]
fn paper_network_unchanged_by_weighting() {
    let sc = Scenario::canonical();
    let (_, plain) = asphalt_dem::pipeline::specimen_and_network(&sc).unwrap();
    let mut w = sc.clone();
    w.network.triangulation = asphalt_dem::network::Triangulation::Weighted;
    let (_, weighted) = asphalt_dem::pipeline::specimen_and_network(&w).unwrap();
    assert_eq!(weighted.network, plain.network);
    assert_eq!(weighted.stats, plain.stats);
}

/// An overlapping sphere inside another, away from the hull, has no power
/// cell: a clear error. (On the hull it would still have one: an extreme
/// point is always a vertex.)
#[test]
fn hidden_sphere_is_an_error() {
    let mut p = Vec::new();
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                p.push([f64::from(i), f64::from(j), f64::from(k)]);
            }
        }
    }
    let mut r = vec![0.4; p.len()];
    p.push([1.01, 1.0, 1.0]);
    r.push(0.01);
    let e = triangulate_weighted(&p, &r).unwrap_err();
    assert_eq!(e, DelaunayError::Hidden(p.len() - 1), "{e}");
    r.pop();
    r.push(-1.0);
    assert!(matches!(
        triangulate_weighted(&p, &r),
        Err(DelaunayError::BadRadius(_))
    ));
}

/// The graded AC 16 specimen, 1 mm cutoff, whole particles inside the mould
/// (the `scenarios/graded-ac16.yaml` packing): certified by the grid check;
/// the neighbour changes against plain Delaunay are printed.
#[test]
fn graded_specimen_certificate() {
    let path = common::root().join("scenarios/graded-ac16.yaml");
    let sc = Scenario::load(Some(&path), &[]).unwrap();
    let sp = asphalt_dem::specimen::build(
        &sc.specimen,
        sc.particle_diameter_mm() * 1e-3,
        &sc.gradation,
    )
    .unwrap();
    let d = triangulate_weighted(&sp.centres, &sp.radii).unwrap();
    common::certify_structure(&sp.centres, &d);
    let checked = certify_grid(&sp.centres, &sp.radii, &d);
    let plain = triangulate(&sp.centres).unwrap();
    let (we, pe) = (d.edges(), plain.edges());
    let shared = we.iter().filter(|e| pe.binary_search(e).is_ok()).count();
    eprintln!(
        "graded specimen: {} spheres, {} weighted tets ({checked} exact tests), {} power edges; {} of the {} Delaunay edges ({:.1} %) are not power neighbours, {} power neighbours are not Delaunay edges",
        sp.radii.len(),
        d.tets.len(),
        we.len(),
        pe.len() - shared,
        pe.len(),
        100.0 * (pe.len() - shared) as f64 / pe.len() as f64,
        we.len() - shared
    );
    assert!(checked > d.tets.len(), "the grid found candidates");
}
