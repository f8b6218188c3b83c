//! Cross-check with the real engines: write the decks, run LAMMPS (and, in a
//! later step, YADE) as subprocesses with a time limit, check their own
//! convergence, parse their reaction force and final positions, and compare
//! with this crate's geometrically nonlinear solve of the same network.

#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "node, element and tetrahedron ids are u32: specimens are validated below 2^31 particles and the memory check refuses networks anywhere near 2^32 entries; engine atom ids parsed from their dumps are positive integers"
)]

pub mod failure;
pub mod heads;
pub mod stage;

use crate::decks::{self, LoadCase};
use crate::network::Network;
use crate::solver::corotational;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Why a cross-check could not be made.
#[derive(Debug, thiserror::Error)]
pub enum CrossError {
    /// The engine is not installed.
    #[error(
        "engine {engine} not found (looked for `{program}` on PATH); install it, e.g. `apt-get install -y --no-install-recommends lammps yade`"
    )]
    Missing {
        /// Engine name.
        engine: &'static str,
        /// Program looked for.
        program: String,
    },
    /// Programs a cross-check needs are not installed (all of them named,
    /// found before any work).
    #[error(
        "not found on PATH: {missing}; install them, e.g. `apt-get install -y --no-install-recommends {packages}`; nothing was run or written"
    )]
    NotInstalled {
        /// Each missing program with what needs it.
        missing: String,
        /// The Debian packages that hold them.
        packages: String,
    },
    /// The engine failed or timed out.
    #[error("engine {engine} failed: {why} (log: {log})")]
    Failed {
        /// Engine.
        engine: &'static str,
        /// What happened.
        why: String,
        /// Log file.
        log: String,
    },
    /// An engine's log could not be made or read.
    #[error("engine {engine}: {path}: {source}")]
    Log {
        /// Engine.
        engine: &'static str,
        /// The log file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// Writing the deck failed.
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
    /// Building our network failed.
    #[error(transparent)]
    Pipeline(#[from] crate::pipeline::PipelineError),
    /// The heads could not be placed.
    #[error(transparent)]
    Marshall(#[from] crate::marshall::MarshallError),
    /// Our co-rotational solve failed.
    #[error("asphalt-dem's own solve of the load case failed: {0}")]
    Ours(#[from] crate::solver::SolveError),
}

impl CrossError {
    /// The scenario key an input error is about, if one.
    pub fn field(&self) -> Option<&str> {
        match self {
            CrossError::Pipeline(e) => e.field(),
            CrossError::Marshall(e) => e.field(),
            _ => None,
        }
    }

    /// Is this the user's input or environment (exit code 2: a missing
    /// engine, a bad scenario) rather than a failure of the tool or an engine?
    pub fn is_input(&self) -> bool {
        match self {
            CrossError::Missing { .. } | CrossError::NotInstalled { .. } => true,
            CrossError::Failed { .. } | CrossError::Log { .. } | CrossError::Ours(_) => false,
            CrossError::Io(e) => e.is_input(),
            CrossError::Pipeline(e) => e.is_input(),
            CrossError::Marshall(e) => e.is_input(),
        }
    }
}

/// One engine's answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EngineResult {
    /// Force on the upper head, z, N.
    pub force_top: f64,
    /// Force on the lower head, z, N.
    pub force_bottom: f64,
    /// Final node positions, m.
    #[serde(skip)]
    pub positions: Vec<[f64; 3]>,
    /// The engine's own convergence criterion was met.
    pub converged: bool,
    /// The engine's version as it prints it.
    pub version: String,
    /// Wall time, s.
    #[serde(skip)]
    pub seconds: f64,
}

/// A comparison row.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Comparison {
    /// Engine (and process count).
    pub engine: String,
    /// Case name.
    pub case: String,
    /// Our upper-head force, N (JSON `ours_force_n`).
    #[serde(rename = "ours_force_n")]
    pub ours_force: f64,
    /// The engine's, N (JSON `engine_force_n`).
    #[serde(rename = "engine_force_n")]
    pub engine_force: f64,
    /// |Δ force| / |ours|.
    pub rel_force: f64,
    /// max |Δ displacement| / max |our displacement|.
    pub rel_displacement: f64,
    /// The engine converged.
    pub converged: bool,
    /// Required relative agreement.
    pub tolerance: f64,
    /// Agreement within the tolerance and converged.
    pub pass: bool,
    /// Engine version.
    pub version: String,
    /// Engine log file.
    pub log: String,
}

/// Check, before any work, that every program of `needs` — (what needs it,
/// program) — is on PATH; the error names every one that is not.
///
/// # Errors
///
/// [`CrossError::NotInstalled`] listing the missing programs.
pub fn require(needs: &[(&str, &str)]) -> Result<(), CrossError> {
    let missing: Vec<&(&str, &str)> = needs
        .iter()
        .filter(|(_, program)| which(program).is_none())
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    fn package(program: &str) -> &str {
        match program {
            "lmp" => "lammps",
            "mpirun" => "openmpi-bin",
            other => other,
        }
    }
    Err(CrossError::NotInstalled {
        missing: missing
            .iter()
            .map(|(what, program)| format!("`{program}` ({what})"))
            .collect::<Vec<_>>()
            .join(", "),
        packages: missing
            .iter()
            .map(|(_, program)| package(program))
            .collect::<Vec<_>>()
            .join(" "),
    })
}

/// Find a program on PATH.
pub fn which(program: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(program))
        .find(|p| p.is_file())
}

