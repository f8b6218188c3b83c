//! The orchestration layer: the forward sequence of §3 as plain function
//! calls, scenario → specimen → network (element stiffness from the contact
//! model) → Marshall test, plus what runs a scenario as a whole: memory
//! checks, seed ensembles, the Marshall calibration and the output files.
//! The domain modules below never see a [`Scenario`]: [`Scenario`] builds
//! their typed inputs, this module wires them (docs/architecture.md).
//!
//! | file | what |
//! |---|---|
//! | [`ensemble`] | statistics over seeds |
//! | [`output`] | the Marshall output files |
//! | [`stiffness`] | what `asphalt-dem stiffness` reports |
//! | [`graded`] | what `specimen` adds for a graded specimen: sieve analysis, volumetrics, modulus |

pub mod ensemble;
pub mod graded;
pub mod output;
pub mod stiffness;

use crate::budget::{BudgetError, Need};
use crate::marshall::{self, MarshallError, ModulusSource, Outcome};
use crate::network::{self, Built, NetworkError};
use crate::scenario::Scenario;
use crate::specimen::{self, Specimen, SpecimenError};

/// Why the specimen or network could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PipelineError {
    /// Packing failed.
    #[error(transparent)]
    Specimen(#[from] SpecimenError),
    /// Network failed.
    #[error(transparent)]
    Network(#[from] NetworkError),
    /// The run cannot fit in the available memory.
    #[error(transparent)]
    Budget(#[from] BudgetError),
    /// The Marshall test failed.
    #[error(transparent)]
    Marshall(#[from] MarshallError),
    /// One member of a seed ensemble failed.
    #[error("specimen seed {seed} (member {member} of {of} of the ensemble): {source}")]
    Member {
        /// Its specimen seed.
        seed: u64,
        /// Its place, from 1.
        member: usize,
        /// Members.
        of: usize,
        /// What failed.
        source: Box<PipelineError>,
    },
    /// An iteration stopped without converging.
    #[error(
        "{what} did not converge in {iterations} iterations (last relative change {}); allowed: inputs for which F(3.8 mm) grows with the modulus factor",
        crate::numfmt::fmt_num(*last_change)
    )]
    NotConverged {
        /// What iterated.
        what: &'static str,
        /// Iterations made.
        iterations: usize,
        /// Relative change of the last iteration.
        last_change: f64,
    },
}

impl PipelineError {
    /// The scenario key an input error is about, if one (to say where its
    /// value came from: [`crate::scenario::Scenario::origin_of`]).
    pub fn field(&self) -> Option<&str> {
        match self {
            PipelineError::Specimen(e) => e.field(),
            PipelineError::Network(e) => e.field(),
            PipelineError::Marshall(e) => e.field(),
            PipelineError::Member { source, .. } => source.field(),
            PipelineError::Budget(_) | PipelineError::NotConverged { .. } => None,
        }
    }

    /// Is this the user's input (exit code 2) rather than a failure of the code?
    pub fn is_input(&self) -> bool {
        match self {
            PipelineError::Specimen(_) | PipelineError::Budget(_) => true,
            PipelineError::Network(n) => n.is_input(),
            PipelineError::Marshall(m) => m.is_input(),
            PipelineError::Member { source, .. } => source.is_input(),
            PipelineError::NotConverged { .. } => false,
        }
    }
}

/// What a command computes, for its memory estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Specimen, network and its rigidity check.
    Network,
    /// Network, then the Marshall curve.
    Marshall,
}

/// The unknowns of the rigidity check, the largest system of a run:
/// 3 a node less the six 3-2-1 constraints (`n` the expected particle count).
#[allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "an estimate from a non-negative particle count validated below 2^31"
)]
fn unknowns(n: f64) -> usize {
    (3.0 * n.max(0.0) - 6.0).max(0.0) as usize
}

