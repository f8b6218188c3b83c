//! Command-line interface: parses arguments and calls the library, one
//! function per subcommand.
//!
//! Exit codes: 0 success; 2 the user's input (scenario, `--set`, arguments,
//! `--out`, a missing engine, a run that cannot fit in memory); 1 a failure
//! of the tool or an engine, with its cause.

use asphalt_dem::{
    calibrate, contact, crosscheck as cc, io, marshall, pipeline, scenario::Scenario, sweep,
};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

// Standard output that tolerates a closed pipe (`asphalt-dem … | head`).
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($t)*);
    }};
}
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

#[derive(Parser)]
#[command(
    name = "asphalt-dem",
    version,
    about = "DEM model of asphalt concrete and its virtual Marshall test (Rimsa et al. 2014)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args)]
struct ScenarioArgs {
    /// Scenario YAML file (default: the built-in canonical scenario).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Override a scenario key, e.g. --set film.thickness_um=12 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

/// An engine with a deck writer.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Engine {
    Lammps,
    Yade,
}

/// Which engines a cross-check runs.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Engines {
    Lammps,
    Yade,
    All,
}

impl Engines {
    /// The value as `--engine` takes it.
    fn name(self) -> &'static str {
        match self {
            Engines::Lammps => "lammps",
            Engines::Yade => "yade",
            Engines::All => "all",
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Two-particle connection element stiffness: every phase (eqns 16-23).
    Stiffness {
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Fit the unstated gap Lg0 and interface modulus Eb to Table 2.
    Calibrate {
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Also calibrate every reading combination (the reading matrix).
        #[arg(long)]
        all_readings: bool,
        /// Calibrate the Marshall modulus factor to Table 4 (no film) instead.
        #[arg(long)]
        marshall: bool,
        /// With --marshall: fit this scenario as given (its film) to your own
        /// force at 3.8 mm, kN, instead of Table 4's no-film 10.99 kN.
        #[arg(long, requires = "marshall")]
        target_kn: Option<f64>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Pack the Marshall specimen and build its network: specimen.json, specimen.vtk.
    Specimen {
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Also measure the network's Young's modulus (affine estimate and a
        /// numerical uniaxial compression): modulus.json.
        #[arg(long)]
        modulus: bool,
    },
    /// Virtual Marshall test: curve.csv, summary.json, curve.svg, displacement.vtk.
    Marshall {
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Run this many specimens (seeds s, s+1, ...) and report statistics (at least 2).
        #[arg(long, value_parser = clap::value_parser!(u32).range(2..=100_000))]
        seeds: Option<u32>,
    },
    /// Virtual indirect tensile test (EN 12697-23; extension, needs `failure.law`):
    /// the Marshall outputs with loading strips, the `its` section's rate and
    /// temperature, and `its` in summary.json (ITS = 2P/(pi D h)).
    Its {
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Output directory.
        #[arg(long, default_value = "out-its")]
        out: PathBuf,
        /// Test this many specimens (seeds s, s+1, ...; EN 12697-23 tests a set)
        /// and report the ITS statistics in ensemble.json (at least 2).
        #[arg(long, value_parser = clap::value_parser!(u32).range(2..=100_000))]
        seeds: Option<u32>,
    },
    /// Write an engine deck for the default load case (the network under the bands, u = 1e-5 m) and this solver's head force for it (reference-<engine>.json)
    Deck {
        /// The engine.
        #[arg(value_enum)]
        engine: Engine,
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Output directory.
        #[arg(long, default_value = "out/deck")]
        out: PathBuf,
        /// Write no reference-<engine>.json (this solver's head force for the deck's
        /// load case, one geometrically nonlinear solve of the network): for a
        /// network handed to the engine because it is too large to solve here.
        #[arg(long)]
        no_reference: bool,
    },
    /// Run the real engines on the same network and compare with this solver.
    Crosscheck {
        /// The engines to run.
        #[arg(long, value_enum, default_value = "all")]
        engine: Engines,
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Work directory for decks and logs.
        #[arg(long, default_value = "out/crosscheck")]
        out: PathBuf,
        /// Also run LAMMPS under mpirun with this many processes.
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..=4096))]
        mpi: Option<u32>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Compare the whole loading curve instead of one small step: our
        /// co-rotational Marshall curve (the scenario's modulus and
        /// formulation) in this many increments, each increment re-solved by
        /// the engines with the springs our step used.
        /// (At most 1000: each increment's springs are kept and written.)
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1000))]
        points: Option<u32>,
        /// End of the loading curve, mm (default: marshall.max_displacement_mm).
        #[arg(long, requires = "points")]
        u_mm: Option<f64>,
        /// Compare brittle failure instead (needs `failure.law: brittle`):
        /// the scenario's network with its strengths, loaded past its peak;
        /// the first 10 broken elements in order and the peak force
        /// (docs/crosscheck.md, "Brittle failure").
        #[arg(long, conflicts_with_all = ["points", "mpi", "u_mm"])]
        failure: bool,
    },
    /// Regenerate the verification report (REPORT.md and its figures).
    Report {
        /// Output directory.
        #[arg(long, default_value = "docs/verification")]
        out: PathBuf,
        /// Directory of the verification cases.
        #[arg(long, default_value = "verification")]
        cases: PathBuf,
    },
    /// Fig 5 and Fig 6 data (CSV) and plots (SVG): the two-particle stiffness k_total of
    /// the scenario's pair (its particle, gap, matrix and readings) against the film
    /// thickness δ = 0..50 µm for E_f = 4e6, 4e7, 4e8 Pa (Fig 5), and against the film
    /// modulus E_f = 1e5..1e10 Pa for δ = 4, 12, 50 µm (Fig 6); the scenario's own film
    /// thickness and modulus are the swept ones, so they are not used
    Sweep {
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Validate a scenario as `marshall` runs it (every key, the packed
    /// specimen and its network, the heads, the failure law against every
    /// element) and print it resolved (every key, after defaults and --set)
    /// as YAML; writes nothing.
    Validate {
        #[command(flatten)]
        sc: ScenarioArgs,
    },
}

/// How a command failed: the user's input (exit 2) or the tool (exit 1).
enum Failure {
    Input(String),
    Other(String),
}

impl Failure {
    /// Classify an error by its own `is_input`.
    fn of(input: bool, e: &dyn std::fmt::Display) -> Self {
        if input {
            Failure::Input(e.to_string())
        } else {
            Failure::Other(e.to_string())
        }
    }
}

macro_rules! classify {
    ($($t:ty => $f:expr),* $(,)?) => {$(
        impl From<$t> for Failure {
            fn from(e: $t) -> Self {
                let input: fn(&$t) -> bool = $f;
                Failure::of(input(&e), &e)
            }
        }
    )*};
}

classify! {
    asphalt_dem::scenario::ScenarioError => |_| true,
    contact::ContactError => |e| e.is_input(),
    io::IoError => |e| e.is_input(),
    asphalt_dem::pipeline::PipelineError => |e| e.is_input(),
    asphalt_dem::budget::BudgetError => |_| true,
    marshall::MarshallError => |e| e.is_input(),
    cc::CrossError => |e| e.is_input(),
    asphalt_dem::report::ReportError => |e| e.is_input(),
}

/// A command's output files, prepared in memory.
type Files = Vec<(String, Vec<u8>)>;

fn load(a: &ScenarioArgs) -> Result<Scenario, Failure> {
    Ok(Scenario::load(a.scenario.as_deref(), &a.sets)?)
}

fn json<T: serde::Serialize>(v: &T) -> Result<String, Failure> {
    serde_json::to_string_pretty(v).map_err(|e| Failure::Other(e.to_string()))
}

/// Check `--out` before any work: creatable, writable, no directory in the
/// way of an output name.
fn prepare_out<S: AsRef<str>>(out: &Path, command: &str, names: &[S]) -> Result<(), Failure> {
    let names: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
    Ok(io::preflight(out, command, &names)?)
}

/// `names` and the provenance file of set `set`.
fn with_provenance(names: &[&str], set: &str) -> Vec<String> {
    let mut v: Vec<String> = names.iter().map(|n| (*n).to_owned()).collect();
    v.push(format!("{set}.provenance.json"));
    v
}

/// Provenance of an output set: tool, version, commit, the output set (the
/// command), the seed and the resolved scenario (every key), so that any
/// result can be re-run. No paths or times: the same run gives the same bytes.
fn provenance(command: &str, sc: Option<&Scenario>) -> Result<(String, Vec<u8>), Failure> {
    provenance_file(command, &provenance_value(command, sc))
}

/// The provenance record of [`provenance`], to extend before it is written.
fn provenance_value(command: &str, sc: Option<&Scenario>) -> serde_json::Value {
    serde_json::json!({
        "tool": "asphalt-dem",
        "version": env!("CARGO_PKG_VERSION"),
        "commit": env!("ASPHALT_DEM_COMMIT"),
        "output_set": command,
        "seed": sc.map(|s| s.specimen.seed),
        "scenario": sc,
    })
}

/// The provenance file of set `command` holding `v`.
fn provenance_file(command: &str, v: &serde_json::Value) -> Result<(String, Vec<u8>), Failure> {
    Ok((format!("{command}.provenance.json"), json(v)?.into_bytes()))
}

/// Write a command's output set (all or nothing) and list what was written.
/// Every number written must be finite: a text output holding `NaN` or `inf`
/// is refused before anything is written.
fn write_outputs(out: &Path, command: &str, files: &Files) -> Result<(), Failure> {
    write_outputs_listing(out, command, files, true)
}

/// [`write_outputs`], listing the written files on standard output
/// (`to_stdout`) or on standard error (when standard output is JSON).
fn write_outputs_listing(
    out: &Path,
    command: &str,
    files: &Files,
    to_stdout: bool,
) -> Result<(), Failure> {
    write_set_listing(out, command, files, to_stdout).map_err(listing_failure)
}

/// A failure of [`write_set_listing`]: a non-finite number written comes
/// from the input (an overflow: exit 2), else as the write's error says.
fn listing_failure(e: io::IoError) -> Failure {
    match e {
        io::IoError::NonFinite { .. } => Failure::Input(e.to_string()),
        other => Failure::from(other),
    }
}

/// [`write_outputs_listing`] with the write's own error (which says whether
/// the set was committed).
fn write_set_listing(
    out: &Path,
    command: &str,
    files: &Files,
    to_stdout: bool,
) -> Result<(), io::IoError> {
    for (name, bytes) in files {
        if name.ends_with(".md") || name.ends_with(".py") {
            continue;
        }
        if let Some((line, word)) = io::non_finite_in(name, &String::from_utf8_lossy(bytes)) {
            return Err(io::IoError::NonFinite {
                name: name.clone(),
                line,
                word,
            });
        }
    }
    for p in io::write_set(out, command, files)? {
        if to_stdout {
            outln!("wrote {}", p.display());
        } else {
            eprintln!("wrote {}", p.display());
        }
    }
    Ok(())
}

fn stiffness(sc: &ScenarioArgs, as_json: bool) -> Result<(), Failure> {
    let s = load(sc)?;
    let r = pipeline::stiffness::stiffness_report(&s)?;
    if as_json {
        outln!("{}", json(&r)?);
    } else {
        out!("{}", pipeline::stiffness::report_text(&r));
        for note in pipeline::output::unit_notes(&s, pipeline::output::MARSHALL_KEYS)
            .into_iter()
            .chain(pipeline::output::unread_notes(&s))
        {
            outln!("{note}");
        }
    }
    Ok(())
}

fn calibrate_marshall(
    sc: &ScenarioArgs,
    as_json: bool,
    target_kn: Option<f64>,
) -> Result<(), Failure> {
    let s = load(sc)?;
    let (factor, f) = match target_kn {
        None => pipeline::calibrate_modulus_factor(&s),
        Some(t) => pipeline::calibrate_modulus_factor_to(&s, t),
    }
    .map_err(|e| located(sc, &s, e))?;
    let target = target_kn.unwrap_or(marshall::TABLE4_NO_FILM_KN);
    if as_json {
        let v = serde_json::json!({"modulus_factor": factor, "force_at_3_8mm_kn": f, "target_kn": target, "seed": s.specimen.seed});
        outln!("{}", json(&v)?);
    } else if target_kn.is_some() {
        outln!(
            "Marshall calibration (modulus: prony, this scenario's film, specimen.seed = {}): marshall.modulus_factor = {factor:.9e} gives F(3.8 mm) = {f:.6} kN (your target: {} kN); a declared calibration: a value fitted to it is not a prediction of it",
            s.specimen.seed,
            asphalt_dem::numfmt::fmt_num(target)
        );
    } else {
        outln!(
            "Marshall calibration (modulus: prony, no film, as Table 4's calibration point, specimen.seed = {}): marshall.modulus_factor = {factor:.9e} gives F(3.8 mm) = {f:.6} kN (Table 4, no film: 10.99 kN; --target-kn fits your own)",
            s.specimen.seed
        );
    }
    if !as_json {
        outln!(
            "NOTE: the factor is fitted to this one specimen: another seed packs another specimen and needs another factor (the canonical seed 2014's F(3.8 mm) lies 1.4 sd below the mean of seeds 2014–2018; docs/model.md, Seed spread)"
        );
    }
    Ok(())
}

fn calibrate_table2(sc: &ScenarioArgs, all_readings: bool, as_json: bool) -> Result<(), Failure> {
    let s = load(sc)?;
    let sum = calibrate::summary(
        &s.contact_input(),
        s.matrix_thickness_mm() * 1e-3,
        all_readings,
    )?;
    if as_json {
        outln!("{}", json(&sum)?);
    } else {
        out!("{}", calibrate::summary_text(&sum));
    }
    Ok(())
}

fn specimen(sc: &ScenarioArgs, out: &Path, with_modulus: bool) -> Result<(), Failure> {
    let s = load(sc)?;
    let graded = s.specimen.packing != asphalt_dem::specimen::Packing::MeanSize;
    let mut names = vec!["specimen.json", "specimen.vtk", "specimen.provenance.json"];
    if graded {
        names.extend(["sieve.csv", "sieve.svg"]);
    }
    if with_modulus {
        names.push("modulus.json");
    }
    prepare_out(out, "specimen", &names)?;
    let (sp, built) =
        asphalt_dem::pipeline::specimen_and_network(&s).map_err(|e| located(sc, &s, e))?;
    out!("{}", io::specimen_json::stats_text(&built.stats));
    let report = pipeline::graded::packing_report(&s, &sp, &built);
    let block = report
        .as_ref()
        .map(serde_json::to_value)
        .transpose()
        .map_err(|e| Failure::Other(format!("packing report: {e}")))?;
    let mut files = vec![
        (
            "specimen.json".to_owned(),
            io::specimen_json::specimen_json_with(&s.name, &built, block.as_ref()).into_bytes(),
        ),
        (
            "specimen.vtk".to_owned(),
            io::vtk::network_vtk(&s.name, &built.network, None, None).into_bytes(),
        ),
    ];
    if let Some(r) = &report {
        let a = &r.sieve;
        outln!(
            "sieve analysis: worst difference {:.2} percentage points over {} sieves above {} mm",
            a.worst_difference_points,
            a.rows.len(),
            asphalt_dem::numfmt::fmt_num(a.smallest_mm)
        );
        outln!(
            "mould filled: {:.4} (whole spheres {:.4}; {} particles cross the mould, by up to {:.3} mm)",
            a.volume_fraction_inside,
            a.volume_fraction_whole_spheres,
            a.particles_crossing_mould,
            a.largest_protrusion_mm
        );
        if let Some(v) = &r.volumetrics {
            outln!(
                "mix: aggregate volume fraction {:.4}, VMA {:.2} %, VFB {:.2} %, modelled particles {:.4}",
                v.aggregate_volume_fraction,
                v.vma_percent,
                v.vfb_percent,
                v.particle_volume_fraction
            );
        }
        files.push((
            "sieve.csv".to_owned(),
            pipeline::graded::sieve_csv(a).into_bytes(),
        ));
        files.push((
            "sieve.svg".to_owned(),
            pipeline::graded::sieve_svg(a, &s.gradation)?.into_bytes(),
        ));
    }
    for note in pipeline::graded::notes(&s, &built) {
        outln!("{note}");
    }
    if with_modulus {
        let m = pipeline::graded::modulus(&s, &sp, &built)
            .map_err(|e| Failure::of(e.is_input(), &e))?;
        outln!(
            "modulus: affine (Voigt) {:.4e} Pa, uniaxial compression {:.4e} Pa (ratio {:.3}), Poisson ratio {:.3}",
            m.affine_pa,
            m.uniaxial_pa,
            m.uniaxial_pa / m.affine_pa,
            m.poisson_ratio
        );
        files.push(("modulus.json".to_owned(), json(&m)?.into_bytes()));
    }
    files.push(provenance("specimen", Some(&s))?);
    write_outputs(out, "specimen", &files)
}

fn marshall_run(sc: &ScenarioArgs, out: &Path, seeds: Option<u32>) -> Result<(), Failure> {
    let s = load(sc)?;
    let (set, names) = pipeline::output::set_names(seeds.is_some(), s.failure.enabled());
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    prepare_out(out, set, &with_provenance(&names, set))?;
    let files = match seeds {
        Some(n) => {
            // A progress bar on a terminal only (indicatif draws nothing otherwise).
            let bar = asphalt_dem::progress::bar(u64::from(n), "specimens");
            let stats =
                pipeline::ensemble::ensemble(&s, n as usize, |k| bar.set_position(k as u64))
                    .map_err(|e| located(sc, &s, e))?;
            bar.finish_and_clear();
            out!("{}", pipeline::output::ensemble_text(&stats));
            print_notes(pipeline::output::scenario_notes(
                &s,
                pipeline::output::MARSHALL_KEYS,
            ));
            vec![
                (names[0].to_owned(), json(&stats)?.into_bytes()),
                provenance(set, Some(&s))?,
            ]
        }
        None => {
            let o = pipeline::simulate(&s).map_err(|e| located(sc, &s, e))?;
            out!("{}", pipeline::output::summary_text(&o));
            print_notes(pipeline::output::notes(&s, &o));
            let mut files = pipeline::output::files(&s, &o)?;
            files.push(provenance(set, Some(&s))?);
            files
        }
    };
    write_outputs(out, set, &files)
}

/// Print NOTE lines (`pipeline::output::notes` of a run, `scenario_notes`
/// of an ensemble).
fn print_notes(notes: Vec<String>) {
    for note in notes {
        outln!("{note}");
    }
}

fn its_run(sc: &ScenarioArgs, out: &Path, seeds: Option<u32>) -> Result<(), Failure> {
    let s = Scenario::load_for(
        sc.scenario.as_deref(),
        &sc.sets,
        asphalt_dem::scenario::Test::Its,
    )?;
    if let Some(n) = seeds {
        let set = pipeline::output::ITS_ENSEMBLE_SET;
        prepare_out(out, set, &with_provenance(&["ensemble.json"], set))?;
        let bar = asphalt_dem::progress::bar(u64::from(n), "specimens");
        let stats =
            pipeline::ensemble::its_ensemble(&s, n as usize, |k| bar.set_position(k as u64))
                .map_err(|e| its_located(sc, &s, e))?;
        bar.finish_and_clear();
        out!("{}", pipeline::output::ensemble_text(&stats));
        print_notes(pipeline::output::scenario_notes(
            &pipeline::its_as_run(&s),
            pipeline::output::ITS_KEYS,
        ));
        print_notes(pipeline::output::its_replaced_notes(&s));
        let mut v = provenance_value(set, Some(&s));
        v["its"] = serde_json::json!(s.its);
        let files = vec![
            ("ensemble.json".to_owned(), json(&stats)?.into_bytes()),
            provenance_file(set, &v)?,
        ];
        return write_outputs(out, set, &files);
    }
    let (_, names) = pipeline::output::set_names(false, true);
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    prepare_out(out, "its", &with_provenance(&names, "its"))?;
    let (run, o) = pipeline::simulate_its(&s).map_err(|e| its_located(sc, &s, e))?;
    if let Some(i) = &o.summary.its {
        out!(
            "indirect tensile strength ITS = 2P/(pi D h) = {:.4} MPa (P = {:.4} kN at {:.3} mm; {} degC, {} mm/min, strips {} mm, {}/{} nodes; specimen.seed = {}: one random specimen, --seeds N gives the spread){}\n",
            i.its_mpa,
            i.peak_force_kn,
            i.displacement_at_peak_mm,
            i.temperature_c,
            i.rate_mm_per_min,
            i.strip_width_mm,
            i.strip_nodes[0],
            i.strip_nodes[1],
            run.specimen.seed,
            if i.post_peak_drop {
                String::new()
            } else {
                pipeline::output::lower_bound_words(
                    o.summary
                        .failure
                        .as_ref()
                        .map_or(f64::NAN, |f| f.end_over_peak),
                    "the ITS",
                )
            }
        );
    }
    print_notes(pipeline::output::notes(&run, &o));
    print_notes(pipeline::output::its_replaced_notes(&s));
    let mut files = pipeline::output::files(&run, &o)?;
    // The scenario as given (it re-runs the same test) and what the test
    // put in place of its keys: the its section, defaults included, the
    // marshall section with the strips, the test temperature.
    let mut v = provenance_value("its", Some(&s));
    v["its"] = serde_json::json!(s.its);
    v["as_run"] = serde_json::json!({
        "marshall": run.marshall,
        "matrix_temperature_c": run.matrix.temperature_c,
    });
    files.push(provenance_file("its", &v)?);
    write_outputs(out, "its", &files)
}

/// An input error found after the scenario was read (packing, network,
/// heads, failure data), with where the value of its key came from, as the
/// scenario's own range errors say it; a derived key says what derives it.
fn with_origin(
    sc: &ScenarioArgs,
    s: &Scenario,
    input: bool,
    field: Option<&str>,
    message: String,
) -> Failure {
    if !input {
        return Failure::Other(message);
    }
    let origin = field.and_then(|f| s.origin_of(sc.scenario.as_deref(), &sc.sets, f));
    Failure::Input(match origin {
        Some(o) => format!("{message} ({o})"),
        None => message,
    })
}

/// [`with_origin`] of a pipeline error.
fn located(sc: &ScenarioArgs, s: &Scenario, e: pipeline::PipelineError) -> Failure {
    with_origin(sc, s, e.is_input(), e.field(), e.to_string())
}

/// A range error of the `its` run located like a scenario's own: a key the
/// `its` section puts in place (the strips' width, the rate, the test
/// temperature) is blamed on the `its` key that gave it.
fn its_located(sc: &ScenarioArgs, s: &Scenario, e: pipeline::PipelineError) -> Failure {
    located(sc, s, its_keys(e))
}

/// `e` with the keys the its section puts in place named as its keys (an
/// ensemble member's error too).
fn its_keys(e: pipeline::PipelineError) -> pipeline::PipelineError {
    use asphalt_dem::pipeline::PipelineError;
    match e {
        PipelineError::Member {
            seed,
            member,
            of,
            source,
        } => PipelineError::Member {
            seed,
            member,
            of,
            source: Box::new(its_keys(*source)),
        },
        PipelineError::Marshall(marshall::MarshallError::Range(mut r)) => {
            if let Some(its_key) = match r.field.as_str() {
                "marshall.strip_width_mm" => Some("its.strip_width_mm"),
                "marshall.rate_mm_per_min" => Some("its.rate_mm_per_min"),
                "matrix.temperature_c" => Some("its.temperature_c"),
                _ => None,
            } {
                r.field = its_key.to_owned();
            }
            PipelineError::Marshall(r.into())
        }
        other => other,
    }
}

fn deck(engine: Engine, sc: &ScenarioArgs, out: &Path, reference: bool) -> Result<(), Failure> {
    let s = load(sc)?;
    let (command, names, tolerance) = match engine {
        Engine::Lammps => (
            "deck-lammps",
            asphalt_dem::decks::file_names("lammps"),
            cc::LAMMPS_TOL,
        ),
        Engine::Yade => (
            "deck-yade",
            asphalt_dem::decks::file_names("yade"),
            cc::YADE_TOL,
        ),
    };
    // Per engine: the two decks share the default folder.
    let reference_name = format!("reference-{}.json", &command["deck-".len()..]);
    let mut all = names.to_vec();
    if reference {
        all.push(&reference_name);
    }
    prepare_out(out, command, &with_provenance(&all, command))?;
    let case = cc::default_case(&s)
        .map_err(|e| with_origin(sc, &s, e.is_input(), e.field(), e.to_string()))?;
    outln!("{}", cc::deck_note(&s));
    let reference = if reference {
        pipeline::check_memory(&s, pipeline::Stage::Marshall).map_err(|e| {
            with_origin(
                sc,
                &s,
                true,
                Some(&e.key),
                format!("{e}; or write the deck alone: --no-reference"),
            )
        })?;
        let (top, _, _) = cc::ours_with(&case, &s.solver)?;
        outln!(
            "reference (this solver, geometrically nonlinear): ASPHALT_DEM_REACTION_TOP_Z = {top} N at u = {} m; the engine's last such line should agree to {} relative ({reference_name})",
            asphalt_dem::numfmt::fmt_num(case.u),
            asphalt_dem::numfmt::fmt_num(tolerance)
        );
        Some(cc::deck_reference(&case, top, tolerance))
    } else {
        None
    };
    let mut files = match engine {
        Engine::Lammps => vec![
            (
                names[0].to_owned(),
                asphalt_dem::decks::lammps::data_file(&case).into_bytes(),
            ),
            (
                names[1].to_owned(),
                asphalt_dem::decks::lammps::input_script(&case).into_bytes(),
            ),
        ],
        Engine::Yade => vec![
            (
                names[0].to_owned(),
                asphalt_dem::decks::yade::network_json(&case).into_bytes(),
            ),
            (
                names[1].to_owned(),
                asphalt_dem::decks::yade::RUN_PY.as_bytes().to_vec(),
            ),
        ],
    };
    if let Some(r) = reference {
        files.push((reference_name.clone(), json(&r)?.into_bytes()));
    }
    // The scenario as given, and what the deck models in its place (as
    // `its` records its `as_run`): a deck handed on says what it holds.
    let mut v = provenance_value(command, Some(&s));
    v["as_run"] = serde_json::json!({
        "load_case": "one elastic step of the upper head under the bands, the lower band held",
        "u_m": case.u,
        "boundary": "bands",
        "band_mm": s.marshall.band_mm,
        "element_stiffness": "the Table 2 interface modulus (interface.youngs_modulus_pa), rate-independent",
        "failure_law": "none",
        "note": cc::deck_note(&s),
    });
    files.push(provenance_file(command, &v)?);
    write_outputs(out, command, &files)
}

fn crosscheck(
    engine: Engines,
    sc: &ScenarioArgs,
    out: &Path,
    mpi: Option<u32>,
    as_json: bool,
) -> Result<(), Failure> {
    let s = load(sc)?;
    require_engines(engine, mpi)?;
    let cs = CrossSet {
        out,
        set: "crosscheck",
        scenario: &s,
        options: cross_options(engine, mpi, None, None, false),
    };
    cs.prepare()?;
    if let Some(note) = cc::one_step_note(&s) {
        // With --json the standard output is the JSON alone.
        if as_json {
            eprintln!("{note}");
        } else {
            outln!("{note}");
        }
    }
    let (do_lammps, do_yade) = (engine != Engines::Yade, engine != Engines::Lammps);
    let limit = std::time::Duration::from_secs(600);
    let (stage, rows) = cs.run_engines(|stage| {
        let mut rows = Vec::new();
        for (k, (name, case)) in cc::standard_cases(&s)?.iter().enumerate() {
            let ours = cc::ours(case)?;
            if do_lammps {
                for np in process_counts(mpi) {
                    let folder = format!("lammps-case{k}");
                    let r = cc::run_lammps(case, &stage.path(&folder), np, limit)?;
                    rows.push(cc::compare(
                        &format!("lammps np={np}"),
                        name,
                        case,
                        &ours,
                        &r,
                        cc::LAMMPS_TOL,
                        &stage.final_path(&folder).join(format!("run-np{np}.log")),
                    ));
                }
            }
            if do_yade {
                let folder = format!("yade-case{k}");
                let r = cc::run_yade(case, &stage.path(&folder), limit)?;
                rows.push(cc::compare(
                    "yade",
                    name,
                    case,
                    &ours,
                    &r,
                    cc::YADE_TOL,
                    &stage.final_path(&folder).join("run.log"),
                ));
            }
        }
        Ok(rows)
    })?;
    let passed = rows.iter().all(|r| r.pass);
    print_rows(
        &cs,
        stage,
        &rows,
        as_json,
        &cc::rows_text(&rows),
        passed,
        "a comparison",
    )
}

/// An error while the engines ran: the user's input leaves nothing (the
/// staging folder goes with `stage`); an engine's failure keeps what was
/// staged as the evidence ([`cc::stage::Stage::fail`]).
fn engine_failed(stage: cc::stage::Stage, e: cc::CrossError) -> Failure {
    match e {
        cc::CrossError::Failed { .. } | cc::CrossError::Log { .. } => {
            Failure::Other(stage.fail(&e.to_string()))
        }
        // Our own solve, a deck that could not be written, the input: nothing stays.
        other => Failure::from(other),
    }
}

/// The programs a cross-check of `engine` needs, checked before any work
/// (every missing one named, exit 2): `lmp`, `mpirun` with `--mpi` N > 1,
/// `yade`. `--mpi` runs LAMMPS only, so it is refused with `--engine yade`.
fn require_engines(engine: Engines, mpi: Option<u32>) -> Result<(), Failure> {
    if engine == Engines::Yade && mpi.is_some() {
        return Err(Failure::Input(
            "--mpi: LAMMPS runs under mpirun; YADE has no MPI run here, so --mpi needs --engine lammps or all".to_owned(),
        ));
    }
    let mut needs = Vec::new();
    let mpi_what;
    if engine != Engines::Yade {
        needs.push(("LAMMPS", "lmp"));
        if let Some(n) = mpi.filter(|&n| n > 1) {
            mpi_what = format!("LAMMPS under --mpi {n}");
            needs.push((mpi_what.as_str(), "mpirun"));
        }
    }
    if engine != Engines::Lammps {
        needs.push(("YADE", "yade"));
    }
    cc::require(&needs).map_err(|e| Failure::Input(e.to_string()))
}

/// LAMMPS runs serial, and under mpirun with `--mpi` processes (once each).
fn process_counts(mpi: Option<u32>) -> Vec<usize> {
    let mut nps = vec![1];
    nps.extend(mpi.map(|n| n as usize).filter(|&n| n > 1));
    nps
}

/// The command-line options of a cross-check as its provenance records
/// them, the same five keys in every mode (null or false where the mode
/// does not take one; `u_mm` the curve's end as run, mm).
fn cross_options(
    engine: Engines,
    mpi: Option<u32>,
    points: Option<u32>,
    u_mm: Option<f64>,
    failure: bool,
) -> serde_json::Value {
    serde_json::json!({
        "engine": engine.name(),
        "mpi": mpi,
        "points": points,
        "u_mm": u_mm,
        "failure": failure,
    })
}

/// The output set of one cross-check mode beside its engines' folders: the
/// rows (`<set>.json`) and the provenance, which records the mode's options
/// so that the run can be repeated.
struct CrossSet<'a> {
    out: &'a Path,
    /// `crosscheck`, `crosscheck-curve` or `crosscheck-failure`.
    set: &'static str,
    scenario: &'a Scenario,
    /// The command-line options of the mode.
    options: serde_json::Value,
}

