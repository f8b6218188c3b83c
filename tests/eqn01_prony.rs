//! Eqn (1) of Rimša et al. (2014), both forms, against hand values computed
//! independently (Python, double precision) from Table 1:
//! E0 = 46 MPa, α = 0.905 / 0.082, t = 0.113 / 2.960 s.

use approx::assert_relative_eq;
use asphalt_dem::material::{Prony, PronyForm};

const HAND: [(f64, f64, f64); 5] = [
    // t (s), printed form (Pa), relaxation form (Pa)
    (0.0, 598000.0000000006, 46000000.0),
    (0.113, 27054463.535388544, 19543536.464611456),
    (1.0, 43303419.47105707, 3294580.528942922),
    (2.96, 44612358.747726254, 1985641.252273741),
    (10.0, 45871364.57179152, 726635.4282084786),
];

#[test]
fn printed_form_matches_hand_values_and_rises() {
    let p = Prony::table1();
    for (t, printed, _) in HAND {
        assert_relative_eq!(
            p.modulus(PronyForm::Printed, t),
            printed,
            max_relative = 1e-13
        );
    }
    assert!(p.modulus_printed(1.0) > p.modulus_printed(0.0));
    assert_relative_eq!(p.modulus_printed(1e6), 46e6, max_relative = 1e-15);
}

#[test]
fn relaxation_form_matches_hand_values_and_falls() {
    let p = Prony::table1();
    for (t, _, relax) in HAND {
        assert_relative_eq!(
            p.modulus(PronyForm::Relaxation, t),
            relax,
            max_relative = 1e-13
        );
    }
    assert!(p.modulus_relaxation(1.0) < p.modulus_relaxation(0.0));
    // E(∞) = E0 (1 − Σα) = 46e6 × 0.013 = 598 kPa.
    assert_relative_eq!(
        p.modulus_long_time(PronyForm::Relaxation),
        598000.0,
        max_relative = 1e-12
    );
}

#[test]
fn the_two_forms_mirror_each_other() {
    // printed(t) + relaxation(t) = E0 (2 − Σα) for every t.
    let p = Prony::table1();
    for t in [0.0, 0.05, 0.5, 5.0, 50.0] {
        assert_relative_eq!(
            p.modulus_printed(t) + p.modulus_relaxation(t),
            46e6 * (2.0 - 0.987),
            max_relative = 1e-14
        );
    }
}

#[test]
fn bad_prony_is_rejected_with_the_key() {
    let mut p = Prony::table1();
    p.terms[1].alpha = 0.2; // Σα = 1.105
    let e = p.validate("matrix.binder").unwrap_err();
    assert!(e.field.contains("alpha"), "{e}");
    let mut p = Prony::table1();
    p.terms[0].tau_s = 0.0;
    assert_eq!(
        p.validate("matrix.binder").unwrap_err().field,
        "matrix.binder.terms[0].tau_s"
    );
}