fn run_with_timeout(
    mut cmd: Command,
    limit: Duration,
    engine: &'static str,
    log: &Path,
) -> Result<(), CrossError> {
    let fail = |why: String| CrossError::Failed {
        engine,
        why,
        log: log.display().to_string(),
    };
    let log_err = |source| CrossError::Log {
        engine,
        path: log.display().to_string(),
        source,
    };
    let logf = std::fs::File::create(log).map_err(log_err)?;
    let errf = logf.try_clone().map_err(log_err)?;
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::from(logf))
        .stderr(Stdio::from(errf))
        .spawn()
        .map_err(|e| fail(format!("cannot start: {e}")))?;
    let t0 = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(status)) if status.success() => return Ok(()),
            Ok(Some(status)) => return Err(fail(format!("exited with {status}"))),
            Ok(None) if t0.elapsed() > limit => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(fail(format!(
                    "time limit of {} s exceeded",
                    limit.as_secs()
                )));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(20)),
            Err(e) => return Err(fail(e.to_string())),
        }
    }
}

/// An engine's log as text.
fn read_log(engine: &'static str, log: &Path) -> Result<String, CrossError> {
    std::fs::read_to_string(log).map_err(|source| CrossError::Log {
        engine,
        path: log.display().to_string(),
        source,
    })
}

/// The number after the last line starting with `key` in an engine's output.
fn last_value(text: &str, key: &str) -> Option<f64> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix(key))
        .filter_map(|v| v.trim().parse::<f64>().ok())
        .next_back()
}

/// Positions from `id x y z` lines (ids start at `first_id`); `None` unless
/// every one of the `n` nodes is present.
fn read_positions<'a>(
    lines: impl Iterator<Item = &'a str>,
    n: usize,
    first_id: usize,
) -> Option<Vec<[f64; 3]>> {
    let mut positions = vec![[f64::NAN; 3]; n];
    for l in lines {
        let v: Vec<f64> = l
            .split_whitespace()
            .filter_map(|x| x.parse().ok())
            .collect();
        if v.len() == 4 && v[0] >= first_id as f64 {
            let id = v[0] as usize - first_id;
            if id < n {
                positions[id] = [v[1], v[2], v[3]];
            }
        }
    }
    positions
        .iter()
        .all(|p| !p[0].is_nan())
        .then_some(positions)
}

/// Run LAMMPS on `case` in `dir` with `np` MPI processes (1: no mpirun).
///
/// # Errors
///
/// `CrossError` when an engine is missing or fails, a deck cannot be written, or our own solve fails.
pub fn run_lammps(
    case: &LoadCase,
    dir: &Path,
    np: usize,
    limit: Duration,
) -> Result<EngineResult, CrossError> {
    run_lammps_script(case, dir, np, limit, decks::lammps::input_script(case))
}

/// [`run_lammps`] with a given input script (one step or a curve).
fn run_lammps_script(
    case: &LoadCase,
    dir: &Path,
    np: usize,
    limit: Duration,
    script: String,
) -> Result<EngineResult, CrossError> {
    let lmp = which("lmp").ok_or(CrossError::Missing {
        engine: "lammps",
        program: "lmp".into(),
    })?;
    crate::io::write_set(
        dir,
        "crosscheck-lammps",
        &[
            (
                "network.data".into(),
                decks::lammps::data_file(case).into_bytes(),
            ),
            ("in.network".into(), script.into_bytes()),
        ],
    )?;
    let log = dir.join(format!("run-np{np}.log"));
    let mut cmd = if np > 1 {
        let mpirun = which("mpirun").ok_or(CrossError::Missing {
            engine: "lammps",
            program: "mpirun".into(),
        })?;
        let mut c = Command::new(mpirun);
        c.args(["--oversubscribe", "-np", &np.to_string()])
            .arg(&lmp);
        c.env("OMPI_ALLOW_RUN_AS_ROOT", "1")
            .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1");
        c
    } else {
        Command::new(&lmp)
    };
    cmd.args([
        "-in",
        "in.network",
        "-log",
        &format!("log-np{np}.lammps"),
        "-nocite",
    ])
    .current_dir(dir);
    let t0 = Instant::now();
    run_with_timeout(cmd, limit, "lammps", &log)?;
    let seconds = t0.elapsed().as_secs_f64();
    let fail = |why: String| CrossError::Failed {
        engine: "lammps",
        why,
        log: log.display().to_string(),
    };
    let text = read_log("lammps", &log)?;
    let grab = |key: &str| {
        last_value(&text, key).ok_or_else(|| fail(format!("no `{key}` line in the output")))
    };
    let force_top = grab("ASPHALT_DEM_REACTION_TOP_Z")?;
    let force_bottom = grab("ASPHALT_DEM_REACTION_BOTTOM_Z")?;
    let converged = text.contains("Stopping criterion = force tolerance");
    let version = text
        .lines()
        .find_map(|l| l.strip_prefix("LAMMPS (").and_then(|v| v.strip_suffix(')')))
        .unwrap_or("unknown")
        .to_owned();
    let dump = std::fs::read_to_string(dir.join("final.dump"))
        .map_err(|e| fail(format!("final.dump: {e}")))?;
    // The dump's atom lines follow "ITEM: ATOMS"; LAMMPS ids start at 1.
    let atoms = dump.split("ITEM: ATOMS").nth(1).unwrap_or("");
    let positions = read_positions(atoms.lines().skip(1), case.network.nodes.len(), 1)
        .ok_or_else(|| fail("final.dump lacks some atoms".into()))?;
    Ok(EngineResult {
        force_top,
        force_bottom,
        positions,
        converged,
        version,
        seconds,
    })
}

/// Run YADE (`yade -n -x run.py`) on `case` in `dir`.
///
/// # Errors
///
/// `CrossError` when an engine is missing or fails, a deck cannot be written, or our own solve fails.
pub fn run_yade(case: &LoadCase, dir: &Path, limit: Duration) -> Result<EngineResult, CrossError> {
    run_yade_json(case, dir, limit, decks::yade::network_json(case))
}

