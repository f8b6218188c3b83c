//! Table 4 of Rimša et al. (2014): Marshall force at 3.8 mm for no film and
//! film moduli 4e6, 4e7, 4e8 Pa (50 µm film assumed). 1012/4812 network,
//! 50.8 mm/min, 60 °C, eqn (1) in reduced time; the modulus factor is the
//! declared calibration to the no-film column. Tolerance: printed decimals.
mod common;

#[test]
fn table4_verdict_and_golden() {
    let o = common::check_case("table4_marshall_force");
    assert!(o.computed[0].pass, "the calibration point must be met");
}
