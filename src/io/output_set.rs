//! Output sets: the files one command writes, replaced all together or not at
//! all, with a manifest a reader checks. See the module documentation of
//! [`crate::io`] for the protocol and docs/outputs.md for what a reader may trust.

use super::IoError;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

/// The environment variable of the fault-injection test hook: abort at a step.
pub const KILL_AT_ENV: &str = "ASPHALT_DEM_KILL_AT";

/// The environment variable of the fault-injection test hook: fail a step
/// with an I/O error (the process goes on and reports it).
pub const FAIL_AT_ENV: &str = "ASPHALT_DEM_FAIL_AT";

/// What every temporary file name of this tool carries: `.<name>` + this + `<pid>`.
const TEMP_MARK: &str = ".asphalt-dem-tmp-";

/// Version of the journal and manifest format.
const FORMAT: u32 = 1;

/// One file of a set, as the manifest and the journal record it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
struct Entry {
    /// File name in the directory.
    name: String,
    /// Size, bytes.
    bytes: u64,
    /// FNV-1a 64 of the contents, 16 hex digits.
    fnv1a64: String,
    /// The temporary it is renamed from (journal only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    temp: Option<String>,
}

/// The manifest `.<command>.manifest.json` and, with `pid` and the temps, the
/// journal `.<command>.journal`.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Record {
    format: u32,
    command: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pid: Option<u32>,
    files: Vec<Entry>,
    /// Journal only: files of the previous set of this command that the new
    /// one does not hold; removed after the renames (a set whose size varies,
    /// e.g. `marshall` with and without failure, leaves no stale file).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    obsolete: Vec<String>,
}

/// FNV-1a, 64 bit.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn hex(h: u64) -> String {
    format!("{h:016x}")
}

/// Name of the journal of `command`.
pub fn journal_name(command: &str) -> String {
    format!(".{command}.journal")
}

/// Name of the manifest of `command`.
pub fn manifest_name(command: &str) -> String {
    format!(".{command}.manifest.json")
}

/// Name of the temporary of `name` written by process `pid`.
pub fn temp_name(name: &str, pid: u32) -> String {
    format!(".{name}{TEMP_MARK}{pid}")
}

/// The writer's pid when `file` is a temporary of this tool.
pub fn temp_pid(file: &str) -> Option<u32> {
    let (head, pid) = file.rsplit_once(TEMP_MARK)?;
    if !head.starts_with('.') || head.len() < 2 || pid.is_empty() {
        return None;
    }
    if !pid.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    pid.parse().ok()
}

/// The test hooks: the N-th mutation step aborts the process (N from
/// [`KILL_AT_ENV`]) or fails with an I/O error before it is done (from
/// [`FAIL_AT_ENV`]: a comma-separated list of `N`, or `N..` for every step
/// from the N-th on, a cause that stays); both read once, counting the same
/// steps.
fn step(what: &str, path: &Path) -> Result<(), IoError> {
    type Hooks = (Option<u64>, Vec<(u64, bool)>);
    static AT: OnceLock<Hooks> = OnceLock::new();
    static COUNT: AtomicU64 = AtomicU64::new(0);
    let (kill, fail) = AT.get_or_init(|| {
        let var = |name| {
            std::env::var(name)
                .ok()
                .map(|v: String| v.trim().to_owned())
        };
        // A test hook set to what it cannot read is a mistake in the test:
        // said once, and the process aborts rather than runs unhooked.
        let bad = |name: &str, v: &str| -> ! {
            eprintln!(
                "{name}={v:?}: not a step number (N >= 1; {FAIL_AT_ENV} also takes N.. and comma-separated lists)"
            );
            std::process::abort()
        };
        let kill = var(KILL_AT_ENV).map(|v| match v.parse::<u64>() {
            Ok(n) if n >= 1 => n,
            _ => bad(KILL_AT_ENV, &v),
        });
        let fail = var(FAIL_AT_ENV)
            .map(|v| {
                v.split(',')
                    .map(|e| {
                        let (from, on) = match e.trim().strip_suffix("..") {
                            Some(from) => (from, true),
                            None => (e.trim(), false),
                        };
                        match from.parse::<u64>() {
                            Ok(n) if n >= 1 => (n, on),
                            _ => bad(FAIL_AT_ENV, &v),
                        }
                    })
                    .collect()
            })
            .unwrap_or_default();
        (kill, fail)
    });
    if kill.is_none() && fail.is_empty() {
        return Ok(());
    }
    let n = COUNT.fetch_add(1, Ordering::Relaxed) + 1;
    if *kill == Some(n) {
        eprintln!("{KILL_AT_ENV}={n}: abort before {what} {}", path.display());
        std::process::abort();
    }
    if fail.iter().any(|&(at, on)| n == at || (on && n > at)) {
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |f| f.to_string_lossy().into_owned(),
        );
        return Err(werr(
            path,
            std::io::Error::other(format!(
                "{FAIL_AT_ENV}={n}: injected failure before the {what} {name}"
            )),
        ));
    }
    Ok(())
}

