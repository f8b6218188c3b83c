//! Summary values of a Marshall curve (§5.1, Fig 8, Fig 13, Tables 3 and 4).

use super::run::Curve;
use serde::Serialize;

/// What `summary.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Force at 3.8 mm, kN (Table 4; linear interpolation between steps);
    /// `null` when the curve ends before 3.8 mm.
    pub force_at_3_8mm_kn: Option<f64>,
    /// Least-squares slope of F(u) over the stage-II window, kN/mm.
    pub stage2_slope_kn_per_mm: f64,
    /// The window, mm.
    pub stage2_window_mm: [f64; 2],
    /// Tangential angle α = atan(slope in kN/mm), degrees (Table 3).
    pub tangent_angle_deg: f64,
    /// Secant stiffness F(3.8)/3.8, kN/mm (`null` with F(3.8 mm)).
    pub secant_kn_per_mm: Option<f64>,
    /// Peak force (Marshall stability), kN, where the curve has an interior maximum.
    pub peak_force_kn: Option<f64>,
    /// Displacement at the peak (flow), mm.
    pub flow_mm: Option<f64>,
    /// Largest |F_top − F_bottom| / F_top over the curve (equilibrium check).
    pub head_force_mismatch: f64,
    /// Steps.
    pub steps: usize,
    /// Nodes on the (upper, lower) head at the end of the curve.
    pub head_contacts: [usize; 2],
    /// The linear solves of the run: solver kind, unknowns, iterations and
    /// final relative residual (iterative), setups.
    pub solver: crate::solver::SolveStats,
    /// With `failure` on (an extension): stability, flow, quotient and the damage.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<FailureSummary>,
    /// The indirect tensile test's result (`its` command only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub its: Option<crate::its::ItsSummary>,
    /// The test as run (filled by `crate::pipeline`, which knows the scenario):
    /// what a lab report states beside stability and flow.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub conditions: Option<Conditions>,
}

/// The conditions of a virtual test, as run (for the its command: the its
/// section's strips, rate and temperature).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Conditions {
    /// The matrix temperature, °C (`matrix.temperature_c`; `its.temperature_c` for the ITS).
    pub temperature_c: f64,
    /// Head (strip) displacement rate, mm/min.
    pub rate_mm_per_min: f64,
    /// Specimen diameter and height, mm.
    pub specimen_mm: [f64; 2],
    /// `specimen.seed`: the random specimen the numbers are of (another seed
    /// packs another specimen; `--seeds N` gives the spread between them).
    pub seed: u64,
    /// Particles (nodes of the network).
    pub particles: usize,
    /// Connection elements.
    pub elements: usize,
    /// How the specimen is loaded (`marshall.boundary`).
    pub boundary: super::Boundary,
    /// The matrix modulus source (`marshall.modulus`).
    pub modulus: super::ModulusSource,
    /// `marshall.steps`: equal load steps to `marshall.max_displacement_mm`.
    pub steps: usize,
    /// `marshall.max_displacement_mm`.
    pub max_displacement_mm: f64,
    /// `failure.law`.
    pub failure_law: crate::failure::Law,
    /// A graded specimen's mix as packed (`specimen.packing: polydisperse`
    /// or `file`; absent for the paper's mean-size packing).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mix: Option<MixAsPacked>,
}

/// A graded specimen's mix as packed: how far the particles are from the
/// gradation, how full the mould is, the volumetrics of the `mix` section
/// (the specimen command's sieve.csv and specimen.json hold the whole analysis).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MixAsPacked {
    /// `specimen.packing`.
    pub packing: crate::specimen::Packing,
    /// Largest difference between generated and target passing over the
    /// sieves above the smallest size drawn, percentage points.
    pub sieve_worst_difference_points: f64,
    /// The sieves compared.
    pub sieves: usize,
    /// Volume fraction of the mould filled by particles (the parts inside it).
    pub mould_filled_fraction: f64,
    /// Voids in the mineral aggregate, % (`mix` section; null without it).
    pub vma_percent: Option<f64>,
    /// Voids filled with binder, % (`mix` section; null without it).
    pub vfb_percent: Option<f64>,
}

