//! The text's percentages about the two-particle stiffness (Rimša et al. 2014,
//! §4.4 and §6): "~5.7 %" for a 50 µm film, "~0.29 %" for 4 µm, and
//! "12 → 50 µm or by 24 % gives up to 56 %". Each is evaluated on the
//! canonical (Table 2-calibrated) model; tolerance: the printed decimals.

mod common;

#[test]
fn film50_percent() {
    common::check_case("text_film50_percent");
}

#[test]
fn film4_percent() {
    common::check_case("text_film4_percent");
}

#[test]
fn film12_to_50_percent() {
    common::check_case("text_film12_to_50_percent");
}