impl CrossSet<'_> {
    fn names(&self) -> Vec<String> {
        with_provenance(&[&format!("{}.json", self.set)], self.set)
    }

    /// Check `--out` for this set and its engines' folders before any
    /// engine runs.
    fn prepare(&self) -> Result<(), Failure> {
        prepare_out(self.out, self.set, &self.names())?;
        Ok(cc::stage::check_out(self.out, self.set)?)
    }

    /// Run the engines by `f` in this set's staging folder
    /// ([`cc::stage::Stage`]): the stage (for [`print_rows`]) and the rows,
    /// or the error, with what stays decided by [`engine_failed`].
    fn run_engines<T>(
        &self,
        f: impl FnOnce(&cc::stage::Stage) -> Result<Vec<T>, cc::CrossError>,
    ) -> Result<(cc::stage::Stage, Vec<T>), Failure> {
        let stage = cc::stage::Stage::new(self.out, self.set)?;
        match f(&stage) {
            Ok(rows) => Ok((stage, rows)),
            Err(e) => Err(engine_failed(stage, e)),
        }
    }
}

/// Print the cross-check rows (JSON or the table), then write them with the
/// provenance ([`CrossSet`]; a failed check is a result too, written before
/// the exit 1), and fail when one did not pass. With `--json` the standard
/// output is the JSON alone (the written files are listed on standard error).
fn print_rows<T: serde::Serialize>(
    cs: &CrossSet<'_>,
    stage: cc::stage::Stage,
    rows: &[T],
    as_json: bool,
    table: &str,
    passed: bool,
    what: &str,
) -> Result<(), Failure> {
    let text = json(&rows)?;
    if as_json {
        outln!("{text}");
    } else {
        out!("{table}");
    }
    let mut v = provenance_value(cs.set, Some(cs.scenario));
    v["crosscheck"] = cs.options.clone();
    let files = vec![
        (format!("{}.json", cs.set), text.into_bytes()),
        provenance_file(cs.set, &v)?,
    ];
    // The engines' folders follow the set's files (crosscheck::stage): in
    // once the set is committed (also when its write failed past the commit
    // point), else removed with the stage.
    let written = match write_set_listing(cs.out, cs.set, &files, !as_json) {
        Ok(()) => stage.commit().map_err(|e| Failure::Other(e.to_string())),
        Err(e) if e.committed() => Err(Failure::Other(match stage.commit() {
            Ok(()) => format!("{e}; the engines' folders of this run are in place"),
            Err(f) => format!("{e}; and {f}"),
        })),
        Err(e) => Err(listing_failure(e)),
    };
    if !passed {
        let verdict =
            format!("cross-check failed: {what} is outside its tolerance or did not converge");
        return Err(match written {
            Ok(()) => Failure::Other(verdict),
            Err(Failure::Input(e) | Failure::Other(e)) => {
                Failure::Other(format!("{verdict}; and writing its results failed: {e}"))
            }
        });
    }
    written
}

