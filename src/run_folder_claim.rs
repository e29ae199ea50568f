//! `RunFolderClaim`: a run folder belongs to one run. Before the first step the folder is
//! created, proven writable and locked for the run's lifetime (an advisory lock on
//! `.sph-run.lock`, released by the operating system even when the process is killed); a
//! folder holding another run's files is refused unless the run was asked to replace them,
//! and a second run on a locked folder is refused at once, naming the first.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::Path;
use std::time::{SystemTime, UNIX_EPOCH};

use crate::usage_error::UsageError;

/// The lock file in a run folder (it stays; only the lock on it is released).
pub const LOCK_FILE: &str = ".sph-run.lock";

/// What a run's files are: everything the tool writes into a run folder.
const RUN_FILES: [&str; 5] = [
    "summary.json",
    "profiles.csv",
    "timeseries.csv",
    "checkpoint.json",
    "snapshots",
];

/// How a run takes its folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClaimMode {
    /// A new run: the folder must be new or empty.
    New,
    /// A new run replacing an earlier run's files (`--force`, or a study's own run folders):
    /// they are removed first; files the tool did not write are left alone.
    Replace,
    /// `sph resume`: the folder's own run continues; its files stay.
    Resume,
}

/// The lock on a run folder, held until dropped.
#[derive(Debug)]
pub struct RunFolderClaim {
    /// A token unique to this run (time and process), written to its summary and checkpoints
    /// so `sph resume` can tell that a checkpoint belongs to the folder's run.
    pub run_id: String,
    _lock: File,
}

impl RunFolderClaim {
    /// Creates (if needed), locks and checks `folder` for one run described by `command`.
    /// `flag` names the option that chose the folder (`--out`, `folder`) in messages.
    pub fn claim(
        folder: &Path,
        mode: ClaimMode,
        flag: &str,
        command: &str,
    ) -> Result<Self, UsageError> {
        let shown = folder.display();
        if folder.exists() && !folder.is_dir() {
            return Err(UsageError::new(
                flag,
                shown,
                "a folder (new, empty, or an earlier run's folder with --force)",
                "choose a path that is not a file",
            ));
        }
        let created = !folder.exists();
        // A refusal after the folder was made leaves nothing behind.
        let undo = |error: UsageError| {
            let _ = std::fs::remove_file(folder.join(LOCK_FILE));
            if created {
                let _ = std::fs::remove_dir(folder);
            }
            error
        };
        std::fs::create_dir_all(folder).map_err(|error| {
            UsageError::new(
                flag,
                &shown,
                "a folder this user can create and write",
                format!("choose another folder ({error})"),
            )
        })?;
        let lock_path = folder.join(LOCK_FILE);
        let mut lock = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&lock_path)
            .map_err(|error| {
                undo(UsageError::new(
                    flag,
                    &shown,
                    "a folder this user can write",
                    format!("make it writable or choose another folder ({error})"),
                ))
            })?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let mut holder = String::new();
                let _ = lock.read_to_string(&mut holder);
                return Err(UsageError::new(
                    flag,
                    &shown,
                    "a folder no other run is writing to",
                    format!(
                        "another run holds it ({}); wait for it to end or choose another folder",
                        holder.trim().replace('\n', ", ")
                    ),
                ));
            }
            Err(TryLockError::Error(error)) => {
                return Err(UsageError::new(
                    flag,
                    &shown,
                    "a folder on a file system that supports file locks",
                    format!("choose another folder ({error})"),
                ));
            }
        }
        let existing = run_files_in(folder);
        match mode {
            ClaimMode::New if !existing.is_empty() || has_other_entries(folder) => {
                let mut listed = existing.clone();
                listed.extend(other_entries(folder));
                return Err(UsageError::new(
                    flag,
                    &shown,
                    "a new or empty folder (a run folder belongs to one run)",
                    format!(
                        "it holds {}; choose another folder, `sph resume {shown}` to continue \
                         a stopped run, or --force to clear the earlier run's files first",
                        listed.join(", ")
                    ),
                ));
            }
            ClaimMode::Replace => {
                for name in &existing {
                    let path = folder.join(name);
                    let removed = if path.is_dir() {
                        std::fs::remove_dir_all(&path)
                    } else {
                        std::fs::remove_file(&path)
                    };
                    removed.map_err(|error| {
                        UsageError::new(
                            flag,
                            &shown,
                            "a folder whose earlier run files can be removed",
                            format!("remove {} by hand ({error})", path.display()),
                        )
                    })?;
                }
            }
            _ => {}
        }
        remove_orphan_temporaries(folder);
        let run_id = format!(
            "{:x}-{:x}",
            SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map_or(0, |elapsed| elapsed.as_nanos()),
            std::process::id()
        );
        let holder = format!(
            "process {}\ncommand {command}\nstarted {}\n",
            std::process::id(),
            utc_now()
        );
        let written = lock
            .set_len(0)
            .and_then(|()| lock.seek(SeekFrom::Start(0)))
            .and_then(|_| lock.write_all(holder.as_bytes()))
            .and_then(|()| lock.sync_all());
        written.map_err(|error| {
            undo(UsageError::new(
                flag,
                &shown,
                "a folder this user can write (with room for the outputs)",
                format!("free space or choose another folder ({error})"),
            ))
        })?;
        Ok(Self {
            run_id,
            _lock: lock,
        })
    }
}