/// Stage III of a run with failure (EN 12697-34, ASTM D6927 quantities).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailureSummary {
    /// The peak, kN: the largest force on the curve, or, where the force
    /// fell below `failure.stop_fraction` of its running maximum and later
    /// rose above it again, the largest force before that first drop (the
    /// bonded specimen's peak; the later rise, carried by loose particles on
    /// stone contacts or heads, is `max_after_drop_kn`). See [`peak_of`].
    pub peak_force_kn: f64,
    /// Stability: the peak times the height correlation ratio, kN.
    pub stability_kn: f64,
    /// The stability correlation ratio for the specimen height (Asphalt
    /// Institute MS-2 Table 5.1, after ASTM D1559; 1.00 at 63.5 mm), linear
    /// between its rows; `null` outside 25.4–76.2 mm or for a diameter other
    /// than the table's 101.6 mm (± 1 mm) (the peak is then not corrected).
    pub height_correlation_ratio: Option<f64>,
    /// Flow: head displacement at the peak force, mm.
    pub flow_mm: f64,
    /// How flow is defined here.
    pub flow_definition: &'static str,
    /// Marshall quotient stability / flow, kN/mm.
    pub quotient_kn_per_mm: f64,
    /// Force at the end of the curve over the peak.
    pub end_over_peak: f64,
    /// Whether the force fell below `failure.stop_fraction` of the peak after
    /// it; false: the curve ended first (at `failure.max_displacement_mm`, or
    /// at a step whose contact set did not settle: `end_reason`) and the
    /// "peak" is only the largest force seen (a lower bound).
    pub post_peak_drop: bool,
    /// Head displacement at the end of the curve, mm.
    pub end_displacement_mm: f64,
    /// Why the curve ended: the post-peak drop, the displacement limit, or
    /// a step that could not settle (the specimen has come apart).
    pub end_reason: String,
    /// Where the largest force of the whole curve came after its first drop
    /// below `failure.stop_fraction` of the peak (so it is not the peak):
    /// that force, kN, and its head displacement, mm; else `null`.
    pub max_after_drop_kn: Option<f64>,
    /// The head displacement of `max_after_drop_kn`, mm.
    pub max_after_drop_mm: Option<f64>,
    /// Elements broken (last tooth passed) at the end.
    pub broken_elements: u32,
    /// Elements with ω > 0 at the end.
    pub damaged_elements: u32,
    /// Elements broken at the peak.
    pub broken_at_peak: u32,
    /// Elements broken over time: `[t_s, displacement_mm, broken]` at each
    /// frame of the damage series (damage_frames.csv: evenly spaced in
    /// steps, the end of the peak's step, the end of the curve); curve.csv
    /// has the count at every curve point.
    pub broken_over_time: Vec<(f64, f64, u32)>,
    /// Events (one element advanced one tooth each).
    pub events: usize,
    /// The first (up to) 10 elements to break, in order.
    pub first_broken: Vec<u32>,
    /// Active stone-on-stone contacts at the end and at most along the curve.
    pub stone_contacts: [u32; 2],
    /// Largest overlap of a stone-contact candidate over the curve, mm (0
    /// without stone contacts).
    pub max_stone_overlap_mm: f64,
    /// Largest overlap of two particles at the end of the curve, mm (the
    /// small-strain gap g₀ − s + n·(u_j − u_i) < 0 on the small-strain paths,
    /// the current positions' |x_j − x_i| − R_i − R_j − s < 0 on the
    /// co-rotational one): with stone contacts of the order
    /// of force / k_s; without them particles pass through each other once
    /// their bonds have failed, and this says by how much.
    pub overlap_at_end_mm: f64,
    /// External work ∫ F du along the path, J: the curve's trapezoids, to
    /// each step's state before its events where they are found at the
    /// steps' ends, and with rigid heads before the ties' snaps
    /// ([`crate::failure::Trace::late_work`]).
    pub external_work_j: f64,
    /// Elastic energy at the end, J, of the elements and the engaged stone
    /// contacts (rate-independent elements with bands, strips or rigid heads
    /// on the small-strain path, or with bands co-rotational, with or without
    /// stone contacts; time-dependent elements of positive Prony arms with
    /// bands or strips and without stone contacts; else `null`).
    pub stored_j: Option<f64>,
    /// Energy released by the events and, with rigid heads, by the ties'
    /// snaps, J (same condition).
    pub dissipated_j: Option<f64>,
    /// Energy the matrix's dashpots dissipated, J (time-dependent elements
    /// of positive Prony moduli — `readings.prony_form: relaxation` —,
    /// hereditary, with bands and without stone contacts, small strain or
    /// co-rotational; else `null`).
    pub viscous_j: Option<f64>,
    /// |W − stored − dissipated − viscous| / W (where they are formed).
    pub energy_balance: Option<f64>,
    /// Σ G_f A_e over the broken elements, J (`linear_softening`): what the
    /// saw-tooth law alone dissipates in them.
    pub fracture_energy_of_broken_j: Option<f64>,
}

