//! Issue 12 acceptance: conjugate gradients preconditioned by smoothed
//! aggregation (`solver.kind: iterative`) and the sparse Cholesky
//! (`solver.kind: direct`) give the same Marshall force to 1e-9 relative at
//! 10^3 and 10^4 nodes, on the `bands` fast path, on rigid heads (stepping,
//! active contact set) and on the co-rotational path over a few steps; a
//! solve that does not converge is an error naming its iterations and
//! residual; `kind: auto` keeps the direct solve at paper size.
//!
//! Parameters: the canonical scenario (1012 particles), and the same
//! specimen scaled to 10^4 particles at constant density (as the benches:
//! diameter and height × (10^4/1012)^(1/3), 4.755 elements per node); the
//! default `solver.rtol` = 1e-10.

#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "small test sizes, far below the target types' ranges"
)]

use asphalt_dem::pipeline;
use asphalt_dem::scenario::Scenario;

const TOL: f64 = 1e-9;

fn scaled(n: usize) -> Vec<String> {
    let s = (n as f64 / 1012.0).cbrt();
    vec![
        format!("specimen.particles={n}"),
        format!("specimen.diameter_mm={}", 101.6 * s),
        format!("specimen.height_mm={}", 63.5 * s),
        format!(
            "network.target_elements={}",
            (4812.0 / 1012.0 * n as f64).round() as usize
        ),
        format!("marshall.head_radius_mm={}", 50.8 * s),
    ]
}

/// (F(3.8 mm) kN or the last force, the summary's solver kind, iterations).
fn force(sets: &[String], kind: &str) -> (f64, String, usize) {
    let mut all = sets.to_vec();
    all.push(format!("solver.kind={kind}"));
    let sc = Scenario::from_yaml("t", "", &all).expect("scenario");
    let out = pipeline::simulate(&sc).expect("run");
    let f = out
        .summary
        .force_at_3_8mm_kn
        .unwrap_or(out.curve.f_top[out.curve.f_top.len() - 1] * 1e-3);
    (
        f,
        out.summary.solver.kind.to_string(),
        out.summary.solver.iterations,
    )
}

fn agree(sets: &[String]) {
    let (fd, kd, _) = force(sets, "direct");
    let (fi, ki, it) = force(sets, "iterative");
    assert_eq!(kd, "direct");
    assert_eq!(ki, "iterative");
    assert!(it > 0, "the iterative solve iterated");
    let rel = ((fi - fd) / fd).abs();
    eprintln!("{sets:?}: direct {fd} kN, iterative {fi} kN, rel {rel:.2e}, {it} iterations");
    assert!(rel <= TOL, "direct {fd} vs iterative {fi}: {rel:e}");
}

#[test]
fn bands_agree_at_1e3_nodes() {
    agree(&[]);
}

#[test]
fn rigid_heads_agree_at_1e3_nodes() {
    agree(&["marshall.boundary=rigid_heads".into()]);
}

#[test]
fn corotational_agrees_at_1e3_nodes_over_five_steps() {
    agree(&[
        "marshall.geometry=corotational".into(),
        "marshall.formulation=secant".into(),
        "marshall.steps=5".into(),
    ]);
}

#[test]
fn secant_with_gap_dependent_stiffness_agrees_at_1e3_nodes() {
    // Every element its own k(t): the matrix changes each step, the
    // hierarchy is reused.
    agree(&[
        "marshall.formulation=secant".into(),
        "network.stiffness=gap_dependent".into(),
        "film.thickness_um=50".into(),
        "marshall.steps=20".into(),
    ]);
}

#[test]
fn bands_agree_at_1e4_nodes() {
    agree(&scaled(10_000));
}

#[test]
fn rigid_heads_agree_at_1e4_nodes() {
    let mut s = scaled(10_000);
    s.push("marshall.boundary=rigid_heads".into());
    s.push("marshall.steps=10".into());
    agree(&s);
}

#[test]
fn auto_keeps_the_direct_solve_at_paper_size() {
    let sc = Scenario::from_yaml("t", "", &[]).expect("scenario");
    let out = pipeline::simulate(&sc).expect("run");
    assert_eq!(out.summary.solver.kind, "direct");
    assert_eq!(out.summary.solver.residual, None);
}

#[test]
fn the_iterative_path_is_bit_reproducible() {
    let sets = vec![
        "solver.kind=iterative".to_string(),
        "marshall.steps=20".into(),
    ];
    let sc = Scenario::from_yaml("t", "", &sets).expect("scenario");
    let a = pipeline::simulate(&sc).expect("run");
    let b = pipeline::simulate(&sc).expect("run");
    assert_eq!(a.curve.f_top, b.curve.f_top);
    assert_eq!(a.curve.displacement, b.curve.displacement);
}

/// The iterative solver's products and sweeps run on fixed chunks
/// (src/solver/par.rs): the outputs are byte-identical with 1 and 2 threads.
/// 3·10^4 particles: about 2.9 × 10^6 stored entries, so the products use
/// several chunks and the fine Gauss–Seidel two.
#[test]
fn outputs_do_not_depend_on_the_thread_count() {
    let dir = std::env::temp_dir().join(format!("asphalt-dem-threads-{}", std::process::id()));
    let mut files = Vec::new();
    for t in ["1", "2"] {
        let out = dir.join(t);
        let mut args: Vec<String> =
            vec!["marshall".into(), "--out".into(), out.display().to_string()];
        for s in scaled(30_000).into_iter().chain([
            "solver.kind=iterative".to_string(),
            "marshall.steps=20".into(),
        ]) {
            args.push("--set".into());
            args.push(s);
        }
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_asphalt-dem"))
            .args(&args)
            .env("ASPHALT_DEM_THREADS", t)
            .output()
            .expect("run");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        files.push(
            ["curve.csv", "summary.json", "displacement.vtk"]
                .map(|f| std::fs::read(out.join(f)).expect("output")),
        );
    }
    assert!(
        files[0] == files[1],
        "outputs differ between 1 and 2 threads"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_solve_that_does_not_converge_is_an_error_naming_iterations_and_residual() {
    let sets = vec![
        "solver.kind=iterative".to_string(),
        "solver.max_iterations=1".into(),
        "solver.rtol=1e-14".into(),
    ]
    .into_iter()
    .chain(scaled(3_000))
    .collect::<Vec<_>>();
    let sc = Scenario::from_yaml("t", "", &sets).expect("scenario");
    let err = pipeline::simulate(&sc)
        .expect_err("must not converge")
        .to_string();
    assert!(
        err.contains("after 1 iterations") && err.contains("relative residual"),
        "{err}"
    );
    assert!(err.contains("solver.max_iterations"), "{err}");
}

#[test]
fn solver_keys_out_of_range_are_refused() {
    for (set, key) in [
        ("solver.rtol=0", "solver.rtol"),
        ("solver.rtol=0.1", "solver.rtol"),
        ("solver.max_iterations=0", "solver.max_iterations"),
    ] {
        let e = Scenario::from_yaml("t", "", &[set.to_string()])
            .expect_err(set)
            .to_string();
        assert!(e.contains(key), "{set}: {e}");
    }
    let e = Scenario::from_yaml("t", "", &["solver.kind=cg".to_string()])
        .expect_err("unknown kind")
        .to_string();
    assert!(e.contains("solver.kind") || e.contains("kind"), "{e}");
}
