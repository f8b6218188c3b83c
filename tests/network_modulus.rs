//! The network's Young's modulus (src/network/modulus.rs, extension, issue 13):
//! affine (Voigt) E_aff = Σ k ℓ² / (6V) and a numerical uniaxial
//! compression between frictionless platens.
//!
//! ```text
//!   ══════ platen: u_y = −ε y, free in x, z ══════
//!   │   network (free)   │   σ = F / (π R²),  E = σ / ε
//!   ══════ platen: u_y = −ε y ════════════════════
//! ```
//!
//! Requirements: (1) FCC blocks of 4³, 8³, 16³ cells tend to the crystal's
//! closed-form uniaxial E = 4k/(3a), ν = 1/3 (each doubling at least
//! shrinks both errors by 0.6), and the affine value is Σ k ℓ²/(6V) to 1e-14; (2) on the paper's specimen
//! 0 < E ≤ E_aff and 0 < ν < 1/2; (3) both are linear in a uniform k
//! (1e-12); (4) a platen without nodes is an input error naming the depth.
#![allow(missing_docs, reason = "test file")]

mod common;

use asphalt_dem::network::modulus::{ModulusError, modulus};
use asphalt_dem::scenario::Scenario;
use asphalt_dem::solver::SolverConfig;

/// E and ν of an n³-cell FCC block between platens (nodes on every face).
fn fcc_block(n: usize) -> (f64, f64, f64) {
    let (a, k) = (10e-3, 7.15e4);
    let mut net = asphalt_dem::crosscheck::fcc_case(n, a, k, 1e-5).network;
    let side = n as f64 * a;
    for p in &mut net.nodes {
        for x in p.iter_mut() {
            *x -= 0.5 * side;
        }
    }
    // Platen area: the block's section, as a circle of the same area.
    let radius = side / std::f64::consts::PI.sqrt();
    let m = modulus(&net, radius, side, 0.25 * a, &SolverConfig::default()).unwrap();
    let bonds_l2: f64 = net
        .elements
        .iter()
        .map(|e| e.k_n * e.length * e.length)
        .sum();
    // The affine formula is its definition: Σ k ℓ² / (6V).
    assert!(common::rel_diff(m.affine_pa, bonds_l2 / (6.0 * side.powi(3))) <= 1e-14);
    (m.uniaxial_pa, m.poisson_ratio, m.affine_pa)
}

/// The FCC crystal (bar stiffness k, cube side a) has C11 = 2k/a, C12 = C44
/// = k/a: uniaxial along a cube axis E = (C11 − C12)(C11 + 2C12)/(C11 + C12)
/// = 4k/(3a), ν = C12/(C11 + C12) = 1/3. A finite block with nodes on its
/// faces approaches them as its surface shrinks relative to its volume.
#[test]
fn fcc_blocks_tend_to_the_crystal() {
    let (a, k) = (10e-3, 7.15e4);
    let e_inf = 4.0 * k / (3.0 * a);
    let mut last: Option<(f64, f64)> = None;
    for n in [4, 8, 16] {
        let (e, nu, e_aff) = fcc_block(n);
        let (de, dnu) = ((e / e_inf - 1.0).abs(), (nu - 1.0 / 3.0).abs());
        eprintln!(
            "FCC {n}^3: E = {e:.6e} Pa ({de:.2e} from 4k/3a = {e_inf:.6e}), nu = {nu:.5} ({dnu:.2e} from 1/3), E_aff = {e_aff:.4e}"
        );
        if let Some((pe, pnu)) = last {
            assert!(de < 0.6 * pe, "E error {de:e} after {pe:e}");
            assert!(dnu < 0.6 * pnu, "nu error {dnu:e} after {pnu:e}");
        }
        last = Some((de, dnu));
    }
}

#[test]
fn paper_specimen_bounds_and_linearity() {
    let sc = Scenario::canonical();
    let (sp, built) = asphalt_dem::pipeline::specimen_and_network(&sc).unwrap();
    let m = asphalt_dem::pipeline::graded::modulus(&sc, &sp, &built).unwrap();
    eprintln!(
        "paper specimen: E_aff = {:.4e} Pa, E = {:.4e} Pa, nu = {:.4}, platen nodes {:?}",
        m.affine_pa, m.uniaxial_pa, m.poisson_ratio, m.platen_nodes
    );
    assert!(m.uniaxial_pa > 0.0 && m.uniaxial_pa <= m.affine_pa);
    assert!(m.poisson_ratio > 0.0 && m.poisson_ratio < 0.5);
    let mut doubled = built.clone();
    for e in &mut doubled.network.elements {
        e.k_n *= 2.0;
    }
    let m2 = asphalt_dem::pipeline::graded::modulus(&sc, &sp, &doubled).unwrap();
    assert!(common::rel_diff(m2.affine_pa, 2.0 * m.affine_pa) <= 1e-12);
    assert!(common::rel_diff(m2.uniaxial_pa, 2.0 * m.uniaxial_pa) <= 1e-12);
    assert!(common::rel_diff(m2.poisson_ratio, m.poisson_ratio) <= 1e-10);
}

#[test]
fn empty_or_overlapping_platens_are_input_errors() {
    let sc = Scenario::canonical();
    let (sp, built) = asphalt_dem::pipeline::specimen_and_network(&sc).unwrap();
    let (r, h) = (sp.cylinder.radius, sp.cylinder.height);
    // Platens deeper than half the height overlap.
    let e = modulus(&built.network, r, h, 0.6 * h, &SolverConfig::default()).unwrap_err();
    assert!(e.is_input(), "{e}");
    assert!(
        matches!(e, ModulusError::Platens { shared, .. } if shared > 0),
        "{e}"
    );
    // A cylinder taller than the specimen: no node near its end faces.
    let e = modulus(&built.network, r, 3.0 * h, 1e-3, &SolverConfig::default()).unwrap_err();
    assert!(
        matches!(
            e,
            ModulusError::Platens {
                top: 0,
                bottom: 0,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("within 1 mm"), "{e}");
}