/// The memory the scenario's run of `stage` needs, by key (lower bounds: [`crate::budget`]).
pub fn memory_needs(sc: &Scenario, stage: Stage) -> Vec<Need> {
    let n = specimen::expected_particles(&sc.specimen, &sc.gradation);
    let count = crate::numfmt::fmt_num(n.round());
    let (count_key, count_value, advice) = match sc.specimen.packing {
        specimen::Packing::MeanSize => (
            "specimen.particles",
            sc.specimen.particles.to_string(),
            "fewer particles",
        ),
        specimen::Packing::File => (
            "specimen.file",
            format!(
                "{} ({count} particles)",
                sc.specimen.file.as_deref().unwrap_or("")
            ),
            "a smaller packing",
        ),
        // The count grows like φ V / d_min³: the smallest size drives it.
        specimen::Packing::Polydisperse => match sc.specimen.min_diameter_mm {
            Some(d) => (
                "specimen.min_diameter_mm",
                format!("{} (about {count} particles)", crate::numfmt::fmt_num(d)),
                "a larger smallest particle, a lower target_volume_fraction or a smaller cylinder",
            ),
            None => (
                "gradation.cutoff_mm",
                format!(
                    "{} (about {count} particles)",
                    crate::numfmt::fmt_num(sc.gradation.cutoff_mm)
                ),
                "a larger cut-off, a lower target_volume_fraction or a smaller cylinder",
            ),
        },
    };
    // A curve with failure is solved directly up to a larger size (the
    // network stage's rigidity check keeps the usual switch).
    let solver = match stage {
        Stage::Marshall => {
            crate::marshall::curve_solver(sc.solver, sc.failure.enabled(), sc.marshall.geometry)
        }
        Stage::Network => sc.solver,
    };
    let (solver_bytes, solver_what) = if solver.iterative_for(unknowns(n)) {
        let deflation = if solver.deflation > 0 {
            crate::budget::deflation_bytes(
                n,
                solver.deflation,
                crate::solver::linear::DEFLATION_DIRECTIONS,
            )
        } else {
            0.0
        };
        (
            crate::budget::network_multigrid_bytes(n) + deflation,
            "the network and the multigrid hierarchy of its stiffness",
        )
    } else {
        (
            crate::budget::network_factor_bytes(n),
            "the network and the sparse Cholesky factor of its stiffness",
        )
    };
    let mut needs = vec![
        Need {
            key: "specimen.diameter_mm".into(),
            value: crate::numfmt::fmt_num(sc.specimen.diameter_mm),
            bytes: specimen::memory_bytes(
                &sc.specimen,
                &sc.gradation,
                sc.particle_diameter_mm() * 1e-3,
                n,
            ),
            what: "the packing's particles and cell list",
            advice: "a smaller cylinder",
        },
        Need {
            key: count_key.into(),
            value: count_value,
            bytes: solver_bytes + crate::budget::network_build_bytes(n),
            what: solver_what,
            advice,
        },
    ];
    if stage == Stage::Marshall {
        needs.push(Need {
            key: "marshall.steps".into(),
            value: sc.marshall.steps.to_string(),
            bytes: sc.marshall.steps as f64 * crate::budget::BYTES_PER_STEP,
            what: "the force-displacement curve and its outputs",
            advice: "fewer steps",
        });
        if sc.failure.enabled() {
            // The damage series: up to FRAMES + 2 frames and the peak step's
            // buffer, each the node displacements and every element's ω
            // (about 5 elements a node).
            needs.push(Need {
                key: "failure.law".into(),
                value: serde_yaml::to_string(&sc.failure.law)
                    .unwrap_or_default()
                    .trim()
                    .to_owned(),
                bytes: (crate::failure::FRAMES + 3) as f64 * (3.0 + 5.0) * 8.0 * n,
                what: "the damage series (damage_*.vtk frames)",
                advice: "a smaller specimen",
            });
        }
    }
    needs
}

/// Check [`memory_needs`] against the memory available now.
///
/// # Errors
///
/// `BudgetError` naming the key of the largest need when the run cannot fit in the available memory.
pub fn check_memory(sc: &Scenario, stage: Stage) -> Result<(), BudgetError> {
    crate::budget::check(&memory_needs(sc, stage), crate::budget::available())
}

/// Pack the specimen and build its network.
///
/// # Errors
///
/// `PipelineError` when the specimen, the network or the Marshall run fails, the run cannot fit in memory, or an iteration does not converge.
pub fn specimen_and_network(sc: &Scenario) -> Result<(Specimen, Built), PipelineError> {
    check_memory(sc, Stage::Network)?;
    build_network(sc)
}

/// [`specimen_and_network`] without its memory check (the caller made it).
fn build_network(sc: &Scenario) -> Result<(Specimen, Built), PipelineError> {
    let sp = specimen::build(
        &sc.specimen,
        sc.particle_diameter_mm() * 1e-3,
        &sc.gradation,
    )?;
    let built = network::build(
        &sp,
        &sc.network,
        &sc.contact_input(),
        sc.films(),
        &sc.solver,
    )?;
    Ok((sp, built))
}

/// Check the memory of a Marshall run, then run it on an already built network.
///
/// # Errors
///
/// `PipelineError` when the specimen, the network or the Marshall run fails, the run cannot fit in memory, or an iteration does not converge.
pub fn simulate_on(sc: &Scenario, built: Built) -> Result<Outcome, PipelineError> {
    simulate_path(sc, built, None)
}