/// The time now as `YYYY-MM-DD hh:mm:ss UTC` (the civil date from days since the epoch:
/// H. Hinnant's `civil_from_days`).
fn utc_now() -> String {
    let seconds = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |elapsed| elapsed.as_secs()) as i64;
    let (days, second_of_day) = (seconds.div_euclid(86_400), seconds.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let day_of_era = z - era * 146_097;
    let year_of_era =
        (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let month_index = (5 * day_of_year + 2) / 153;
    let day = day_of_year - (153 * month_index + 2) / 5 + 1;
    let month = if month_index < 10 {
        month_index + 3
    } else {
        month_index - 9
    };
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02} UTC",
        second_of_day / 3600,
        second_of_day / 60 % 60,
        second_of_day % 60
    )
}

/// The run files present in `folder` (by name).
pub fn run_files_in(folder: &Path) -> Vec<String> {
    RUN_FILES
        .iter()
        .filter(|name| folder.join(name).exists())
        .map(|name| name.to_string())
        .collect()
}

fn other_entries(folder: &Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(folder) else {
        return Vec::new();
    };
    let mut names: Vec<String> = entries
        .filter_map(|entry| entry.ok())
        .map(|entry| entry.file_name().to_string_lossy().into_owned())
        .filter(|name| {
            name != LOCK_FILE && !RUN_FILES.contains(&name.as_str()) && !is_temporary(name)
        })
        .collect();
    names.sort();
    names
}

fn has_other_entries(folder: &Path) -> bool {
    !other_entries(folder).is_empty()
}

/// A temporary file of an atomic write (`.<name>.<pid>.<serial>.tmp`).
fn is_temporary(name: &str) -> bool {
    name.starts_with('.') && name.ends_with(".tmp")
}

/// Removes the temporary files an earlier process left when it was killed mid-write (the
/// folder is locked, so no live writer owns them).
fn remove_orphan_temporaries(folder: &Path) {
    for sub in [folder.to_path_buf(), folder.join("snapshots")] {
        let Ok(entries) = std::fs::read_dir(&sub) else {
            continue;
        };
        for entry in entries.filter_map(|entry| entry.ok()) {
            if is_temporary(&entry.file_name().to_string_lossy()) {
                let _ = std::fs::remove_file(entry.path());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_claim_on_a_held_folder_is_refused_naming_the_first() {
        let root = tempfile::tempdir().expect("temp dir");
        let folder = root.path().join("run");
        let first = RunFolderClaim::claim(&folder, ClaimMode::New, "--out", "sph run first")
            .expect("first claim");
        let error = RunFolderClaim::claim(&folder, ClaimMode::Replace, "--out", "sph run second")
            .expect_err("held");
        assert!(error.message.contains("sph run first"), "{error}");
        drop(first);
        RunFolderClaim::claim(&folder, ClaimMode::New, "--out", "sph run third")
            .expect("released with the first claim");
    }

    #[test]
    fn a_folder_with_an_earlier_run_is_refused_and_replace_clears_only_run_files() {
        let root = tempfile::tempdir().expect("temp dir");
        let folder = root.path().join("run");
        std::fs::create_dir_all(folder.join("snapshots")).expect("folder");
        std::fs::write(folder.join("summary.json"), "{}").expect("write");
        std::fs::write(folder.join(".summary.json.1.0.tmp"), "half").expect("write");
        let error = RunFolderClaim::claim(&folder, ClaimMode::New, "--out", "sph run")
            .expect_err("earlier run");
        assert!(error.message.contains("summary.json"), "{error}");
        assert!(error.message.contains("--force"), "{error}");
        std::fs::write(folder.join("notes.txt"), "mine").expect("write");
        let claim = RunFolderClaim::claim(&folder, ClaimMode::Replace, "--out", "sph run")
            .expect("replace");
        assert!(run_files_in(&folder).is_empty());
        assert!(!folder.join(".summary.json.1.0.tmp").exists());
        assert!(folder.join("notes.txt").exists(), "not the tool's file");
        assert!(!claim.run_id.is_empty());
    }

    #[test]
    fn a_path_that_is_a_file_is_refused() {
        let root = tempfile::tempdir().expect("temp dir");
        let file = root.path().join("file");
        std::fs::write(&file, "x").expect("write");
        let error =
            RunFolderClaim::claim(&file, ClaimMode::New, "--out", "sph run").expect_err("a file");
        assert!(error.message.contains("--out"), "{error}");
    }
}