fn werr(p: &Path, e: std::io::Error) -> IoError {
    IoError::Write {
        path: p.display().to_string(),
        source: e,
    }
}

fn set_err(p: &Path, message: impl Into<String>) -> IoError {
    IoError::Set {
        path: p.display().to_string(),
        message: message.into(),
    }
}

fn out_dir(p: &Path, why: impl Into<String>) -> IoError {
    IoError::OutDir {
        path: p.display().to_string(),
        why: why.into(),
    }
}

/// Make the directory entries of `dir` durable (no-op where directories cannot be opened).
fn sync_dir(dir: &Path) -> Result<(), IoError> {
    step("fsync of directory", dir)?;
    #[cfg(unix)]
    std::fs::File::open(dir)
        .and_then(|f| f.sync_all())
        .map_err(|e| werr(dir, e))?;
    Ok(())
}

/// Write `bytes` to `path` and fsync it: two steps.
fn write_synced(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    use std::io::Write as _;
    step("write of", path)?;
    let mut f = std::fs::File::create(path).map_err(|e| werr(path, e))?;
    f.write_all(bytes).map_err(|e| werr(path, e))?;
    step("fsync of", path)?;
    f.sync_all().map_err(|e| werr(path, e))
}

/// Replace `dir/name` by `bytes` atomically and durably: temp, fsync, rename, fsync dir.
fn write_durable(dir: &Path, name: &str, bytes: &[u8]) -> Result<(), IoError> {
    let tmp = dir.join(temp_name(name, std::process::id()));
    let target = dir.join(name);
    if let Err(e) = write_synced(&tmp, bytes) {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    if let Err(e) = step("rename onto", &target)
        .and_then(|()| std::fs::rename(&tmp, &target).map_err(|e| werr(&target, e)))
    {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    sync_dir(dir)
}

/// Remove `path`; a missing file is not an error.
fn remove(path: &Path) -> Result<(), IoError> {
    step("removal of", path)?;
    match std::fs::remove_file(path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(werr(path, e)),
    }
}

/// Does `path` hold exactly the file `e` describes?
fn matches(path: &Path, e: &Entry) -> bool {
    std::fs::read(path)
        .map(|b| b.len() as u64 == e.bytes && hex(fnv1a64(&b)) == e.fnv1a64)
        .unwrap_or(false)
}

fn valid_command(command: &str) -> bool {
    !command.is_empty()
        && command
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_')
}

fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with('.')
        && !name.contains(['/', '\\'])
        && name.len() < 200
        && !name.contains(TEMP_MARK)
}

/// The components of `dir` that do not exist, deepest first: what
/// `create_dir_all(dir)` would make, and [`remove_empty`] undoes.
pub(crate) fn missing_dirs(dir: &Path) -> Vec<PathBuf> {
    dir.ancestors()
        .take_while(|a| !a.as_os_str().is_empty() && !a.exists())
        .map(Path::to_path_buf)
        .collect()
}

/// Remove `dirs` ([`missing_dirs`], deepest first) where they are empty:
/// anything another process put there stays.
pub(crate) fn remove_empty(dirs: &[PathBuf]) {
    for d in dirs {
        let _ = std::fs::remove_dir(d);
    }
}

/// Is the writer `pid` possibly still running? Our own pid counts as dead: a
/// file of ours found at the start of a write is from an earlier process that
/// had the same pid. Where liveness cannot be checked (no /proc) every other
/// writer counts as dead.
pub(crate) fn alive(pid: u32) -> bool {
    pid != std::process::id()
        && Path::new("/proc/self").exists()
        && Path::new("/proc").join(pid.to_string()).exists()
}

/// Why a roll-forward stopped.
enum Roll {
    /// The journal cannot be completed: a temp and its matching target are
    /// both gone, or a temp does not match the journal (changed by hand).
    Incomplete(IoError),
    /// A step failed (an I/O error): the journal stays valid, and a later
    /// roll-forward, once the cause is removed, completes it.
    Io(IoError),
}

impl From<IoError> for Roll {
    fn from(e: IoError) -> Self {
        Roll::Io(e)
    }
}

impl Roll {
    fn into_inner(self) -> IoError {
        match self {
            Roll::Incomplete(e) | Roll::Io(e) => e,
        }
    }
}

/// Finish a committed write: rename every temp still present onto its target,
/// write the manifest, drop the journal. Idempotent and safe to run by several
/// processes at once (a temp another process already moved is accepted when
/// its target has the journal's hash). `verify`: check each temp's hash first.
fn roll_forward(dir: &Path, j: &Record, verify: bool) -> Result<(), Roll> {
    let journal = dir.join(journal_name(&j.command));
    for e in &j.files {
        let target = dir.join(&e.name);
        let Some(temp) = e.temp.as_deref() else {
            return Err(Roll::Incomplete(set_err(
                &journal,
                format!("no temp named for {}", e.name),
            )));
        };
        let tmp = dir.join(temp);
        if verify && tmp.exists() && !matches(&tmp, e) {
            return Err(Roll::Incomplete(set_err(
                &tmp,
                format!("does not match the journal {}", journal.display()),
            )));
        }
        step("rename onto", &target)?;
        match std::fs::rename(&tmp, &target) {
            Ok(()) => {}
            Err(err) if err.kind() == std::io::ErrorKind::NotFound => {
                if !matches(&target, e) {
                    return Err(Roll::Incomplete(set_err(
                        &journal,
                        format!(
                            "cannot be completed: neither the temp {} nor a matching {} exists",
                            tmp.display(),
                            target.display()
                        ),
                    )));
                }
            }
            Err(err) => return Err(werr(&target, err).into()),
        }
    }
    for name in &j.obsolete {
        let path = dir.join(name);
        if valid_name(name) && path.is_file() {
            step("removal of obsolete file", &path)?;
            match std::fs::remove_file(&path) {
                Ok(()) => {}
                Err(err) if err.kind() == std::io::ErrorKind::NotFound => {}
                Err(err) => {
                    return Err(set_err(
                        &path,
                        format!("a file of the previous set cannot be removed: {err}"),
                    )
                    .into());
                }
            }
        }
    }
    sync_dir(dir)?;
    let manifest = Record {
        format: FORMAT,
        command: j.command.clone(),
        obsolete: Vec::new(),
        pid: None,
        files: j
            .files
            .iter()
            .map(|e| Entry {
                temp: None,
                ..e.clone()
            })
            .collect(),
    };
    let text = serde_json::to_string_pretty(&manifest)
        .map_err(|e| set_err(&journal, e.to_string()))?
        + "\n";
    write_durable(dir, &manifest_name(&j.command), text.as_bytes())?;
    remove(&journal)?;
    Ok(sync_dir(dir)?)
}

fn read_record(path: &Path) -> Result<Record, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::Read {
        path: path.display().to_string(),
        source: e,
    })?;
    let r: Record = serde_json::from_str(&text).map_err(|e| set_err(path, e.to_string()))?;
    if r.format != FORMAT || !valid_command(&r.command) {
        return Err(set_err(path, "unknown format or command"));
    }
    for e in &r.files {
        if !valid_name(&e.name) || e.temp.as_deref().is_some_and(|t| temp_pid(t).is_none()) {
            return Err(set_err(path, format!("invalid file name {:?}", e.name)));
        }
    }
    Ok(r)
}

