//! Trends of Figs 5 and 6 of Rimša et al. (2014): k_total rises with the film
//! thickness for every film modulus (Fig 5), and saturates in the film modulus
//! beyond ~100 E_b (Fig 6, §4.4). Conditions stated in the case files.

mod common;

#[test]
fn fig5_monotone() {
    common::check_case("fig5_monotone_in_delta");
}

#[test]
fn fig6_saturation() {
    common::check_case("fig6_saturation_in_ef");
}