/// `crosscheck --failure`: brittle failure past the peak (issue 14, item 7).
fn crosscheck_failure(
    engine: Engines,
    sc: &ScenarioArgs,
    out: &Path,
    as_json: bool,
) -> Result<(), Failure> {
    use asphalt_dem::crosscheck::failure as cf;
    let s = load(sc)?;
    require_engines(engine, None)?;
    let cs = CrossSet {
        out,
        set: "crosscheck-failure",
        scenario: &s,
        options: cross_options(engine, None, None, None, true),
    };
    cs.prepare()?;
    let limit = std::time::Duration::from_secs(3600);
    let fc = cf::specimen_check(&s, cf::Schedule::default())?;
    let tol = cf::tolerance(&fc);
    let (stage, rows) = cs.run_engines(|stage| {
        let mut rows = Vec::new();
        if engine != Engines::Yade {
            let e = cf::run_lammps_failure(&fc, &stage.path("lammps-failure"), limit)?;
            rows.push(cf::compare_failure("lammps", &fc, &e, tol));
        }
        if engine != Engines::Lammps {
            let e = cf::run_yade_failure(&fc, &stage.path("yade-failure"), limit)?;
            rows.push(cf::compare_failure("yade", &fc, &e, tol));
        }
        Ok(rows)
    })?;
    let mut text: String = rows.iter().map(cf::failure_text).collect();
    text.push_str(
        "(the strengths are scaled so that the first element breaks at 1e-5 x the mean element length, where the small-strain and the engines' exact bars agree: the forces are the scaled network's, not the Marshall curve's; docs/crosscheck.md)\n",
    );
    let passed = rows.iter().all(|r| r.pass);
    // Each engine's own cascade rule (docs/crosscheck.md): LAMMPS breaks
    // every bond past its limit at an equilibrium at once, YADE's dynamics
    // one after another.
    let rule_of = |engine: &str| {
        if engine == "lammps" {
            asphalt_dem::failure::Events::AllOver
        } else {
            asphalt_dem::failure::Events::MostCritical
        }
    };
    // Only where that is what failed: the first breaks agree, untied, and
    // the peak does not.
    for r in rows.iter().filter(|r| {
        !r.pass
            && r.converged
            && r.ties == 0
            && r.ours_first.len() == cf::FIRST
            && r.ours_first == r.engine_first
            && (r.rel_peak.is_nan() || r.rel_peak > r.tolerance)
            && rule_of(&r.engine) != s.failure.events
    }) {
        let rule = asphalt_dem::failure::Events::name;
        text.push_str(&format!(
            "{}: the first breaks agree and the peak does not: {} breaks its bonds as failure.events = {} does (LAMMPS every bond past its limit at an equilibrium at once, YADE's dynamics one after another), this run used {}; where a cascade follows, the two rules give different peaks (6.3 % on the 200-particle specimen with the default bands, docs/crosscheck.md): --set failure.events={} compares like with like\n",
            r.engine,
            r.engine,
            rule(rule_of(&r.engine)),
            rule(s.failure.events),
            rule(rule_of(&r.engine))
        ));
    }
    if !passed && s.failure.strength_weibull_modulus == 0.0 {
        text.push_str(
            "without strength scatter (failure.strength_weibull_modulus = 0) near-equal strengths fail in cascades whose order the engines' dynamics and our statics may resolve differently (ties); the documented passing runs draw a scatter: --set failure.strength_weibull_modulus=4 (docs/crosscheck.md)\n",
        );
    }
    print_rows(
        &cs,
        stage,
        &rows,
        as_json,
        &text,
        passed,
        "the breaking order or a force",
    )
}

