//! Shared helpers of the integration tests.
#![allow(dead_code)]
#![allow(
    missing_docs,
    clippy::float_cmp,
    clippy::cast_possible_wrap,
    clippy::cast_possible_truncation,
    reason = "test helpers; exact equality is the first branch of the relative comparison; point counts far below i64::MAX"
)]

use asphalt_dem::network::delaunay::Delaunay;
use asphalt_dem::scenario::Scenario;
use asphalt_dem::verification::{self, Outcome, Verdict};
use std::path::PathBuf;

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Evaluate `verification/<id>.yaml` on the canonical scenario, assert that
/// the computed verdict equals the pinned one, and snapshot the numbers into
/// `golden/<id>.snap`.
pub fn check_case(id: &str) -> Outcome {
    let case =
        verification::load_case(&root().join("verification").join(format!("{id}.yaml"))).unwrap();
    let out = verification::evaluate(&case, &Scenario::canonical()).unwrap();
    for c in &out.computed {
        eprintln!(
            "{id}: {:<60} paper {:>12} computed {:>22.15e} {} {}",
            c.label,
            c.paper
                .map(|p| format!("{p:e}"))
                .unwrap_or_else(|| "-".into()),
            c.computed.unwrap_or(f64::NAN),
            c.unit,
            if c.informational {
                "(info)"
            } else if c.pass {
                "pass"
            } else {
                "FAIL"
            }
        );
    }
    assert_eq!(
        out.verdict, case.verdict,
        "{id}: the numbers give {:?} but the case pins {:?}",
        out.verdict, case.verdict
    );
    if case.verdict == Verdict::NotReproducible {
        assert!(case.reason.is_some());
    }
    assert_golden_json(id, &out);
    out
}

/// Relative tolerance of a golden number. faer picks its SIMD kernels (AVX2,
/// SSE2, ...) at run time, so what goes through the linear solver differs in
/// the last bits from CPU to CPU: between AVX2 and an emulated Nehalem (no AVX)
/// the golden numbers differ by at most 2.1e-13 relative (a percentage that is
/// the difference of two forces, `text_marshall_percentages`), F(3.8 mm) by
/// 8.1e-16 (docs/model.md, "Determinism"). 1e-11 leaves a factor 50. No golden
/// number is near zero (the smallest, a gap of 4.5e-7 m, is geometry without
/// the solver), so there is no absolute floor.
pub const GOLDEN_REL_TOL: f64 = 1e-11;

/// Should the golden files be rewritten (through insta, as before)? Yes when
/// `UPDATE_GOLDEN=1` or `INSTA_UPDATE` is set (other than `no`): insta then
/// compares exactly and writes `.snap.new` (`INSTA_UPDATE=always`: the `.snap`).
pub fn golden_update() -> bool {
    std::env::var("UPDATE_GOLDEN").as_deref() == Ok("1")
        || std::env::var("INSTA_UPDATE").is_ok_and(|v| v != "no")
}

/// Compare `value`, serialised to JSON, with `golden/<name>.snap`: keys,
/// array lengths, strings, booleans, nulls and integers exactly, floating-point
/// numbers within [`GOLDEN_REL_TOL`] (relative to the larger magnitude); the
/// worst difference is printed. Without the file, or under [`golden_update`],
/// insta's `assert_json_snapshot!` runs as before (it writes the file).
pub fn assert_golden_json<T: serde::Serialize>(name: &str, value: &T) {
    let path = root().join("golden").join(format!("{name}.snap"));
    if golden_update() || !path.exists() {
        insta::with_settings!({snapshot_path => root().join("golden"), prepend_module_to_snapshot => false, omit_expression => true}, {
            insta::assert_json_snapshot!(name, value);
        });
        return;
    }
    let text = std::fs::read_to_string(&path).unwrap();
    let golden: serde_json::Value = serde_json::from_str(snap_body(&text))
        .unwrap_or_else(|e| panic!("golden/{name}.snap: the body is not JSON: {e}"));
    let ours = serde_json::to_value(value).unwrap();
    let worst = compare_json(&golden, &ours).unwrap_or_else(|e| {
        panic!(
            "golden/{name}.snap differs at {e} (numbers within {GOLDEN_REL_TOL:e} relative); \
             rewrite with INSTA_UPDATE=always if the change is intended"
        )
    });
    if worst.rel == 0.0 {
        eprintln!("golden/{name}.snap: matches, every number identical");
    } else {
        eprintln!(
            "golden/{name}.snap: matches; worst relative difference {:.2e} at {} (tolerance {GOLDEN_REL_TOL:e})",
            worst.rel, worst.at
        );
    }
}

