//! Brittle failure in the engines (issue 14, item 7; an extension beyond
//! the paper): the same network of brittle bars, loaded past its peak by
//! the upper head in LAMMPS (`fix bond/break`, one per bond type), YADE
//! (`CohFrictPhys`, fragile normal cohesion) and our event-by-event solve.
//!
//! ```text
//!   held ████████████████  upper layer / band, moved down by u_k
//!        ●──●──●──●──●     bars: k_n, L, strength f_t (Weibull scatter)
//!        ●──●──●──●──●     broken when the tension reaches f_t
//!   held ████████████████  lower layer / band
//! ```
//!
//! Cases: an FCC lattice (2 × 2 × 2 cells, 63 nodes, 240 bars, k = 7e4
//! N/m, strengths Weibull m = 4, pulled: the lower layer driven down) and a few-hundred-particle specimen of the
//! scenario's model (its own network and Table 2 stiffness, strengths
//! σ_t A_e w_e with Weibull m = 4 from the specimen seed). Required: the
//! same first 10 broken elements in the same order, no tie among them,
//! and the peak force (and every force while the broken counts agree)
//! within 2 u_p/L̄, the geometric difference between the engines' exact
//! bars and our small-strain ones (`crosscheck::failure::tolerance`;
//! `src/crosscheck/failure.rs` states why each engine is quasi-static).
#![allow(missing_docs, reason = "test file")]

mod common;

use asphalt_dem::crosscheck::failure::{
    FailureCheck, Schedule, compare_failure, failure_check, failure_text, run_lammps_failure,
    run_yade_failure, specimen_check, tolerance,
};
use asphalt_dem::crosscheck::fcc_case;
use asphalt_dem::failure::{Events, scatter};
use asphalt_dem::scenario::Scenario;
use asphalt_dem::solver::SolverConfig;
use std::time::Duration;

fn dir(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("asphalt-dem-failure-{name}-{}", std::process::id()))
}

fn lattice() -> FailureCheck {
    // Pulled: the lower layer is the driven head (it moves down), the
    // upper one held, so the vertical bars are in tension and the lattice
    // has a peak (under compression only its lateral ties would break and
    // the force rise for ever).
    let mut case = fcc_case(2, 10e-3, 7e4, 0.0);
    std::mem::swap(&mut case.top, &mut case.bottom);
    let n = case.network.elements.len();
    let s = scatter(n, 4.0, 2014);
    failure_check(
        "fcc lattice 2x2x2",
        case,
        &s,
        Events::MostCritical,
        SolverConfig::default(),
        Schedule::default(),
    )
    .unwrap()
}

fn specimen() -> FailureCheck {
    let sets = common::small_failure_sets(&["failure.strength_weibull_modulus=4"]);
    let sc = Scenario::from_yaml("test", "", &sets).unwrap();
    specimen_check(&sc, Schedule::default()).unwrap()
}

fn check(engine: &str, fc: &FailureCheck) {
    eprintln!(
        "ours {}: {} events to increment {}, first {:?}, {:.2} s",
        fc.name,
        fc.events.len(),
        fc.increments.len(),
        fc.events.iter().take(10).collect::<Vec<_>>(),
        fc.seconds
    );
    let d = dir(&format!("{engine}-{}", fc.name.replace(' ', "-")));
    let e = if engine == "lammps" {
        run_lammps_failure(fc, &d, Duration::from_secs(900)).unwrap()
    } else {
        run_yade_failure(fc, &d, Duration::from_secs(1800)).unwrap()
    };
    let c = compare_failure(engine, fc, &e, tolerance(fc));
    eprint!("{}", failure_text(&c));
    assert!(c.pass, "{}", failure_text(&c));
    // Quasi-static: the engines' first ten are ours in order, none tied.
    assert_eq!(c.ties, 0);
}

#[test]
fn lattice_lammps() {
    if common::engine_available("lmp", "lammps") {
        check("lammps", &lattice());
    }
}

#[test]
fn lattice_yade() {
    if common::engine_available("yade", "yade") {
        check("yade", &lattice());
    }
}

#[test]
fn specimen_lammps() {
    if common::engine_available("lmp", "lammps") {
        check("lammps", &specimen());
    }
}

#[test]
fn specimen_yade() {
    if common::engine_available("yade", "yade") {
        check("yade", &specimen());
    }
}

/// The same specimen with the default bands, where a cascade follows the
/// first breaks (docs/crosscheck.md, "With the default bands the cascade
/// rule decides"): LAMMPS's `fix bond/break` removes every bond past its
/// limit at an equilibrium at once, which is `failure.events: all_over`;
/// with that rule the codes agree as above (measured: peak 1.56e-5 apart,
/// where `most_critical` parts from LAMMPS by 6.3e-2 and agrees with YADE).
#[test]
fn specimen_default_bands_lammps_all_over() {
    if common::engine_available("lmp", "lammps") {
        let sets: Vec<String> = common::small_failure_sets(&[
            "failure.strength_weibull_modulus=4",
            "failure.events=all_over",
        ])
        .into_iter()
        .filter(|s| !s.starts_with("marshall.band_mm"))
        .collect();
        // Its own name: the engine's work folder is named after it, and
        // `specimen_lammps` may run at the same time.
        let sc = Scenario::from_yaml("test-default-bands", "", &sets).unwrap();
        check("lammps", &specimen_check(&sc, Schedule::default()).unwrap());
    }
}

#[test]
fn the_specimen_check_refuses_rigid_heads() {
    // The engines' decks drive the bands' nodes: a scenario with rigid
    // heads is refused by name, not run on bands without a word.
    for boundary in ["rigid_heads", "strips"] {
        let set = format!("marshall.boundary={boundary}");
        let sets = common::small_failure_sets(&[&set]);
        let sc = Scenario::from_yaml("test", "", &sets).unwrap();
        let e = specimen_check(&sc, Schedule::default()).unwrap_err();
        assert!(e.is_input(), "{e}");
        let text = e.to_string();
        assert!(
            text.contains("marshall.boundary") && text.contains(boundary),
            "{e}"
        );
    }
}
