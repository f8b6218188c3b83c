//! Property-based tests over the scenario space (issue 10): random values for
//! every key of the canonical scenario — NaN, ±inf, 0, −0, ±1e308, 1e−308,
//! log-uniform numbers and wrong types — through validation and through the
//! commands that run in well under a second (not the engines). Properties:
//! never a panic, a hang, a non-finite output or a partial output set; every
//! rejection exits 2 and names a key. Case counts are bounded (256 library
//! cases, 48 `stiffness` runs, 12 `marshall` runs) to keep CI to about a minute,
//! and the seed is fixed (2014) so that every run tries the same cases; change
//! the seed locally to explore further. Found so far: a particle modulus of
//! 1e-308 underflowed k_total to 0 (now refused below 1 Pa).
mod common;

use asphalt_dem::scenario::{CANONICAL_YAML, Scenario};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::process::Command;

/// Every scalar leaf of the canonical scenario as a dotted key (sequence
/// items as `key[i]`, set through the whole sequence).
fn leaf_keys() -> Vec<(String, Option<usize>)> {
    fn walk(v: &serde_yaml::Value, at: &str, out: &mut Vec<(String, Option<usize>)>) {
        match v {
            serde_yaml::Value::Mapping(m) => {
                for (k, x) in m {
                    let k = k.as_str().unwrap();
                    let key = if at.is_empty() {
                        k.to_owned()
                    } else {
                        format!("{at}.{k}")
                    };
                    walk(x, &key, out);
                }
            }
            serde_yaml::Value::Sequence(s) => {
                for (i, x) in s.iter().enumerate() {
                    if x.is_mapping() {
                        walk(x, &format!("{at}[{i}]"), out);
                    } else {
                        out.push((at.to_owned(), Some(i)));
                    }
                }
            }
            _ => out.push((at.to_owned(), None)),
        }
    }
    let v: serde_yaml::Value = serde_yaml::from_str(CANONICAL_YAML).unwrap();
    let mut out = Vec::new();
    walk(&v, "", &mut out);
    out.retain(|(k, _)| !k.contains('[')); // list-of-mapping items (Prony terms) are set whole below
    out.dedup();
    out
}

fn nasty() -> impl Strategy<Value = String> {
    prop_oneof![
        Just(".nan".to_owned()),
        Just(".inf".to_owned()),
        Just("-.inf".to_owned()),
        Just("0".to_owned()),
        Just("-0.0".to_owned()),
        Just("1e308".to_owned()),
        Just("-1e308".to_owned()),
        Just("1e-308".to_owned()),
        Just("abc".to_owned()),
        Just("[1, 2]".to_owned()),
        Just("{a: 1}".to_owned()),
        Just("true".to_owned()),
        Just("null".to_owned()),
        Just("-1".to_owned()),
        (-12.0f64..12.0).prop_map(|e| format!("{}", 10f64.powf(e))),
        (-300.0f64..300.0).prop_map(|x| format!("{x}")),
        (0u64..5000).prop_map(|n| n.to_string()),
    ]
}

/// The canonical value at a dotted key (a sequence item with `item`).
fn canonical_at(key: &str, item: Option<usize>) -> serde_yaml::Value {
    let canon: serde_yaml::Value = serde_yaml::from_str(CANONICAL_YAML).unwrap();
    let mut cur = &canon;
    for p in key.split('.') {
        cur = &cur[p];
    }
    match item {
        Some(i) => cur[i].clone(),
        None => cur.clone(),
    }
}

/// A `--set` for one random key: half the time a nasty value (a sequence
/// key gets a sequence of it), half the time a plausible one (a numeric
/// canonical value scaled by 0.5–2), so that runs also succeed.
fn random_set() -> impl Strategy<Value = String> {
    let keys = leaf_keys();
    (
        0..keys.len(),
        nasty(),
        any::<bool>(),
        any::<bool>(),
        0.5f64..2.0,
    )
        .prop_map(move |(i, v, whole, plausible, f)| {
            let (k, item) = &keys[i];
            let canon = canonical_at(k, *item);
            let v = match canon.as_f64() {
                Some(c) if plausible && !canon.is_u64() => format!("{}", c * f),
                Some(c) if plausible => format!("{}", (c * f).round()),
                _ => v,
            };
            match item {
                Some(_) if whole => format!("{k}=[{v}]"),
                Some(i) => {
                    // Replace one item of the canonical sequence.
                    let canon: serde_yaml::Value = serde_yaml::from_str(CANONICAL_YAML).unwrap();
                    let mut cur = &canon;
                    for p in k.split('.') {
                        cur = &cur[p];
                    }
                    let mut items: Vec<String> = cur
                        .as_sequence()
                        .unwrap()
                        .iter()
                        .map(|x| serde_yaml::to_string(x).unwrap().trim().to_owned())
                        .collect();
                    items[*i] = v;
                    format!("{k}=[{}]", items.join(", "))
                }
                None => format!("{k}={v}"),
            }
        })
}

