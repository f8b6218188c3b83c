//! FCC nearest-neighbour lattice under homogeneous deformation in all three
//! codes against closed forms: every surface node of a 3 × 3 × 3-cell block is
//! displaced affinely (u = H x) and held, interior nodes are free. FCC is
//! centrosymmetric, so the affine field is the exact (also geometrically
//! nonlinear) equilibrium, and the virial stress of the central atom has the
//! closed form σ = (1/Ω) Σ ½ k (l − l0) l lᵀ/l over its 12 affinely deformed
//! bonds (Ω = a³/4). Its small-strain limits are the elastic constants
//! C11 = 2k/a, C12 = C44 = k/a. Two cases: uniaxial strain ε_zz = −1e-4
//! (σ_zz = C11 ε, σ_xx = C12 ε) and simple shear u_x = γ z, γ = 1e-4
//! (σ_xz = C44 γ). Requirements: each code within 1e-6 (YADE 1e-5) of the
//! affine closed form, and the closed form within 1e-3 (O(strain)) of the
//! elastic constants. Engines skipped visibly without them unless REQUIRE_ENGINES=1.
mod common;

use asphalt_dem::crosscheck::{central_virial, fcc_affine_case, ours, run_lammps, run_yade};
use asphalt_dem::decks::LoadCase;
use std::time::Duration;

const A: f64 = 10e-3;
const K: f64 = 7.15e4;

/// The affine closed-form virial of a bulk FCC atom under u = H x.
fn affine_closed_form(h: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let l0 = A / 2f64.sqrt();
    let omega = A * A * A / 4.0;
    let mut s = [[0.0; 3]; 3];
    for (p, q) in [(0usize, 1usize), (0, 2), (1, 2)] {
        for sp in [-1.0, 1.0] {
            for sq in [-1.0, 1.0] {
                let mut v = [0.0; 3];
                v[p] = sp * A / 2.0;
                v[q] = sq * A / 2.0;
                let w: Vec<f64> = (0..3)
                    .map(|r| v[r] + h[r][0] * v[0] + h[r][1] * v[1] + h[r][2] * v[2])
                    .collect();
                let l = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
                let f = K * (l - l0);
                for r in 0..3 {
                    for c in 0..3 {
                        s[r][c] += 0.5 * f * w[r] * w[c] / l / omega;
                    }
                }
            }
        }
    }
    s
}

/// Run all codes on `case`; compare component (r, c) with the closed form
/// and the closed form with `constant · strain`.
fn run_case(name: &str, h: [[f64; 3]; 3], comps: &[((usize, usize), f64, &str)]) {
    let case: LoadCase = fcc_affine_case(3, A, K, h);
    let exact = affine_closed_form(&h);
    for &((r, c), target, label) in comps {
        let rel = ((exact[r][c] - target) / target).abs();
        eprintln!(
            "{name}: closed form sigma[{r}][{c}] = {:e}, {label} = {target:e} (rel {rel:e})",
            exact[r][c]
        );
        assert!(rel < 1e-3, "{name}: closed form vs {label}");
    }
    let mut results: Vec<(String, Vec<[f64; 3]>, f64)> = Vec::new();
    let (_, u, _) = ours(&case).unwrap();
    let pos = case
        .network
        .nodes
        .iter()
        .enumerate()
        .map(|(i, p)| [p[0] + u[3 * i], p[1] + u[3 * i + 1], p[2] + u[3 * i + 2]])
        .collect();
    results.push(("asphalt-dem".into(), pos, 1e-6));
    let d = std::env::temp_dir().join(format!("asphalt-dem-fcc-{name}-{}", std::process::id()));
    if common::engine_available("lmp", "lammps") {
        let r = run_lammps(&case, &d.join("lammps"), 1, Duration::from_secs(600)).unwrap();
        assert!(r.converged, "LAMMPS did not converge");
        results.push(("lammps".into(), r.positions, 1e-6));
    }
    if common::engine_available("yade", "yade") {
        let r = run_yade(&case, &d.join("yade"), Duration::from_secs(600)).unwrap();
        assert!(r.converged, "YADE did not converge");
        results.push(("yade".into(), r.positions, 1e-5));
    }
    for (who, pos, tol) in &results {
        let s = central_virial(&case, pos, A);
        for &((r, c), _, _) in comps {
            let rel = ((s[r][c] - exact[r][c]) / exact[r][c]).abs();
            eprintln!(
                "{name}: {who} sigma[{r}][{c}] = {:e} (rel to closed form {rel:e})",
                s[r][c]
            );
            assert!(rel < *tol, "{name}: {who} sigma[{r}][{c}]");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn fcc_c11_c12_uniaxial_strain_in_all_three_codes() {
    let eps = -1e-4;
    let mut h = [[0.0; 3]; 3];
    h[2][2] = eps;
    run_case(
        "uniaxial",
        h,
        &[
            ((2, 2), 2.0 * K / A * eps, "C11 eps"),
            ((0, 0), K / A * eps, "C12 eps"),
        ],
    );
}

#[test]
fn fcc_c44_simple_shear_in_all_three_codes() {
    let gamma = 1e-4;
    let mut h = [[0.0; 3]; 3];
    h[0][2] = gamma;
    run_case("shear", h, &[((0, 2), K / A * gamma, "C44 gamma")]);
}
