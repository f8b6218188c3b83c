//! Output files of a Marshall run: curve.csv, summary.json, curve.svg
//! (Fig 12 style, with the physical test point) and displacement.vtk (Fig 11).

use super::ensemble::Stat;
use crate::io::csv::Col;
use crate::io::{self, IoError};
use crate::marshall::Outcome;
use crate::scenario::Scenario;

/// Text summary.
/// With failure on, the stability line comes right after the network's, and
/// the paper's linear measures after it say that they are the paper's.
pub fn summary_text(o: &Outcome) -> String {
    let seed = specimen_lines(o);
    let text = linear_text(o);
    let failure = failure_text(o);
    if failure.is_empty() {
        return format!("{text}{seed}");
    }
    let (first, rest) = text.split_once('\n').unwrap_or((&text, ""));
    format!(
        "{first}\n{failure}the paper's linear measures of the same curve (its stage-II window, where Fig 13's tangential angle is read, may lie past the peak):\n{rest}{seed}"
    )
}

/// Which random specimen the numbers are of, and how to see their spread;
/// a graded specimen's mix as packed before it.
fn specimen_lines(o: &Outcome) -> String {
    o.summary.conditions.as_ref().map_or_else(String::new, |c| {
        let mix = c.mix.as_ref().map_or_else(String::new, |m| {
            let vol = match (m.vma_percent, m.vfb_percent) {
                (Some(vma), Some(vfb)) => format!(", VMA {vma:.2} %, VFB {vfb:.2} %"),
                _ => String::new(),
            };
            format!(
                "mix as packed ({}): sieve analysis worst difference {:.2} percentage points over {} sieves, mould filled {:.4}{vol} (the specimen command writes the whole analysis)\n",
                crate::numfmt::plain(&m.packing),
                m.sieve_worst_difference_points,
                m.sieves,
                m.mould_filled_fraction
            )
        });
        mix + &format!(
            "specimen.seed = {}: these numbers are of one random specimen; another seed packs another one (--seeds N runs N and gives the mean, sd and 95 % interval)\n",
            c.seed
        )
    })
}

fn linear_text(o: &Outcome) -> String {
    let s = &o.summary;
    format!(
        "nodes {}, elements {}, nodes on the heads at the end: top {}, bottom {}\nF(3.8 mm) = {}\nstage-II slope ({}-{} mm) = {:.4} kN/mm, tangential angle = {:.3} deg\nsecant F(3.8)/3.8 = {}\nmatrix modulus at the end = {:.6e} Pa\npeak force: {}\nhead force mismatch (equilibrium) = {:.2e}\n",
        o.built.stats.nodes,
        o.built.stats.elements,
        s.head_contacts[0],
        s.head_contacts[1],
        s.force_at_3_8mm_kn
            .map(|f| format!("{f:.4} kN"))
            .unwrap_or_else(|| "not reached (the curve ends before 3.8 mm)".into()),
        s.stage2_window_mm[0],
        s.stage2_window_mm[1],
        s.stage2_slope_kn_per_mm,
        s.tangent_angle_deg,
        s.secant_kn_per_mm
            .map(|f| format!("{f:.4} kN/mm"))
            .unwrap_or_else(|| "-".into()),
        o.final_modulus_pa,
        s.peak_force_kn
            .map(|f| format!("{f:.4} kN at {:.3} mm", s.flow_mm.unwrap_or(f64::NAN)))
            .unwrap_or_else(|| "none (no maximum on the curve: the model has no stage III)".into()),
        s.head_force_mismatch
    )
}

fn failure_text(o: &Outcome) -> String {
    match &o.summary.failure {
        Some(f) => format!(
            "stability = {:.4} kN (height ratio {}), flow = {:.3} mm, Marshall quotient = {:.4} kN/mm; broken elements {} ({} at the peak), {} events; the curve ended at {:.3} mm: {}; largest particle overlap at the end {:.4} mm{}\n",
            f.stability_kn,
            f.height_correlation_ratio.map_or_else(
                || "none: the table is for 101.6 mm x 25.4-76.2 mm specimens".to_owned(),
                |r| format!("{r:.3}")
            ),
            f.flow_mm,
            f.quotient_kn_per_mm,
            f.broken_elements,
            f.broken_at_peak,
            f.events,
            f.end_displacement_mm,
            f.end_reason,
            f.overlap_at_end_mm,
            if f.post_peak_drop {
                String::new()
            } else {
                lower_bound_words(f.end_over_peak, "the peak")
            }
        ),
        None => String::new(),
    }
}