/// Bring `dir` to a consistent state after an interrupted write: roll every
/// journal forward, then remove this tool's temporaries that no journal names
/// and whose writer is not running. Nothing else is touched. A missing `dir`
/// is consistent. A journal that cannot be completed (its temps were removed
/// by hand, say) is left with its temps, unless it is `own`'s: the caller is
/// about to write that whole set again, so it is discarded.
///
/// # Errors
///
/// `IoError` when a file cannot be written or read, the output directory is unusable, or a plot cannot be drawn.
pub fn recover(dir: &Path, own: Option<&str>) -> Result<(), IoError> {
    let list = match std::fs::read_dir(dir) {
        Ok(l) => l,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => {
            return Err(IoError::Read {
                path: dir.display().to_string(),
                source: e,
            });
        }
    };
    let names: Vec<String> = list
        .filter_map(|e| e.ok())
        .filter_map(|e| e.file_name().into_string().ok())
        .collect();
    let mut kept: HashSet<String> = HashSet::new();
    for n in &names {
        let Some(command) = n.strip_prefix('.').and_then(|s| s.strip_suffix(".journal")) else {
            continue;
        };
        if !valid_command(command) {
            continue;
        }
        let path = dir.join(n);
        let journal = read_record(&path)
            .and_then(|j| {
                if j.command == command {
                    Ok(j)
                } else {
                    Err(set_err(&path, "names another command"))
                }
            })
            .ok();
        match journal.as_ref().map(|j| roll_forward(dir, j, true)) {
            Some(Ok(())) => continue,
            // A step failed: the journal stays valid. Never discarded (that
            // would leave a set of part old, part new files): the caller's
            // own set is an error, another command's is left for later.
            Some(Err(Roll::Io(e))) => {
                if own == Some(command) {
                    return Err(set_err(
                        &path,
                        format!(
                            "the interrupted `{command}` write this folder holds cannot be completed now ({e}); its journal is kept, and the next `{command}` run, once the cause is removed, completes it"
                        ),
                    ));
                }
                if let Some(j) = journal {
                    kept.extend(j.files.into_iter().filter_map(|f| f.temp));
                }
                continue;
            }
            Some(Err(Roll::Incomplete(_))) | None => {}
        }
        if own == Some(command) {
            // Discard: the new write replaces the whole set; the temps go below.
            remove(&path)?;
        } else if let Some(j) = journal {
            // Left for a later write of that command; its reader rejects a mixed set.
            kept.extend(j.files.into_iter().filter_map(|f| f.temp));
        }
    }
    let mut removed = false;
    for n in &names {
        let Some(pid) = temp_pid(n) else { continue };
        if kept.contains(n) || alive(pid) {
            continue;
        }
        let p = dir.join(n);
        if p.is_file() {
            remove(&p)?;
            removed = true;
        }
    }
    if removed {
        sync_dir(dir)?;
    }
    Ok(())
}

