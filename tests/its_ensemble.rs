//! EN 12697-23 reports the indirect tensile strength of a set of specimens:
//! `its --seeds N` tests N specimens (seeds s, s+1, …) and writes the ITS,
//! its peak force and the displacement at it with mean, sample sd and the
//! 95 % interval of the mean (Student t) to ensemble.json (extension,
//! issue 14). Each member is the single `its` run of its seed, to the bit.
//!
//! ```text
//!   seed s ──► its ──► ITS₁ ┐
//!   seed s+1 ─► its ──► ITS₂ ├─► mean, sd, t₀.₉₇₅ · sd/√n
//!   seed s+2 ─► its ──► ITS₃ ┘
//! ```
mod common;

use std::process::Command;

fn its(extra: &[&str], out: &std::path::Path) -> (i32, String, String) {
    let o = Command::new(common::bin())
        .arg("its")
        .args(common::small_failure_args())
        .args(extra)
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn json(p: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn its_seeds_gives_the_members_single_runs_and_their_statistics() {
    let d = std::env::temp_dir().join(format!("asphalt-dem-its-ens-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let (code, out, err) = its(&["--seeds", "3"], &d.join("set"));
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("its_mpa"), "{out}");
    let e = json(&d.join("set/ensemble.json"));
    let stats = e.as_array().unwrap();
    let names: Vec<&str> = stats.iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["its_mpa", "peak_force_kn", "displacement_at_peak_mm"]
    );
    let its_stat = &stats[0];
    let seeds: Vec<u64> = its_stat["seeds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_u64().unwrap())
        .collect();
    assert_eq!(seeds, [2014, 2015, 2016]);
    let values: Vec<f64> = its_stat["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    // Each member equals the single run of its seed (same machine: bitwise).
    for (k, seed) in seeds.iter().enumerate() {
        let one = d.join(format!("one-{seed}"));
        let (code, _, err) = its(&["--set", &format!("specimen.seed={seed}")], &one);
        assert_eq!(code, 0, "{err}");
        let s = json(&one.join("summary.json"));
        // An ITS summary has no Marshall measures (fifth trial: it had
        // stability with the MS-2 height ratio, quotient and flow), and
        // names the specimen's seed.
        for k in asphalt_dem::pipeline::output::ITS_DROPS {
            assert!(s.get(k).is_none(), "{k}");
        }
        for k in asphalt_dem::pipeline::output::ITS_FAILURE_DROPS {
            assert!(s["failure"].get(k).is_none(), "failure.{k}");
        }
        assert!(s["failure"]["peak_force_kn"].is_f64());
        assert_eq!(s["conditions"]["seed"].as_u64(), Some(*seed));
        assert_eq!(
            s["its"]["its_mpa"].as_f64().unwrap().to_bits(),
            values[k].to_bits(),
            "seed {seed}"
        );
    }
    // Mean, sample sd (n − 1) and t(0.975, 2) = 4.30265273 (to 9 digits).
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let sd = (values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    assert!(rel(its_stat["mean"].as_f64().unwrap(), mean) < 1e-12);
    assert!(rel(its_stat["sd"].as_f64().unwrap(), sd) < 1e-12);
    let h = 4.302_652_73 * sd / n.sqrt();
    assert!(rel(its_stat["ci95_high"].as_f64().unwrap(), mean + h) < 1e-12);
    assert_eq!(its_stat["post_peak_drop"].as_array().unwrap().len(), 3);
    // The provenance holds the its section with its defaults.
    let p = json(&d.join("set/its-ensemble.provenance.json"));
    assert_eq!(p["its"]["temperature_c"].as_f64(), Some(15.0));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn its_seeds_without_a_failure_law_is_refused_before_any_member() {
    let d = std::env::temp_dir().join(format!("asphalt-dem-its-ens-off-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let o = Command::new(common::bin())
        .args(["its", "--seeds", "3", "--out", d.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("failure.law = none"), "{err}");
    assert!(!err.contains("member"), "{err}");
    assert!(!d.exists());
}