/// Steps before the peak below which the CLI prints [`step_note`].
pub const STEP_NOTE_MIN: usize = 50;

/// A line for the CLI when a failure curve whose events are found at the
/// steps' ends (time-dependent elements, stone contacts, rigid heads; not the
/// step-cut rate-independent path on bands) peaks within its first
/// [`STEP_NOTE_MIN`] steps: there the peak converges with the step.
/// `sc` is the scenario as run (the its test's, for `its`).
pub fn step_note(sc: &Scenario, o: &Outcome) -> Option<String> {
    use crate::marshall::Boundary;
    let f = o.summary.failure.as_ref()?;
    let m = &sc.marshall;
    let time_dependent = sc.relaxation().terms.iter().any(|&(e, _)| e != 0.0);
    let at_step_ends =
        time_dependent || sc.failure.stone_contact || m.boundary == Boundary::RigidHeads;
    let du = m.max_displacement_mm / m.steps as f64;
    let k = (f.flow_mm / du).round();
    if !at_step_ends || k.is_nan() || k > STEP_NOTE_MIN as f64 {
        return None;
    }
    Some(format!(
        "NOTE: the peak came at step {k:.0} of marshall.steps = {} ({} mm a step): these events are found at the steps' ends, so the peak can depend on the step (brittle, measured: the canonical specimen 1.1254 / 1.1398 / 1.1398 kN at 190 / 380 / 760 steps; a 200-particle one with marshall.band_mm = 5, peak at step 6, 0.2489 / 0.2637 / 0.2739 kN and 0.2790 from 1520 on); check with --set marshall.steps={}",
        m.steps,
        crate::numfmt::fmt_num(du),
        4 * m.steps
    ))
}

/// The keys a user sets a test's temperature and rate with: the scenario's
/// for `marshall`, the `its` section's for `its` (whose scenario as run
/// holds them in `matrix.temperature_c` and `marshall.rate_mm_per_min`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TestKeys {
    /// The temperature's key.
    pub temperature: &'static str,
    /// The rate's key.
    pub rate: &'static str,
}

/// The Marshall test's keys.
pub const MARSHALL_KEYS: TestKeys = TestKeys {
    temperature: "matrix.temperature_c",
    rate: "marshall.rate_mm_per_min",
};

/// The indirect tensile test's keys.
pub const ITS_KEYS: TestKeys = TestKeys {
    temperature: "its.temperature_c",
    rate: "its.rate_mm_per_min",
};

/// Every NOTE line of a run (`as_run`: the scenario the test ran; an `its`
/// outcome names the `its` keys): [`scenario_notes`], [`step_note`],
/// [`rise_after_drop_note`], [`overlap_note`] and the specimen's
/// ([`super::graded::notes`]). `its` adds [`its_replaced_notes`] of the
/// scenario as given.
pub fn notes(as_run: &Scenario, o: &Outcome) -> Vec<String> {
    let keys = if o.summary.its.is_some() {
        ITS_KEYS
    } else {
        MARSHALL_KEYS
    };
    let mut notes = scenario_notes(as_run, keys);
    notes.extend(step_note(as_run, o));
    notes.extend(rise_after_drop_note(o));
    notes.extend(run_to_limit_note(as_run, o));
    notes.extend(overlap_note(as_run, o));
    notes.extend(super::graded::notes(as_run, &o.built));
    notes
}

/// The notes that need only the scenario as run: [`unit_notes`],
/// [`unread_notes`], [`prony_note`].
pub fn scenario_notes(sc: &Scenario, keys: TestKeys) -> Vec<String> {
    let mut notes = unit_notes(sc, keys);
    notes.extend(unread_notes(sc));
    notes.extend(prony_note(sc, keys));
    notes
}

