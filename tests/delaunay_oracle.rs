//! Our Bowyer–Watson Delaunay (src/network/delaunay.rs) against an
//! independent implementation, the `delaunay` crate 0.7.8 (dev-dependency
//! only; ~3 s for 1000 points, too slow for the tool itself). Requirement:
//! identical edge sets for 5 seeds at n = 1000 (random points in a cube) and
//! for the default Marshall specimen's 1012 centres.
#![allow(
    clippy::cast_possible_truncation,
    reason = "small test sizes and ids, far below the target types' ranges"
)]
use asphalt_dem::network::delaunay::triangulate;
use asphalt_dem::pipeline::specimen_and_network;
use asphalt_dem::scenario::Scenario;
use asphalt_dem::specimen::rng::{Random, Stream};
use delaunay::prelude::construction::{DelaunayTriangulationBuilder, vertex};
use std::collections::HashMap;

fn oracle_edges(pts: &[[f64; 3]]) -> Vec<(u32, u32)> {
    let vs: Vec<_> = pts
        .iter()
        .enumerate()
        .map(|(i, p)| vertex!(*p, i))
        .collect();
    let dt = DelaunayTriangulationBuilder::new(&vs)
        .build::<()>()
        .expect("oracle triangulation");
    let mut id: HashMap<_, usize> = HashMap::new();
    for (k, v) in dt.vertices() {
        id.insert(k, *v.data().expect("vertex id"));
    }
    let mut e: Vec<(u32, u32)> = dt
        .edges()
        .map(|ek| {
            let (a, b) = ek.endpoints();
            let (a, b) = (id[&a] as u32, id[&b] as u32);
            (a.min(b), a.max(b))
        })
        .collect();
    e.sort_unstable();
    e.dedup();
    e
}

#[test]
fn edge_sets_equal_the_oracle_for_five_seeds() {
    for seed in 1..=5 {
        let mut r = Random::new(seed, Stream::Placement);
        let pts: Vec<[f64; 3]> = (0..1000).map(|_| [r.unit(), r.unit(), r.unit()]).collect();
        let ours = triangulate(&pts).unwrap().edges();
        let theirs = oracle_edges(&pts);
        eprintln!(
            "seed {seed}: {} edges (ours) vs {} (oracle)",
            ours.len(),
            theirs.len()
        );
        assert_eq!(ours, theirs, "seed {seed}");
    }
}

#[test]
fn edge_set_equals_the_oracle_for_the_default_specimen() {
    let (sp, b) = specimen_and_network(&Scenario::canonical()).unwrap();
    let ours = triangulate(&sp.centres).unwrap().edges();
    assert_eq!(ours.len(), b.stats.delaunay_edges);
    assert_eq!(ours, oracle_edges(&sp.centres));
}