/// `crosscheck --points N [--u-mm U]`: the whole loading curve (issue 15).
fn crosscheck_curve(
    engine: Engines,
    sc: &ScenarioArgs,
    out: &Path,
    mpi: Option<u32>,
    as_json: bool,
    points: u32,
    u_mm: Option<f64>,
) -> Result<(), Failure> {
    let s = load(sc)?;
    let u = u_mm.unwrap_or(s.marshall.max_displacement_mm);
    require_engines(engine, mpi)?;
    let cs = CrossSet {
        out,
        set: "crosscheck-curve",
        scenario: &s,
        options: cross_options(engine, mpi, Some(points), Some(u), false),
    };
    cs.prepare()?;
    let (do_lammps, do_yade) = (engine != Engines::Yade, engine != Engines::Lammps);
    let limit = std::time::Duration::from_secs(3600);
    let curve = cc::curve_check(&s, points as usize, u)?;
    if s.marshall.geometry == marshall::Geometry::SmallStrain && !as_json {
        outln!(
            "NOTE: the curve checked is the co-rotational (geometrically nonlinear) one, as the engines compute it; this scenario's `marshall` runs small strain (marshall.geometry: small_strain), whose force departs from it as the displacement grows (`marshall --set marshall.geometry=corotational` gives the curve checked here)"
        );
    }
    let name = format!(
        "{} ({:?}, {:?}, {:?} stiffness)",
        s.name, s.marshall.modulus, s.marshall.formulation, s.network.stiffness
    );
    let (stage, rows) = cs.run_engines(|stage| {
        let mut rows = Vec::new();
        if do_lammps {
            for np in process_counts(mpi) {
                let dir = stage.path(&format!("lammps-curve-np{np}"));
                let e = cc::run_lammps_curve(&curve, &dir, np, limit)?;
                rows.push(cc::compare_curve(
                    &format!("lammps np={np}"),
                    &name,
                    &curve,
                    &e,
                    cc::LAMMPS_CURVE_TOL,
                ));
            }
        }
        if do_yade {
            let e = cc::run_yade_curve(&curve, &stage.path("yade-curve"), limit)?;
            rows.push(cc::compare_curve(
                "yade",
                &name,
                &curve,
                &e,
                cc::YADE_CURVE_TOL,
            ));
        }
        Ok(rows)
    })?;
    let passed = rows.iter().all(|r| r.pass);
    print_rows(
        &cs,
        stage,
        &rows,
        as_json,
        &cc::curve_rows_text(&rows),
        passed,
        "an increment",
    )
}