/// [`run_yade`] with a given `network.json` (one step or a curve).
fn run_yade_json(
    case: &LoadCase,
    dir: &Path,
    limit: Duration,
    json: String,
) -> Result<EngineResult, CrossError> {
    let yade = which("yade").ok_or(CrossError::Missing {
        engine: "yade",
        program: "yade".into(),
    })?;
    crate::io::write_set(
        dir,
        "crosscheck-yade",
        &[
            ("network.json".into(), json.into_bytes()),
            ("run.py".into(), decks::yade::RUN_PY.as_bytes().to_vec()),
        ],
    )?;
    let log = dir.join("run.log");
    let mut cmd = Command::new(yade);
    cmd.args(["-n", "-x", "run.py"]).current_dir(dir);
    let t0 = Instant::now();
    let status = run_with_timeout(cmd, limit, "yade", &log);
    let seconds = t0.elapsed().as_secs_f64();
    let fail = |why: String| CrossError::Failed {
        engine: "yade",
        why,
        log: log.display().to_string(),
    };
    let text = read_log("yade", &log)?;
    let converged = match status {
        Ok(()) => true,
        Err(CrossError::Failed { why, .. }) if why.contains("exit status: 3") => false,
        Err(e) => return Err(e),
    };
    let grab = |key: &str| {
        last_value(&text, key).ok_or_else(|| fail(format!("no `{key}` line in the output")))
    };
    let force_top = grab("ASPHALT_DEM_REACTION_TOP_Z")?;
    let force_bottom = grab("ASPHALT_DEM_REACTION_BOTTOM_Z")?;
    let unbalanced = grab("ASPHALT_DEM_UNBALANCED")?;
    let version = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("Welcome to Yade "))
        .unwrap_or("unknown")
        .trim()
        .to_owned();
    let pos = std::fs::read_to_string(dir.join("final_positions.txt"))
        .map_err(|e| fail(format!("final_positions.txt: {e}")))?;
    let positions = read_positions(pos.lines(), case.network.nodes.len(), 0)
        .ok_or_else(|| fail("final_positions.txt lacks some bodies".into()))?;
    Ok(EngineResult {
        force_top,
        force_bottom,
        positions,
        converged: converged && unbalanced < decks::yade::UNBALANCED_TOL,
        version,
        seconds,
    })
}

/// Our geometrically nonlinear answer: (upper-head force, displacements, seconds).
///
/// # Errors
///
/// `CrossError` when an engine is missing or fails, a deck cannot be written, or our own solve fails.
pub fn ours(case: &LoadCase) -> Result<(f64, Vec<f64>, f64), CrossError> {
    ours_with(case, &crate::solver::SolverConfig::default())
}

/// [`ours`] with a chosen linear solver (the bench compares them).
///
/// # Errors
///
/// `CrossError` when the Newton solve fails.
pub fn ours_with(
    case: &LoadCase,
    cfg: &crate::solver::SolverConfig,
) -> Result<(f64, Vec<f64>, f64), CrossError> {
    let net = &case.network;
    let n = net.nodes.len();
    let mut pres = vec![false; 3 * n];
    let mut u0 = vec![0.0; 3 * n];
    for &i in case.top.iter().chain(&case.bottom) {
        for a in 0..3 {
            pres[3 * i as usize + a] = true;
        }
    }
    for &i in &case.top {
        u0[3 * i as usize + 2] = -case.u;
    }
    for &i in &case.rollers {
        pres[3 * i as usize] = true;
        pres[3 * i as usize + 1] = true;
    }
    if let Some((h, ids)) = &case.affine {
        for &i in ids {
            let x = net.nodes[i as usize];
            for a in 0..3 {
                pres[3 * i as usize + a] = true;
                u0[3 * i as usize + a] = h[a][0] * x[0] + h[a][1] * x[1] + h[a][2] * x[2];
            }
        }
    }
    let umax = u0.iter().fold(case.u, |m, v| m.max(v.abs()));
    let scale = net.elements.iter().map(|e| e.k_n).fold(0.0, f64::max) * umax;
    let t0 = Instant::now();
    let eq = corotational::solve(
        &net.nodes,
        &net.elements,
        &pres,
        &u0,
        1e-13 * scale,
        50,
        cfg,
        &mut None,
    )?;
    let secs = t0.elapsed().as_secs_f64();
    let fz = corotational::node_forces_z(&net.nodes, &eq.u, &net.elements, &eq.force);
    let top: f64 = case.top.iter().map(|&i| fz[i as usize]).sum();
    Ok((top, eq.u, secs))
}

/// What `deck` writes beside a deck (`reference-<engine>.json`): this solver's answer
/// for the deck's load case, for a user who runs the engine by hand.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DeckReference {
    /// What the numbers are.
    pub what: &'static str,
    /// The engine's output line to compare (its last one).
    pub engine_line: &'static str,
    /// This solver's upper-head reaction along z, N ([`ours`]).
    pub reaction_top_z_n: f64,
    /// The upper head's displacement, m (downwards).
    pub u_m: f64,
    /// Upper- and lower-head nodes.
    pub head_nodes: [usize; 2],
    /// Nodes and elements of the network.
    pub nodes: usize,
    /// Connection elements.
    pub elements: usize,
    /// The relative agreement `crosscheck` requires of this engine.
    pub tolerance_relative: f64,
}

