//! What `asphalt-dem stiffness` reports: the inputs used and every phase stiffness.

use crate::contact::{ContactError, ContactInput, ContactResult, element_stiffness};
use crate::scenario::Scenario;
use serde::Serialize;

/// Inputs and results of one two-particle stiffness evaluation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StiffnessReport {
    /// Scenario name.
    pub scenario: String,
    /// Mean diameter D, mm.
    pub diameter_mm: f64,
    /// Film thickness δ, µm.
    pub film_thickness_um: f64,
    /// Where the interface values come from.
    pub interface_provenance: String,
    /// All inputs in SI units.
    pub input: ContactInput,
    /// All phase stiffnesses, N/m.
    pub result: ContactResult,
}

/// Evaluate the scenario's connection element.
///
/// # Errors
///
/// `ContactError` when an input is outside its range (naming the key), the film fills the gap, a phase stiffness is not finite, or the eqn (22) quadrature fails.
pub fn stiffness_report(sc: &Scenario) -> Result<StiffnessReport, ContactError> {
    let input = sc.contact_input();
    Ok(StiffnessReport {
        scenario: sc.name.clone(),
        diameter_mm: sc.particle_diameter_mm(),
        film_thickness_um: sc.film_thickness_um(),
        interface_provenance: sc.interface.provenance.clone(),
        input,
        result: element_stiffness(&input)?,
    })
}

/// Text form of a report.
pub fn report_text(r: &StiffnessReport) -> String {
    use std::fmt::Write;
    let i = &r.input;
    let c = &r.result;
    let mut o = String::new();
    let _ = writeln!(o, "scenario: {}", r.scenario);
    let _ = writeln!(o, "inputs:");
    let n = crate::numfmt::fmt_num;
    let _ = writeln!(
        o,
        "  D = {} mm (Rp = {} mm), delta = {} um",
        n(r.diameter_mm),
        n(i.rp_m * 1e3),
        n(r.film_thickness_um)
    );
    let _ = writeln!(
        o,
        "  particle E = {} Pa, nu = {}; film E_f = {} Pa, nu_f = {}; interface E_b = {} Pa, nu_b = {}",
        n(i.particle.youngs_modulus_pa),
        n(i.particle.poisson_ratio),
        n(i.film.youngs_modulus_pa),
        n(i.film.poisson_ratio),
        n(i.bond.youngs_modulus_pa),
        n(i.bond.poisson_ratio)
    );
    let _ = writeln!(
        o,
        "  Lg0 = {} mm ({})",
        n(i.gap0_m * 1e3),
        r.interface_provenance
    );
    let _ = writeln!(
        o,
        "  readings: {} (interface integral: {:?})",
        i.readings.label(),
        i.readings.interface_integral
    );
    let _ = writeln!(
        o,
        "geometry: R = {} mm, Lg = {} mm",
        n(c.radius_m * 1e3),
        n(c.gap_m * 1e3)
    );
    let _ = writeln!(o, "stiffness (N/m):");
    let _ = writeln!(o, "  k12     = {:.6e}  particle (eqn 18)", c.k12);
    match c.k23 {
        Some(k) => {
            let _ = writeln!(o, "  k23     = {k:.6e}  film (eqn 19)");
        }
        None => {
            let _ = writeln!(
                o,
                "  k23     = —             no film (delta = 0): no film spring"
            );
        }
    }
    let _ = writeln!(
        o,
        "  k13     = {:.6e}  layered particle (eqn 20 / series)",
        c.k13
    );
    let _ = writeln!(o, "  k34     = {:.6e}  interface (eqn 22)", c.k34);
    let _ = writeln!(
        o,
        "  k_total = {:.6e}  (eqn 23) = {:.2e} to 3 s.f.",
        c.k_total, c.k_total
    );
    o
}
