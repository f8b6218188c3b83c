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

/// The golden comparison forgives last-bit noise and nothing else.
#[test]
fn golden_comparison_forgives_noise_only() {
    let golden = common::golden_json("table4_marshall_force");
    let f = golden["computed"][0]["computed"].as_f64().unwrap();
    let with = |x: serde_json::Value| {
        let mut v = golden.clone();
        v["computed"][0]["computed"] = x;
        v
    };
    // The measured Nehalem value: 8.1e-16 relative.
    let w = common::compare_json(&golden, &with(10.989999552700276.into())).unwrap();
    assert!(w.rel > 0.0 && w.rel < 1e-15 && w.at == "$.computed[0].computed");
    assert!(common::compare_json(&golden, &with((f * (1.0 + 1e-10)).into())).is_err());
    let mut v = golden.clone();
    v["computed"][0]["pass"] = false.into();
    assert!(common::compare_json(&golden, &v).is_err());
    let mut v = golden.clone();
    v["computed"][0]["unit"] = "N".into();
    assert!(common::compare_json(&golden, &v).is_err());
    let mut v = golden.clone();
    v["computed"].as_array_mut().unwrap().pop();
    assert!(common::compare_json(&golden, &v).is_err());
}