/// The `reference-<engine>.json` of a deck of `case`, `top` from [`ours`].
pub fn deck_reference(case: &LoadCase, top: f64, tolerance: f64) -> DeckReference {
    DeckReference {
        what: "this solver's geometrically nonlinear equilibrium of the deck's load case (upper-head nodes moved down by u_m, lower-head nodes held): the upper head's reaction along z, to compare with the engine's last ASPHALT_DEM_REACTION_TOP_Z line",
        engine_line: "ASPHALT_DEM_REACTION_TOP_Z",
        reaction_top_z_n: top,
        u_m: case.u,
        head_nodes: [case.top.len(), case.bottom.len()],
        nodes: case.network.nodes.len(),
        elements: case.network.elements.len(),
        tolerance_relative: tolerance,
    }
}

/// Required relative agreement with LAMMPS (force and displacements).
pub const LAMMPS_TOL: f64 = 1e-6;
/// Required relative agreement with YADE (its damped relaxation stops at an
/// unbalanced-force ratio of 1e-9).
pub const YADE_TOL: f64 = 1e-5;
/// Required relative agreement with LAMMPS along a loading curve (issue 15:
/// at every increment, up to the Marshall end point).
pub const LAMMPS_CURVE_TOL: f64 = 1e-9;
/// Required relative agreement with YADE along a loading curve.
pub const YADE_CURVE_TOL: f64 = 1e-6;
/// Bar stiffness of the lattice cases, N/m (Table 2, no film).
pub const LATTICE_K: f64 = 7.15e4;
/// Lattice constant of the lattice cases, m.
pub const LATTICE_A: f64 = 10e-3;
/// Displacement of the upper head in every standard case, m (an elastic step).
pub const STEP_U: f64 = 1e-5;

/// The FCC block of the standard cases (3 × 3 × 3 cells).
pub fn standard_fcc() -> LoadCase {
    fcc_case(3, LATTICE_A, LATTICE_K, STEP_U)
}

/// The simple cubic columns of the standard cases (4 × 4 × 6) with their closed form.
pub fn standard_columns() -> (LoadCase, f64) {
    cubic_columns_case(4, 6, LATTICE_A, LATTICE_K, STEP_U)
}

/// The cross-check's load cases, defined once for the CLI, the tests and the
/// bench: the scenario's specimen, an FCC block, simple cubic columns.
///
/// # Errors
///
/// `CrossError` when an engine is missing or fails, a deck cannot be written, or our own solve fails.
pub fn standard_cases(
    sc: &crate::scenario::Scenario,
) -> Result<Vec<(String, LoadCase)>, CrossError> {
    let case = default_case(sc)?;
    Ok(vec![
        (specimen_label(sc, case.network.nodes.len()), case),
        ("fcc lattice 3x3x3".to_owned(), standard_fcc()),
        ("cubic columns 4x4x6".to_owned(), standard_columns().0),
    ])
}

/// The name of the scenario's specimen case: "default specimen" where the
/// network and its load case are the built-in scenario's (what
/// [`default_case`] reads: particles, sieve curve, film, interface, matrix,
/// readings, specimen, network, the bands); a changed one (`--set`) keeps
/// the built-in name, so it is called "changed default specimen" with its
/// particle count; else the scenario's name with the count.
fn specimen_label(sc: &crate::scenario::Scenario, particles: usize) -> String {
    let c = crate::scenario::Scenario::canonical();
    let same = sc.particle == c.particle
        && sc.gradation == c.gradation
        && sc.film == c.film
        && sc.interface == c.interface
        && sc.matrix == c.matrix
        && sc.readings == c.readings
        && sc.specimen == c.specimen
        && sc.network == c.network
        && sc.marshall.band_mm.to_bits() == c.marshall.band_mm.to_bits();
    if same {
        "default specimen".to_owned()
    } else if sc.name == c.name {
        format!("changed default specimen ({particles} particles)")
    } else {
        format!("{} specimen ({particles} particles)", sc.name)
    }
}

/// The comparison rows as a text table.
pub fn rows_text(rows: &[Comparison]) -> String {
    let w = rows.iter().map(|r| r.case.len()).fold(20, usize::max);
    let mut o = format!(
        "{:<14} {:<w$} {:>22} {:>22} {:>10} {:>10} {:>9} {:>6}\n",
        "engine", "case", "ours F_top N", "engine F_top N", "rel F", "rel u", "converged", "pass"
    );
    for r in rows {
        o.push_str(&format!(
            "{:<14} {:<w$} {:>22.15e} {:>22.15e} {:>10.2e} {:>10.2e} {:>9} {:>6}\n",
            r.engine,
            r.case,
            r.ours_force,
            r.engine_force,
            r.rel_force,
            r.rel_displacement,
            r.converged,
            r.pass
        ));
    }
    let failed = rows.iter().filter(|r| !r.pass).count();
    let tols: Vec<String> = rows
        .iter()
        .map(|r| format!("{:e}", r.tolerance))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    o.push_str(&if failed == 0 {
        format!(
            "verdict: pass: all {} comparisons converged with rel F and rel u within their tolerances ({})\n",
            rows.len(),
            tols.join(", ")
        )
    } else {
        format!(
            "verdict: FAIL: {failed} of {} comparisons not converged or outside their tolerances ({})\n",
            rows.len(),
            tols.join(", ")
        )
    });
    o
}

/// Compare an engine's answer with ours.
pub fn compare(
    engine: &str,
    name: &str,
    case: &LoadCase,
    ours: &(f64, Vec<f64>, f64),
    r: &EngineResult,
    tol: f64,
    log: &Path,
) -> Comparison {
    let (f, u, _) = ours;
    let mut max_u: f64 = 0.0;
    let mut max_d: f64 = 0.0;
    for (i, p) in r.positions.iter().enumerate() {
        for a in 0..3 {
            let ue = p[a] - case.network.nodes[i][a];
            max_u = max_u.max(u[3 * i + a].abs());
            max_d = max_d.max((ue - u[3 * i + a]).abs());
        }
    }
    let rel_force = ((r.force_top - f) / f).abs();
    let rel_displacement = max_d / max_u;
    Comparison {
        engine: engine.to_owned(),
        case: name.to_owned(),
        ours_force: *f,
        engine_force: r.force_top,
        rel_force,
        rel_displacement,
        converged: r.converged,
        tolerance: tol,
        pass: r.converged && rel_force <= tol && rel_displacement <= tol,
        version: r.version.clone(),
        log: log.display().to_string(),
    }
}