fn report(out: &Path, cases: &Path) -> Result<(), Failure> {
    prepare_out(out, "report", asphalt_dem::report::FILE_NAMES)?;
    let files = asphalt_dem::report::build(cases)?;
    write_outputs(out, "report", &files)
}

fn sweep_run(sc: &ScenarioArgs, out: &Path) -> Result<(), Failure> {
    let s = load(sc)?;
    let names = sweep::FILE_NAMES;
    prepare_out(out, "sweep", &with_provenance(names, "sweep"))?;
    let base = s.contact_input();
    let f5 = sweep::fig5(&base)?;
    let f6 = sweep::fig6(&base)?;
    let files = vec![
        (
            names[0].to_owned(),
            sweep::to_csv(&f5, "ef_pa", "delta_um").into_bytes(),
        ),
        (
            names[1].to_owned(),
            sweep::to_csv(&f6, "delta_um", "ef_pa").into_bytes(),
        ),
        (
            names[2].to_owned(),
            io::svg::line_chart("fig5", &sweep::fig5_chart(&f5, sweep::paper_pair(&base)))?
                .into_bytes(),
        ),
        (
            names[3].to_owned(),
            io::svg::line_chart("fig6", &sweep::fig6_chart(&f6))?.into_bytes(),
        ),
        provenance("sweep", Some(&s))?,
    ];
    write_outputs(out, "sweep", &files)
}

