//! The engines' folders of one cross-check run (`lammps-case0/`,
//! `yade-curve/`, …) as part of its result: they are written into a staging
//! folder `<out>/.<set>.engines-<pid>/` while the engines run, and only once
//! the run's own files (`<set>.json` and its provenance, an output set of
//! [`crate::io::write_set`]) are committed do they replace the folders of the
//! set's previous run — all of them, those of an engine this run did not use
//! included, so the folder never shows one run's rows beside another run's
//! decks. A run whose engine fails leaves the previous set and its folders
//! as they were and moves what it staged to `<out>/<set>.failed/` (the
//! evidence: decks and the engine's log, which the error names; the next
//! committed run of the set removes it); any other error removes the
//! staging folder.
//!
//! The replacement after the commit is a sequence of renames, not one
//! atomic step: a process killed between them leaves the new set with part
//! of the old folders, and the next run of the set replaces them. A process
//! killed while its engines run (Ctrl-C) leaves its staging folder; the next
//! run of the set in that folder removes it (a staging folder whose process
//! is not in this machine's `/proc`: a run sharing the folder from another
//! PID namespace would look gone).

use crate::io::IoError;
use std::path::{Path, PathBuf};

/// The engines' folders of a set (see the module documentation).
#[derive(Debug)]
pub struct Stage {
    out: PathBuf,
    set: &'static str,
    dir: PathBuf,
    /// The components of `out` that did not exist before the stage was
    /// made, deepest first (removed again, when empty, if the run leaves
    /// nothing).
    made: Vec<PathBuf>,
    done: bool,
}

/// Is `name` a folder of set `set`'s engines?
fn of_set(set: &str, name: &str) -> bool {
    match set {
        "crosscheck" => name.starts_with("lammps-case") || name.starts_with("yade-case"),
        "crosscheck-curve" => name.starts_with("lammps-curve-np") || name == "yade-curve",
        "crosscheck-failure" => name == "lammps-failure" || name == "yade-failure",
        _ => false,
    }
}

/// Does `dir` hold an engine deck set of this tool (its manifest, or the
/// journal of a deck write that was interrupted)?
fn is_deck_folder(dir: &Path) -> bool {
    ["crosscheck-lammps", "crosscheck-yade"].iter().any(|c| {
        dir.join(crate::io::manifest_name(c)).is_file()
            || dir.join(crate::io::journal_name(c)).is_file()
    })
}

/// Does `dir` hold only engine folders of `set` (an earlier `<set>.failed`)?
fn only_engine_folders(set: &str, dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|rd| {
        rd.filter_map(Result::ok)
            .all(|e| of_set(set, &e.file_name().to_string_lossy()) && is_deck_folder(&e.path()))
    })
}

/// Check `out` before any engine runs: an entry with the name of one of
/// `set`'s engine folders that is not such a folder (a file, or a folder
/// this tool did not write) would stop the folders' replacement after the
/// set is committed, so it is refused now (a bad `--out`, exit 2).
///
/// # Errors
///
/// [`IoError::OutDir`] naming the entry.
pub fn check_out(out: &Path, set: &str) -> Result<(), IoError> {
    let Ok(rd) = std::fs::read_dir(out) else {
        return Ok(());
    };
    for e in rd.filter_map(Result::ok) {
        let name = e.file_name().to_string_lossy().into_owned();
        let failed = name == format!("{set}.failed");
        if !(of_set(set, &name) || failed) {
            continue;
        }
        let p = e.path();
        let ours = if failed {
            p.is_dir() && only_engine_folders(set, &p)
        } else {
            p.is_dir() && is_deck_folder(&p)
        };
        if !ours {
            return Err(IoError::OutDir {
                path: out.display().to_string(),
                why: format!(
                    "{} is in the way of the `{set}` engines' folders and was not written by a cross-check (no deck manifest); remove it or choose another --out",
                    p.display()
                ),
            });
        }
    }
    Ok(())
}

fn set_err(p: &Path, message: impl Into<String>) -> IoError {
    IoError::Set {
        path: p.display().to_string(),
        message: message.into(),
    }
}

