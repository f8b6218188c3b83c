//! Eqn (3) of Rimša et al. (2014): δ = B·D^m, B = 11, m = 0.84 (granite).
//! Hand values: δ(1 mm) = 11 µm; δ(7.1 mm) = 11·7.1^0.84 = 57.0755 µm (Python).
use approx::assert_relative_eq;
use asphalt_dem::material::FilmLaw;

#[test]
fn film_law_hand_values() {
    let f = FilmLaw::default();
    assert_relative_eq!(f.thickness_um(1.0), 11.0, max_relative = 1e-15);
    assert_relative_eq!(
        f.thickness_um(7.1),
        57.075496496569585,
        max_relative = 1e-13
    );
}