/// Lines for the keys a user may set expecting the curve to change, which it
/// does not read: Fig 10's mastic factor and eqn (25)'s particle volume
/// fraction (read by `report` and `calibrate`'s prediction check only), when
/// set away from their canonical values.
pub fn unread_notes(sc: &Scenario) -> Vec<String> {
    let canonical = Scenario::canonical();
    let mut notes = Vec::new();
    if sc.matrix.mastic_factor.to_bits() != canonical.matrix.mastic_factor.to_bits() {
        notes.push(format!(
            "NOTE: matrix.mastic_factor = {} is read by no command: it is Fig 10's mastic factor, whose paper value 2 `report` uses from its own verification cases (its row of the uncalibrated paper inputs); the factor on eqn (1)'s modulus in the curve is marshall.modulus_factor (here {})",
            crate::numfmt::fmt_num(sc.matrix.mastic_factor),
            crate::numfmt::fmt_num(sc.marshall.modulus_factor)
        ));
    }
    if sc.matrix.particle_volume_fraction.to_bits()
        != canonical.matrix.particle_volume_fraction.to_bits()
    {
        notes.push(format!(
            "NOTE: matrix.particle_volume_fraction = {} is not read by `marshall`, `its`, `specimen` or `stiffness`: it is k of eqn (25), the matrix thickness, which only `calibrate` (its prediction check) reads (`report` uses its own verification cases'); the packing's fraction is specimen.target_volume_fraction",
            crate::numfmt::fmt_num(sc.matrix.particle_volume_fraction)
        ));
    }
    notes
}

/// Lines for the CLI on values that are allowed but look like a unit slip:
/// a film between 0 and 0.1 µm (mm or m typed for µm), particles no stiffer
/// than the binder (MPa typed for Pa), a test temperature outside
/// −40…100 °C (kelvin typed for °C). The run goes on: they may be meant.
pub fn unit_notes(sc: &Scenario, keys: TestKeys) -> Vec<String> {
    let mut notes = Vec::new();
    let film = sc.film_thickness_um();
    if film > 0.0 && film < 0.1 {
        notes.push(format!(
            "NOTE: the film is {} µm thick: bitumen films are about 5 to 50 µm (Table 2: 4, 12, 50; eqn (3) gives {:.1} µm for D = {:.3} mm); film.thickness_um is in µm",
            crate::numfmt::fmt_num(film),
            sc.film.law.thickness_um(sc.particle_diameter_mm()),
            sc.particle_diameter_mm()
        ));
    }
    let binder = sc
        .film
        .youngs_modulus_pa
        .max(sc.interface.youngs_modulus_pa);
    if sc.particle.youngs_modulus_pa <= binder {
        notes.push(format!(
            "NOTE: particle.youngs_modulus_pa = {} Pa is not above the binder's ({} Pa, film or interface): stone is about 1e10 to 1e11 Pa (the paper's granite: 3e10); the moduli are in Pa",
            crate::numfmt::fmt_num(sc.particle.youngs_modulus_pa),
            crate::numfmt::fmt_num(binder)
        ));
    }
    let t = sc.matrix.temperature_c;
    if !(-40.0..=100.0).contains(&t) {
        notes.push(format!(
            "NOTE: {} = {} °C lies outside -40 to 100 °C, where bitumen is tested (Marshall 60 °C, ITS 5 to 25 °C); the temperature is in °C",
            keys.temperature,
            crate::numfmt::fmt_num(t)
        ));
    }
    notes
}

/// A line for the CLI when a test with the time-dependent modulus of the
/// printed eqn (1) runs at another temperature or rate than the paper's
/// (60 °C, 50.8 mm/min): that form's E(t) rises with time (errata E-PRONY),
/// so a colder or faster test is softer, not stiffer.
pub fn prony_note(sc: &Scenario, keys: TestKeys) -> Option<String> {
    use crate::marshall::ModulusSource;
    use crate::material::PronyForm;
    let paper = Scenario::canonical();
    let mut away = Vec::new();
    #[allow(clippy::float_cmp, reason = "the paper's values exactly, as given")]
    {
        if sc.matrix.temperature_c != paper.matrix.temperature_c {
            away.push(format!(
                "{} = {} °C",
                keys.temperature,
                crate::numfmt::fmt_num(sc.matrix.temperature_c)
            ));
        }
        if sc.marshall.rate_mm_per_min != paper.marshall.rate_mm_per_min {
            away.push(format!(
                "{} = {} mm/min",
                keys.rate,
                crate::numfmt::fmt_num(sc.marshall.rate_mm_per_min)
            ));
        }
    }
    if sc.marshall.modulus != ModulusSource::Prony
        || sc.readings.prony_form != PronyForm::Printed
        || away.is_empty()
    {
        return None;
    }
    Some(format!(
        "NOTE: {} (the paper's: 60 °C, 50.8 mm/min) with eqn (1) as printed (readings.prony_form: printed, the paper's): that form's E(t) rises with time, so a colder or faster test comes out softer, not stiffer (docs/errata.md, E-PRONY); readings.prony_form: relaxation gives the physical trend (marshall.modulus_factor is calibrated for the printed form)",
        away.join(", ")
    ))
}