/// [`simulate_on`] through a chosen solution path (`None`: the one the
/// scenario's geometry selects); the tests compare the paths.
///
/// # Errors
///
/// `PipelineError` when the specimen, the network or the Marshall run fails, the run cannot fit in memory, or an iteration does not converge.
pub fn simulate_path(
    sc: &Scenario,
    built: Built,
    path: Option<marshall::run::Path>,
) -> Result<Outcome, PipelineError> {
    check_memory(sc, Stage::Marshall)?;
    Ok(with_conditions(
        sc,
        marshall::simulate(&sc.marshall_input(), built, path)?,
        None,
    ))
}

/// `o` with `summary.conditions` filled from the scenario it ran, and a
/// graded specimen's mix as packed from its `report`.
fn with_conditions(
    sc: &Scenario,
    mut o: Outcome,
    report: Option<&graded::PackingReport>,
) -> Outcome {
    let mix = report.map(|r| marshall::summary::MixAsPacked {
        packing: sc.specimen.packing,
        sieve_worst_difference_points: r.sieve.worst_difference_points,
        sieves: r.sieve.rows.len(),
        mould_filled_fraction: r.sieve.volume_fraction_inside,
        vma_percent: r.volumetrics.as_ref().map(|v| v.vma_percent),
        vfb_percent: r.volumetrics.as_ref().map(|v| v.vfb_percent),
    });
    o.summary.conditions = Some(marshall::summary::Conditions {
        temperature_c: sc.matrix.temperature_c,
        rate_mm_per_min: sc.marshall.rate_mm_per_min,
        specimen_mm: [sc.specimen.diameter_mm, sc.specimen.height_mm],
        seed: sc.specimen.seed,
        particles: o.built.stats.nodes,
        elements: o.built.stats.elements,
        boundary: sc.marshall.boundary,
        modulus: sc.marshall.modulus,
        steps: sc.marshall.steps,
        max_displacement_mm: sc.marshall.max_displacement_mm,
        failure_law: sc.failure.law,
        mix,
    });
    o
}

/// What `validate` checks: everything [`simulate`] would stop at before
/// its first solve — the memory, the packing and its network, the heads,
/// the failure law against every element — without running the test.
/// Returns the network it built (`validate` prints its counts).
///
/// # Errors
///
/// The `PipelineError` [`simulate`] would stop with before its first solve.
pub fn check(sc: &Scenario) -> Result<Built, PipelineError> {
    check_memory(sc, Stage::Marshall)?;
    let (_, built) = build_network(sc)?;
    marshall::check(&sc.marshall_input(), &built)?;
    Ok(built)
}

/// Build the specimen and network, then run the Marshall test.
///
/// # Errors
///
/// `PipelineError` when the specimen, the network or the Marshall run fails, the run cannot fit in memory, or an iteration does not converge.
pub fn simulate(sc: &Scenario) -> Result<Outcome, PipelineError> {
    check_memory(sc, Stage::Marshall)?;
    let (sp, built) = build_network(sc)?;
    let report = graded::packing_report(sc, &sp, &built);
    drop(sp);
    Ok(with_conditions(
        sc,
        marshall::simulate(&sc.marshall_input(), built, None)?,
        report.as_ref(),
    ))
}

/// The scenario as the indirect tensile test runs it: the `marshall` section
/// with the strips and the `its` rate (`stage2_window_mm` the whole stroke:
/// not read), `matrix.temperature_c` the test's.
pub fn its_as_run(sc: &Scenario) -> Scenario {
    let mut s = sc.clone();
    s.marshall = sc.its.loading(&sc.marshall);
    // Not read by the test (no stage II is reported): the whole stroke, so
    // that a shorter stroke needs no window of its own.
    s.marshall.stage2_window_mm = [0.0, s.marshall.max_displacement_mm];
    s.matrix.temperature_c = sc.its.temperature_c;
    s
}

/// The indirect tensile test (EN 12697-23, [`crate::its`]) of the scenario:
/// its strips, rate and temperature on the scenario's specimen, network and
/// failure law. Returns the scenario as run (the `marshall` section with the
/// strips, `matrix.temperature_c` the test's) and its outcome with
/// `summary.its` filled.
///
/// # Errors
///
/// `PipelineError` when failure is off (a linear model has no peak) or the run fails.
pub fn simulate_its(sc: &Scenario) -> Result<(Scenario, Outcome), PipelineError> {
    its_needs_failure(sc)?;
    let s = its_as_run(sc);
    // The failure section against the strips, before the specimen is packed.
    marshall::validate_failure(&s.marshall, &s.failure, s.specimen.diameter_mm)
        .map_err(MarshallError::from)?;
    let mut o = simulate(&s)?;
    let (peak, at, drop) = match &o.summary.failure {
        Some(f) => (f.peak_force_kn, f.flow_mm, f.post_peak_drop),
        None => (0.0, 0.0, false),
    };
    o.summary.its = Some(crate::its::ItsSummary {
        its_mpa: crate::its::strength_mpa(peak * 1e3, s.specimen.diameter_mm, s.specimen.height_mm),
        peak_force_kn: peak,
        displacement_at_peak_mm: at,
        temperature_c: s.its.temperature_c,
        rate_mm_per_min: s.its.rate_mm_per_min,
        strip_width_mm: s.its.strip_width_mm,
        strip_nodes: [o.heads.top.len(), o.heads.bottom.len()],
        post_peak_drop: drop,
    });
    Ok((s, o))
}