/// ASTM D1559 / MS-2 Table 5.1 stability correlation ratios: (approximate
/// specimen thickness mm, ratio), 101.6 mm diameter.
const CORRELATION: [(f64, f64); 33] = [
    (25.4, 5.56),
    (27.0, 5.00),
    (28.6, 4.55),
    (30.2, 4.17),
    (31.8, 3.85),
    (33.3, 3.57),
    (34.9, 3.33),
    (36.5, 3.03),
    (38.1, 2.78),
    (39.7, 2.50),
    (41.3, 2.27),
    (42.9, 2.08),
    (44.4, 1.92),
    (46.0, 1.79),
    (47.6, 1.67),
    (49.2, 1.56),
    (50.8, 1.47),
    (52.4, 1.39),
    (54.0, 1.32),
    (55.6, 1.25),
    (57.2, 1.19),
    (58.7, 1.14),
    (60.3, 1.09),
    (61.9, 1.04),
    (63.5, 1.00),
    (65.1, 0.96),
    (66.7, 0.93),
    (68.3, 0.89),
    (69.8, 0.86),
    (71.4, 0.83),
    (73.0, 0.81),
    (74.6, 0.78),
    (76.2, 0.76),
];

/// The stability correlation ratio at height `h_mm` (linear between rows;
/// `None` outside the table).
pub fn correlation_ratio(h_mm: f64) -> Option<f64> {
    CORRELATION.windows(2).find_map(|w| {
        let ((h0, r0), (h1, r1)) = (w[0], w[1]);
        (h_mm >= h0 && h_mm <= h1).then(|| r0 + (h_mm - h0) / (h1 - h0) * (r1 - r0))
    })
}

/// External work ∫ F du along the curve (trapezoids; exact between events,
/// where the response is linear), J.
pub fn external_work(c: &Curve) -> f64 {
    (1..c.u.len())
        .map(|k| 0.5 * (c.f_top[k] + c.f_top[k - 1]) * (c.u[k] - c.u[k - 1]))
        .sum()
}

/// The peak of a failure curve `f` (N), with `broken` elements at each
/// point: (its index, its force, and the index of the largest force after
/// the first drop where that is larger).
///
/// The peak is the largest force, unless the force first fell below
/// `stop_fraction` × its running maximum with elements broken (the
/// post-peak drop that ends a curve past `marshall.max_displacement_mm`;
/// a dip before any element has broken, as while rigid heads seat, is no
/// drop) and later rose above that maximum again: then the peak is the
/// running maximum at the first drop, and the later largest force is
/// returned beside it. A specimen whose bonds have failed down to a few per
/// cent of the peak is no longer the specimen whose stability the test
/// measures; what loads it again is a skeleton of loose particles (stone
/// contacts, rough heads). With `stop_fraction` 0 (run to the limit) the
/// peak is the largest force.
pub fn peak_of(f: &[f64], broken: &[u32], stop_fraction: f64) -> (usize, f64, Option<usize>) {
    let largest = |f: &[f64]| {
        f.iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or((0, 0.0), |(k, &v)| (k, v))
    };
    let (k, peak) = largest(f);
    if stop_fraction > 0.0 {
        let mut run = (0, f64::NEG_INFINITY);
        for (j, &v) in f.iter().enumerate() {
            if v > run.1 {
                run = (j, v);
            }
            if run.1 > 0.0 && v < stop_fraction * run.1 && broken.get(j).is_some_and(|&b| b > 0) {
                // The first drop: the peak is before it unless nothing later is higher.
                // A later force equal to the peak is no rise above it.
                return if k > j {
                    (run.0, run.1, (peak > run.1).then_some(k))
                } else {
                    (k, peak, None)
                };
            }
        }
    }
    (k, peak, None)
}

