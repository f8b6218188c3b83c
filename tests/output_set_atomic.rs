//! Every command's output set is atomic as a set (issue 10, item 5): the unit
//! is the set of files ONE command writes, not the folder. After a kill at any
//! instant of a write, the library's reader (`io::read_set`) finds either the
//! complete previous set or the complete new one, and the files on disk equal
//! what it returns after its recovery; no temporary or journal survives the
//! next run. Several commands share a folder without touching each other's
//! files or manifests. A bad `--out` (a directory where an output file goes,
//! a path that cannot be created) exits 2 before computing, with nothing
//! written.
mod common;

use asphalt_dem::io;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

type Set = Vec<(String, Vec<u8>)>;

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("asphalt-dem-outset-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run(args: &[&str], kill_at: Option<usize>) -> Output {
    let mut c = Command::new(common::bin());
    c.args(args).env_remove(io::KILL_AT_ENV);
    if let Some(n) = kill_at {
        c.env(io::KILL_AT_ENV, n.to_string());
    }
    c.output().unwrap()
}

/// `sweep` with the particle diameter `diameter_mm` (every one of its four
/// files depends on it; the film thickness, which it sweeps, does not).
fn sweep(dir: &Path, diameter_mm: &str, kill_at: Option<usize>) -> Output {
    let set = format!("particle.diameter_mm={diameter_mm}");
    run(
        &["sweep", "--set", &set, "--out", dir.to_str().unwrap()],
        kill_at,
    )
}

/// The directory's entries, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    v.sort();
    v
}

/// Temporaries and journals of this tool in `dir`.
fn leftovers(dir: &Path) -> Vec<String> {
    entries(dir)
        .into_iter()
        .filter(|n| io::temp_pid(n).is_some() || n.ends_with(".journal"))
        .collect()
}

/// The files of `set` as they are on disk.
fn on_disk(dir: &Path, set: &Set) -> Set {
    set.iter()
        .map(|(n, _)| (n.clone(), std::fs::read(dir.join(n)).unwrap()))
        .collect()
}

fn reference(name: &str, diameter_mm: &str) -> Set {
    let d = tmpdir(name);
    let o = sweep(&d, diameter_mm, None);
    assert!(o.status.success(), "{o:?}");
    let set = io::read_set(&d, "sweep").unwrap();
    assert_eq!(set.len(), 5, "four figures files and sweep.provenance.json");
    let _ = std::fs::remove_dir_all(&d);
    set
}

/// The old and the new scenario of the kill test.
const OLD: &str = "7.1";
const NEW: &str = "8";

