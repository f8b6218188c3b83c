//! Output writers: atomic output sets, CSV, SVG plots.
//!
//! Every command prepares all its outputs in memory first and writes them
//! with [`write_set`]`(dir, command, files)`. The unit of atomicity is the
//! *set of files one command writes*, not the directory: several commands may
//! share a directory (`specimen --out o` and `marshall --out o`), and a write
//! touches only its own files, its own manifest and journal, and stale
//! temporaries of this tool. Before computing, a command calls
//! [`preflight`]`(dir, names)` so that a bad `--out` (not creatable, not
//! writable, a directory where an output file goes) fails fast with
//! [`IoError::OutDir`], a user-input error (exit code 2), and nothing written
//! (a directory it creates for the check is removed again). [`write_set`]
//! repeats the directory-in-the-way check before it writes anything.
//!
//! # Protocol
//!
//! 0. Recovery ([`recover`]) of earlier interrupted writes in `dir`.
//! 1. Every file is written to `.<name>.asphalt-dem-tmp-<pid>` in `dir` and fsynced.
//! 2. The journal `.<command>.journal` (JSON: pid, and for every file its
//!    temp, target name, size and FNV-1a 64 hash) is written to a temp,
//!    fsynced, renamed into place, and the directory is fsynced. **Its rename
//!    is the commit point**: before it the previous set is untouched; after
//!    it (the directory's fsync included) the new set is what the directory
//!    will hold.
//! 3. The temps are renamed onto their targets; the directory is fsynced.
//! 4. The manifest `.<command>.manifest.json` (names, sizes, hashes) is
//!    written (temp, fsync, rename, fsync directory); the journal is removed
//!    and the directory fsynced.
//!
//! Recovery, run at the start of every [`write_set`] and by [`read_set`],
//! rolls every journal forward (steps 3 and 4: a temp already moved is
//! accepted when its target has the journal's hash; this is idempotent and
//! safe to race), then removes this tool's temporaries (only names matching
//! `.*.asphalt-dem-tmp-<pid>`) that no journal names and whose writer is not
//! running. So after a kill at any instant, [`read_set`] returns either the
//! complete previous set (as its manifest lists it) or the complete new one,
//! each file checked against the manifest's size and hash, and no temporary
//! survives the next write. A reader that opens files directly may see a
//! half-renamed set while a journal is pending; docs/outputs.md says what a
//! plain reader may trust.
//!
//! # Test hook
//!
//! Fault injection for tests: when the environment variable
//! `ASPHALT_DEM_KILL_AT=N` is set (read once per process), the N-th file
//! system mutation step of [`write_set`] and of recovery (each temp write,
//! each fsync of a file or the directory, each rename, each removal) calls
//! `std::process::abort()` just before doing it, after naming the step on
//! standard error. tests/output_set_atomic.rs kills a run at every step this way.
//! `ASPHALT_DEM_FAIL_AT=N` (counting the same steps) makes the N-th step fail
//! with an I/O error instead, which the command reports as any write error:
//! the same test checks the message of a write that fails before and after
//! its commit point.

pub mod csv;
pub mod specimen_json;
pub mod svg;
pub mod vtk;

mod output_set;