/// Overlap at the end, as a fraction of the smallest particle diameter,
/// above which the CLI prints [`overlap_note`].
pub const OVERLAP_NOTE_FRACTION: f64 = 0.1;

/// Lines for the Marshall keys a user set that `its` replaces by its own
/// (`crate::its::Its::loading`, the test temperature): the value is not
/// read, and the `its` key that is.
pub fn its_replaced_notes(sc: &Scenario) -> Vec<String> {
    use crate::marshall::Boundary;
    let c = Scenario::canonical();
    let num = crate::numfmt::fmt_num;
    let mut notes = Vec::new();
    if sc.marshall.boundary != c.marshall.boundary && sc.marshall.boundary != Boundary::Strips {
        let b = crate::numfmt::plain(&sc.marshall.boundary);
        notes.push(format!(
            "NOTE: marshall.boundary = {b} is not read by `its`: the indirect tensile test loads through its strips (its.strip_width_mm = {}; docs/scenario.md, the its section)",
            num(sc.its.strip_width_mm)
        ));
    }
    // (the Marshall key, its value, the `its` key read instead, its value)
    for (key, given, canonical, its_key, used) in [
        (
            "marshall.strip_width_mm",
            sc.marshall.strip_width_mm,
            c.marshall.strip_width_mm,
            "its.strip_width_mm",
            sc.its.strip_width_mm,
        ),
        (
            "marshall.rate_mm_per_min",
            sc.marshall.rate_mm_per_min,
            c.marshall.rate_mm_per_min,
            "its.rate_mm_per_min",
            sc.its.rate_mm_per_min,
        ),
        (
            "matrix.temperature_c",
            sc.matrix.temperature_c,
            c.matrix.temperature_c,
            "its.temperature_c",
            sc.its.temperature_c,
        ),
    ] {
        if given.to_bits() != canonical.to_bits() {
            notes.push(format!(
                "NOTE: {key} = {} is not read by `its`: the indirect tensile test uses {its_key} = {} (docs/scenario.md, the its section)",
                num(given),
                num(used)
            ));
        }
    }
    notes
}

/// The line for a failure curve whose force rose again after its first
/// drop below `failure.stop_fraction` of the peak, above that peak
/// ([`crate::marshall::summary::peak_of`]).
pub fn rise_after_drop_note(o: &Outcome) -> Option<String> {
    let f = o.summary.failure.as_ref()?;
    let (kn, mm) = (f.max_after_drop_kn?, f.max_after_drop_mm?);
    let what = if o.summary.its.is_some() {
        "the peak P and the ITS are"
    } else {
        "the peak, stability and flow are"
    };
    Some(format!(
        "NOTE: after falling below failure.stop_fraction of its peak ({:.4} kN at {:.3} mm) the force rose again, to {kn:.4} kN at {mm:.3} mm (summary.json max_after_drop_kn): that load is carried by particles whose bonds have failed (on stone contacts, heads or strips), not by the bonded specimen, so {what} those before the drop",
        f.peak_force_kn, f.flow_mm
    ))
}

/// The `failure.stop_fraction` a run to the limit (`stop_fraction` 0) is
/// compared with in [`run_to_limit_note`]: the default.
const RUN_TO_LIMIT_REFERENCE: f64 = 0.3;