/// Compare a golden JSON value with ours as [`assert_golden_json`] does:
/// the worst relative difference of the numbers, or where they differ.
pub fn compare_json(golden: &serde_json::Value, ours: &serde_json::Value) -> Result<Worst, String> {
    let mut worst = Worst::default();
    json_close(golden, ours, "$", &mut worst)?;
    Ok(worst)
}

/// The golden JSON of `golden/<name>.snap`.
pub fn golden_json(name: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(root().join("golden").join(format!("{name}.snap"))).unwrap();
    serde_json::from_str(snap_body(&text)).unwrap()
}

/// The CLI as a command. Under a cargo runner for the target
/// (`CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_RUNNER`, e.g. `qemu-x86_64 -cpu
/// Nehalem`, which the test process inherits) the CLI runs through the same
/// runner, so an emulated test run emulates the CLI too.
pub fn cli() -> std::process::Command {
    let runner = std::env::var("CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_RUNNER").unwrap_or_default();
    let mut words = runner.split_whitespace();
    match words.next() {
        Some(program) => {
            let mut c = std::process::Command::new(program);
            c.args(words).arg(bin());
            c
        }
        None => std::process::Command::new(bin()),
    }
}

/// The body of an insta snapshot file: what follows the `---` header.
pub fn snap_body(text: &str) -> &str {
    let rest = text
        .strip_prefix("---\n")
        .expect("an insta snapshot starts with a `---` header");
    let end = rest
        .find("\n---\n")
        .expect("an insta snapshot's header ends with `---`");
    &rest[end + 5..]
}

/// The largest relative difference seen so far and where.
#[derive(Default)]
pub struct Worst {
    pub rel: f64,
    pub at: String,
}

/// Relative difference of two numbers (0 when equal, including both zero).
pub fn rel_diff(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

fn json_close(
    g: &serde_json::Value,
    o: &serde_json::Value,
    at: &str,
    worst: &mut Worst,
) -> Result<(), String> {
    use serde_json::Value as V;
    match (g, o) {
        (V::Object(a), V::Object(b)) => {
            let (ka, kb): (Vec<_>, Vec<_>) = (a.keys().collect(), b.keys().collect());
            if ka != kb {
                return Err(format!("{at}: keys {ka:?} golden, {kb:?} now"));
            }
            for (k, v) in a {
                json_close(v, &b[k], &format!("{at}.{k}"), worst)?;
            }
            Ok(())
        }
        (V::Array(a), V::Array(b)) => {
            if a.len() != b.len() {
                return Err(format!("{at}: {} items golden, {} now", a.len(), b.len()));
            }
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                json_close(x, y, &format!("{at}[{i}]"), worst)?;
            }
            Ok(())
        }
        (V::Number(a), V::Number(b)) => {
            if (a.is_f64() || b.is_f64()) && a.as_f64().is_some() && b.as_f64().is_some() {
                let (x, y) = (a.as_f64().unwrap(), b.as_f64().unwrap());
                let r = rel_diff(x, y);
                if r > worst.rel || worst.at.is_empty() {
                    worst.rel = r;
                    worst.at = at.to_string();
                }
                if r <= GOLDEN_REL_TOL {
                    return Ok(());
                }
                return Err(format!(
                    "{at}: {x:?} golden, {y:?} now (relative difference {r:.2e})"
                ));
            }
            if a == b {
                Ok(())
            } else {
                Err(format!("{at}: {a} golden, {b} now"))
            }
        }
        _ if g == o => Ok(()),
        _ => Err(format!("{at}: {g} golden, {o} now")),
    }
}

/// Path of the built binary.
pub fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_asphalt-dem")
}