pub use crate::numfmt::fmt_num;
pub use output_set::{
    FAIL_AT_ENV, KILL_AT_ENV, fnv1a64, journal_name, manifest_name, preflight, read_set, recover,
    temp_name, temp_pid, write_set,
};
pub(crate) use output_set::{alive, missing_dirs, remove_empty};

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
    /// The output directory cannot take the outputs (a bad `--out`): it cannot
    /// be created or written, or a directory stands where an output file goes.
    #[error("output directory {path}: {why}")]
    OutDir {
        /// The directory.
        path: String,
        /// What is wrong, naming the offending path.
        why: String,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// An output set is missing, incomplete or does not match its manifest.
    #[error("output set: {path}: {message}")]
    Set {
        /// The file or directory.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A write of an output set failed past its commit point: the new set
    /// stands (complete, or completed by the next run that writes or reads
    /// the folder), as the message says.
    #[error("output set: {path}: {message}")]
    Committed {
        /// The directory or the set's journal.
        path: String,
        /// What is done and what is not.
        message: String,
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
    /// Is this the user's fault (a bad `--out`)? The CLI exits with code 2 then.
    pub fn is_input(&self) -> bool {
        matches!(self, IoError::OutDir { .. })
    }

    /// Did the write fail past its commit point (the new set stands)?
    pub fn committed(&self) -> bool {
        matches!(self, IoError::Committed { .. })
    }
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

/// [`non_finite_word`] of an output file `name` holding `text`, outside the
/// places that hold free text the user gave (a scenario name, a file path, a
/// provenance note), which may spell `Inf` or `NaN` as words: JSON string
/// literals (`.json`, `.series`), a legacy VTK file's title (its line 2), and
/// SVG text between tags. Numbers are never there: a JSON number, a VTK
/// value and an SVG coordinate are all outside them.
pub fn non_finite_in(name: &str, text: &str) -> Option<(usize, String)> {
    let masked: String = if name.ends_with(".json") || name.ends_with(".series") {
        let (mut in_string, mut escaped) = (false, false);
        text.chars()
            .map(|c| {
                let inside = in_string;
                if in_string {
                    if escaped {
                        escaped = false;
                    } else if c == '\\' {
                        escaped = true;
                    } else if c == '"' {
                        in_string = false;
                    }
                } else if c == '"' {
                    in_string = true;
                }
                if inside && c != '\n' { ' ' } else { c }
            })
            .collect()
    } else if name.ends_with(".vtk") {
        text.split_inclusive('\n')
            .enumerate()
            .map(|(i, l)| if i == 1 { "\n" } else { l })
            .collect()
    } else if name.ends_with(".svg") {
        let mut in_text = false;
        text.chars()
            .map(|c| {
                match c {
                    '<' => in_text = false,
                    '>' => {
                        in_text = true;
                        return c;
                    }
                    _ => {}
                }
                if in_text && c != '\n' { ' ' } else { c }
            })
            .collect()
    } else {
        text.to_owned()
    };
    non_finite_word(&masked)
}

/// Format a float with 17 significant digits (round-trips exactly).
pub fn f17(x: f64) -> String {
    format!("{x:.16e}")
}

#[cfg(test)]
mod tests {
    use super::{non_finite_in, non_finite_word};

    #[test]
    fn finds_non_finite_words_not_names_that_contain_them() {
        assert_eq!(non_finite_word("a,b\n1,NaN\n"), Some((2, "NaN".into())));
        assert_eq!(non_finite_word("x = -inf"), Some((1, "inf".into())));
        assert_eq!(non_finite_word("e_inf info infinite 1e308"), None);
    }

    #[test]
    fn a_users_text_may_spell_inf_but_a_number_may_not() {
        // The scenario's name and a path, in JSON strings, a VTK title, SVG text.
        let json = "{\n  \"name\": \"Inf mix \\\" NaN\",\n  \"file\": \"/data/inf/p.csv\"\n}\n";
        assert_eq!(non_finite_in("specimen.json", json), None);
        assert_eq!(
            non_finite_in("summary.json", "{\n  \"f\": NaN\n}\n"),
            Some((2, "NaN".into()))
        );
        let vtk = "# vtk DataFile Version 3.0\nInf mix\nASCII\nPOINTS 1 double\n0 0 NaN\n";
        assert_eq!(non_finite_in("specimen.vtk", vtk), Some((5, "NaN".into())));
        assert_eq!(
            non_finite_in("specimen.vtk", &vtk.replace(" NaN", " 0")),
            None
        );
        let svg = "<svg><text x=\"1\">Inf mix</text>\n<line x1=\"inf\"/></svg>";
        assert_eq!(non_finite_in("curve.svg", svg), Some((2, "inf".into())));
        assert_eq!(
            non_finite_in("curve.svg", &svg.replace("\"inf\"", "\"2\"")),
            None
        );
        // Elsewhere (CSV) every word counts.
        assert_eq!(
            non_finite_in("curve.csv", "a\nInf\n"),
            Some((2, "Inf".into()))
        );
    }
}
