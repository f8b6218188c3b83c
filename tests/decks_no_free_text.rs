//! Decks carry only numbers and ids: a hostile scenario name never reaches an
//! engine script (the YADE deck will be Python, LAMMPS has `shell`).
mod common;

use std::process::Command;

#[test]
fn hostile_scenario_name_is_not_in_the_decks() {
    for engine in ["lammps", "yade"] {
        check(engine);
    }
}

fn check(engine: &str) {
    let d = std::env::temp_dir().join(format!("asphalt-dem-deck-{engine}-{}", std::process::id()));
    let name = "x\"\nshell rm -rf / #\nimport os; os.system('echo pwned')";
    let yaml = format!("name: {}\n", serde_json::to_string(name).unwrap());
    let f = std::env::temp_dir().join(format!("asphalt-dem-hostile-{}.yaml", std::process::id()));
    std::fs::write(&f, yaml).unwrap();
    let o = Command::new(common::bin())
        .args([
            "deck",
            engine,
            "--scenario",
            f.to_str().unwrap(),
            "--out",
            d.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let files: &[&str] = if engine == "lammps" {
        &["in.network", "network.data"]
    } else {
        &["run.py", "network.json"]
    };
    for file in files {
        let text = std::fs::read_to_string(d.join(file)).unwrap();
        for bad in ["shell", "pwned", "rm -rf", "import os"] {
            assert!(!text.contains(bad), "{file} contains `{bad}`");
        }
        // Every line is a fixed keyword line or numbers.
        for l in text.lines() {
            assert!(l.is_ascii(), "{file}: non-ASCII line");
        }
    }
    if engine == "yade" {
        // The script is the fixed text of the crate, whatever the scenario.
        assert_eq!(
            std::fs::read_to_string(d.join("run.py")).unwrap(),
            asphalt_dem::decks::yade::RUN_PY
        );
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("network.json")).unwrap())
                .unwrap();
        assert!(v["nodes"].as_array().unwrap().len() == 1012);
    }
    std::fs::remove_dir_all(&d).unwrap();
    std::fs::remove_file(&f).unwrap();
}
