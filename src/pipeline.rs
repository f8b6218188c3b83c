//! The forward sequence of §3 as plain function calls: scenario → specimen →
//! network (with element stiffness from the contact model).

use crate::budget::{BudgetError, Need};
use crate::network::delaunay::DelaunayError;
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
}

impl PipelineError {
    /// Is this the user's input (exit code 2) rather than a failure of the code?
    pub fn is_input(&self) -> bool {
        match self {
            PipelineError::Specimen(_) | PipelineError::Budget(_) => true,
            PipelineError::Network(n) => match n {
                NetworkError::Range(_)
                | NetworkError::TargetOutOfRange { .. }
                | NetworkError::Rigidity(_) => true,
                NetworkError::Contact(c) => c.is_input(),
                // Too few or coplanar particles is the specimen's input; a
                // failed cavity is the triangulation's own failure.
                NetworkError::Delaunay(d) => !matches!(d, DelaunayError::Inconsistent(_)),
            },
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

/// The memory the scenario's run of `stage` needs, by key (lower bounds: [`crate::budget`]).
pub fn memory_needs(sc: &Scenario, stage: Stage) -> Vec<Need> {
    let n = specimen::expected_particles(&sc.specimen, &sc.gradation);
    let count_key = match sc.specimen.packing {
        specimen::Packing::MeanSize => ("specimen.particles", sc.specimen.particles.to_string()),
        specimen::Packing::Polydisperse => (
            "specimen.target_volume_fraction",
            format!(
                "{} (about {} particles)",
                sc.specimen.target_volume_fraction,
                crate::numfmt::fmt_num(n.round())
            ),
        ),
    };
    let mut needs = vec![
        Need {
            key: "specimen.diameter_mm".into(),
            value: crate::numfmt::fmt_num(sc.specimen.diameter_mm),
            bytes: specimen::memory_bytes(&sc.specimen, sc.diameter_mm() * 1e-3, n),
            what: "the packing's lattice sites and cell list",
        },
        Need {
            key: count_key.0.into(),
            value: count_key.1.clone(),
            bytes: crate::budget::network_factor_bytes(n) + crate::budget::network_build_bytes(n),
            what: "the network and the sparse Cholesky factor of its stiffness",
        },
    ];
    if stage == Stage::Marshall {
        needs.push(Need {
            key: "marshall.steps".into(),
            value: sc.marshall.steps.to_string(),
            bytes: sc.marshall.steps as f64 * crate::budget::BYTES_PER_STEP,
            what: "the force-displacement curve and its outputs",
        });
    }
    needs
}

/// Check [`memory_needs`] against the memory available now.
pub fn check_memory(sc: &Scenario, stage: Stage) -> Result<(), BudgetError> {
    crate::budget::check(&memory_needs(sc, stage), crate::budget::available())
}

/// Pack the specimen and build its network.
pub fn specimen_and_network(sc: &Scenario) -> Result<(Specimen, Built), PipelineError> {
    check_memory(sc, Stage::Network)?;
    let sp = specimen::build(&sc.specimen, sc.diameter_mm() * 1e-3, &sc.gradation)?;
    let built = network::build(&sp, &sc.network, &sc.contact_input())?;
    Ok((sp, built))
}