/// Check an output directory before computing, so that a bad `--out` fails
/// fast with nothing written: `dir` must be a directory or creatable, a file
/// must be creatable and removable in it, and no name of `names` may be an
/// existing directory. Directories it had to create for the check are removed
/// again (a failing computation then leaves no trace; [`write_set`] creates
/// them). Errors are [`IoError::OutDir`] (a user-input error).
///
/// # Errors
///
/// `IoError` when a file cannot be written or read, the output directory is unusable, or a plot cannot be drawn.
pub fn preflight(dir: &Path, command: &str, names: &[&str]) -> Result<(), IoError> {
    if dir.exists() && !dir.is_dir() {
        return Err(out_dir(dir, "exists and is not a directory"));
    }
    check_other_sets(dir, command, names)?;
    let created = missing_dirs(dir);
    let checked = probe(dir)
        .and_then(|()| check_targets(dir, names.iter().copied()))
        .and_then(|()| check_previous(dir, command));
    remove_empty(&created);
    checked
}

/// Refuse a set whose files another command's set in `dir` lists (`marshall`
/// and `its` both write summary.json, curve.csv, …): writing it would leave
/// that set's manifest and provenance describing files it no longer holds.
fn check_other_sets(dir: &Path, command: &str, names: &[&str]) -> Result<(), IoError> {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    let mut manifests: Vec<String> = rd
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| {
            n.starts_with('.')
                && ((n.ends_with(".manifest.json") && *n != manifest_name(command))
                    // A set being written (or interrupted) holds its files too.
                    || (n.ends_with(".journal") && *n != journal_name(command)))
        })
        .collect();
    manifests.sort();
    for m in manifests {
        let Ok(r) = read_record(&dir.join(&m)) else {
            continue;
        };
        let shared: Vec<&str> = names
            .iter()
            .copied()
            .filter(|n| r.files.iter().any(|e| e.name == *n))
            .collect();
        if !shared.is_empty() {
            let more = shared.len().saturating_sub(4);
            return Err(out_dir(
                dir,
                format!(
                    "holds the `{}` output set, whose {}{} `{command}` would write over; give `{command}` another --out (or remove that set's files and its {m})",
                    r.command,
                    shared[..shared.len().min(4)].join(", "),
                    if more > 0 {
                        format!(" and {more} more")
                    } else {
                        String::new()
                    }
                ),
            ));
        }
    }
    Ok(())
}

