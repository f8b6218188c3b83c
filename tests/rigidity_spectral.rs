//! Issue 12, item 3: the rigidity check of large networks is a spectral check
//! (LOBPCG for the smallest eigenpair of the 3-2-1-constrained unit
//! stiffness, preconditioned by smoothed-aggregation AMG; module doc of
//! `network::rigidity`), not a count of elements per node. It must find
//!
//! * a node held by fewer than three elements, and
//! * a hinge: two rigid blocks joined only along a line,
//!
//! at 10^3 and 10^5 nodes, and certify a rigid network, with every eigen-residual
//! below `EIGEN_RESIDUAL_TOL` = 1e-12 · max K_ii (a hundredth of the zero
//! threshold `ZERO_MODE_TOL` = 1e-10).
//!
//! Sketch of the hinge (FCC nearest-neighbour lattice of m × m × m cells,
//! nodes on the half-lattice grid i + j + k even):
//!
//! ```text
//!        block A (x < 0 plane and the plane x = 0)   |   block B (x > 0)
//!   ---------------------------------------------- L ----------------------
//!   line L: x = 0, z = 0 — the only nodes with bars into block B
//! ```
//!
//! Every bar from a node with x > 0 to a node with x ≤ 0 is removed unless
//! the x ≤ 0 end lies on L; block B can then rotate about L (each bar from B
//! to L keeps its length to first order), an exact extra zero mode.

#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_possible_wrap,
    reason = "small lattice indices, far below the target types' ranges"
)]

use asphalt_dem::network::Element;
use asphalt_dem::network::rigidity::{
    EIGEN_RESIDUAL_TOL, RigidityError, ZERO_MODE_TOL, check_with, spectral,
};
use asphalt_dem::solver::{SolverConfig, SolverKind};
use std::collections::HashMap;

fn iterative() -> SolverConfig {
    SolverConfig {
        kind: SolverKind::Iterative,
        ..SolverConfig::default()
    }
}

/// FCC nearest-neighbour lattice on the half-grid [−m, m] × [−m, m] × [0, 2m]
/// (lattice constant 2, bars of length √2): nodes (integer triples, i+j+k even)
/// and bars.
type Lattice = (Vec<[i32; 3]>, Vec<[f64; 3]>, Vec<(u32, u32)>);

fn fcc(m: i32) -> Lattice {
    let mut ids = Vec::new();
    let mut index = HashMap::new();
    for i in -m..=m {
        for j in -m..=m {
            for k in 0..=2 * m {
                if (i + j + k).rem_euclid(2) == 0 {
                    index.insert([i, j, k], ids.len() as u32);
                    ids.push([i, j, k]);
                }
            }
        }
    }
    let offsets = [
        [1, 1, 0],
        [1, -1, 0],
        [1, 0, 1],
        [1, 0, -1],
        [0, 1, 1],
        [0, 1, -1],
    ];
    let mut bars = Vec::new();
    for (a, p) in ids.iter().enumerate() {
        for o in offsets {
            for s in [1, -1] {
                let q = [p[0] + s * o[0], p[1] + s * o[1], p[2] + s * o[2]];
                if let Some(&b) = index.get(&q) {
                    if (a as u32) < b {
                        bars.push((a as u32, b));
                    }
                }
            }
        }
    }
    let coords = ids
        .iter()
        .map(|p| [f64::from(p[0]), f64::from(p[1]), f64::from(p[2])])
        .collect();
    (ids, coords, bars)
}

fn elements(coords: &[[f64; 3]], bars: &[(u32, u32)]) -> Vec<Element> {
    let radii = vec![0.5; coords.len()];
    bars.iter()
        .map(|&(i, j)| Element::new(i, j, coords, &radii, 1.0))
        .collect()
}

/// The hinge of the module doc.
fn hinge(ids: &[[i32; 3]], bars: &[(u32, u32)]) -> Vec<(u32, u32)> {
    let on_line = |p: [i32; 3]| p[0] == 0 && p[2] == m_mid(ids);
    bars.iter()
        .copied()
        .filter(|&(a, b)| {
            let (p, q) = (ids[a as usize], ids[b as usize]);
            let crosses = (p[0] > 0) != (q[0] > 0);
            if !crosses {
                return true;
            }
            let low = if p[0] > 0 { q } else { p };
            on_line(low)
        })
        .collect()
}

