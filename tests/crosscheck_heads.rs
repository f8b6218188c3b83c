//! Frictionless rigid heads in the engines (issue 15, item 4): a
//! 150-particle specimen (the paper's particles and element density in a
//! 50 × 30 mm cylinder, heads of its 25 mm radius, ±60° arcs, eight
//! particles seated per head) with normal contact only, loaded in six
//! increments to 0.3 mm (YADE: three, 0.01, 0.02 and 0.05 mm, before any
//! particle enters, walls one decade softer: its relaxation takes minutes
//! per increment). Ours: small strain, exact unilateral contact
//! (`marshall.head_contact: frictionless`). LAMMPS: a penalty cylinder about
//! the moving axis (exact geometry, `fix addforce` law, FIRE). YADE: one
//! frictionless facet per candidate, laid tangent to its moved cylinder at
//! the particle. Both engines start each increment from our solution there.
//!
//! ```text
//!        ╭────────╮  upper head, axis z_c − u      k_w = β k,  β = 1e2, 1e3, 1e4 (YADE 1e1 …)
//!      ●╱  network ╲●                             F∞ = Richardson on the two stiffest
//!      ●╲          ╱●                             tol_k = 2 (extrapolation_k + g u_k)
//!        ╰────────╯  lower head, fixed
//! ```
//!
//! At every increment: the extrapolated engine force within the tolerance
//! built from the two measured differences (src/crosscheck/heads.rs), and
//! the contact count on each head equal to ours at every wall stiffness.
#![allow(missing_docs, reason = "test file")]

mod common;

use asphalt_dem::crosscheck::heads::{self, heads_check, heads_rows_text, run_heads};
use asphalt_dem::scenario::Scenario;
use std::time::Duration;

fn check(engine: &str) {
    let program = if engine == "lammps" { "lmp" } else { "yade" };
    if !common::engine_available(program, engine) {
        return;
    }
    let sets: Vec<String> = heads::SPECIMEN.iter().map(|s| (*s).to_owned()).collect();
    let sc = Scenario::from_yaml("test", "", &sets).unwrap();
    let increments: &[f64] = if engine == "yade" {
        &heads::YADE_INCREMENTS_MM
    } else {
        &heads::INCREMENTS_MM
    };
    let hc = heads_check(&sc, increments, heads::STEP_MM).unwrap();
    let dir =
        std::env::temp_dir().join(format!("asphalt-dem-heads-{engine}-{}", std::process::id()));
    let c = run_heads(engine, &hc, &dir, Duration::from_secs(1800)).unwrap();
    eprintln!("{}", heads_rows_text(&c));
    assert!(c.converged, "{engine} did not converge at every increment");
    assert!(c.contacts_equal, "contact counts differ: {c:?}");
    assert!(c.drift_increments >= 2);
    // The measured small-strain difference is of the order u/R_h (element
    // and contact normals turning by angles ~ u/R_h): at most twice that at
    // every increment, else the comparison is not a small-strain one.
    let rh = hc.deck.heads.radius;
    for r in &c.rows {
        assert!(
            r.small_strain <= 2.0 * 1e-3 * r.u_mm / rh,
            "small-strain difference {} at {} mm",
            r.small_strain,
            r.u_mm
        );
    }
    assert!(c.pass, "{c:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn frictionless_heads_agree_with_lammps() {
    check("lammps");
}

#[test]
fn frictionless_heads_agree_with_yade() {
    check("yade");
}
