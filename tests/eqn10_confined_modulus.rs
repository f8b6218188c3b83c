//! Eqn (10) of Rimša et al. (2014): Ẽ = E/(1 − ν²).
//! Hand values: granite 3e10/(1 − 0.0625) = 3.2e10 Pa; bitumen ν = 0.46: 4e7/0.7884.
use approx::assert_relative_eq;
use asphalt_dem::material::Elastic;

#[test]
fn confined_modulus_hand_values() {
    assert_relative_eq!(
        Elastic::granite().confined_modulus(),
        3.2e10,
        max_relative = 1e-15
    );
    let b = Elastic::new("film", 4e7, 0.46).unwrap();
    assert_relative_eq!(
        b.confined_modulus(),
        50735667.17402334,
        max_relative = 1e-14
    );
}

#[test]
fn confined_modulus_ranges() {
    for nu in [0.5, 0.6, -1.0, -2.0, f64::NAN] {
        let e = Elastic::new("particle", 3e10, nu).unwrap_err();
        assert_eq!(e.field, "particle.poisson_ratio");
        assert_eq!(e.allowed, "(-1, 0.5)");
    }
    for e in [0.0, -1.0, f64::INFINITY] {
        assert_eq!(
            Elastic::new("film", e, 0.3).unwrap_err().field,
            "film.youngs_modulus_pa"
        );
    }
}
