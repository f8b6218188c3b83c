//! Default Marshall specimen of Rimša et al. (2014, §5.2): 1012 particles of
//! the mean diameter 7.1 mm in a 101.6 × 63.5 mm cylinder, "1012 nodes and
//! 4812 elements". Requirements: exactly 1012 nodes and 4812 elements; no two
//! centres closer than D; every centre inside the cylinder; the network rigid
//! (exactly 6 zero-energy modes); specimen.json and specimen.vtk bit-identical
//! across runs and equal to the golden hash (up to the solver's last bits in
//! the rigidity ratio, see the hash test).
mod common;

use asphalt_dem::pipeline::specimen_and_network;
use asphalt_dem::scenario::Scenario;

/// FNV-1a, 64 bit (stable across Rust versions, unlike std's hasher).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

#[test]
fn default_specimen_has_the_papers_counts_and_is_rigid() {
    let sc = Scenario::canonical();
    let (sp, b) = specimen_and_network(&sc).unwrap();
    assert_eq!(b.stats.nodes, 1012);
    assert_eq!(b.stats.elements, 4812);
    assert_eq!(b.rigidity.zero_modes, 6);
    assert!(b.rigidity.lambda_min_ratio > 1e-8);
    let d = 7.1e-3;
    for i in 0..sp.centres.len() {
        let p = sp.centres[i];
        assert!(p[0] * p[0] + p[2] * p[2] <= 0.0508 * 0.0508 && p[1].abs() <= 0.03175);
        for j in 0..i {
            let q = sp.centres[j];
            let l2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2);
            assert!(l2 >= d * d, "particles {i} and {j} overlap");
        }
    }
    // Volume fraction: 1012 spheres of 7.1 mm in the cylinder = 36.84 % (errata E-77).
    assert!((b.stats.volume_fraction - 0.36838603506603335).abs() < 1e-12);
    assert!(b.stats.coordination_min >= 6);
    common::assert_golden_json("specimen_default_stats", &b.stats);
}

/// The keys of specimen.json that carry the rigidity ratio λ_min/max K_ii: an
/// inverse iteration with faer's Cholesky, so its last bits depend on the CPU
/// (4.3e-14 relative between AVX2 and Nehalem).
const SOLVER_KEYS: [&str; 2] = ["\"rigidity_lambda_min_ratio\": ", "\"lambda_min_ratio\": "];

/// specimen.json with the solver's numbers ([`SOLVER_KEYS`]) checked against
/// the golden network stats within [`common::GOLDEN_REL_TOL`] and replaced by
/// the golden's, so that the hash guards every other byte exactly.
fn without_solver_noise(json: &[u8]) -> Vec<u8> {
    let golden = common::golden_json("specimen_default_stats")["rigidity_lambda_min_ratio"]
        .as_f64()
        .unwrap();
    let mut text = String::from_utf8(json.to_vec()).unwrap();
    for key in SOLVER_KEYS {
        let at = text
            .find(key)
            .unwrap_or_else(|| panic!("specimen.json has no {key}"))
            + key.len();
        let len = text[at..].find([',', '\n', '}']).unwrap();
        let ours: f64 = text[at..at + len].parse().unwrap();
        let r = common::rel_diff(golden, ours);
        assert!(
            r <= common::GOLDEN_REL_TOL,
            "specimen.json {key}{ours:?}, golden {golden:?}: relative difference {r:.2e}"
        );
        text.replace_range(at..at + len, &serde_json::to_string(&golden).unwrap());
    }
    text.into_bytes()
}

/// Three runs give the same bytes (exact: one machine, one thread: faer is
/// built without rayon and the tool spawns no threads, see
/// tests/marshall_outputs.rs). The golden hash: specimen.vtk is hashed as it
/// is, because it is the same on every CPU (positions and radii come from the
/// packing, which is sequential f64 arithmetic with `libm` and no solver:
/// identical bytes under an emulated Nehalem); specimen.json carries the
/// rigidity ratio, which differs in its last bits, so that number is compared
/// within the golden tolerance and the rest hashed. Under a cargo runner
/// (`qemu-x86_64 -cpu Nehalem`) the CLI runs emulated too (`common::cli`).
#[test]
fn specimen_json_is_bit_identical_across_runs_and_equal_to_the_golden_hash() {
    let base = std::env::temp_dir().join(format!("asphalt-dem-spec-{}", std::process::id()));
    let mut outs = Vec::new();
    for run in 0..3 {
        let d = base.join(format!("r{run}"));
        let o = common::cli()
            .args(["specimen", "--out", d.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        outs.push((
            std::fs::read(d.join("specimen.json")).unwrap(),
            std::fs::read(d.join("specimen.vtk")).unwrap(),
        ));
    }
    assert!(outs.windows(2).all(|w| w[0] == w[1]));
    let h = format!(
        "specimen.json fnv1a64 {:016x}, specimen.vtk fnv1a64 {:016x}",
        fnv1a(&without_solver_noise(&outs[0].0)),
        fnv1a(&outs[0].1)
    );
    insta::with_settings!({snapshot_path => common::root().join("golden"), prepend_module_to_snapshot => false, omit_expression => true}, {
        insta::assert_snapshot!("specimen_default_hash", h);
    });
    std::fs::remove_dir_all(&base).unwrap();
}

#[test]
fn five_seeds_are_rigid_with_4812_elements() {
    for seed in 1..=5 {
        let sc = Scenario::from_yaml("t", "", &[format!("specimen.seed={seed}")]).unwrap();
        let (_, b) = specimen_and_network(&sc).unwrap();
        assert_eq!(
            (b.stats.nodes, b.stats.elements, b.rigidity.zero_modes),
            (1012, 4812, 6),
            "seed {seed}"
        );
    }
}

#[test]
fn polydisperse_packing_reports_its_fraction_and_is_rigid() {
    let sc = Scenario::from_yaml(
        "t",
        "specimen: {packing: polydisperse}\nnetwork: {selection: gap_cutoff}\n",
        &[],
    )
    .unwrap();
    let (sp, b) = specimen_and_network(&sc).unwrap();
    let f = sp.volume_fraction();
    assert!((f - 0.40).abs() < 0.01, "fraction {f}");
    assert_eq!(b.rigidity.zero_modes, 6);
    // Sizes span the sieve fractions from 4 to 16 mm.
    let dmax = sp.radii.iter().cloned().fold(0.0, f64::max) * 2e3;
    let dmin = sp.radii.iter().cloned().fold(1.0, f64::min) * 2e3;
    assert!(dmin >= 4.0 && dmax <= 16.0 && dmax > 11.2, "{dmin} {dmax}");
}
