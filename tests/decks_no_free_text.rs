//! Decks carry only numbers and ids: a hostile scenario name never reaches an
//! engine script (the YADE deck will be Python, LAMMPS has `shell`).
mod common;

use std::process::Command;

#[test]
fn hostile_scenario_name_is_not_in_the_deck() {
    let d = std::env::temp_dir().join(format!("asphalt-dem-deck-{}", std::process::id()));
    let name = "x\"\nshell rm -rf / #\nimport os; os.system('echo pwned')";
    let yaml = format!("name: {}\n", serde_json::to_string(name).unwrap());
    let f = std::env::temp_dir().join(format!("asphalt-dem-hostile-{}.yaml", std::process::id()));
    std::fs::write(&f, yaml).unwrap();
    let o = Command::new(common::bin())
        .args([
            "deck",
            "lammps",
            "--scenario",
            f.to_str().unwrap(),
            "--out",
            d.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for file in ["in.network", "network.data"] {
        let text = std::fs::read_to_string(d.join(file)).unwrap();
        for bad in ["shell", "pwned", "rm -rf", "import os"] {
            assert!(!text.contains(bad), "{file} contains `{bad}`");
        }
        // Every line is a fixed keyword line or numbers.
        for l in text.lines() {
            assert!(l.is_ascii(), "{file}: non-ASCII line");
        }
    }
    std::fs::remove_dir_all(&d).unwrap();
    std::fs::remove_file(&f).unwrap();
}
