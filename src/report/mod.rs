//! The verification report: one command (`asphalt-dem report`) runs every
//! case in `verification/` and writes `REPORT.md` with its figures (SVG).
//! The text holds no dates or timings, so the same inputs give the same bytes.
//!
//! Split by operation: [`compute`] runs the cases and the model into a
//! [`ReportData`]; [`figures`] draws it; [`render`] writes the Markdown.

pub mod compute;
pub mod figures;
pub mod render;

use crate::io;
use crate::verification;
use std::path::Path;

pub use compute::{ReportData, compute};

/// Why the report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A case failed.
    #[error(transparent)]
    Case(#[from] verification::CaseError),
    /// A figure failed.
    #[error(transparent)]
    Io(#[from] io::IoError),
    /// The two-particle model failed.
    #[error(transparent)]
    Contact(#[from] crate::contact::ContactError),
    /// A specimen, network or Marshall run failed.
    #[error(transparent)]
    Pipeline(#[from] crate::pipeline::PipelineError),
    /// The network's modulus could not be measured.
    #[error(transparent)]
    Modulus(#[from] crate::network::modulus::ModulusError),
    /// A file the report includes could not be read.
    #[error("{path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The cross-check results file is not JSON.
    #[error("{path}: {source}")]
    Json {
        /// The file.
        path: String,
        /// The cause.
        source: serde_json::Error,
    },
}

/// The files [`build`] returns, in its order (tests/report_is_current.rs checks this).
pub const FILE_NAMES: &[&str] = &[
    "REPORT.md",
    "fig5_k_vs_delta.svg",
    "fig6_k_vs_ef.svg",
    "fig12_marshall_curves.svg",
    "fig13_tangents.svg",
    "table4_film_modulus.svg",
    "ensemble_spread.svg",
    "boundary_options.svg",
    "graded_curve.svg",
    "crosscheck_curve.svg",
    "failure_curves.svg",
    "crack_pattern.svg",
    "its_crack_pattern.svg",
];

/// Build the report files (name, bytes) for the cases in `cases_dir`.
///
/// # Errors
///
/// `ReportError` when a case, a model run, a figure or an included file fails.
pub fn build(cases_dir: &Path) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
    let data = compute(cases_dir)?;
    let mut files = vec![("REPORT.md".to_owned(), render::markdown(&data).into_bytes())];
    files.extend(figures::all(&data)?);
    Ok(files)
}
