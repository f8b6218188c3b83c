//! The forward sequence of §3 as plain function calls: scenario → specimen →
//! network (with element stiffness from the contact model).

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
}

impl PipelineError {
    /// Is this the user's input (exit code 2) rather than a failure of the code?
    pub fn is_input(&self) -> bool {
        match self {
            PipelineError::Specimen(_) => true,
            PipelineError::Network(
                NetworkError::Range(_) | NetworkError::Contact(_) | NetworkError::Rigidity(_),
            ) => true,
            PipelineError::Network(_) => true,
        }
    }
}

/// Pack the specimen and build its network.
pub fn specimen_and_network(sc: &Scenario) -> Result<(Specimen, Built), PipelineError> {
    let sp = specimen::build(&sc.specimen, sc.diameter_mm() * 1e-3, &sc.gradation)?;
    let built = network::build(&sp, &sc.network, &sc.contact_input())?;
    Ok((sp, built))
}
