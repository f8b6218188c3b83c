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

pub use crate::numfmt::fmt_num;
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
    /// The output directory cannot take the outputs (checked before any work).
    #[error(
        "--out {path}: {why}; allowed: a writable directory (created when missing) with no directory named like an output file"
    )]
    OutDir {
        /// The path.
        path: String,
        /// What is wrong.
        why: String,
    },
    /// An output would carry a non-finite number.
    #[error(
        "{name} line {line}: `{word}` would be written; every number written must be finite (an input overflowed: see the ranges in docs/scenario.md)"
    )]
    NonFinite {
        /// Output file name.
        name: String,
        /// Line.
        line: usize,
        /// The word.
        word: String,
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

impl IoError {
    /// Is this the user's input (a bad `--out`, exit code 2) rather than a
    /// failure of the tool? Failing writes of a writable directory are the latter.
    pub fn is_input(&self) -> bool {
        matches!(self, IoError::OutDir { .. })
    }
}

/// Check an output directory before any work, creating nothing: the
/// directory (or, when it does not exist yet, its nearest existing ancestor)
/// must be a writable directory, and no output name may be a directory.
pub fn preflight(dir: &Path, names: &[&str]) -> Result<(), IoError> {
    let werr = |p: &Path, e: std::io::Error| IoError::OutDir {
        path: p.display().to_string(),
        why: e.to_string(),
    };
    let mut base = dir;
    while !base.exists() {
        match base.parent() {
            Some(p) if !p.as_os_str().is_empty() => base = p,
            _ => {
                base = Path::new(".");
                break;
            }
        }
    }
    if !base.is_dir() {
        return Err(werr(
            dir,
            std::io::Error::other(format!("{} is not a directory", base.display())),
        ));
    }
    let probe = base.join(format!(".asphalt-dem-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| werr(dir, e))?;
    let _ = std::fs::remove_file(&probe);
    for n in names {
        let p = dir.join(n);
        if p.is_dir() {
            return Err(werr(&p, std::io::Error::other("a directory is in the way")));
        }
    }
    Ok(())
}

/// Write one command's output set.
pub fn write_set(
    dir: &Path,
    _command: &str,
    files: &[(String, Vec<u8>)],
) -> Result<Vec<PathBuf>, IoError> {
    write_atomic(dir, files)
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

/// The first non-finite number written in `text` (a whole word `NaN`,
/// `inf`, `-inf`, `infinity`, any case), as (1-based line, word): every
/// number the tool writes must be finite.
pub fn non_finite_word(text: &str) -> Option<(usize, String)> {
    for (i, line) in text.lines().enumerate() {
        for w in line.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.')) {
            let l = w.to_ascii_lowercase();
            if matches!(l.as_str(), "nan" | "inf" | "infinity") {
                return Some((i + 1, w.to_owned()));
            }
        }
    }
    None
}

/// Format a float with 17 significant digits (round-trips exactly).
pub fn f17(x: f64) -> String {
    format!("{x:.16e}")
}