impl Stage {
    /// Make the staging folder of `set` in `out`; staging folders of the set
    /// left by a process that no longer runs are removed first.
    ///
    /// # Errors
    ///
    /// `IoError` when the folder cannot be made.
    pub fn new(out: &Path, set: &'static str) -> Result<Self, IoError> {
        let made = crate::io::missing_dirs(out);
        let prefix = format!(".{set}.engines-");
        if let Ok(rd) = std::fs::read_dir(out) {
            for e in rd.filter_map(Result::ok) {
                let name = e.file_name().to_string_lossy().into_owned();
                let Some(pid) = name.strip_prefix(&prefix) else {
                    continue;
                };
                // Our own pid's is removed below, as a dead writer's would be.
                if pid.parse::<u32>().is_ok_and(|p| !crate::io::alive(p)) {
                    let _ = std::fs::remove_dir_all(e.path());
                }
            }
        }
        let dir = out.join(format!("{prefix}{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).map_err(|e| {
            set_err(
                &dir,
                format!("the engines' staging folder cannot be made: {e}"),
            )
        })?;
        Ok(Stage {
            out: out.to_owned(),
            set,
            dir,
            made,
            done: false,
        })
    }

    /// Where the engine of folder `name` runs now.
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// Where folder `name` will be once the run's set is committed (what
    /// the rows record).
    pub fn final_path(&self, name: &str) -> PathBuf {
        self.out.join(name)
    }

    /// After the set's files are committed: remove the set's previous
    /// engine folders, move the staged ones into their place.
    ///
    /// # Errors
    ///
    /// `IoError` naming the folder that could not be removed or moved (the
    /// set's files are in place; the message says which folders are not).
    pub fn commit(mut self) -> Result<(), IoError> {
        self.done = true;
        let staged: Vec<String> = std::fs::read_dir(&self.dir)
            .map_err(|e| set_err(&self.dir, e.to_string()))?
            .filter_map(Result::ok)
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        let old: Vec<PathBuf> = std::fs::read_dir(&self.out)
            .map_err(|e| set_err(&self.out, e.to_string()))?
            .filter_map(Result::ok)
            .filter(|e| {
                let n = e.file_name().to_string_lossy().into_owned();
                of_set(self.set, &n) && e.path().is_dir() && is_deck_folder(&e.path())
            })
            .map(|e| e.path())
            .collect();
        let undone = |what: String| {
            set_err(
                &self.out,
                format!(
                    "the new `{}` set is in place, but its engines' folders are not: {what}; they are in {}",
                    self.set,
                    self.dir.display()
                ),
            )
        };
        for p in old {
            std::fs::remove_dir_all(&p)
                .map_err(|e| undone(format!("{} cannot be removed: {e}", p.display())))?;
        }
        for n in staged {
            let to = self.out.join(&n);
            std::fs::rename(self.dir.join(&n), &to)
                .map_err(|e| undone(format!("{} cannot be moved in: {e}", to.display())))?;
        }
        let _ = std::fs::remove_dir(&self.dir);
        // The evidence of an earlier failed run is not this run's.
        let failed = self.out.join(format!("{}.failed", self.set));
        if failed.is_dir() && only_engine_folders(self.set, &failed) {
            std::fs::remove_dir_all(&failed).map_err(|e| {
                set_err(
                    &failed,
                    format!("an earlier failed run's folder cannot be removed: {e}"),
                )
            })?;
        }
        Ok(())
    }

    /// An engine failed: keep what was staged as `<out>/<set>.failed/`
    /// (replacing an earlier one) and return `message` with the staged
    /// paths it names rewritten to their place there.
    pub fn fail(mut self, message: &str) -> String {
        self.done = true;
        let failed = self.out.join(format!("{}.failed", self.set));
        if failed.is_dir() && only_engine_folders(self.set, &failed) {
            let _ = std::fs::remove_dir_all(&failed);
        }
        match std::fs::rename(&self.dir, &failed) {
            Ok(()) => format!(
                "{}; the previous `{}` set is unchanged; this run's decks and logs are in {}",
                message.replace(
                    &self.dir.display().to_string(),
                    &failed.display().to_string()
                ),
                self.set,
                failed.display()
            ),
            Err(_) => format!(
                "{message}; the previous `{}` set is unchanged; this run's decks and logs are in {}",
                self.set,
                self.dir.display()
            ),
        }
    }
}

impl Drop for Stage {
    /// Neither committed nor failed (another error): nothing staged stays.
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.dir);
            crate::io::remove_empty(&self.made);
        }
    }
}