/// The line L runs at mid-height.
fn m_mid(ids: &[[i32; 3]]) -> i32 {
    ids.iter().map(|p| p[2]).max().unwrap_or(0) / 2
}

/// Node `victim` keeps only two of its bars.
fn under_connected(bars: &[(u32, u32)], victim: u32) -> Vec<(u32, u32)> {
    let mut kept = 0;
    bars.iter()
        .copied()
        .filter(|&(a, b)| {
            if a != victim && b != victim {
                return true;
            }
            kept += 1;
            kept <= 2
        })
        .collect()
}

fn cases(m: i32) {
    let (ids, coords, bars) = fcc(m);
    let n = coords.len();
    // Rigid: certified, residuals stated.
    let rep = check_with(&coords, &elements(&coords, &bars), &iterative()).expect("rigid lattice");
    let ritz = rep.ritz_ratios.clone().expect("spectral check ran");
    assert!(ritz[0] > ZERO_MODE_TOL, "{ritz:?}");
    let res = rep.eigen_residual_ratio.expect("residual");
    assert!(res <= EIGEN_RESIDUAL_TOL, "{res}");
    eprintln!(
        "{n} nodes rigid: Ritz/maxK = {ritz:?}, residual {res:.2e}, {} LOBPCG iterations",
        rep.iterations.unwrap_or(0)
    );
    // A node with two bars, found by the spectral check alone.
    // Away from the centroid (the 3-2-1 constraint holds the node nearest it).
    let victim = (n / 3) as u32;
    let els = elements(&coords, &under_connected(&bars, victim));
    match spectral(&coords, &els, &iterative()) {
        Err(RigidityError::Mechanism { nodes, ratio }) => {
            assert_eq!(nodes.first(), Some(&victim), "{nodes:?}");
            assert!(ratio < ZERO_MODE_TOL, "{ratio}");
        }
        other => panic!("under-connected node not found: {other:?}"),
    }
    // The hinge.
    let els = elements(&coords, &hinge(&ids, &bars));
    match check_with(&coords, &els, &iterative()) {
        Err(RigidityError::Mechanism { nodes, ratio }) => {
            assert!(ratio < ZERO_MODE_TOL, "{ratio}");
            // The named nodes all lie in one block (they move with it),
            // farthest from the line.
            let side: Vec<bool> = nodes.iter().map(|&i| ids[i as usize][0] > 0).collect();
            assert!(
                side.iter().all(|&s| s == side[0]),
                "nodes of both blocks named: {nodes:?}"
            );
        }
        other => panic!("hinge not found: {other:?}"),
    }
}

#[test]
fn spectral_check_finds_an_under_connected_node_and_a_hinge_at_1e3_nodes() {
    // m = 5: 11 × 11 × 11 half-grid, 666 nodes... m = 6: 1099 nodes.
    let (_, coords, _) = fcc(6);
    assert!((1_000..2_000).contains(&coords.len()), "{}", coords.len());
    cases(6);
}

#[test]
fn spectral_check_finds_an_under_connected_node_and_a_hinge_at_1e5_nodes() {
    // m = 29: 59 × 59 × 59 half-grid, 102 690 nodes.
    let (_, coords, _) = fcc(29);
    assert!(
        (100_000..200_000).contains(&coords.len()),
        "{}",
        coords.len()
    );
    cases(29);
}

#[test]
fn direct_and_spectral_agree_on_the_small_cases() {
    // The direct check (Cholesky, inverse iteration) finds the same defects.
    let (ids, coords, bars) = fcc(6);
    let direct = SolverConfig {
        kind: SolverKind::Direct,
        ..SolverConfig::default()
    };
    assert!(check_with(&coords, &elements(&coords, &bars), &direct).is_ok());
    assert!(matches!(
        check_with(&coords, &elements(&coords, &hinge(&ids, &bars)), &direct),
        Err(RigidityError::Mechanism { .. })
    ));
    assert!(matches!(
        spectral(
            &coords,
            &elements(&coords, &under_connected(&bars, 500)),
            &direct
        ),
        Err(RigidityError::Mechanism { .. })
    ));
}
