//! Parameter sweeps of the two-particle stiffness: the data behind Fig 5
//! (k_total vs film thickness δ for three film moduli) and Fig 6 (k_total vs
//! film modulus E_f for three thicknesses).

use crate::contact::{ContactError, ContactInput, element_stiffness};
use crate::io::svg::{Chart, Series};
use serde::Serialize;

/// The files of `asphalt-dem sweep`: Fig 5 and Fig 6 as CSV and SVG.
pub const FILE_NAMES: &[&str] = &[
    "fig5_k_vs_delta.csv",
    "fig6_k_vs_ef.csv",
    "fig5_k_vs_delta.svg",
    "fig6_k_vs_ef.svg",
];

/// The sweeps put films of up to 50 µm into the gap: it must leave room.
fn room_for_films(base: &ContactInput) -> Result<(), ContactError> {
    let need = base.readings.film_gap.shrink_factor() * 50e-6;
    if base.gap0_m > need {
        Ok(())
    } else {
        Err(crate::material::RangeError::new(
            "interface.gap_mm",
            base.gap0_m * 1e3,
            format!(
                "({}, 1000] mm for the sweeps: Figs 5 and 6 put films of up to 50 um into the gap (readings.film_gap = {})",
                crate::numfmt::fmt_num(need * 1e3),
                base.readings.film_gap.name()
            ),
        )
        .into())
    }
}

/// Fig 5 curves I–III: E_f in Pa.
pub const FIG5_EF_PA: [f64; 3] = [4e6, 4e7, 4e8];
/// Fig 6 curves I–III: δ in µm.
pub const FIG6_DELTA_UM: [f64; 3] = [4.0, 12.0, 50.0];

/// One curve of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Curve {
    /// The fixed parameter's value (E_f in Pa for Fig 5, δ in µm for Fig 6).
    pub fixed: f64,
    /// (swept value, k_total in N/m).
    pub points: Vec<(f64, f64)>,
}

/// k_total of `base` with δ and E_f replaced.
///
/// # Errors
///
/// `ContactError` when an input is outside its range (naming the key), the film fills the gap, a phase stiffness is not finite, or the eqn (22) quadrature fails.
pub fn k_total(base: &ContactInput, delta_um: f64, ef_pa: f64) -> Result<f64, ContactError> {
    let mut c = *base;
    c.delta_m = delta_um * 1e-6;
    c.film.youngs_modulus_pa = ef_pa;
    Ok(element_stiffness(&c)?.k_total)
}

/// Fig 5: δ = 0, 1, …, 50 µm for each E_f of [`FIG5_EF_PA`].
///
/// # Errors
///
/// `ContactError` when an input is outside its range (naming the key), the film fills the gap, a phase stiffness is not finite, or the eqn (22) quadrature fails.
pub fn fig5(base: &ContactInput) -> Result<Vec<Curve>, ContactError> {
    room_for_films(base)?;
    FIG5_EF_PA
        .iter()
        .map(|&ef| {
            let points = (0..=50)
                .map(|i| {
                    let d = i as f64;
                    k_total(base, d, ef).map(|k| (d, k))
                })
                .collect::<Result<_, _>>()?;
            Ok(Curve { fixed: ef, points })
        })
        .collect()
}

/// Fig 6: E_f = 10^5 … 10^10 Pa (10 points a decade) for each δ of [`FIG6_DELTA_UM`].
///
/// # Errors
///
/// `ContactError` when an input is outside its range (naming the key), the film fills the gap, a phase stiffness is not finite, or the eqn (22) quadrature fails.
pub fn fig6(base: &ContactInput) -> Result<Vec<Curve>, ContactError> {
    room_for_films(base)?;
    FIG6_DELTA_UM
        .iter()
        .map(|&d| {
            let points = (0..=50)
                .map(|i| {
                    let ef = libm::pow(10.0, 5.0 + i as f64 / 10.0);
                    k_total(base, d, ef).map(|k| (ef, k))
                })
                .collect::<Result<_, _>>()?;
            Ok(Curve { fixed: d, points })
        })
        .collect()
}

/// Long-format CSV of a sweep.
pub fn to_csv(curves: &[Curve], fixed_name: &'static str, swept_name: &'static str) -> String {
    use crate::io::csv::Col;
    let header = [
        Col::count("curve"),
        Col::real(fixed_name),
        Col::real(swept_name),
        Col::real("k_total_n_per_m"),
    ];
    let rows: Vec<Vec<f64>> = curves
        .iter()
        .enumerate()
        .flat_map(|(i, c)| {
            c.points
                .iter()
                .map(move |&(x, k)| vec![(i + 1) as f64, c.fixed, x, k])
        })
        .collect();
    crate::io::csv::table(&header, &rows)
}

/// Is `base` the paper's pair (Table 2's particles, gap, interface and
/// readings), whatever its film — the sweep's own variables? Only then are
/// Table 2's points drawn on Fig 5.
pub fn paper_pair(base: &ContactInput) -> bool {
    let mut paper = crate::scenario::Scenario::canonical().contact_input();
    paper.delta_m = base.delta_m;
    paper.film.youngs_modulus_pa = base.film.youngs_modulus_pa;
    paper == *base
}

/// Chart of Fig 5's equivalent; `with_table2`: Table 2's points as markers
/// (for the paper's pair, [`paper_pair`]).
pub fn fig5_chart(curves: &[Curve], with_table2: bool) -> Chart {
    let roman = ["I", "II", "III"];
    Chart {
        title: "Fig 5: total normal element stiffness vs film thickness".into(),
        x_label: "film thickness delta (um)".into(),
        y_label: "k_total (N/m)".into(),
        log_x: false,
        series: curves
            .iter()
            .enumerate()
            .map(|(i, c)| Series {
                name: format!("{} - E_f = {:.0e} Pa", roman[i % 3], c.fixed),
                points: c.points.clone(),
            })
            .collect(),
        markers: if with_table2 {
            crate::calibrate::TABLE2.to_vec()
        } else {
            Vec::new()
        },
        marker_label: if with_table2 {
            "Table 2 (paper)".into()
        } else {
            String::new()
        },
    }
}

/// Chart of Fig 6's equivalent.
pub fn fig6_chart(curves: &[Curve]) -> Chart {
    let roman = ["I", "II", "III"];
    Chart {
        title: "Fig 6: total normal element stiffness vs film modulus".into(),
        x_label: "film modulus E_f (Pa, log scale)".into(),
        y_label: "k_total (N/m)".into(),
        log_x: true,
        series: curves
            .iter()
            .enumerate()
            .map(|(i, c)| Series {
                name: format!("{} - delta = {} um", roman[i % 3], c.fixed),
                points: c.points.clone(),
            })
            .collect(),
        markers: vec![],
        marker_label: String::new(),
    }
}