/// The line for a failure curve run to the limit (`failure.stop_fraction`
/// 0, whose peak is the largest force of the whole curve) whose force first
/// fell below [`RUN_TO_LIMIT_REFERENCE`] of its running maximum with
/// elements broken and later rose above it: at that stop fraction the peak
/// would be the one before the drop ([`crate::marshall::summary::peak_of`]).
pub fn run_to_limit_note(sc: &Scenario, o: &Outcome) -> Option<String> {
    if sc.failure.stop_fraction != 0.0 {
        return None;
    }
    let f = o.summary.failure.as_ref()?;
    let tr = o.curve.failure.as_ref()?;
    let (j, before, later) =
        crate::marshall::summary::peak_of(&o.curve.f_top, &tr.broken, RUN_TO_LIMIT_REFERENCE);
    later?;
    let what = if o.summary.its.is_some() {
        "the peak P and the ITS"
    } else {
        "the peak, stability and flow"
    };
    Some(format!(
        "NOTE: failure.stop_fraction = 0 takes the largest force of the whole curve as the peak ({:.4} kN at {:.3} mm), but the force had first fallen below {RUN_TO_LIMIT_REFERENCE} (the default stop_fraction) of {:.4} kN at {:.3} mm with elements broken: the later load is carried by particles whose bonds have failed, and with failure.stop_fraction > 0 {what} are those before the drop",
        f.peak_force_kn,
        f.flow_mm,
        before * 1e-3,
        o.curve.u[j] * 1e3
    ))
}

/// A line for the CLI when a failure curve ends with particles overlapping
/// by more than [`OVERLAP_NOTE_FRACTION`] of the smallest diameter: past the
/// peak the state is then not physical (docs/limitations.md).
pub fn overlap_note(sc: &Scenario, o: &Outcome) -> Option<String> {
    use crate::marshall::{Boundary, Geometry};
    let f = o.summary.failure.as_ref()?;
    let d_min_mm = o.built.network.diameter_range_mm().0;
    // NaN (no particles) or small: no note.
    if f.overlap_at_end_mm
        .partial_cmp(&(OVERLAP_NOTE_FRACTION * d_min_mm))
        != Some(std::cmp::Ordering::Greater)
    {
        return None;
    }
    let remedy = if !sc.failure.stone_contact {
        match sc.marshall.boundary {
            Boundary::Bands => {
                "without stone contacts (the default) particles pass through each other once their bonds have failed; failure.stone_contact: true keeps them apart, experimental, best with marshall.geometry: corotational for large displacement"
            }
            Boundary::RigidHeads | Boundary::Strips => {
                "without stone contacts (the default) particles pass through each other once their bonds have failed; failure.stone_contact: true keeps them apart (experimental; small strain: past the peak the skeleton can jam and the force rise again)"
            }
        }
    } else if sc.marshall.geometry == Geometry::SmallStrain {
        "the small-strain contacts use the initial centre lines, which sliding particles leave; marshall.geometry: corotational uses the current positions"
    } else {
        "the contacts did not keep the particles apart"
    };
    Some(format!(
        "NOTE: particles overlap by up to {:.3} mm at the end of the curve (the smallest particle is {:.3} mm across): past the peak the state is not physical; {remedy}; docs/limitations.md",
        f.overlap_at_end_mm, d_min_mm
    ))
}

/// What the CLI says of a failure curve that ended before its force fell
/// below `failure.stop_fraction` of the peak (`end_over_peak`: the force at
/// the end over the peak).
/// `what` names the value: "the peak", "the ITS".
pub fn lower_bound_words(end_over_peak: f64, what: &str) -> String {
    format!(
        "; NO drop below failure.stop_fraction of the peak before the curve ended (it ended at {end_over_peak:.2} of the peak): a later, higher peak is not ruled out, so {what} is a lower bound (from the largest force seen)"
    )
}

/// Text table of an ensemble.
pub fn ensemble_text(st: &[Stat]) -> String {
    let mut o = format!(
        "{:<26} {:>12} {:>12} {:>26}\n",
        "value", "mean", "sd", "95% interval of the mean"
    );
    for s in st {
        o.push_str(&format!(
            "{:<26} {:>12.5} {:>12.5} {:>12.5} .. {:<12.5}\n",
            s.name, s.mean, s.sd, s.ci95_low, s.ci95_high
        ));
    }
    let seeds = st.first().map_or(&[][..], |s| &s.seeds[..]);
    o.push_str(&format!(
        "seeds: {}{}\n",
        seeds.len(),
        match (seeds.first(), seeds.last()) {
            (Some(a), Some(b)) => format!(" ({a} .. {b})"),
            _ => String::new(),
        }
    ));
    if let Some(drops) = st.iter().find_map(|s| s.post_peak_drop.as_ref()) {
        let short: Vec<String> = seeds
            .iter()
            .zip(drops)
            .filter(|(_, d)| !**d)
            .map(|(s, _)| s.to_string())
            .collect();
        if !short.is_empty() {
            o.push_str(&format!(
                "NOTE: seed(s) {}: NO drop below failure.stop_fraction of the peak before the curve ended: their peak values are only the largest force seen (lower bounds: stability, quotient, ITS) and its displacement (flow); the statistics above include them\n",
                short.join(", ")
            ));
        }
    }
    o
}