fn probe(dir: &Path) -> Result<(), IoError> {
    std::fs::create_dir_all(dir).map_err(|e| out_dir(dir, format!("cannot be created: {e}")))?;
    let probe = dir.join(temp_name("asphalt-dem-probe", std::process::id()));
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .map_err(|e| out_dir(dir, format!("is not writable: {e}")))?;
    std::fs::remove_file(&probe).map_err(|e| out_dir(dir, format!("is not writable: {e}")))
}

fn check_targets<'a>(dir: &Path, names: impl Iterator<Item = &'a str>) -> Result<(), IoError> {
    for name in names {
        let p = dir.join(name);
        if std::fs::symlink_metadata(&p).is_ok_and(|m| m.is_dir()) {
            return Err(out_dir(
                dir,
                format!(
                    "{} is a directory where an output file goes; remove it or choose another --out",
                    p.display()
                ),
            ));
        }
        changeable(dir, &p)?;
    }
    Ok(())
}

/// Refuse a file the set would have to replace or remove but cannot
/// (immutable or append-only: the rename onto it or its removal fails with
/// EPERM), found before anything is computed or committed. Opening it for
/// writing, without truncating, tells; a file that is only read-only
/// (EACCES) can still be renamed over or removed, so it is not refused.
fn changeable(dir: &Path, p: &Path) -> Result<(), IoError> {
    const EPERM: i32 = 1;
    if !std::fs::symlink_metadata(p).is_ok_and(|m| m.is_file()) {
        return Ok(());
    }
    match std::fs::OpenOptions::new().write(true).open(p) {
        Err(e) if e.raw_os_error() == Some(EPERM) => Err(out_dir(
            dir,
            format!(
                "{} cannot be replaced or removed ({e}; an immutable or append-only file, see lsattr); remove the attribute or choose another --out",
                p.display()
            ),
        )),
        _ => Ok(()),
    }
}

/// [`changeable`] for this command's bookkeeping files and every file of
/// its previous set that the write replaces or removes (not one another
/// command's set lists, which [`write_set`] leaves alone).
fn check_previous(dir: &Path, command: &str) -> Result<(), IoError> {
    let manifest = dir.join(manifest_name(command));
    changeable(dir, &manifest)?;
    changeable(dir, &dir.join(journal_name(command)))?;
    if let Ok(old) = read_record(&manifest) {
        if old.command == command {
            let others = files_of_other_sets(dir, command);
            for e in old
                .files
                .iter()
                .filter(|e| valid_name(&e.name) && !others.contains(&e.name))
            {
                changeable(dir, &dir.join(&e.name))?;
            }
        }
    }
    Ok(())
}

/// The files other commands' manifests in `dir` list.
fn files_of_other_sets(dir: &Path, command: &str) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(Result::ok)
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| {
                    n.starts_with('.')
                        && n.ends_with(".manifest.json")
                        && *n != manifest_name(command)
                })
                .filter_map(|n| read_record(&dir.join(n)).ok())
                .flat_map(|r| r.files.into_iter().map(|e| e.name))
                .collect()
        })
        .unwrap_or_default()
}