/// What `deck` says of its deck against the scenario: the deck is the
/// network of [`default_case`], one elastic step under the bands, so the
/// scenario's time dependence, heads and failure are not in it; and which
/// engine check covers more of the scenario, where one does.
pub fn deck_note(sc: &crate::scenario::Scenario) -> String {
    let mut note = format!(
        "NOTE: the deck is the scenario's specimen and network with the element stiffness of the Table 2 interface modulus, loaded by one elastic step of 1e-5 m under the bands: a check of the network, not the Marshall curve; {}",
        further_check(sc)
    );
    let left = left_out(sc);
    if !left.is_empty() {
        note.push_str("; of this scenario it leaves out ");
        note.push_str(&left.join(", "));
    }
    note
}

/// What the one-step `crosscheck` says where the scenario's heads are not
/// the bands or its elements fail (what its step leaves out, as in
/// [`deck_note`]), else nothing: the check passes on the network alone, so
/// a pass says nothing of those. (The time-dependent modulus of the
/// canonical scenario alone is not worth a line: docs/crosscheck.md says
/// the step takes the Table 2 modulus.)
pub fn one_step_note(sc: &crate::scenario::Scenario) -> Option<String> {
    if sc.marshall.boundary == crate::marshall::Boundary::Bands && !sc.failure.enabled() {
        return None;
    }
    let left = left_out(sc);
    Some(format!(
        "NOTE: the one-step check loads the scenario's network with the element stiffness of the Table 2 interface modulus by one elastic step of 1e-5 m under the bands, so it leaves out {}: it checks the network, not those; {}",
        left.join(", "),
        further_check(sc)
    ))
}

/// The parts of the scenario a one-step deck leaves out ([`deck_note`]).
fn left_out(sc: &crate::scenario::Scenario) -> Vec<String> {
    use crate::marshall::{Boundary, ModulusSource};
    let mut left = Vec::new();
    if sc.marshall.modulus == ModulusSource::Prony {
        left.push(format!(
            "the time-dependent modulus (marshall.modulus: prony, so matrix.temperature_c = {} and marshall.rate_mm_per_min = {})",
            crate::numfmt::fmt_num(sc.matrix.temperature_c),
            crate::numfmt::fmt_num(sc.marshall.rate_mm_per_min)
        ));
    }
    if sc.marshall.boundary != Boundary::Bands {
        left.push(format!(
            "marshall.boundary: {} (the deck holds the bands of marshall.band_mm)",
            crate::numfmt::plain(&sc.marshall.boundary)
        ));
    }
    if sc.failure.enabled() {
        left.push(format!(
            "failure.law: {}",
            crate::numfmt::plain(&sc.failure.law)
        ));
    }
    left
}

/// Which engine check covers more of the scenario than one step.
fn further_check(sc: &crate::scenario::Scenario) -> &'static str {
    use crate::failure::Law;
    use crate::marshall::Boundary;
    if sc.marshall.boundary != Boundary::Bands {
        "the engine checks along a curve load the bands (`crosscheck --points N`; docs/crosscheck.md)"
    } else if sc.failure.law == Law::Brittle {
        "`crosscheck --failure` runs the engines on this brittle network past its peak (docs/crosscheck.md)"
    } else if sc.failure.enabled() {
        "no engine check covers linear softening (`crosscheck --failure` takes brittle elements)"
    } else {
        "`crosscheck --points N` runs the engines along the whole curve (docs/crosscheck.md)"
    }
}

/// The default specimen's load case: the canonical network with its Table 2
/// element stiffness, the Marshall heads, u = 1e-5 m (an elastic step).
///
/// # Errors
///
/// `CrossError` when an engine is missing or fails, a deck cannot be written, or our own solve fails.
pub fn default_case(sc: &crate::scenario::Scenario) -> Result<LoadCase, CrossError> {
    let (_, built) = crate::pipeline::specimen_and_network(sc)?;
    let radius = 0.5e-3 * sc.specimen.diameter_mm;
    let hd = crate::marshall::loading::heads(
        &built.network.nodes,
        radius,
        sc.marshall.band_mm * 1e-3,
        sc.marshall.band_mm,
    )?;
    Ok(LoadCase {
        network: built.network,
        top: hd.top,
        bottom: hd.bottom,
        u: 1e-5,
        rollers: Vec::new(),
        affine: None,
    })
}

