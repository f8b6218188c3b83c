//! Eqn (24) of Rimša et al. (2014): d̄ = Σ w_i d̄_i / Σ w_i over fractions ≥ 1 mm.
//! Hand value: sieves 1, 2, 4 mm passing 0, 50, 100 % → (50·1.5 + 50·3)/100 = 2.25 mm.
//! Canonical AC 16 curve: (8·1.5 + 10·3 + 9·4.8 + 12·6.8 + 16·9.6 + 11·13.6)/66 = 7.1212 mm.
mod common;

use approx::assert_relative_eq;
use asphalt_dem::material::Gradation;

#[test]
fn eqn24_case_verdict() {
    common::check_case("eqn24_mean_diameter");
}

#[test]
fn eqn24_hand_values() {
    let g = Gradation {
        sieves_mm: vec![1.0, 2.0, 4.0],
        passing_percent: vec![0.0, 50.0, 100.0],
        cutoff_mm: 1.0,
    };
    assert_relative_eq!(g.mean_diameter_mm(), 2.25, max_relative = 1e-15);
    assert_relative_eq!(
        Gradation::ac16_canonical().mean_diameter_mm(),
        7.121212121212121,
        max_relative = 1e-14
    );
}

#[test]
fn sieve_table_errors_name_the_entry() {
    let mut g = Gradation::ac16_canonical();
    g.passing_percent[5] = 10.0;
    assert_eq!(
        g.validate("gradation").unwrap_err().field,
        "gradation.passing_percent[5]"
    );
    let mut g = Gradation::ac16_canonical();
    g.passing_percent[10] = 101.0;
    assert_eq!(g.validate("gradation").unwrap_err().allowed, "[0, 100] %");
    let mut g = Gradation::ac16_canonical();
    g.sieves_mm[3] = 0.1;
    assert_eq!(
        g.validate("gradation").unwrap_err().field,
        "gradation.sieves_mm[3]"
    );
}