/// The Marshall test's own measures, which an indirect tensile test's
/// summary.json leaves out: the paper's (F at 3.8 mm, the stage-II slope,
/// window and angle, the secant; §6, Table 4, Fig 13) and the stage III ones
/// of EN 12697-34 (flow, stability with its MS-2 height correction,
/// quotient). Its `its` block gives P, the displacement at it and the ITS.
pub const ITS_DROPS: [&str; 6] = [
    "force_at_3_8mm_kn",
    "stage2_slope_kn_per_mm",
    "stage2_window_mm",
    "tangent_angle_deg",
    "secant_kn_per_mm",
    "flow_mm",
];
/// The `failure` block's Marshall-only keys (see [`ITS_DROPS`]).
pub const ITS_FAILURE_DROPS: [&str; 5] = [
    "stability_kn",
    "height_correlation_ratio",
    "flow_mm",
    "flow_definition",
    "quotient_kn_per_mm",
];

/// summary.json's text: the summary as it is for a Marshall run (its
/// fields in their order); for the indirect tensile test without the
/// Marshall measures ([`ITS_DROPS`], [`ITS_FAILURE_DROPS`]; keys sorted).
pub fn summary_json(o: &Outcome) -> String {
    if o.summary.its.is_none() {
        return serde_json::to_string_pretty(&o.summary).unwrap_or_default();
    }
    let mut v = serde_json::to_value(&o.summary).unwrap_or_default();
    if let Some(m) = v.as_object_mut() {
        for k in ITS_DROPS {
            m.remove(k);
        }
    }
    if let Some(m) = v.get_mut("failure").and_then(|f| f.as_object_mut()) {
        for k in ITS_FAILURE_DROPS {
            m.remove(k);
        }
    }
    serde_json::to_string_pretty(&v).unwrap_or_default()
}