/// An FCC nearest-neighbour lattice block (n × n × n cubic cells, lattice
/// constant a, bar stiffness k) compressed by u between its top and bottom
/// layers.
pub fn fcc_case(n: usize, a: f64, k: f64, u: f64) -> LoadCase {
    let mut nodes = Vec::new();
    let basis = [
        [0.0, 0.0, 0.0],
        [0.5, 0.5, 0.0],
        [0.5, 0.0, 0.5],
        [0.0, 0.5, 0.5],
    ];
    for i in 0..=n {
        for j in 0..=n {
            for l in 0..=n {
                for b in basis {
                    let p = [
                        (i as f64 + b[0]) * a,
                        (j as f64 + b[1]) * a,
                        (l as f64 + b[2]) * a,
                    ];
                    if p.iter().all(|&x| x <= n as f64 * a + 1e-12) {
                        nodes.push(p);
                    }
                }
            }
        }
    }
    let radii = vec![0.25 * a; nodes.len()];
    let nn = a / std::f64::consts::SQRT_2;
    let mut elements = Vec::new();
    for i in 0..nodes.len() {
        for j in i + 1..nodes.len() {
            let d: f64 = (0..3)
                .map(|c| (nodes[i][c] - nodes[j][c]).powi(2))
                .sum::<f64>()
                .sqrt();
            if (d - nn).abs() < 1e-9 * a {
                elements.push(crate::network::Element::new(
                    i as u32, j as u32, &nodes, &radii, k,
                ));
            }
        }
    }
    let zmax = n as f64 * a;
    let top = (0..nodes.len())
        .filter(|&i| nodes[i][2] > zmax - 1e-9 * a)
        .map(|i| i as u32)
        .collect();
    let bottom = (0..nodes.len())
        .filter(|&i| nodes[i][2] < 1e-9 * a)
        .map(|i| i as u32)
        .collect();
    LoadCase {
        network: Network {
            nodes,
            radii,
            elements,
        },
        top,
        bottom,
        u,
        rollers: Vec::new(),
        affine: None,
    }
}

/// A simple cubic lattice of `side` × `side` columns and `layers` layers
/// (spacing a, bar stiffness k; vertical and horizontal bars), compressed by u
/// between its top and bottom layers. Closed form (columns in series; the
/// horizontal bars stay unstretched even geometrically nonlinearly):
/// F = side² k u / (layers − 1). Laterally it is a mechanism, so our solver
/// holds the free nodes' x and y (`rollers`); the engines need no constraint.
pub fn cubic_columns_case(side: usize, layers: usize, a: f64, k: f64, u: f64) -> (LoadCase, f64) {
    let mut nodes = Vec::new();
    for l in 0..layers {
        for y in 0..side {
            for x in 0..side {
                nodes.push([x as f64 * a, y as f64 * a, l as f64 * a]);
            }
        }
    }
    let id = |x: usize, y: usize, l: usize| (l * side * side + y * side + x) as u32;
    let radii = vec![0.25 * a; nodes.len()];
    let mut elements = Vec::new();
    for l in 0..layers {
        for y in 0..side {
            for x in 0..side {
                if l + 1 < layers {
                    elements.push(crate::network::Element::new(
                        id(x, y, l),
                        id(x, y, l + 1),
                        &nodes,
                        &radii,
                        k,
                    ));
                }
                if x + 1 < side {
                    elements.push(crate::network::Element::new(
                        id(x, y, l),
                        id(x + 1, y, l),
                        &nodes,
                        &radii,
                        k,
                    ));
                }
                if y + 1 < side {
                    elements.push(crate::network::Element::new(
                        id(x, y, l),
                        id(x, y + 1, l),
                        &nodes,
                        &radii,
                        k,
                    ));
                }
            }
        }
    }
    let per = side * side;
    let top: Vec<u32> = ((layers - 1) * per..layers * per)
        .map(|i| i as u32)
        .collect();
    let bottom: Vec<u32> = (0..per).map(|i| i as u32).collect();
    let rollers: Vec<u32> = (per..(layers - 1) * per).map(|i| i as u32).collect();
    let exact = per as f64 * k * u / (layers - 1) as f64;
    (
        LoadCase {
            network: Network {
                nodes,
                radii,
                elements,
            },
            top,
            bottom,
            u,
            rollers,
            affine: None,
        },
        exact,
    )
}

/// An FCC nearest-neighbour block (n³ cubic cells, lattice constant a, bar
/// stiffness k) under a homogeneous deformation u = H x: every surface node is
/// displaced affinely and held; interior nodes are free. FCC is
/// centrosymmetric, so the affine field is the equilibrium (also geometrically
/// nonlinearly) and an interior atom's virial stress has a closed form; its
/// small-strain limit gives C11 = 2k/a, C12 = C44 = k/a.
pub fn fcc_affine_case(n: usize, a: f64, k: f64, h: [[f64; 3]; 3]) -> LoadCase {
    let mut c = fcc_case(n, a, k, 0.0);
    let lim = n as f64 * a;
    let on_surface = |p: &[f64; 3]| p.iter().any(|&x| x < 1e-9 * a || x > lim - 1e-9 * a);
    let surface: Vec<u32> = (0..c.network.nodes.len())
        .filter(|&i| on_surface(&c.network.nodes[i]))
        .map(|i| i as u32)
        .collect();
    // One node stays in each head group (u = 0, so the head moves add nothing;
    // both are also strained) so the decks' head commands stay valid.
    c.top.truncate(1);
    c.bottom.truncate(1);
    c.affine = Some((h, surface));
    c
}

/// Virial stress tensor of the node nearest the block centre from final
/// positions: σ = (1/Ω) Σ over its bonds of ½ f l lᵀ / l, Ω = a³/4,
/// f = k (l − l0) (tension positive).
pub fn central_virial(case: &LoadCase, positions: &[[f64; 3]], a: f64) -> [[f64; 3]; 3] {
    let net = &case.network;
    let mut c = [0.0; 3];
    for p in &net.nodes {
        for q in 0..3 {
            c[q] += p[q] / net.nodes.len() as f64;
        }
    }
    let d2 = |p: &[f64; 3]| (0..3).map(|q| (p[q] - c[q]).powi(2)).sum::<f64>();
    let centre = (0..net.nodes.len())
        .min_by(|&x, &y| d2(&net.nodes[x]).total_cmp(&d2(&net.nodes[y])))
        .unwrap_or(0) as u32;
    let omega = a * a * a / 4.0;
    let mut s = [[0.0; 3]; 3];
    for e in net
        .elements
        .iter()
        .filter(|e| e.i == centre || e.j == centre)
    {
        let (pi, pj) = (positions[e.i as usize], positions[e.j as usize]);
        let d = [pj[0] - pi[0], pj[1] - pi[1], pj[2] - pi[2]];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let f = e.k_n * (l - e.length);
        for r in 0..3 {
            for q in 0..3 {
                s[r][q] += 0.5 * f * d[r] * d[q] / l / omega;
            }
        }
    }
    s
}

