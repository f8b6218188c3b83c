//! FCC nearest-neighbour lattice under homogeneous uniaxial strain in all
//! three codes against closed forms: every surface node of a 3 × 3 × 3-cell
//! block is displaced affinely (ε_zz = −1e-4) and held, interior nodes are
//! free. FCC is centrosymmetric, so the affine field is the exact (also
//! geometrically nonlinear) equilibrium; the virial stress of the central atom
//! then has the closed form σ = (1/Ω) Σ ½ k (l − l0) l lᵀ/l² over its 12
//! affinely stretched bonds (Ω = a³/4), whose small-strain limit is
//! σ_zz = C11 ε, σ_xx = C12 ε with C11 = 2k/a, C12 = k/a. Requirements: each
//! code within 1e-6 (YADE 1e-5) of the affine closed form, and that within
//! 1e-3 (O(ε)) of C11 ε and C12 ε. Engines as in the other cross-check tests
//! (skipped visibly without them unless REQUIRE_ENGINES=1).
use asphalt_dem::crosscheck::{
    self, central_virial, fcc_uniaxial_case, ours, run_lammps, run_yade,
};
use asphalt_dem::decks::LoadCase;
use std::time::Duration;

const A: f64 = 10e-3;
const K: f64 = 7.15e4;
const EPS: f64 = -1e-4;

/// The affine closed form (σ_xx, σ_zz) of a bulk FCC atom: its 12 neighbours
/// at (a/2)(±1, ±1, 0) and permutations, stretched by z → (1 + ε) z.
fn affine_closed_form() -> (f64, f64) {
    let l0 = A / 2f64.sqrt();
    let (mut sxx, mut szz) = (0.0, 0.0);
    for (p, q) in [(0usize, 1usize), (0, 2), (1, 2)] {
        for sp in [-1.0, 1.0] {
            for sq in [-1.0, 1.0] {
                let mut v = [0.0; 3];
                v[p] = sp * A / 2.0;
                v[q] = sq * A / 2.0;
                v[2] *= 1.0 + EPS;
                let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                let f = K * (l - l0);
                sxx += 0.5 * f * v[0] * v[0] / l;
                szz += 0.5 * f * v[2] * v[2] / l;
            }
        }
    }
    let omega = A * A * A / 4.0;
    (sxx / omega, szz / omega)
}

fn check(who: &str, positions: &[[f64; 3]], case: &LoadCase, tol: f64) {
    let (sxx, szz) = central_virial(case, positions, A);
    let (exx, ezz) = affine_closed_form();
    let (c11, c12) = (2.0 * K / A, K / A);
    eprintln!(
        "{who}: sigma_zz {szz:e} (affine {ezz:e}, C11 eps {:e}); sigma_xx {sxx:e} (affine {exx:e}, C12 eps {:e})",
        c11 * EPS,
        c12 * EPS
    );
    assert!(
        ((szz - ezz) / ezz).abs() < tol,
        "{who}: sigma_zz vs affine closed form"
    );
    assert!(
        ((sxx - exx) / exx).abs() < tol,
        "{who}: sigma_xx vs affine closed form"
    );
    assert!(((ezz - c11 * EPS) / (c11 * EPS)).abs() < 1e-3);
    assert!(((exx - c12 * EPS) / (c12 * EPS)).abs() < 1e-3);
}

fn have(program: &str) -> bool {
    if crosscheck::which(program).is_some() {
        return true;
    }
    if std::env::var("REQUIRE_ENGINES").as_deref() == Ok("1") {
        panic!("REQUIRE_ENGINES=1 but `{program}` is not installed");
    }
    let _ = std::io::Write::write_all(
        &mut std::io::stderr(),
        format!("SKIPPED: `{program}` not installed; its FCC elastic-constant check did not run\n")
            .as_bytes(),
    );
    false
}

#[test]
fn fcc_elastic_constants_in_all_three_codes() {
    let case = fcc_uniaxial_case(3, A, K, EPS);
    let (_, u, _) = ours(&case).unwrap();
    let pos: Vec<[f64; 3]> = case
        .network
        .nodes
        .iter()
        .enumerate()
        .map(|(i, p)| [p[0] + u[3 * i], p[1] + u[3 * i + 1], p[2] + u[3 * i + 2]])
        .collect();
    check("asphalt-dem", &pos, &case, 1e-6);
    let d = std::env::temp_dir().join(format!("asphalt-dem-fcc-c11-{}", std::process::id()));
    if have("lmp") {
        let r = run_lammps(&case, &d.join("lammps"), 1, Duration::from_secs(600)).unwrap();
        assert!(r.converged, "LAMMPS did not converge");
        check("lammps", &r.positions, &case, 1e-6);
    }
    if have("yade") {
        let r = run_yade(&case, &d.join("yade"), Duration::from_secs(600)).unwrap();
        assert!(r.converged, "YADE did not converge");
        check("yade", &r.positions, &case, 1e-5);
    }
    let _ = std::fs::remove_dir_all(&d);
}