/// All output files, prepared in memory.
///
/// # Errors
///
/// `IoError` when a file cannot be written or read, the output directory is unusable, or a plot cannot be drawn.
pub fn files(sc: &Scenario, o: &Outcome) -> Result<Vec<(String, Vec<u8>)>, IoError> {
    let c = &o.curve;
    let tr = c.failure.as_ref();
    let rows: Vec<Vec<f64>> = (0..c.t.len())
        .map(|k| {
            let mut row = vec![
                c.t[k],
                c.u[k] * 1e3,
                c.f_top[k] * 1e-3,
                c.contacts[k][0] as f64,
                c.contacts[k][1] as f64,
            ];
            if let Some(tr) = tr {
                row.push(f64::from(tr.broken[k]));
                row.push(f64::from(tr.damaged[k]));
                row.push(f64::from(tr.stones[k]));
            }
            row
        })
        .collect();
    let mut header = vec![
        Col::real("t_s"),
        Col::real("displacement_mm"),
        Col::real("force_kn"),
        Col::count("top_head_nodes"),
        Col::count("bottom_head_nodes"),
    ];
    if tr.is_some() {
        header.extend([
            Col::count("broken_elements"),
            Col::count("damaged_elements"),
            Col::count("stone_contacts"),
        ]);
    }
    let csv = io::csv::table(&header, &rows);
    let summary = summary_json(o);
    let mut series = vec![io::svg::Series {
        name: if sc.film.per_particle {
            "DE model, per-particle films (eqn 3)".to_owned()
        } else {
            format!(
                "DE model, {} um film",
                crate::numfmt::fmt_num(sc.film_thickness_um())
            )
        },
        points: c.points_mm_kn(),
    }];
    // The indirect tensile test has no paper point to show. A curve with
    // failure marks its own peak: a vertical line at the flow up to the
    // peak force (the stability, height-corrected, named beside it).
    let physical = physical_marker(sc);
    if let Some(f) = &o.summary.failure {
        // The line reaches the curve's force; a height-corrected stability
        // differs from it and is named beside it.
        let corrected = if o.summary.its.is_none()
            && f.height_correlation_ratio
                .is_some_and(|r| (r - 1.0).abs() > 1e-12)
        {
            format!(
                " (stability {:.4} kN with the height ratio)",
                f.stability_kn
            )
        } else if o.summary.its.is_none() {
            " = stability".to_owned()
        } else {
            String::new()
        };
        series.push(io::svg::Series {
            name: format!(
                "peak: {:.4} kN{corrected}, at {:.3} mm{}",
                f.peak_force_kn,
                f.flow_mm,
                if f.post_peak_drop {
                    ""
                } else {
                    " (a lower bound)"
                }
            ),
            points: vec![(f.flow_mm, 0.0), (f.flow_mm, f.peak_force_kn)],
        });
    }
    // The title gives the conditions as run, the x axis the scenario's name.
    let of = o.summary.conditions.as_ref().map_or_else(String::new, |c| {
        format!(
            ", {} °C, {} mm/min",
            crate::numfmt::fmt_num(c.temperature_c),
            crate::numfmt::fmt_num(c.rate_mm_per_min)
        )
    });
    let name = io::svg::plain_text(&sc.name, 80);
    let chart = if o.summary.its.is_some() {
        io::svg::Chart {
            title: format!("Indirect tensile test (EN 12697-23){of}"),
            x_label: format!("strip displacement (mm); scenario: {name}"),
            y_label: "force (kN)".into(),
            log_x: false,
            series,
            markers: Vec::new(),
            marker_label: String::new(),
        }
    } else {
        io::svg::Chart {
            title: format!("Marshall test (Fig 12 style){of}"),
            x_label: format!("displacement (mm); scenario: {name}"),
            y_label: "force (kN)".into(),
            log_x: false,
            series,
            markers: physical
                .iter()
                .map(|_| (sc.marshall.physical_point[0], sc.marshall.physical_point[1]))
                .collect(),
            marker_label: physical.unwrap_or_default(),
        }
    };
    let svg = io::svg::line_chart("curve.svg", &chart)?;
    let net = &o.built.network;
    let vtk = io::vtk::network_vtk(
        &sc.name,
        net,
        Some(&c.displacement),
        tr.map(|t| t.omega.as_slice()),
    );
    let mut out = vec![
        (FILE_NAMES[0].into(), csv.into_bytes()),
        (FILE_NAMES[1].into(), summary.into_bytes()),
        (FILE_NAMES[2].into(), svg.into_bytes()),
        (FILE_NAMES[3].into(), vtk.into_bytes()),
    ];
    if let Some(tr) = tr {
        out.extend(failure_files(sc, o, tr));
    }
    Ok(out)
}

/// The label of curve.svg's physical test point, or `None` to draw none: a
/// point the user set (`marshall.physical_point` not the paper's) is theirs;
/// the paper's (§6: 9.5 kN at 3.8 mm) is drawn only for the paper's mix and
/// test conditions — its sieve curve, binder, temperature and rate — since it
/// is a measurement of that mix, not a reference for another, and not with
/// failure on (a force at the physical test's flow limit, it would squash a
/// curve that peaks near 1 kN; the report compares the two).
#[allow(
    clippy::float_cmp,
    reason = "a value is the paper's only when it is the canonical scenario's exactly"
)]
pub fn physical_marker(sc: &Scenario) -> Option<String> {
    let paper = Scenario::canonical();
    let p = sc.marshall.physical_point;
    if p != paper.marshall.physical_point {
        return Some(format!(
            "physical test (marshall.physical_point: {} kN at {} mm)",
            crate::numfmt::fmt_num(p[1]),
            crate::numfmt::fmt_num(p[0])
        ));
    }
    let same_mix = !sc.failure.enabled()
        && sc.gradation.sieves_mm == paper.gradation.sieves_mm
        && sc.gradation.passing_percent == paper.gradation.passing_percent
        && sc.matrix.binder == paper.matrix.binder
        && sc.matrix.temperature_c == paper.matrix.temperature_c
        && sc.marshall.rate_mm_per_min == paper.marshall.rate_mm_per_min;
    same_mix.then(|| "physical test (paper, 9.5 kN at 3.8 mm)".into())
}