/// Is the engine program installed? Without it: panic under REQUIRE_ENGINES=1
/// (CI), otherwise say SKIPPED on the stderr handle itself (the harness
/// captures only the print macros, so the notice shows in a plain `cargo test`).
pub fn engine_available(program: &str, package: &str) -> bool {
    if asphalt_dem::crosscheck::which(program).is_some() {
        return true;
    }
    if std::env::var("REQUIRE_ENGINES").as_deref() == Ok("1") {
        panic!(
            "REQUIRE_ENGINES=1 but `{program}` is not installed: apt-get install -y --no-install-recommends {package}"
        );
    }
    let _ = std::io::Write::write_all(
        &mut std::io::stderr(),
        format!("SKIPPED: `{program}` not installed; this engine cross-check did not run (REQUIRE_ENGINES=1 makes it a failure)\n").as_bytes(),
    );
    false
}

fn c3(p: [f64; 3]) -> robust::Coord3D<f64> {
    robust::Coord3D {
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

/// The structure of a tetrahedralisation of `p` (plain or weighted), by
/// exact orientation: (1) every tetrahedron positively oriented, (3) every
/// point inside or on every hull face, (4) the volumes add up to the hull's,
/// (5) V − E + F − T = 1 with every point a vertex. The emptiness test (2)
/// is the caller's (insphere or power).
pub fn certify_structure(p: &[[f64; 3]], d: &Delaunay) {
    let pt = |i: u32| p[i as usize];
    let mut vol = 0.0;
    for t in &d.tets {
        let o = robust::orient3d(c3(pt(t[0])), c3(pt(t[1])), c3(pt(t[2])), c3(pt(t[3])));
        assert!(o > 0.0, "tet {t:?} not positively oriented");
        vol += det(
            sub(pt(t[0]), pt(t[3])),
            sub(pt(t[1]), pt(t[3])),
            sub(pt(t[2]), pt(t[3])),
        ) / 6.0;
    }
    let mut hull_vol = 0.0;
    for f in &d.hull {
        for q in p {
            assert!(
                robust::orient3d(c3(pt(f[0])), c3(pt(f[1])), c3(pt(f[2])), c3(*q)) >= 0.0,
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

/// A vertical chain of `n` bars of length `len` hanging below its held end
/// (node 0, the "bottom" head); the lateral dofs of the inner nodes on
/// rollers (returned, for `Problem::extra_fixed`). The driven ("top") head,
/// node n, moves down as in the Marshall test, so it pulls the chain.
pub fn bar_chain(
    n: usize,
    len: f64,
) -> (
    asphalt_dem::network::Network,
    asphalt_dem::marshall::loading::Heads,
    Vec<usize>,
) {
    use asphalt_dem::network::{Element, Network};
    let nodes: Vec<[f64; 3]> = (0..=n).map(|i| [0.0, 0.0, -(i as f64) * len]).collect();
    let radii = vec![0.25 * len; n + 1];
    let elements = (0..n)
        .map(|i| Element::new(i as u32, i as u32 + 1, &nodes, &radii, 1.0))
        .collect();
    let rollers = (1..n).flat_map(|i| [3 * i, 3 * i + 1]).collect();
    let heads = asphalt_dem::marshall::loading::Heads {
        top: vec![n as u32],
        bottom: vec![0],
    };
    (
        Network {
            nodes,
            radii,
            elements,
        },
        heads,
        rollers,
    )
}

/// The small specimen of the failure tests and their engine check: 200
/// particles in a 50 × 30 mm cylinder, 950 elements, 5 mm bands, brittle
/// failure; then `extra` (`--set` arguments).
pub fn small_failure_sets(extra: &[&str]) -> Vec<String> {
    [
        "specimen.particles=200",
        "specimen.diameter_mm=50",
        "specimen.height_mm=30",
        "network.target_elements=950",
        "marshall.band_mm=5",
        "failure.law=brittle",
    ]
    .iter()
    .chain(extra)
    .map(|s| (*s).to_owned())
    .collect()
}

/// [`small_failure_sets`] as command-line arguments (`--set K=V` …).
pub fn small_failure_args() -> Vec<String> {
    small_failure_sets(&[])
        .into_iter()
        .flat_map(|s| ["--set".to_owned(), s])
        .collect()
}

/// Run the CLI with `args`: exit code, stdout, stderr.
pub fn run_cli<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> (i32, String, String) {
    let o = std::process::Command::new(bin())
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The elements of a failure curve's events, in their order (empty without failure).
pub fn event_elements(c: &asphalt_dem::marshall::run::Curve) -> Vec<u32> {
    c.failure
        .as_ref()
        .map(|f| f.events.iter().map(|e| e.element).collect())
        .unwrap_or_default()
}
