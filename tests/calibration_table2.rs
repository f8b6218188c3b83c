//! Calibration of the two inputs Table 2 of Rimša et al. (2014) leaves
//! unstated: the gap Lg0 between bare particles and the interface modulus Eb.
//!
//! Requirements:
//! * the calibration run from scratch gives the values stored in the canonical
//!   scenario (to their 7 printed significant figures) — the scenario carries
//!   no number typed in by hand;
//! * the fit lies inside the feasible set (all four values round to Table 2);
//! * Lg0 = 2h (eqn 25, h = 0.3232 mm) is inside the feasible Lg0 range under
//!   the canonical readings — a prediction, since h comes from eqn (25);
//! * the reading matrix: no reading with a fixed gap can reproduce Table 2.
use asphalt_dem::calibrate::{self, TABLE2};
use asphalt_dem::contact::{FilmGap, FilmRadius, Readings};
use asphalt_dem::scenario::Scenario;
use asphalt_dem::sweep::k_total;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn canonical_interface_values_are_the_calibration() {
    let sc = Scenario::canonical();
    let c = calibrate::table2(&sc.contact_input()).unwrap();
    eprintln!(
        "fit: Lg0 = {} m, Eb = {} Pa, residuals {:?}",
        c.gap0_m, c.eb_pa, c.residuals
    );
    assert!(
        rel(sc.interface.gap_mm * 1e-3, c.gap0_m) < 5e-7,
        "{} vs {}",
        sc.interface.gap_mm,
        c.gap0_m * 1e3
    );
    assert!(
        rel(sc.interface.youngs_modulus_pa, c.eb_pa) < 5e-7,
        "{} vs {}",
        sc.interface.youngs_modulus_pa,
        c.eb_pa
    );
    assert!(sc.interface.provenance.contains("calibrated to Table 2"));
    assert!(c.fit_reproduces);
    let f = c.feasible.expect("feasible set");
    assert_eq!(f.pieces, 1);
    assert!(f.gap0_min_m < c.gap0_m && c.gap0_m < f.gap0_max_m);
    assert!(f.eb_min_pa < c.eb_pa && c.eb_pa < f.eb_max_pa);
    // Every feasible edge really is feasible, and just outside is not.
    let t = sc.contact_input();
    assert!(
        calibrate::window_at(&t, f.gap0_min_m * (1.0 + 1e-9))
            .unwrap()
            .is_some()
    );
    assert!(
        calibrate::window_at(&t, f.gap0_min_m * (1.0 - 1e-6))
            .unwrap()
            .is_none()
    );
    assert!(
        calibrate::window_at(&t, f.gap0_max_m * (1.0 + 1e-6))
            .unwrap()
            .is_none()
    );
}

#[test]
fn two_h_is_inside_the_feasible_range() {
    let sc = Scenario::canonical();
    let h = sc.matrix_thickness_mm() * 1e-3;
    let fit = calibrate::table2_fixed_gap(&sc.contact_input(), 2.0 * h).unwrap();
    eprintln!(
        "at Lg0 = 2h = {} m: Eb = {} Pa, window {:?}",
        2.0 * h,
        fit.eb_pa,
        fit.eb_window_pa
    );
    assert!(fit.reproduces);
    let mut t = sc.contact_input();
    t.gap0_m = 2.0 * h;
    t.bond.youngs_modulus_pa = fit.eb_pa;
    for (d, p) in TABLE2 {
        assert!(calibrate::rounds_to_table2(k_total(&t, d, 4e7).unwrap(), p));
    }
}

#[test]
fn fixed_gap_readings_cannot_reproduce_table2() {
    let sc = Scenario::canonical();
    let all = calibrate::all_readings(&sc.contact_input()).unwrap();
    assert_eq!(all.len(), 72);
    let feasible: Vec<&calibrate::Calibration> =
        all.iter().filter(|c| c.feasible.is_some()).collect();
    eprintln!("{} of 72 readings reproduce Table 2", feasible.len());
    assert_eq!(feasible.len(), 48);
    for c in &all {
        let fixed = c.readings.ends_with("/fixed");
        assert_eq!(c.feasible.is_none(), fixed, "{}", c.readings);
    }
}

#[test]
fn with_a_fixed_gap_the_film_effect_is_too_small_or_negative() {
    let sc = Scenario::canonical();
    let mut t = sc.contact_input();
    t.readings = Readings {
        film_gap: FilmGap::Fixed,
        ..t.readings
    };
    let rise = k_total(&t, 50.0, 4e7).unwrap() / k_total(&t, 0.0, 4e7).unwrap() - 1.0;
    t.readings.film_radius = FilmRadius::Neglected;
    let fall = k_total(&t, 50.0, 4e7).unwrap() / k_total(&t, 0.0, 4e7).unwrap() - 1.0;
    eprintln!("fixed gap: R = Rp + delta: {rise:+e}; R = Rp: {fall:+e}");
    assert!(rise > 0.0 && rise < 7.59 / 7.15 - 1.0 - 0.01);
    assert!(fall < 0.0);
}