/// The crack pattern (crack.svg) of a run with failure.
pub fn crack_svg(sc: &Scenario, o: &Outcome, tr: &crate::failure::Trace) -> String {
    let net = &o.built.network;
    let c = &o.curve;
    let pairs: Vec<(u32, u32)> = net.elements.iter().map(|e| (e.i, e.j)).collect();
    // 0 intact, 1 damaged, 2 broken (past the last tooth).
    let teeth = sc.failure.teeth_count();
    let state: Vec<u8> = tr
        .stage
        .iter()
        .map(|&st| u8::from(st > 0) + u8::from(st >= teeth))
        .collect();
    io::svg::crack_map(
        &format!(
            "crack pattern at {} mm ({})",
            crate::numfmt::fmt_num(c.u.last().copied().unwrap_or(0.0) * 1e3),
            match sc.failure.law {
                crate::failure::Law::Brittle => "brittle",
                _ => "linear softening",
            }
        ),
        &net.nodes,
        &pairs,
        &state,
        sc.specimen.diameter_mm * 1e-3,
    )
}

/// With failure: the crack pattern (crack.svg), the damage series
/// (damage_NNN.vtk, a legacy-VTK file series), its index
/// (damage_frames.csv) and ParaView's file-series meta file
/// (damage.vtk.series, JSON: each frame's file and its time in s, so the
/// series opens with the test's time axis, not the frame numbers).
fn failure_files(sc: &Scenario, o: &Outcome, tr: &crate::failure::Trace) -> Vec<(String, Vec<u8>)> {
    let net = &o.built.network;
    let c = &o.curve;
    let svg = crack_svg(sc, o, tr);
    let mut files = vec![("crack.svg".to_owned(), svg.into_bytes())];
    let mut rows = Vec::new();
    let mut series = Vec::new();
    for (f, snap) in tr.frames.iter().enumerate() {
        let k = snap.point;
        let vtk = io::vtk::network_vtk(
            &format!("{} frame {f}", sc.name),
            net,
            Some(&snap.displacement),
            Some(&snap.omega),
        );
        files.push((frame_name(f), vtk.into_bytes()));
        series.push(serde_json::json!({"name": frame_name(f), "time": c.t[k]}));
        rows.push(vec![
            f as f64,
            k as f64,
            c.t[k],
            c.u[k] * 1e3,
            c.f_top[k] * 1e-3,
            f64::from(tr.broken[k]),
            f64::from(u8::from(tr.peak_frame == Some(f))),
        ]);
    }
    files.push((
        "damage_frames.csv".to_owned(),
        io::csv::table(
            &[
                Col::count("frame"),
                Col::count("curve_point"),
                Col::real("t_s"),
                Col::real("displacement_mm"),
                Col::real("force_kn"),
                Col::count("broken_elements"),
                Col::count("peak_step"),
            ],
            &rows,
        )
        .into_bytes(),
    ));
    let meta = serde_json::json!({"file-series-version": "1.0", "files": series});
    files.push((
        SERIES_NAME.to_owned(),
        serde_json::to_string_pretty(&meta)
            .unwrap_or_default()
            .into_bytes(),
    ));
    files
}

/// ParaView's file-series meta file of the damage series.
const SERIES_NAME: &str = "damage.vtk.series";

/// File name of damage frame `f`.
fn frame_name(f: usize) -> String {
    format!("damage_{f:03}.vtk")
}

/// The files of one Marshall run, in the order [`files`] returns them.
pub const FILE_NAMES: [&str; 4] = ["curve.csv", "summary.json", "curve.svg", "displacement.vtk"];

/// The `its --seeds N` output set: ensemble.json (and its provenance).
pub const ITS_ENSEMBLE_SET: &str = "its-ensemble";

/// The output set (its command name for [`crate::io::write_set`]) and its file
/// names: one run, or `--seeds` (the ensemble).
pub fn set_names(ensemble: bool, failure: bool) -> (&'static str, Vec<String>) {
    if ensemble {
        ("marshall-ensemble", vec!["ensemble.json".to_owned()])
    } else {
        let mut names: Vec<String> = FILE_NAMES.iter().map(|s| (*s).to_owned()).collect();
        if failure {
            // Every name the set may hold (at most FRAMES + 2 frames: the
            // evenly spaced ones with the end of the curve, and the peak's
            // step), and one to spare.
            names.extend([
                "crack.svg".to_owned(),
                "damage_frames.csv".to_owned(),
                SERIES_NAME.to_owned(),
            ]);
            names.extend((0..=crate::failure::FRAMES + 2).map(frame_name));
        }
        ("marshall", names)
    }
}