#[test]
fn killed_at_every_step_the_reader_sees_the_old_or_the_new_set() {
    let t0 = std::time::Instant::now();
    let (old, new) = (reference("ref-old", OLD), reference("ref-new", NEW));
    for ((name, a), (_, b)) in old.iter().zip(&new) {
        assert!(
            a != b,
            "{name}: the two scenarios must give different files"
        );
    }
    let d = tmpdir("kill");
    let mut killed = 0;
    let mut first_new = None;
    for n in 1.. {
        assert!(n < 1000, "the kill loop does not end");
        // Start every kill from the complete old set (this run also recovers).
        let o = sweep(&d, OLD, None);
        assert!(o.status.success(), "{o:?}");
        assert_eq!(leftovers(&d), Vec::<String>::new(), "after a clean run");
        assert!(io::read_set(&d, "sweep").unwrap() == old);

        let o = sweep(&d, NEW, Some(n));
        if o.status.success() {
            break;
        }
        assert_eq!(o.status.code(), None, "step {n}: not aborted: {o:?}");
        let why = String::from_utf8_lossy(&o.stderr);
        assert!(why.contains(io::KILL_AT_ENV), "step {n}: {why}");
        killed += 1;
        let got = io::read_set(&d, "sweep")
            .unwrap_or_else(|e| panic!("step {n} ({}): reader: {e}", why.trim()));
        let is_new = got == new;
        assert!(
            is_new || got == old,
            "step {n} ({}): the reader's set is neither the old nor the new one",
            why.trim()
        );
        if is_new {
            first_new.get_or_insert(n);
        } else {
            assert!(
                first_new.is_none(),
                "step {n}: old set after a kill at an earlier step gave the new one"
            );
        }
        assert!(
            on_disk(&d, &got) == got,
            "step {n}: files on disk differ from the reader's"
        );
        assert_eq!(
            leftovers(&d),
            Vec::<String>::new(),
            "step {n}: the reader's recovery leaves temps or a journal"
        );
        eprintln!(
            "kill at step {n:>2}: {} -> {}",
            why.trim(),
            if is_new { "new" } else { "old" }
        );
    }
    // A final run without the hook: the new set, nothing left over.
    let o = sweep(&d, NEW, None);
    assert!(o.status.success(), "{o:?}");
    assert_eq!(leftovers(&d), Vec::<String>::new());
    let got = io::read_set(&d, "sweep").unwrap();
    assert!(got == new && on_disk(&d, &got) == got);
    let mut names: Vec<String> = got.iter().map(|(n, _)| n.clone()).collect();
    names.push(".sweep.manifest.json".into());
    names.sort();
    assert_eq!(entries(&d), names, "only the set and its manifest");
    eprintln!(
        "{killed} kill points visited (first giving the new set: {first_new:?}) in {:.2} s",
        t0.elapsed().as_secs_f64()
    );
    assert!(
        killed > 4 * 2,
        "only {killed} kill points: the hook did not reach every step"
    );
    assert!(
        first_new.is_some_and(|f| f > 8),
        "the commit point comes after the temps are written and synced"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// A write that fails with an I/O error (the process goes on, unlike a kill)
/// at any step says where its set stands, and the folder is as it says:
/// before the commit point the previous set stays whole and nothing of the new
/// one is left; past it the error says the new set is committed but not
/// complete and how many of its files are not in place (the temporaries the
/// folder holds), and the next reader completes the new set; a failure of the
/// very last step (the folder's fsync) says the set is complete; one before
/// the commit point says the new set was not committed.
#[test]
fn a_write_failing_at_every_step_says_where_its_set_stands() {
    let (old, new) = (reference("ref-old-f", OLD), reference("ref-new-f", NEW));
    let d = tmpdir("fail");
    let (mut before, mut after) = (0, 0);
    for n in 1.. {
        assert!(n < 1000, "the failure loop does not end");
        assert!(sweep(&d, OLD, None).status.success());
        let mut c = Command::new(common::bin());
        let set = format!("particle.diameter_mm={NEW}");
        c.args(["sweep", "--set", &set, "--out", d.to_str().unwrap()])
            .env_remove(io::KILL_AT_ENV)
            .env(io::FAIL_AT_ENV, n.to_string());
        let o = c.output().unwrap();
        if o.status.success() {
            break;
        }
        let why = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(1), "step {n}: a write error: {why}");
        assert!(why.contains(io::FAIL_AT_ENV), "step {n}: {why}");
        let temps = entries(&d)
            .iter()
            .filter(|e| io::temp_pid(e).is_some())
            .count();
        let journal = d.join(io::journal_name("sweep")).exists();
        if why.contains("is complete and in place") {
            after += 1;
            assert!(!journal && temps == 0, "step {n}: {why}");
            assert!(io::read_set(&d, "sweep").unwrap() == new, "step {n}: {why}");
        } else if why.contains("committed but not complete") {
            after += 1;
            assert!(journal, "step {n}: committed without a journal: {why}");
            let state = if temps > 0 {
                format!("{temps} of its {} files are not in place", new.len())
            } else {
                "its files are all in place".to_owned()
            };
            assert!(why.contains(&state), "step {n}: {temps} temps, but: {why}");
            let got = io::read_set(&d, "sweep").unwrap_or_else(|e| panic!("step {n}: {e}"));
            assert!(
                got == new,
                "step {n}: the reader does not complete the new set"
            );
        } else {
            before += 1;
            assert!(why.contains("was not committed"), "step {n}: {why}");
            assert!(
                !journal && temps == 0,
                "step {n}: before the commit point nothing of the new set is left: {:?}",
                entries(&d)
            );
            let got = io::read_set(&d, "sweep").unwrap_or_else(|e| panic!("step {n}: {e}"));
            assert!(got == old, "step {n}: the previous set is not whole");
        }
        let got = io::read_set(&d, "sweep").unwrap();
        assert!(
            on_disk(&d, &got) == got,
            "step {n}: files on disk differ from the reader's"
        );
        assert_eq!(leftovers(&d), Vec::<String>::new(), "step {n}");
    }
    eprintln!("{before} failure points before the commit point, {after} after");
    // sweep's 5 files: 2 × 5 + 3 steps up to the journal's rename, 5 + 8 after it.
    assert_eq!(
        (before, after),
        (13, 13),
        "failure points before and after the commit"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// Into a folder that does not exist yet, a write failing before its commit
/// point leaves no folder behind (it said nothing is left), and one failing
/// after it does not speak of a set "before" that never was. A test hook set
/// to what it cannot read stops the run instead of running it unhooked.
#[test]
fn a_write_into_a_new_folder_failing_says_what_is_true_of_that_folder() {
    let d = tmpdir("fail-new");
    let mut after = 0;
    for n in 1.. {
        assert!(n < 1000, "the failure loop does not end");
        let _ = std::fs::remove_dir_all(&d);
        let o = sweep_failing(&d, NEW, &n.to_string());
        if o.status.success() {
            break;
        }
        let why = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(
            why.contains("injected failure before the "),
            "step {n}: {why}"
        );
        if why.contains("was not committed") {
            assert!(!d.exists(), "step {n}: a folder is left: {why}");
        } else {
            after += 1;
            assert!(!why.contains("the one before"), "step {n}: {why}");
        }
    }
    assert!(after > 0, "no failure past the commit point");
    for bad in ["abc", "0", "3,x", ""] {
        let _ = std::fs::remove_dir_all(&d);
        let o = sweep_failing(&d, NEW, bad);
        let why = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(!o.status.success(), "{bad:?}: ran unhooked");
        assert!(why.contains("not a step number"), "{bad:?}: {why}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// `sweep` of `diameter_mm` into `dir` with file-system steps failing:
/// `fail` is `ASPHALT_DEM_FAIL_AT` (`N`, or `N..` for every step from N on).
fn sweep_failing(dir: &Path, diameter_mm: &str, fail: &str) -> Output {
    let set = format!("particle.diameter_mm={diameter_mm}");
    Command::new(common::bin())
        .args(["sweep", "--set", &set, "--out", dir.to_str().unwrap()])
        .env_remove(io::KILL_AT_ENV)
        .env(io::FAIL_AT_ENV, fail)
        .output()
        .unwrap()
}

/// A committed write left pending (its first rename failed), then the next
/// write failing in its recovery or its own write — at one step m and again
/// d steps later, or at every step from m on (a cause that stays, as a full
/// disk): the folder never holds a set no reader can complete. A recovery
/// whose step fails keeps the journal and stops the write; it used to
/// discard it as if it could not be completed, which left part old, part
/// new files and no journal once the new write failed too.
#[test]
fn a_recovery_failing_at_every_step_never_loses_both_sets() {
    let (old, new) = (reference("ref-old-rf", OLD), reference("ref-new-rf", NEW));
    let d = tmpdir("fail-recovery");
    let pending_at = |n: usize| {
        assert!(sweep(&d, OLD, None).status.success());
        let o = sweep_failing(&d, NEW, &n.to_string());
        String::from_utf8_lossy(&o.stderr).contains(&format!(
            "{} of its {} files are not in place",
            new.len(),
            new.len()
        ))
    };
    let first_rename = (1..100).find(|&n| pending_at(n)).expect("a first rename");
    let mut failed = 0;
    for m in 1.. {
        assert!(m < 1000, "the failure loop does not end");
        let mut any = false;
        for fail in [1, 4, 8, 16]
            .map(|d| format!("{m},{}", m + d))
            .into_iter()
            .chain([format!("{m}..")])
        {
            assert!(pending_at(first_rename));
            let o = sweep_failing(&d, OLD, &fail);
            let why = String::from_utf8_lossy(&o.stderr).into_owned();
            let got = io::read_set(&d, "sweep").unwrap_or_else(|e| panic!("{fail} ({why}): {e}"));
            assert!(got == new || got == old, "{fail}: a mixed set ({why})");
            assert!(on_disk(&d, &got) == got, "{fail}: disk differs");
            assert_eq!(leftovers(&d), Vec::<String>::new(), "{fail}");
            if o.status.success() {
                assert!(got == old, "{fail}");
            } else {
                assert_eq!(o.status.code(), Some(1), "{fail}: {why}");
                failed += 1;
                any = true;
            }
        }
        if !any {
            break;
        }
    }
    eprintln!("{failed} failing runs in recovery + rewrite");
    assert!(failed > 40, "only {failed} failing runs");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_recovery_killed_at_every_step_still_leaves_a_complete_set() {
    let (old, new) = (reference("ref-old-r", OLD), reference("ref-new-r", NEW));
    let d = tmpdir("kill-recovery");
    // A new write killed just before its first rename: journal committed, all
    // temps present. Find that step once (the count is the same on every run).
    let kill_new_at = |n: usize| {
        assert!(sweep(&d, OLD, None).status.success());
        let o = sweep(&d, NEW, Some(n));
        assert!(!o.status.success(), "step {n}: not killed");
        let why = String::from_utf8_lossy(&o.stderr).into_owned();
        why.contains("rename onto") && !why.contains("journal")
    };
    let first_rename = (1..100).find(|&n| kill_new_at(n)).expect("a rename step");
    let pending = || assert!(kill_new_at(first_rename));
    let mut killed = 0;
    for m in 1.. {
        assert!(m < 1000, "the kill loop does not end");
        pending();
        // The next write (of the old scenario) first recovers: kill it at step m.
        let o = sweep(&d, OLD, Some(m));
        let got = io::read_set(&d, "sweep").unwrap_or_else(|e| panic!("step {m}: {e}"));
        assert!(got == new || got == old, "step {m}: a mixed set");
        assert!(on_disk(&d, &got) == got, "step {m}: disk differs");
        assert_eq!(leftovers(&d), Vec::<String>::new(), "step {m}");
        if o.status.success() {
            assert!(got == old);
            break;
        }
        killed += 1;
    }
    eprintln!("{killed} kill points in recovery + rewrite");
    assert!(killed > 8, "only {killed} kill points");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_directory_in_the_way_exits_2_naming_it_and_writes_nothing() {
    let d = tmpdir("dir-in-the-way");
    let blocker = d.join("fig5_k_vs_delta.svg");
    std::fs::create_dir_all(&blocker).unwrap();
    let before = entries(&d);
    let o = sweep(&d, OLD, None);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    assert!(err.contains(blocker.to_str().unwrap()), "{err}");
    assert!(o.stdout.is_empty(), "nothing may be reported written");
    assert_eq!(entries(&d), before, "nothing new in the directory");
    assert!(entries(&blocker).is_empty());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_immutable_target_exits_2_before_anything_is_replaced() {
    // Fifth trial: `chattr +i` on one file of a set made the next run fail
    // at its renames (exit 1), the set half replaced. It is now refused
    // before the run, naming the file. Needs chattr and a file system that
    // takes the attribute (as root); otherwise there is nothing to check.
    let d = tmpdir("immutable");
    assert!(sweep(&d, OLD, None).status.success());
    let chattr = |flag: &str, path: &Path| {
        Command::new("chattr")
            .args([flag, path.to_str().unwrap()])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    let target = d.join("fig5_k_vs_delta.svg");
    if !chattr("+i", &target) {
        eprintln!("SKIPPED: chattr +i is not available here");
        let _ = std::fs::remove_dir_all(&d);
        return;
    }
    chattr("-i", &target);
    let before = io::read_set(&d, "sweep").unwrap();
    // A file of the set, then the set's manifest (review: that one failed
    // past the commit point, exit 1, every new file already in place).
    for blocked in [target, d.join(io::manifest_name("sweep"))] {
        assert!(chattr("+i", &blocked));
        let o = sweep(&d, NEW, None);
        chattr("-i", &blocked);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains(&format!(
                "{} cannot be replaced or removed",
                blocked.display()
            )),
            "{err}"
        );
        assert_eq!(
            io::read_set(&d, "sweep").unwrap(),
            before,
            "the old set, whole"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn commands_sharing_a_directory_do_not_touch_each_other() {
    let d = tmpdir("shared");
    let dir = d.to_str().unwrap();
    let o = run(&["specimen", "--out", dir], None);
    assert!(o.status.success(), "{o:?}");
    let specimen = io::read_set(&d, "specimen").unwrap();
    let specimen_manifest = std::fs::read(d.join(io::manifest_name("specimen"))).unwrap();
    let specimen_times: Vec<_> = specimen
        .iter()
        .map(|(n, _)| std::fs::metadata(d.join(n)).unwrap().modified().unwrap())
        .collect();
    let o = sweep(&d, OLD, None);
    assert!(o.status.success(), "{o:?}");
    let sweep_set = io::read_set(&d, "sweep").unwrap();
    let sweep_manifest = std::fs::read(d.join(io::manifest_name("sweep"))).unwrap();
    // Sweep left specimen's files (contents and times) and manifest alone.
    assert!(io::read_set(&d, "specimen").unwrap() == specimen);
    assert_eq!(
        std::fs::read(d.join(io::manifest_name("specimen"))).unwrap(),
        specimen_manifest
    );
    for ((n, _), t) in specimen.iter().zip(&specimen_times) {
        assert_eq!(
            std::fs::metadata(d.join(n)).unwrap().modified().unwrap(),
            *t,
            "{n} was rewritten"
        );
    }
    // And specimen again leaves sweep's alone.
    let o = run(&["specimen", "--out", dir], None);
    assert!(o.status.success(), "{o:?}");
    assert!(io::read_set(&d, "sweep").unwrap() == sweep_set);
    assert_eq!(
        std::fs::read(d.join(io::manifest_name("sweep"))).unwrap(),
        sweep_manifest
    );
    let mut names: Vec<String> = specimen
        .iter()
        .chain(&sweep_set)
        .map(|(n, _)| n.clone())
        .collect();
    names.push(io::manifest_name("specimen"));
    names.push(io::manifest_name("sweep"));
    names.sort();
    assert_eq!(entries(&d), names);
    // A foreign file is never touched, even one that looks like a temporary.
    let foreign = d.join(".notes.tmp-1");
    std::fs::write(&foreign, b"mine").unwrap();
    assert!(sweep(&d, OLD, None).status.success());
    assert_eq!(std::fs::read(&foreign).unwrap(), b"mine");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_unusable_out_exits_2_before_computing() {
    let d = tmpdir("unusable");
    std::fs::create_dir_all(&d).unwrap();
    let file = d.join("plain-file");
    std::fs::write(&file, b"x").unwrap();
    for out in [file.join("sub"), file.clone()] {
        // specimen prints its statistics after computing and before writing:
        // an empty stdout shows that it failed before computing.
        let o = run(&["specimen", "--out", out.to_str().unwrap()], None);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}: {o:?}", out.display());
        assert!(o.stdout.is_empty(), "{}: computed first", out.display());
        assert!(err.contains(out.to_str().unwrap()), "{err}");
    }
    assert_eq!(entries(&d), vec!["plain-file".to_owned()]);
    // A directory in the way below a missing --out: nothing is left, not even the directory.
    let missing = d.join("a").join("b");
    let o = run(
        &["deck", "nosuch", "--out", missing.to_str().unwrap()],
        None,
    );
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    assert!(!d.join("a").exists(), "preflight left a directory behind");
    assert_eq!(std::fs::read(&file).unwrap(), b"x");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_reader_rejects_a_file_that_does_not_match_its_manifest() {
    let d = tmpdir("tampered");
    assert!(sweep(&d, OLD, None).status.success());
    std::fs::write(d.join("fig6_k_vs_ef.csv"), b"edited by hand\n").unwrap();
    let e = io::read_set(&d, "sweep").unwrap_err().to_string();
    assert!(
        e.contains("fig6_k_vs_ef.csv") && e.contains("does not match"),
        "{e}"
    );
    assert!(io::read_set(&d, "specimen").is_err(), "no such set here");
    let _ = std::fs::remove_dir_all(&d);
}
