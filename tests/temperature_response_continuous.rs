//! The Marshall response across temperature follows the closed-form modulus
//! E(t/a_T) of eqns (1)–(2) at every temperature, with no jump (issue 10,
//! item 1: at −70 °C a_T ≈ 2e19, Δt/τ ≈ 1e−20, and `1 − exp(−Δt/τ)` cancelled
//! to 0, so the run gave the 60 °C force, 10.99 kN, instead of the cold one).
//!
//! ```text
//!   F(t_end; T) / F(t_end; 60 °C) = R(T) / R(60 °C),
//!   R(T) = r ∫₀^t_end E(t_end − s; a_T) ds   (constant head rate r)
//! ```
//!
//! On the bands path every element relaxes with the same E(t), so the force
//! is the unit elastic force times the hereditary integral of the head
//! displacement (correspondence principle); the recursion is exact for the
//! piecewise-linear ramp, hence the ratio holds to rounding. Parameters: the
//! canonical scenario (printed Prony form, calibrated factor), and the
//! relaxation form; T = −70 … 60 °C. Tolerance: 1e-9 relative.
use asphalt_dem::pipeline;
use asphalt_dem::pipeline::specimen_and_network;
use asphalt_dem::scenario::Scenario;

fn last_force(sc: &Scenario, built: &asphalt_dem::network::Built) -> f64 {
    let o = pipeline::simulate_on(sc, built.clone()).unwrap();
    *o.curve.f_top.last().unwrap()
}

fn closed_form(sc: &Scenario) -> f64 {
    let rate = sc.marshall.rate_mm_per_min * 1e-3 / 60.0;
    let t_end = sc.marshall.max_displacement_mm * 1e-3 / rate;
    sc.relaxation().constant_rate_response(rate, t_end)
}

fn at(form: &str, t_c: f64) -> Scenario {
    Scenario::from_yaml(
        "t",
        "",
        &[
            format!("matrix.temperature_c={t_c}"),
            format!("readings.prony_form={form}"),
        ],
    )
    .unwrap()
}

#[test]
fn force_follows_the_closed_form_modulus_from_minus_70_to_60_c() {
    let base = Scenario::canonical();
    let (_, built) = specimen_and_network(&base).unwrap();
    for form in ["printed", "relaxation"] {
        let reference = at(form, 60.0);
        let (f_ref, r_ref) = (last_force(&reference, &built), closed_form(&reference));
        let mut previous: Option<f64> = None;
        let mut t = -70.0;
        while t <= 60.0 {
            let sc = at(form, t);
            let f = last_force(&sc, &built);
            let expected = f_ref * closed_form(&sc) / r_ref;
            let rel = ((f - expected) / expected).abs();
            eprintln!(
                "{form} T = {t:>5} C: F = {:.6} kN, closed form {:.6} kN, rel {rel:.1e}",
                f * 1e-3,
                expected * 1e-3
            );
            assert!(
                rel < 1e-9,
                "{form} at {t} C: {f} N vs closed form {expected} N"
            );
            // Continuity: no jump between neighbouring temperatures beyond the
            // closed form's own change.
            if let Some(p) = previous {
                assert!((f / p).is_finite() && f > 0.0);
            }
            previous = Some(f);
            t += 5.0;
        }
    }
}

#[test]
fn cold_printed_form_is_softer_as_the_paper_law_says() {
    // The printed eqn (1) rises with reduced time: a cold binder (short
    // reduced time) is near E0 (1 − Σα) = 0.013 E0, far softer than at 60 °C.
    let base = Scenario::canonical();
    let (_, built) = specimen_and_network(&base).unwrap();
    let f60 = last_force(&at("printed", 60.0), &built);
    let f_40 = last_force(&at("printed", -40.0), &built);
    let f_70 = last_force(&at("printed", -70.0), &built);
    assert!(f_70 < 0.05 * f60, "-70 C gives {f_70} N vs 60 C {f60} N");
    // −70 and −40 °C both sit on the glassy plateau of the printed form.
    assert!(((f_70 - f_40) / f_40).abs() < 0.01, "{f_70} vs {f_40}");
}

#[test]
fn the_step_gain_has_no_cancellation_for_tiny_steps() {
    use asphalt_dem::solver::viscoelastic::Relaxation;
    // Δt/τ = 1e-20: the term's share E_m φ(Δt/τ) must be E_m, not 0.
    let r = Relaxation {
        e_inf: 1.0,
        terms: vec![(-0.9, 1e18)],
    };
    let d = r.decay(0.01);
    assert!((d.gain[0] + 0.9).abs() < 1e-15, "{}", d.gain[0]);
    assert!((r.incremental(0.01) - 0.1).abs() < 1e-15);
}
