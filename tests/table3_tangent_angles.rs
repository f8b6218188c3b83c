//! Table 3 of Rimša et al. (2014): stage-II tangential angles α = atan(slope
//! in kN/mm) of the no-film model, the 50 µm model and the physical test.
mod common;

#[test]
fn table3_verdict_and_golden() {
    common::check_case("table3_tangent_angles");
}