fn names_a_key(msg: &str) -> bool {
    // A dotted key (section.key), or a command-line option.
    msg.split(|c: char| c.is_whitespace() || c == ':' || c == '`')
        .any(|w| {
            let w = w.trim_matches(|c: char| {
                !c.is_ascii_alphanumeric() && c != '_' && c != '.' && c != '[' && c != ']'
            });
            w.contains('.')
                && w.chars().next().is_some_and(|c| c.is_ascii_lowercase())
                && !w.ends_with('.')
        })
        || msg.contains("--")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, rng_seed: RngSeed::Fixed(2014), ..ProptestConfig::default() })]

    /// Validation never panics; an accepted scenario gives a finite element stiffness.
    #[test]
    fn validation_accepts_or_names_a_key(sets in proptest::collection::vec(random_set(), 1..4)) {
        match Scenario::from_yaml("proptest", "", &sets) {
            Ok(sc) => {
                let k = asphalt_dem::contact::element_stiffness(&sc.contact_input()).unwrap();
                prop_assert!(k.k_total.is_finite() && k.k_total > 0.0, "{sets:?}: k = {}", k.k_total);
            }
            Err(e) => prop_assert!(names_a_key(&e.to_string()), "{sets:?}: {e}"),
        }
    }
}

fn run(args: &[String]) -> (i32, String, String) {
    let o = Command::new(common::bin()).args(args).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, rng_seed: RngSeed::Fixed(2014), ..ProptestConfig::default() })]

    /// `stiffness --json`: exit 0 with finite numbers, or exit 2 naming a key.
    #[test]
    fn stiffness_is_finite_or_a_named_error(sets in proptest::collection::vec(random_set(), 1..3)) {
        let mut args = vec!["stiffness".to_owned(), "--json".to_owned()];
        for s in &sets {
            args.push("--set".into());
            args.push(s.clone());
        }
        let (code, out, err) = run(&args);
        match code {
            0 => prop_assert!(asphalt_dem::io::non_finite_word(&out).is_none(), "{sets:?}: {out}"),
            2 => prop_assert!(out.is_empty() && names_a_key(&err), "{sets:?}: {err}"),
            c => prop_assert!(false, "{sets:?}: exit {c}: {err}"),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, failure_persistence: None, rng_seed: RngSeed::Fixed(2014), ..ProptestConfig::default() })]

    /// `marshall` (20 steps): the whole output set, all finite, or exit 2 and nothing written.
    #[test]
    fn marshall_writes_a_whole_finite_set_or_nothing(set in random_set(), k in 0u32..1_000_000) {
        let dir = std::env::temp_dir().join(format!("asphalt-dem-prop-{}-{k}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let args: Vec<String> = vec![
            "marshall".into(), "--set".into(), "marshall.steps=20".into(),
            "--set".into(), set.clone(), "--out".into(), dir.display().to_string(),
        ];
        let (code, _, err) = run(&args);
        match code {
            0 => {
                for f in asphalt_dem::pipeline::output::FILE_NAMES.iter().chain(&["marshall.provenance.json"]) {
                    let text = std::fs::read_to_string(dir.join(f)).unwrap_or_default();
                    prop_assert!(!text.is_empty(), "{set}: {f} missing");
                    prop_assert!(asphalt_dem::io::non_finite_word(&text).is_none(), "{set}: {f} not finite");
                }
            }
            2 => {
                prop_assert!(names_a_key(&err), "{set}: {err}");
                prop_assert!(!dir.exists(), "{set}: wrote into {}", dir.display());
            }
            c => prop_assert!(false, "{set}: exit {c}: {err}"),
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
