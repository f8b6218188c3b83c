//! The committed verification report (docs/verification/) is what
//! `asphalt-dem report` produces now, byte for byte: the document never goes
//! stale. Regenerate with `cargo run --release -- report`.
mod common;

#[test]
fn committed_report_equals_regenerated() {
    let files = asphalt_dem::report::build(&common::root().join("verification")).unwrap();
    let dir = common::root().join("docs").join("verification");
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        asphalt_dem::report::FILE_NAMES,
        "report::FILE_NAMES (checked by `report`'s preflight) must list build()'s files"
    );
    for (name, bytes) in &files {
        let committed = std::fs::read(dir.join(name)).unwrap_or_else(|_| {
            panic!("docs/verification/{name} missing: run `cargo run --release -- report`")
        });
        assert!(
            committed == *bytes,
            "docs/verification/{name} is stale: run `cargo run --release -- report` and commit"
        );
    }
    let report = String::from_utf8(files[0].1.clone()).unwrap();
    // Every verdict names its test, and every case appears.
    for c in asphalt_dem::verification::load_all(&common::root().join("verification")).unwrap() {
        assert!(
            report.contains(&c.id) && report.contains(&c.test),
            "{}",
            c.id
        );
    }
    assert!(report.contains("tests/crosscheck_lammps.rs") && report.contains("docs/crosscheck.md"));
}