fn validate(sc: &ScenarioArgs) -> Result<(), Failure> {
    let s = load(sc)?;
    // What `marshall` would stop at before its first solve: the memory of
    // its specimen, network and curve, the packing and its network, the
    // heads, the failure law against every element.
    let built = pipeline::check(&s).map_err(|e| located(sc, &s, e))?;
    let text = serde_yaml::to_string(&s).map_err(|e| Failure::Other(e.to_string()))?;
    out!("{text}");
    // What was built, as comments (the text re-reads to the same scenario).
    let st = &built.stats;
    outln!(
        "# checked: {} particles (volume fraction {:.4}), {} elements, coordination mean {:.3} (min {}, max {})",
        st.nodes,
        st.volume_fraction,
        st.elements,
        st.coordination_mean,
        st.coordination_min,
        st.coordination_max
    );
    for note in pipeline::output::scenario_notes(&s, pipeline::output::MARSHALL_KEYS)
        .into_iter()
        .chain(pipeline::graded::notes(&s, &built))
    {
        outln!("# {note}");
    }
    // The extension sections the resolved scenario leaves out (failure
    // while its law is none, its at its defaults), shown as comments (the
    // text re-reads to the same scenario).
    let mut off = serde_yaml::Mapping::new();
    if s.failure.is_off() {
        off.insert(
            "failure".into(),
            serde_yaml::to_value(&s.failure).map_err(|e| Failure::Other(e.to_string()))?,
        );
    }
    if s.its.is_default() {
        off.insert(
            "its".into(),
            serde_yaml::to_value(&s.its).map_err(|e| Failure::Other(e.to_string()))?,
        );
    }
    if !off.is_empty() {
        let more = serde_yaml::to_string(&off).map_err(|e| Failure::Other(e.to_string()))?;
        outln!(
            "# Extension sections left out while off (failure: law none) or at their defaults (its); not the paper's, uncomment to change:"
        );
        for line in more.lines() {
            outln!("# {line}");
        }
    }
    Ok(())
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Stiffness { sc, json } => stiffness(&sc, json),
        Command::Calibrate {
            sc,
            marshall: true,
            json,
            target_kn,
            ..
        } => calibrate_marshall(&sc, json, target_kn),
        Command::Calibrate {
            sc,
            all_readings,
            json,
            ..
        } => calibrate_table2(&sc, all_readings, json),
        Command::Specimen { sc, out, modulus } => specimen(&sc, &out, modulus),
        Command::Marshall { sc, out, seeds } => marshall_run(&sc, &out, seeds),
        Command::Its { sc, out, seeds } => its_run(&sc, &out, seeds),
        Command::Deck {
            engine,
            sc,
            out,
            no_reference,
        } => deck(engine, &sc, &out, !no_reference),
        Command::Crosscheck {
            engine,
            sc,
            out,
            json,
            failure: true,
            ..
        } => crosscheck_failure(engine, &sc, &out, json),
        Command::Crosscheck {
            engine,
            sc,
            out,
            mpi,
            json,
            points: Some(points),
            u_mm,
            ..
        } => crosscheck_curve(engine, &sc, &out, mpi, json, points, u_mm),
        Command::Crosscheck {
            engine,
            sc,
            out,
            mpi,
            json,
            ..
        } => crosscheck(engine, &sc, &out, mpi, json),
        Command::Report { out, cases } => report(&out, &cases),
        Command::Sweep { sc, out } => sweep_run(&sc, &out),
        Command::Validate { sc } => validate(&sc),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    if let Err(m) = asphalt_dem::solver::par::check_threads_env() {
        eprintln!("error: {m}");
        return ExitCode::from(2);
    }
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(2)
        }
        Err(Failure::Other(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(1)
        }
    }
}