/// Write the output set of `command` (`files`: name in `dir`, contents) so
/// that it replaces the previous set of that command all together or not at
/// all, and record it in `dir/.<command>.manifest.json`. Other files in `dir`
/// (other commands' sets included) are not touched. Returns the written paths
/// in the order of `files`.
///
/// Recovery of earlier interrupted writes runs first. The commit point is the
/// journal's rename onto its name. An error before it leaves the previous set
/// and removes the temporaries; after it (the directory's fsync that follows
/// included), the journal stays and the next write or read completes the set.
///
/// # Errors
///
/// `IoError` when a file cannot be written or read, the output directory is unusable, or a plot cannot be drawn.
pub fn write_set(
    dir: &Path,
    command: &str,
    files: &[(String, Vec<u8>)],
) -> Result<Vec<PathBuf>, IoError> {
    if !valid_command(command) {
        return Err(set_err(dir, format!("invalid command name {command:?}")));
    }
    let mut seen = HashSet::new();
    for (name, _) in files {
        if !valid_name(name) || !seen.insert(name.as_str()) {
            return Err(set_err(
                dir,
                format!("invalid or repeated output file name {name:?}"),
            ));
        }
    }
    if dir.exists() && !dir.is_dir() {
        return Err(out_dir(dir, "exists and is not a directory"));
    }
    // A write that fails before its commit point removes the folders it
    // made again (when empty), so nothing is left.
    let created = missing_dirs(dir);
    let undo_dirs = || remove_empty(&created);
    std::fs::create_dir_all(dir).map_err(|e| out_dir(dir, format!("cannot be created: {e}")))?;
    check_targets(dir, files.iter().map(|(n, _)| n.as_str())).inspect_err(|_| undo_dirs())?;
    check_previous(dir, command)?;
    recover(dir, Some(command))?;
    // After the recovery, which may have completed a pending earlier set.
    let had_previous = dir.join(manifest_name(command)).exists();

    // (1) every file to a temporary, fsynced.
    let pid = std::process::id();
    let mut entries = Vec::with_capacity(files.len());
    for (name, bytes) in files {
        let temp = temp_name(name, pid);
        let tmp = dir.join(&temp);
        entries.push(Entry {
            name: name.clone(),
            bytes: bytes.len() as u64,
            fnv1a64: hex(fnv1a64(bytes)),
            temp: Some(temp),
        });
        if let Err(e) = write_synced(&tmp, bytes) {
            for en in &entries {
                let _ = std::fs::remove_file(dir.join(en.temp.as_deref().unwrap_or_default()));
            }
            undo_dirs();
            return Err(before_commit(dir, command, &e));
        }
    }
    // Files of the previous set that this one drops.
    let previous = dir.join(manifest_name(command));
    let obsolete: Vec<String> = match previous.exists().then(|| read_record(&previous)) {
        Some(Ok(old)) if old.command == command => old
            .files
            .into_iter()
            .map(|e| e.name)
            .filter(|n| !files.iter().any(|(m, _)| m == n))
            .collect(),
        _ => Vec::new(),
    };
    // Never a file another command's set in this folder lists.
    let others = files_of_other_sets(dir, command);
    let obsolete: Vec<String> = obsolete
        .into_iter()
        .filter(|n| !others.contains(n))
        .collect();
    // (2) the journal: the commit point.
    let journal = Record {
        format: FORMAT,
        command: command.to_owned(),
        pid: Some(pid),
        files: entries,
        obsolete,
    };
    let text =
        serde_json::to_string_pretty(&journal).map_err(|e| set_err(dir, e.to_string()))? + "\n";
    // The rename of the journal onto its name is the commit point: a failure
    // up to it removes the journal's temp and the set's temps (the previous
    // set stays), one after it (the directory's fsync included) is past it.
    let journal_path = dir.join(journal_name(command));
    let journal_temp = dir.join(temp_name(&journal_name(command), pid));
    if let Err(e) = write_synced(&journal_temp, text.as_bytes())
        .and_then(|()| step("rename onto", &journal_path))
        .and_then(|()| {
            std::fs::rename(&journal_temp, &journal_path).map_err(|e| werr(&journal_path, e))
        })
    {
        let _ = std::fs::remove_file(&journal_temp);
        for en in &journal.files {
            let _ = std::fs::remove_file(dir.join(en.temp.as_deref().unwrap_or_default()));
        }
        undo_dirs();
        return Err(before_commit(dir, command, &e));
    }
    // (3) renames, (4) manifest, journal removed. Past the commit point a
    // failure leaves the journal: the error says so (the folder holds part
    // of each set until the next write or read completes the new one).
    sync_dir(dir)
        .map_err(Roll::Io)
        .and_then(|()| roll_forward(dir, &journal, false))
        .map_err(|e| {
        let e = e.into_inner();
        let committed = |p: &Path, message: String| IoError::Committed {
            path: p.display().to_string(),
            message,
        };
        if !journal_path.exists() {
            // Only the last step, the directory's fsync after the journal's removal, failed.
            return committed(
                dir,
                format!(
                    "{e}: the new `{command}` set is complete and in place, but the folder's last change (its journal removed) may not be on disk yet"
                ),
            );
        }
        // A temp still there is a new file not yet renamed into place.
        let waiting = journal
            .files
            .iter()
            .filter(|en| en.temp.as_deref().is_some_and(|t| dir.join(t).exists()))
            .count();
        let state = if waiting > 0 && had_previous {
            format!(
                "{waiting} of its {} files are not in place, so until then some files are of the new run and some of the one before",
                journal.files.len()
            )
        } else if waiting > 0 {
            format!(
                "{waiting} of its {} files are not in place yet (the folder held no earlier `{command}` set)",
                journal.files.len()
            )
        } else {
            "its files are all in place; its bookkeeping (removing the old files it drops, writing its manifest, removing the journal) is not finished".to_owned()
        };
        committed(
            &journal_path,
            format!(
                "{e}: the new `{command}` set is committed but not complete (its journal is kept; the next `{command}` run that writes or reads this folder, once the cause is removed, completes it): {state}"
            ),
        )
    })?;
    Ok(files.iter().map(|(n, _)| dir.join(n)).collect())
}

