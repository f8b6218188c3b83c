//! The text's Marshall-level claims (Rimša et al. 2014, §6 and Conclusions):
//! "~0.29 %" (4 µm), "6.5 %" (50 µm), "~13 %" and F_DE = 10.9 kN, and the
//! Fig 12 comparisons with the physical curve ("~9 % at 0.8 s", "0.9 %").
mod common;

#[test]
fn marshall_percentages() {
    common::check_case("text_marshall_percentages");
}

#[test]
fn fig12_physical_curve_claims() {
    common::check_case("fig12_physical_curve");
}
