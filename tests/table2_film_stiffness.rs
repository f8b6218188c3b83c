//! Table 2 of Rimša et al. (2014): total normal stiffness of two particles of
//! average size for film thickness δ = 0, 4, 12, 50 µm.
//!
//! ```text
//!   (particle+film) ── interface gap Lg ── (film+particle)     k_total⁻¹ = 2/k13 + 1/k34
//! ```
//!
//! Parameters: D = 7.1 mm, granite E = 30 GPa, ν = 0.25; E_f = 4e7 Pa (assumed),
//! ν_f = ν_b = 0.46; Lg0 and E_b calibrated to the table (declared calibration).
//! Tolerance: each value rounds to the printed three significant figures.

mod common;

use asphalt_dem::calibrate::{TABLE2, rounds_to_table2};
use asphalt_dem::scenario::Scenario;
use asphalt_dem::sweep::k_total;

#[test]
fn table2_verdict_and_golden() {
    let out = common::check_case("table2_film_stiffness");
    assert_eq!(out.computed.len(), 4);
}

#[test]
fn table2_each_row_rounds_to_print() {
    let sc = Scenario::canonical();
    let base = sc.contact_input();
    for (d, p) in TABLE2 {
        let k = k_total(&base, d, 4e7).unwrap();
        assert!(
            rounds_to_table2(k, p),
            "delta = {d} um: k = {k} N/m does not round to {p}"
        );
    }
}

#[test]
fn table2_with_quadrature_agrees_with_closed_form() {
    use asphalt_dem::contact::InterfaceIntegral;
    let sc = Scenario::canonical();
    let mut q = sc.contact_input();
    q.readings.interface_integral = InterfaceIntegral::Quadrature;
    let c = sc.contact_input();
    for (d, _) in TABLE2 {
        let (a, b) = (k_total(&q, d, 4e7).unwrap(), k_total(&c, d, 4e7).unwrap());
        assert!(((a - b) / b).abs() <= 1e-12, "delta = {d}: {a} vs {b}");
    }
}