/// A write that failed before its commit point: the error, and that the
/// previous set stands (its temporaries were removed).
fn before_commit(dir: &Path, command: &str, e: &IoError) -> IoError {
    set_err(
        dir,
        format!(
            "{e}: the new `{command}` set was not committed; the previous one (if any) is unchanged and nothing of the new one is left"
        ),
    )
}

/// Read the output set of `command` in `dir` after running [`recover`]: the
/// files its manifest lists, in the manifest's order, each checked against
/// the manifest's size and hash. Errors when there is no manifest or a file
/// does not match it.
///
/// # Errors
///
/// `IoError` when a file cannot be written or read, the output directory is unusable, or a plot cannot be drawn.
pub fn read_set(dir: &Path, command: &str) -> Result<Vec<(String, Vec<u8>)>, IoError> {
    if !valid_command(command) {
        return Err(set_err(dir, format!("invalid command name {command:?}")));
    }
    // A concurrent writer may commit between our recovery and our reads: retry then.
    let mut attempt = 0;
    loop {
        attempt += 1;
        recover(dir, None)?;
        match read_once(dir, command) {
            Err(_) if attempt < 5 && dir.join(journal_name(command)).exists() => {
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
            r => return r,
        }
    }
}

fn read_once(dir: &Path, command: &str) -> Result<Vec<(String, Vec<u8>)>, IoError> {
    let mpath = dir.join(manifest_name(command));
    if !mpath.exists() {
        return Err(set_err(
            &mpath,
            format!("missing: no complete `{command}` output set in this directory"),
        ));
    }
    let m = read_record(&mpath)?;
    if m.command != command {
        return Err(set_err(&mpath, "names another command"));
    }
    let mut out = Vec::with_capacity(m.files.len());
    for e in &m.files {
        let p = dir.join(&e.name);
        let bytes = std::fs::read(&p).map_err(|err| IoError::Read {
            path: p.display().to_string(),
            source: err,
        })?;
        let h = hex(fnv1a64(&bytes));
        if bytes.len() as u64 != e.bytes || h != e.fnv1a64 {
            return Err(set_err(
                &p,
                format!(
                    "does not match {} ({} bytes, FNV-1a {h}; manifest: {} bytes, {})",
                    mpath.display(),
                    bytes.len(),
                    e.bytes,
                    e.fnv1a64
                ),
            ));
        }
        out.push((e.name.clone(), bytes));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_reference_values() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn temp_names_parse() {
        assert_eq!(temp_pid(&temp_name("curve.csv", 42)), Some(42));
        assert_eq!(temp_pid(&temp_name("sweep.journal", 7)), Some(7));
        assert_eq!(temp_pid(".curve.csv.tmp-42"), None);
        assert_eq!(temp_pid("curve.csv.asphalt-dem-tmp-42"), None);
        assert_eq!(temp_pid(".x.asphalt-dem-tmp-4a"), None);
    }
}
