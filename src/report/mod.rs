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
    /// What the report is made from is not there (a user's input error:
    /// the command was run outside the source tree).
    #[error(
        "{0}; the report regenerates docs/verification from the source tree: run it from the repository root, or give --cases <repository>/verification"
    )]
    Sources(String),
}

impl ReportError {
    /// Is this the user's input (exit code 2) rather than a failure of the code?
    pub fn is_input(&self) -> bool {
        matches!(self, ReportError::Sources(_))
    }
}

/// The docs folder the report reads (docs/errata.md and the results files):
/// beside the cases folder, whose parent is the repository root.
pub fn docs_dir(cases_dir: &Path) -> std::path::PathBuf {
    cases_dir.parent().unwrap_or(Path::new(".")).join("docs")
}

/// Check that the report's sources are there: at least one case
/// (`*.yaml`), docs/errata.md (included) and docs/crosscheck-curve.json (a
/// figure draws it); the other results files are optional (their sections
/// say when absent).
///
/// # Errors
///
/// [`ReportError::Sources`] naming what is missing.
pub fn check_sources(cases_dir: &Path) -> Result<(), ReportError> {
    let has_case = std::fs::read_dir(cases_dir).is_ok_and(|rd| {
        rd.filter_map(Result::ok)
            .any(|e| e.path().extension().is_some_and(|x| x == "yaml"))
    });
    if !has_case {
        return Err(ReportError::Sources(format!(
            "--cases {}: no verification case (*.yaml) there",
            cases_dir.display()
        )));
    }
    let docs = docs_dir(cases_dir);
    for name in ["errata.md", "crosscheck-curve.json"] {
        if !docs.join(name).is_file() {
            return Err(ReportError::Sources(format!(
                "{}: missing (the report includes it)",
                docs.join(name).display()
            )));
        }
    }
    Ok(())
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
    check_sources(cases_dir)?;
    let data = compute(cases_dir)?;
    let mut files = vec![("REPORT.md".to_owned(), render::markdown(&data).into_bytes())];
    files.extend(figures::all(&data)?);
    Ok(files)
}