/// The whole loading curve of a scenario, to compare with the engines
/// (issue 15): our co-rotational Marshall curve in `points` increments to
/// `u_mm`, with each increment's springs, on the scenario's specimen under
/// its bands.
#[derive(Debug, Clone)]
pub struct CurveCheck {
    /// The network and heads (u = the last increment).
    pub case: LoadCase,
    /// The increments: displacement and springs.
    pub increments: Vec<decks::lammps::Increment>,
    /// Our force on the upper head after each increment, N.
    pub ours: Vec<f64>,
    /// Our node displacements after the last increment, m (3 per node).
    pub ours_u: Vec<f64>,
    /// Our wall time, s.
    pub seconds: f64,
}

/// Refuse a scenario whose `marshall.boundary` is not `bands` (the engines'
/// decks drive the bands' nodes): the error names the boundary given
/// (`rigid_heads`, `strips`) and allows `bands` `why`.
///
/// # Errors
///
/// A `CrossError` of the user's input naming `marshall.boundary`.
pub(crate) fn require_bands(sc: &crate::scenario::Scenario, why: &str) -> Result<(), CrossError> {
    if sc.marshall.boundary == crate::marshall::Boundary::Bands {
        return Ok(());
    }
    let given = crate::numfmt::plain(&sc.marshall.boundary);
    Err(
        crate::marshall::MarshallError::from(crate::material::RangeError::choice(
            "marshall.boundary",
            &given,
            format!("bands {why}"),
        ))
        .into(),
    )
}

/// Build the curve check: the scenario's network, `marshall.geometry:
/// corotational` (needs `boundary: bands`) with its formulation and
/// modulus, `points` steps to `u_mm`.
///
/// # Errors
///
/// `CrossError` when the network or our curve fails (a bad scenario is the
/// user's input).
pub fn curve_check(
    sc: &crate::scenario::Scenario,
    points: usize,
    u_mm: f64,
) -> Result<CurveCheck, CrossError> {
    use crate::material::RangeError;
    require_bands(
        sc,
        "with crosscheck --points (the curve is the co-rotational one, which has bands only)",
    )?;
    if sc.failure.enabled() {
        return Err(crate::marshall::MarshallError::from(RangeError::choice(
            "failure.law",
            &crate::numfmt::plain(&sc.failure.law),
            "none with crosscheck --points (the curve cross-check loads the engines with elastic springs; failure has crosscheck --failure)",
        ))
        .into());
    }
    let radius_mm = 0.5 * sc.specimen.diameter_mm;
    if !(u_mm.is_finite() && u_mm > 0.0 && u_mm < radius_mm) {
        return Err(crate::marshall::MarshallError::from(RangeError::new(
            "--u-mm",
            u_mm,
            format!("(0, {radius_mm}) mm (the specimen radius)"),
        ))
        .into());
    }
    let mut s = sc.clone();
    s.marshall.geometry = crate::marshall::Geometry::Corotational;
    s.marshall.steps = points;
    s.marshall.max_displacement_mm = u_mm;
    // The curve's own summary is not compared: a window over the whole
    // curve keeps its validation satisfied for any --points and --u-mm.
    s.marshall.stage2_window_mm = [0.0, u_mm];
    let (_, built) = crate::pipeline::specimen_and_network(&s)?;
    let t0 = Instant::now();
    let o = crate::pipeline::simulate_path(
        &s,
        built,
        Some(crate::marshall::run::run_corotational_recording),
    )?;
    let seconds = t0.elapsed().as_secs_f64();
    let c = &o.curve;
    let increments = c
        .springs
        .iter()
        .zip(c.u.iter().skip(1))
        .map(|(sp, &u)| decks::lammps::Increment {
            u,
            springs: sp.clone(),
        })
        .collect();
    let ours_u = c
        .displacement
        .iter()
        .flat_map(|d| d.iter().copied())
        .collect();
    Ok(CurveCheck {
        case: LoadCase {
            network: o.built.network,
            top: o.heads.top,
            bottom: o.heads.bottom,
            u: u_mm * 1e-3,
            rollers: Vec::new(),
            affine: None,
        },
        increments,
        ours: c.f_top[1..].to_vec(),
        ours_u,
        seconds,
    })
}

/// An engine's curve: the upper-head force per increment, the final
/// positions, whether every increment met the engine's own criterion.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineCurve {
    /// Upper-head force after each increment, N.
    pub force_top: Vec<f64>,
    /// Lower-head force after each increment, N.
    pub force_bottom: Vec<f64>,
    /// Every increment converged on the engine's own criterion.
    pub converged: bool,
    /// The final result (last increment) as a single-step answer.
    pub last: EngineResult,
}

/// `ASPHALT_DEM_STEP k top bottom [unbalanced ok]` lines in order:
/// (top, bottom, ok), `ok` the fifth field when there is one (YADE), else true.
fn step_lines(text: &str) -> Vec<(f64, f64, bool)> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix("ASPHALT_DEM_STEP"))
        .filter_map(|rest| {
            let v: Vec<f64> = rest
                .split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect();
            #[allow(clippy::float_cmp, reason = "the flag is printed as 0 or 1")]
            let ok = v.get(4).is_none_or(|f| *f == 1.0);
            (v.len() >= 3).then(|| (v[1], v[2], ok))
        })
        .collect()
}

