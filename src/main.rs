//! Command-line interface: parses arguments and calls the library.
//! Exit codes: 0 success, 2 bad input (scenario, `--set`, arguments), 1 other failures.

use asphalt_dem::{calibrate, contact, io, scenario::Scenario, sweep};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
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
    },
    /// Virtual Marshall test: curve.csv, summary.json, curve.svg, displacement.vtk.
    Marshall {
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Run this many specimens (seeds s, s+1, ...) and report statistics.
        #[arg(long)]
        seeds: Option<usize>,
    },
    /// Write an engine deck for the default load case (the network under the heads, u = 1e-5 m).
    Deck {
        /// lammps or yade.
        engine: String,
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Output directory.
        #[arg(long, default_value = "out/deck")]
        out: PathBuf,
    },
    /// Run the real engines on the same network and compare with this solver.
    Crosscheck {
        /// lammps, yade or all.
        #[arg(long, default_value = "all")]
        engine: String,
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Work directory for decks and logs.
        #[arg(long, default_value = "out/crosscheck")]
        out: PathBuf,
        /// Also run LAMMPS under mpirun with this many processes.
        #[arg(long)]
        mpi: Option<usize>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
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
    /// Fig 5 and Fig 6 data (CSV) and plots (SVG).
    Sweep {
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
}

enum Failure {
    Input(String),
    Other(String),
}

impl From<asphalt_dem::scenario::ScenarioError> for Failure {
    fn from(e: asphalt_dem::scenario::ScenarioError) -> Self {
        Failure::Input(e.to_string())
    }
}
impl From<contact::ContactError> for Failure {
    fn from(e: contact::ContactError) -> Self {
        match e {
            contact::ContactError::Quadrature(_) => Failure::Other(e.to_string()),
            _ => Failure::Input(e.to_string()),
        }
    }
}
impl From<io::IoError> for Failure {
    fn from(e: io::IoError) -> Self {
        if e.is_input() {
            Failure::Input(e.to_string())
        } else {
            Failure::Other(e.to_string())
        }
    }
}

impl From<asphalt_dem::pipeline::PipelineError> for Failure {
    fn from(e: asphalt_dem::pipeline::PipelineError) -> Self {
        if e.is_input() {
            Failure::Input(e.to_string())
        } else {
            Failure::Other(e.to_string())
        }
    }
}

impl From<asphalt_dem::marshall::MarshallError> for Failure {
    fn from(e: asphalt_dem::marshall::MarshallError) -> Self {
        use asphalt_dem::marshall::MarshallError as M;
        match &e {
            M::Solve(_) => Failure::Other(e.to_string()),
            M::Pipeline(p) if !p.is_input() => Failure::Other(e.to_string()),
            _ => Failure::Input(e.to_string()),
        }
    }
}

fn load(a: &ScenarioArgs) -> Result<Scenario, Failure> {
    Ok(Scenario::load(a.scenario.as_deref(), &a.sets)?)
}

fn json<T: serde::Serialize>(v: &T) -> Result<String, Failure> {
    serde_json::to_string_pretty(v).map_err(|e| Failure::Other(e.to_string()))
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Stiffness { sc, json: as_json } => {
            let s = load(&sc)?;
            let r = contact::summary::stiffness_report(&s)?;
            if as_json {
                outln!("{}", json(&r)?);
            } else {
                out!("{}", contact::summary::report_text(&r));
            }
        }
        Command::Calibrate {
            sc,
            marshall: true,
            json: as_json,
            ..
        } => {
            let s = load(&sc)?;
            let (factor, f) = asphalt_dem::marshall::calibrate_modulus_factor(&s)?;
            if as_json {
                outln!(
                    "{}",
                    json(
                        &serde_json::json!({"modulus_factor": factor, "force_at_3_8mm_kn": f, "target_kn": asphalt_dem::marshall::TABLE4_NO_FILM_KN})
                    )?
                );
            } else {
                outln!(
                    "Marshall calibration: marshall.modulus_factor = {factor:.9} gives F(3.8 mm) = {f:.6} kN (Table 4, no film: 10.99 kN)"
                );
            }
        }
        Command::Calibrate {
            sc,
            all_readings,
            json: as_json,
            ..
        } => {
            let s = load(&sc)?;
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
        }
        Command::Specimen { sc, out } => {
            let s = load(&sc)?;
            io::preflight(&out, &["specimen.json", "specimen.vtk"])?;
            let (_, built) = asphalt_dem::pipeline::specimen_and_network(&s)?;
            out!("{}", io::specimen_json::stats_text(&built.stats));
            let files = vec![
                (
                    "specimen.json".to_owned(),
                    io::specimen_json::specimen_json(&s.name, &built).into_bytes(),
                ),
                (
                    "specimen.vtk".to_owned(),
                    io::vtk::network_vtk(&s.name, &built.network, None).into_bytes(),
                ),
            ];
            for p in io::write_set(&out, "specimen", &files)? {
                outln!("wrote {}", p.display());
            }
        }
        Command::Marshall { sc, out, seeds } => {
            let s = load(&sc)?;
            let (set, names) = asphalt_dem::marshall::output::set_names(seeds.is_some());
            io::preflight(&out, names)?;
            let files = match seeds {
                Some(n) => {
                    // A progress bar on a terminal only (indicatif draws nothing otherwise).
                    let bar = if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
                        indicatif::ProgressBar::new(n.max(1) as u64)
                    } else {
                        indicatif::ProgressBar::hidden()
                    };
                    bar.set_message("specimens");
                    let stats = asphalt_dem::marshall::ensemble::ensemble(&s, n.max(1), |k| {
                        bar.set_position(k as u64)
                    })?;
                    bar.finish_and_clear();
                    out!("{}", asphalt_dem::marshall::output::ensemble_text(&stats));
                    vec![("ensemble.json".to_owned(), json(&stats)?.into_bytes())]
                }
                None => {
                    let o = asphalt_dem::marshall::simulate(&s)?;
                    out!("{}", asphalt_dem::marshall::output::summary_text(&o));
                    asphalt_dem::marshall::output::files(&s, &o)?
                }
            };
            for p in io::write_set(&out, set, &files)? {
                outln!("wrote {}", p.display());
            }
        }
        Command::Deck { engine, sc, out } => {
            let s = load(&sc)?;
            io::preflight(&out, asphalt_dem::decks::file_names(&engine))?;
            let case = asphalt_dem::crosscheck::default_case(&s)
                .map_err(|e| Failure::Other(e.to_string()))?;
            let files = match engine.as_str() {
                "lammps" => vec![
                    (
                        "network.data".to_owned(),
                        asphalt_dem::decks::lammps::data_file(&case).into_bytes(),
                    ),
                    (
                        "in.network".to_owned(),
                        asphalt_dem::decks::lammps::input_script(&case).into_bytes(),
                    ),
                ],
                "yade" => vec![
                    (
                        "network.json".to_owned(),
                        asphalt_dem::decks::yade::network_json(&case).into_bytes(),
                    ),
                    (
                        "run.py".to_owned(),
                        asphalt_dem::decks::yade::RUN_PY.as_bytes().to_vec(),
                    ),
                ],
                other => {
                    return Err(Failure::Input(format!(
                        "deck engine `{other}`: allowed values are lammps, yade"
                    )));
                }
            };
            for p in io::write_set(&out, &format!("deck-{engine}"), &files)? {
                outln!("wrote {}", p.display());
            }
        }
        Command::Crosscheck {
            engine,
            sc,
            out,
            mpi,
            json: as_json,
        } => {
            use asphalt_dem::crosscheck as cc;
            let s = load(&sc)?;
            if !matches!(engine.as_str(), "lammps" | "yade" | "all") {
                return Err(Failure::Input(format!(
                    "--engine {engine}: allowed values are lammps, yade, all"
                )));
            }
            io::preflight(&out, &[])?;
            let (do_lammps, do_yade) = (engine != "yade", engine != "lammps");
            let limit = std::time::Duration::from_secs(600);
            let mut rows = Vec::new();
            let cases = [
                (
                    "default specimen".to_owned(),
                    cc::default_case(&s).map_err(|e| Failure::Other(e.to_string()))?,
                ),
                (
                    "fcc lattice 3x3x3".to_owned(),
                    cc::fcc_case(3, 10e-3, 7.15e4, 1e-5),
                ),
                (
                    "cubic columns 4x4x6".to_owned(),
                    cc::cubic_columns_case(4, 6, 10e-3, 7.15e4, 1e-5).0,
                ),
            ];
            for (k, (name, case)) in cases.iter().enumerate() {
                let ours = cc::ours(case).map_err(|e| Failure::Other(e.to_string()))?;
                if do_lammps {
                    let mut nps = vec![1];
                    if let Some(n) = mpi {
                        nps.push(n);
                    }
                    for np in nps {
                        let dir = out.join(format!("lammps-case{k}"));
                        let r = cc::run_lammps(case, &dir, np, limit)
                            .map_err(|e| Failure::Other(e.to_string()))?;
                        rows.push(cc::compare(
                            &format!("lammps np={np}"),
                            name,
                            case,
                            &ours,
                            &r,
                            1e-6,
                            &dir.join(format!("run-np{np}.log")),
                        ));
                    }
                }
                if do_yade {
                    let dir = out.join(format!("yade-case{k}"));
                    let r = cc::run_yade(case, &dir, limit)
                        .map_err(|e| Failure::Other(e.to_string()))?;
                    rows.push(cc::compare(
                        "yade",
                        name,
                        case,
                        &ours,
                        &r,
                        1e-5,
                        &dir.join("run.log"),
                    ));
                }
            }
            if as_json {
                outln!("{}", json(&rows)?);
            } else {
                outln!(
                    "{:<14} {:<20} {:>22} {:>22} {:>10} {:>10} {:>9} {:>6}",
                    "engine",
                    "case",
                    "ours F_top N",
                    "engine F_top N",
                    "rel F",
                    "rel u",
                    "converged",
                    "pass"
                );
                for r in &rows {
                    outln!(
                        "{:<14} {:<20} {:>22.15e} {:>22.15e} {:>10.2e} {:>10.2e} {:>9} {:>6}",
                        r.engine,
                        r.case,
                        r.ours_force,
                        r.engine_force,
                        r.rel_force,
                        r.rel_displacement,
                        r.converged,
                        r.pass
                    );
                }
            }
            if rows.iter().any(|r| !r.pass) {
                return Err(Failure::Other(
                    "cross-check failed: a comparison is outside its tolerance or did not converge"
                        .into(),
                ));
            }
        }
        Command::Report { out, cases } => {
            io::preflight(&out, asphalt_dem::report::FILE_NAMES)?;
            let files =
                asphalt_dem::report::build(&cases).map_err(|e| Failure::Other(e.to_string()))?;
            for p in io::write_set(&out, "report", &files)? {
                outln!("wrote {}", p.display());
            }
        }
        Command::Sweep { sc, out } => {
            let s = load(&sc)?;
            io::preflight(&out, sweep::FILE_NAMES)?;
            let base = s.contact_input();
            let f5 = sweep::fig5(&base)?;
            let f6 = sweep::fig6(&base)?;
            let files = vec![
                (
                    "fig5_k_vs_delta.csv".to_owned(),
                    sweep::to_csv(&f5, "ef_pa", "delta_um").into_bytes(),
                ),
                (
                    "fig6_k_vs_ef.csv".to_owned(),
                    sweep::to_csv(&f6, "delta_um", "ef_pa").into_bytes(),
                ),
                (
                    "fig5_k_vs_delta.svg".to_owned(),
                    io::svg::line_chart("fig5", &sweep::fig5_chart(&f5))?.into_bytes(),
                ),
                (
                    "fig6_k_vs_ef.svg".to_owned(),
                    io::svg::line_chart("fig6", &sweep::fig6_chart(&f6))?.into_bytes(),
                ),
            ];
            for p in io::write_set(&out, "sweep", &files)? {
                outln!("wrote {}", p.display());
            }
        }
    }
    Ok(())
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
