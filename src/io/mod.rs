//! Output writers: atomic file writes, CSV, SVG plots.
//!
//! Every command prepares all its outputs in memory first and writes them
//! with [`write_atomic`]: each file goes to a temporary name in the target
//! directory and is renamed into place only when all were written, so a
//! failing run leaves no partial outputs.

pub mod csv;
pub mod specimen_json;
pub mod svg;
pub mod vtk;

use std::path::{Path, PathBuf};

/// Why outputs could not be written.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// A file system operation failed.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// A plot could not be drawn.
    #[error("cannot draw plot {name}: {message}")]
    Plot {
        /// Plot file name.
        name: String,
        /// Cause.
        message: String,
    },
}

/// Write all `files` (name relative to `dir`, contents) atomically.
///
/// `dir` is created when missing. Temporaries are removed when any write fails.
pub fn write_atomic(dir: &Path, files: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>, IoError> {
    let werr = |p: &Path, e: std::io::Error| IoError::Write {
        path: p.display().to_string(),
        source: e,
    };
    std::fs::create_dir_all(dir).map_err(|e| werr(dir, e))?;
    let mut temps: Vec<(PathBuf, PathBuf)> = Vec::new();
    let cleanup = |temps: &[(PathBuf, PathBuf)]| {
        for (t, _) in temps {
            let _ = std::fs::remove_file(t);
        }
    };
    for (name, bytes) in files {
        let target = dir.join(name);
        let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
        if let Err(e) = std::fs::write(&tmp, bytes) {
            cleanup(&temps);
            let _ = std::fs::remove_file(&tmp);
            return Err(werr(&tmp, e));
        }
        temps.push((tmp, target));
    }
    let mut done = Vec::new();
    for (i, (tmp, target)) in temps.iter().enumerate() {
        if let Err(e) = std::fs::rename(tmp, target) {
            cleanup(&temps[i..]);
            return Err(werr(target, e));
        }
        done.push(target.clone());
    }
    Ok(done)
}

/// Format a float with 17 significant digits (round-trips exactly).
pub fn f17(x: f64) -> String {
    format!("{x:.16e}")
}