/// Fill the stage-III values of a run with failure (specimen `diameter_mm`
/// × `height_mm`; the height correction only for the table's 101.6 mm).
pub fn add_failure(
    s: &mut Summary,
    c: &Curve,
    f: &crate::failure::Failure,
    diameter_mm: f64,
    height_mm: f64,
) {
    let Some(tr) = &c.failure else { return };
    let (k, peak, later) = peak_of(&c.f_top, &tr.broken, f.config.stop_fraction);
    let ratio = ((diameter_mm - 101.6).abs() <= 1.0)
        .then(|| correlation_ratio(height_mm))
        .flatten();
    let stability = 1e-3 * peak * ratio.unwrap_or(1.0);
    let flow = c.u[k] * 1e3;
    s.peak_force_kn = Some(peak * 1e-3);
    s.flow_mm = Some(flow);
    let mut first = Vec::new();
    for ev in &tr.events {
        if first.len() < 10 && ev.tooth == f.config.teeth_count() {
            first.push(ev.element);
        }
    }
    let w = external_work(c) + tr.late_work;
    let (stored, dissipated) = (tr.stored.last().copied(), tr.dissipated.last().copied());
    let viscous = tr.viscous.last().copied();
    let balance = match (stored, dissipated) {
        (Some(a), Some(b)) if w > 0.0 => Some((w - a - b - viscous.unwrap_or(0.0)).abs() / w),
        _ => None,
    };
    let g_f = (f.config.law == crate::failure::Law::LinearSoftening).then(|| {
        tr.stage
            .iter()
            .enumerate()
            .filter(|&(_, &st)| st == f.config.teeth_count())
            .map(|(e, _)| f.config.fracture_energy_j_per_m2 * f.area[e])
            .sum()
    });
    s.failure = Some(FailureSummary {
        peak_force_kn: peak * 1e-3,
        stability_kn: stability,
        height_correlation_ratio: ratio,
        flow_mm: flow,
        flow_definition: "head displacement at the peak force, from the start of loading (EN 12697-34 / ASTM D6927 flow without a tangent correction)",
        quotient_kn_per_mm: stability / flow,
        end_over_peak: c.f_top.last().copied().unwrap_or(0.0) / peak,
        // stop_fraction 0 (run to the limit): any fall after the peak.
        post_peak_drop: later.is_some()
            || (k + 1 < c.u.len()
                && c.f_top.last().copied().unwrap_or(0.0)
                    < if f.config.stop_fraction > 0.0 {
                        f.config.stop_fraction
                    } else {
                        1.0 - 1e-9
                    } * peak),
        max_after_drop_kn: later.map(|j| c.f_top[j] * 1e-3),
        max_after_drop_mm: later.map(|j| c.u[j] * 1e3),
        end_displacement_mm: c.u.last().copied().unwrap_or(0.0) * 1e3,
        end_reason: tr.ended.clone().unwrap_or_else(|| {
            // The stop rule's peak: the largest force of the whole curve.
            let largest = c.f_top.iter().fold(0.0_f64, |m, v| m.max(*v));
            if c.f_top.last().copied().unwrap_or(0.0) < f.config.stop_fraction * largest {
                "the force fell below failure.stop_fraction of the peak".to_owned()
            } else {
                "failure.max_displacement_mm".to_owned()
            }
        }),
        broken_elements: tr.broken.last().copied().unwrap_or(0),
        damaged_elements: tr.damaged.last().copied().unwrap_or(0),
        broken_at_peak: tr.broken.get(k).copied().unwrap_or(0),
        broken_over_time: tr
            .frames
            .iter()
            .filter_map(|fr| {
                let p = fr.point;
                Some((*c.t.get(p)?, *c.u.get(p)? * 1e3, *tr.broken.get(p)?))
            })
            .collect(),
        events: tr.events.len(),
        first_broken: first,
        stone_contacts: [
            tr.stones.last().copied().unwrap_or(0),
            tr.stones.iter().copied().max().unwrap_or(0),
        ],
        max_stone_overlap_mm: tr.max_overlap * 1e3,
        overlap_at_end_mm: tr.overlap_at_end * 1e3,
        external_work_j: w,
        stored_j: stored,
        dissipated_j: dissipated,
        viscous_j: viscous,
        energy_balance: balance,
        fracture_energy_of_broken_j: g_f,
    });
}

/// Force (kN) at displacement `u_mm` by linear interpolation.
pub fn force_at(c: &Curve, u_mm: f64) -> Option<f64> {
    let u = u_mm * 1e-3;
    for k in 1..c.u.len() {
        if u <= c.u[k] * (1.0 + 1e-12) {
            let span = c.u[k] - c.u[k - 1];
            // Only at k = 1 (a later zero span matched the point before it):
            // the force at a vertical drop is the one before the drop.
            let w = if span > 0.0 {
                ((u - c.u[k - 1]) / span).clamp(0.0, 1.0)
            } else {
                1.0
            };
            return Some(1e-3 * (c.f_top[k - 1] + w * (c.f_top[k] - c.f_top[k - 1])));
        }
    }
    None
}