/// Run LAMMPS on the curve in `dir` with `np` processes.
///
/// # Errors
///
/// `CrossError` when LAMMPS is missing or fails, or prints fewer increments.
pub fn run_lammps_curve(
    cc: &CurveCheck,
    dir: &Path,
    np: usize,
    limit: Duration,
) -> Result<EngineCurve, CrossError> {
    let script = decks::lammps::curve_script(&cc.case, &cc.increments);
    let last = run_lammps_script(&cc.case, dir, np, limit, script)?;
    let log = dir.join(format!("run-np{np}.log"));
    let text = read_log("lammps", &log)?;
    let steps = step_lines(&text);
    // Each minimisation's stopping criterion precedes its STEP line.
    let mut criteria = Vec::new();
    let mut current = "";
    for l in text.lines() {
        if let Some(c) = l.trim().strip_prefix("Stopping criterion = ") {
            current = c;
        }
        if l.trim().starts_with("ASPHALT_DEM_STEP") {
            criteria.push(current == "force tolerance");
        }
    }
    engine_curve(cc, steps, criteria.iter().all(|c| *c), last, "lammps", &log)
}

/// Run YADE on the curve in `dir`.
///
/// # Errors
///
/// `CrossError` when YADE is missing or fails, or prints fewer increments.
pub fn run_yade_curve(
    cc: &CurveCheck,
    dir: &Path,
    limit: Duration,
) -> Result<EngineCurve, CrossError> {
    let json = decks::yade::curve_json(&cc.case, &cc.increments);
    let last = run_yade_json(&cc.case, dir, limit, json)?;
    let log = dir.join("run.log");
    let text = read_log("yade", &log)?;
    let steps = step_lines(&text);
    let converged = last.converged && steps.iter().all(|s| s.2);
    engine_curve(cc, steps, converged, last, "yade", &log)
}

fn engine_curve(
    cc: &CurveCheck,
    steps: Vec<(f64, f64, bool)>,
    converged: bool,
    last: EngineResult,
    engine: &'static str,
    log: &Path,
) -> Result<EngineCurve, CrossError> {
    if steps.len() != cc.increments.len() {
        return Err(CrossError::Failed {
            engine,
            why: format!(
                "printed {} of {} increments",
                steps.len(),
                cc.increments.len()
            ),
            log: log.display().to_string(),
        });
    }
    Ok(EngineCurve {
        force_top: steps.iter().map(|s| s.0).collect(),
        force_bottom: steps.iter().map(|s| s.1).collect(),
        converged,
        last,
    })
}

/// One engine's agreement with our curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurveComparison {
    /// Engine (and process count).
    pub engine: String,
    /// Case name.
    pub case: String,
    /// Increments.
    pub points: usize,
    /// Final head displacement, mm.
    pub u_mm: f64,
    /// (u mm, ours N, engine N, relative difference) per increment.
    pub rows: Vec<[f64; 4]>,
    /// Largest relative force difference over the increments.
    pub worst_rel_force: f64,
    /// max |Δ displacement| / max |our displacement| after the last increment.
    pub rel_displacement: f64,
    /// Every increment converged.
    pub converged: bool,
    /// Required agreement.
    pub tolerance: f64,
    /// Within the tolerance at every increment and converged.
    pub pass: bool,
    /// Engine version.
    pub version: String,
}

/// Compare an engine's curve with ours.
pub fn compare_curve(
    engine: &str,
    name: &str,
    cc: &CurveCheck,
    e: &EngineCurve,
    tol: f64,
) -> CurveComparison {
    let rows: Vec<[f64; 4]> = cc
        .increments
        .iter()
        .zip(&cc.ours)
        .zip(&e.force_top)
        .map(|((inc, &o), &f)| [inc.u * 1e3, o, f, ((f - o) / o).abs()])
        .collect();
    let worst = rows.iter().map(|r| r[3]).fold(0.0, f64::max);
    // Every increment within the tolerance (a NaN fails; a max would drop it).
    let all_within = rows.iter().all(|r| r[3] <= tol);
    let last = compare(
        engine,
        name,
        &cc.case,
        &(
            cc.ours.last().copied().unwrap_or(f64::NAN),
            cc.ours_u.clone(),
            0.0,
        ),
        &e.last,
        tol,
        Path::new(""),
    );
    let pass = e.converged && all_within && last.rel_displacement <= tol;
    CurveComparison {
        engine: engine.to_owned(),
        case: name.to_owned(),
        points: rows.len(),
        u_mm: cc.case.u * 1e3,
        rows,
        worst_rel_force: worst,
        rel_displacement: last.rel_displacement,
        converged: e.converged,
        tolerance: tol,
        pass,
        version: e.last.version.clone(),
    }
}

/// The curve comparisons as a text table: every increment, then each
/// engine's worst difference.
pub fn curve_rows_text(rows: &[CurveComparison]) -> String {
    let mut o = format!(
        "{:<14} {:>8} {:>24} {:>24} {:>10}\n",
        "engine", "u mm", "ours F_top N", "engine F_top N", "rel F"
    );
    for r in rows {
        for x in &r.rows {
            o.push_str(&format!(
                "{:<14} {:>8.4} {:>24.15e} {:>24.15e} {:>10.2e}\n",
                r.engine, x[0], x[1], x[2], x[3]
            ));
        }
    }
    for r in rows {
        o.push_str(&format!(
            "{}: {} increments to {} mm, worst rel F {:.2e}, rel u (last) {:.2e}, converged {}, required {:e}: {}\n",
            r.engine,
            r.points,
            r.u_mm,
            r.worst_rel_force,
            r.rel_displacement,
            r.converged,
            r.tolerance,
            if r.pass { "pass" } else { "FAIL" }
        ));
    }
    o
}