/// The indirect tensile test needs a failure law (a linear model has no peak).
///
/// # Errors
///
/// `PipelineError` naming `failure.law` when it is `none`.
pub fn its_needs_failure(sc: &Scenario) -> Result<(), PipelineError> {
    if sc.failure.enabled() {
        return Ok(());
    }
    Err(MarshallError::from(crate::material::RangeError::choice(
        "failure.law",
        "none",
        "brittle or linear_softening for the its command (a linear model has no peak)",
    ))
    .into())
}

/// Most iterations of [`calibrate_modulus_factor`].
pub const CALIBRATION_ITERATIONS: usize = 50;

/// The declared Marshall calibration: the multiplier s of eqn (1) for which
/// the no-film specimen gives Table 4's 10.99 kN at 3.8 mm (fixed point on
/// s ← s · 10.99 / F(s); F is nearly proportional to s, so it converges in a
/// few iterations to a relative change below 1e-13). An error when it does not.
///
/// # Errors
///
/// `PipelineError` when the specimen, the network or the Marshall run fails, the run cannot fit in memory, or an iteration does not converge.
pub fn calibrate_modulus_factor(sc: &Scenario) -> Result<(f64, f64), PipelineError> {
    let mut s = sc.clone();
    s.film.thickness_um = Some(0.0);
    s.marshall.modulus = ModulusSource::Prony;
    calibrate_modulus_factor_to(&s, marshall::TABLE4_NO_FILM_KN)
}

/// The user's calibration: the `marshall.modulus_factor` that gives this
/// scenario as it is (its film; `marshall.modulus: prony`, the only modulus
/// the factor scales) F(3.8 mm) = `target_kn`. Returns (factor, F at 3.8 mm
/// in kN).
///
/// # Errors
///
/// As [`calibrate_modulus_factor`]; a target that is not positive and finite
/// is a `RangeError` on `--target-kn`, `marshall.modulus: table2` one on
/// `marshall.modulus`, a failure law one on `failure.law`.
pub fn calibrate_modulus_factor_to(
    sc: &Scenario,
    target_kn: f64,
) -> Result<(f64, f64), PipelineError> {
    if !(target_kn.is_finite() && target_kn > 0.0) {
        return Err(MarshallError::Range(crate::material::RangeError::new(
            "--target-kn",
            target_kn,
            "(0, +inf) kN: the force at 3.8 mm to fit",
        ))
        .into());
    }
    if sc.marshall.modulus != ModulusSource::Prony {
        return Err(MarshallError::Range(crate::material::RangeError::choice(
            "marshall.modulus",
            "table2",
            "prony to calibrate marshall.modulus_factor (it scales eqn (1); Table 2's constant modulus does not use it)",
        ))
        .into());
    }
    if sc.failure.enabled() {
        return Err(MarshallError::Range(crate::material::RangeError::choice(
            "failure.law",
            sc.failure.law.name(),
            "none to calibrate marshall.modulus_factor: the fit is of the linear curve's F(3.8 mm), which a failing curve has left behind at its peak (--set failure.law=none; the factor found holds for the failure runs too, whose curve is the linear one up to the first event)",
        ))
        .into());
    }
    let mut s = sc.clone();
    check_memory(&s, Stage::Marshall)?;
    let (_, built) = build_network(&s)?;
    let mut factor = 1.0;
    let mut change = f64::INFINITY;
    for _ in 0..CALIBRATION_ITERATIONS {
        s.marshall.modulus_factor = factor;
        let f = marshall::simulate(&s.marshall_input(), built.clone(), None)?
            .summary
            .force_at_3_8mm_kn
            .ok_or_else(|| {
                MarshallError::Range(crate::material::RangeError::new(
                    "marshall.max_displacement_mm",
                    s.marshall.max_displacement_mm,
                    "[3.8, specimen radius) for the calibration (F at 3.8 mm)",
                ))
            })?;
        let next = factor * target_kn / f;
        change = ((next - factor) / factor).abs();
        if !change.is_finite() {
            break;
        }
        if change < 1e-13 {
            return Ok((next, f));
        }
        factor = next;
    }
    Err(PipelineError::NotConverged {
        what: "the Marshall calibration (marshall.modulus_factor)",
        iterations: CALIBRATION_ITERATIONS,
        last_change: change,
    })
}