/// Summarise a curve.
pub fn summarize(c: &Curve, window_mm: [f64; 2]) -> Summary {
    let f38 = force_at(c, 3.8);
    let (mut sx, mut sy, mut sxx, mut sxy, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..c.u.len() {
        let x = c.u[k] * 1e3;
        if x >= window_mm[0] - 1e-12 && x <= window_mm[1] + 1e-12 {
            let y = c.f_top[k] * 1e-3;
            sx += x;
            sy += y;
            sxx += x * x;
            sxy += x * y;
            n += 1.0;
        }
    }
    let slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    let mut peak = None;
    for k in 1..c.f_top.len().saturating_sub(1) {
        if c.f_top[k] > c.f_top[k - 1] && c.f_top[k] >= c.f_top[k + 1] {
            peak = Some(k);
            break;
        }
    }
    let mismatch = c
        .f_top
        .iter()
        .zip(&c.f_bottom)
        .skip(1)
        // Exactly equal (both zero before the heads touch): no mismatch.
        .map(|(a, b)| {
            #[allow(clippy::float_cmp, reason = "an exact tie, not a tolerance")]
            let same = a == b;
            if same { 0.0 } else { ((a - b) / a).abs() }
        })
        .fold(0.0, f64::max);
    Summary {
        force_at_3_8mm_kn: f38,
        stage2_slope_kn_per_mm: slope,
        stage2_window_mm: window_mm,
        tangent_angle_deg: libm::atan(slope).to_degrees(),
        secant_kn_per_mm: f38.map(|f| f / 3.8),
        peak_force_kn: peak.map(|k| c.f_top[k] * 1e-3),
        flow_mm: peak.map(|k| c.u[k] * 1e3),
        head_force_mismatch: mismatch,
        steps: c.u.len() - 1,
        head_contacts: c.contacts.last().copied().unwrap_or_default(),
        solver: c.solver.clone(),
        failure: None,
        its: None,
        conditions: None,
    }
}

#[cfg(test)]
mod tests {
    use super::peak_of;

    #[test]
    fn the_peak_is_the_one_before_the_first_drop_when_the_force_rises_again() {
        // Rises to 3, falls below 0.3 × 3, rises again to 5: the peak is 3.
        let f = [0.0, 1.0, 2.0, 3.0, 0.5, 0.2, 4.0, 5.0];
        let broken = [0, 0, 0, 1, 5, 9, 9, 9];
        assert_eq!(peak_of(&f, &broken, 0.3), (3, 3.0, Some(7)));
        // A dip before any element has broken (heads seating) is no drop.
        assert_eq!(peak_of(&f, &[0; 8], 0.3), (7, 5.0, None));
        // A later force equal to the peak is no rise: the first one.
        let f = [0.0, 3.0, 0.5, 3.0];
        assert_eq!(peak_of(&f, &[0, 1, 2, 2], 0.3), (1, 3.0, None));
        // No rise above the peak after the drop: the largest force.
        let f = [0.0, 1.0, 3.0, 0.5, 2.0];
        assert_eq!(peak_of(&f, &[0, 0, 1, 4, 4], 0.3), (2, 3.0, None));
        // No drop below the fraction: the largest force, late or not.
        let f = [0.0, 3.0, 1.5, 5.0];
        assert_eq!(peak_of(&f, &[0, 1, 2, 2], 0.3), (3, 5.0, None));
        // Run to the limit (stop_fraction 0): the largest force.
        let f = [0.0, 3.0, 0.1, 5.0];
        assert_eq!(peak_of(&f, &[0, 1, 2, 2], 0.0), (3, 5.0, None));
    }

    use super::correlation_ratio;

    #[test]
    fn the_height_ratio_follows_ms2_table_5_1() {
        // Rows of the table exactly, linear between them, none outside.
        assert_eq!(correlation_ratio(63.5), Some(1.00));
        assert_eq!(correlation_ratio(25.4), Some(5.56));
        assert!((correlation_ratio(76.2).unwrap() - 0.76).abs() < 1e-12);
        assert!((correlation_ratio(60.3).unwrap() - 1.09).abs() < 1e-12);
        let mid = correlation_ratio(0.5 * (60.3 + 61.9)).unwrap();
        assert!((mid - 0.5 * (1.09 + 1.04)).abs() < 1e-12, "{mid}");
        assert_eq!(correlation_ratio(25.3), None);
        assert_eq!(correlation_ratio(76.3), None);
    }
}
