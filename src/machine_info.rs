//! The machine, commit and date a report ran on.

use std::path::Path;
use std::process::Command;

/// Where and when a report was made.
#[derive(Debug, Clone, PartialEq)]
pub struct MachineInfo {
    /// `uname -srmo` (or "unknown").
    pub uname: String,
    /// Logical CPUs available to the process.
    pub cpus: usize,
    /// `/proc/loadavg`'s first three fields (or "unknown").
    pub load_average: String,
    /// `git rev-parse HEAD` (or "unknown"), with `-dirty` when the work tree has changes.
    pub commit: String,
    /// UTC date and time, ISO 8601.
    pub date: String,
}

/// A command's trimmed standard output if it succeeded (possibly empty).
fn command_stdout(command: &mut Command) -> Option<String> {
    let output = command.output().ok()?;
    output
        .status
        .success()
        .then(|| String::from_utf8_lossy(&output.stdout).trim().to_string())
}

/// [`command_stdout`] of `program arguments`, `None` when it printed nothing.
fn command_output(program: &str, arguments: &[&str]) -> Option<String> {
    command_stdout(Command::new(program).args(arguments)).filter(|text| !text.is_empty())
}

/// `git rev-parse HEAD` (or "unknown"), with `-dirty` when a tracked file has changes;
/// files under `outputs` (the folder a command is writing) do not count.
pub fn commit(outputs: Option<&Path>) -> String {
    commit_of(Path::new("."), outputs)
}

/// [`commit`] of the work tree at `directory`.
fn commit_of(directory: &Path, outputs: Option<&Path>) -> String {
    let git = |arguments: &[&str]| {
        command_stdout(Command::new("git").arg("-C").arg(directory).args(arguments))
    };
    let Some(hash) = git(&["rev-parse", "HEAD"]).filter(|hash| !hash.is_empty()) else {
        return "unknown".to_string();
    };
    let plain = ["status", "--porcelain", "--untracked-files=no"];
    // Outputs outside the work tree make git refuse the exclusion: then every change counts.
    let changes = outputs
        .and_then(|outputs| {
            let exclude = format!(":(exclude){}", outputs.display());
            // `:/` is the whole work tree, wherever in it the command runs.
            git(&[plain.as_slice(), &["--", ":/", &exclude]].concat())
        })
        .or_else(|| git(&plain));
    if changes.is_some_and(|changes| !changes.is_empty()) {
        format!("{hash}-dirty")
    } else {
        hash
    }
}

impl MachineInfo {
    /// Reads the current machine; `commit` as [`commit`] gives it.
    pub fn current(commit: String) -> Self {
        Self {
            uname: command_output("uname", &["-srmo"]).unwrap_or_else(|| "unknown".into()),
            cpus: std::thread::available_parallelism().map_or(1, |count| count.get()),
            load_average: std::fs::read_to_string("/proc/loadavg")
                .ok()
                .map(|text| {
                    text.split_whitespace()
                        .take(3)
                        .collect::<Vec<_>>()
                        .join(" ")
                })
                .unwrap_or_else(|| "unknown".into()),
            commit,
            date: command_output("date", &["-u", "+%Y-%m-%dT%H:%M:%SZ"])
                .unwrap_or_else(|| "unknown".into()),
        }
    }

    /// A markdown bullet list.
    pub fn to_markdown(&self) -> String {
        format!(
            "- machine: `{}`, {} CPUs, load average {}\n- commit: `{}`\n- date: {}\n",
            self.uname, self.cpus, self.load_average, self.commit, self.date
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn git(directory: &Path, arguments: &[&str]) {
        let status = Command::new("git")
            .arg("-C")
            .arg(directory)
            .args(["-c", "user.name=t", "-c", "user.email=t@t"])
            .args(arguments)
            .status()
            .expect("git runs");
        assert!(status.success(), "git {arguments:?}");
    }

    #[test]
    fn a_change_under_the_outputs_leaves_the_commit_clean_and_one_elsewhere_marks_it_dirty() {
        let tree = tempfile::tempdir().expect("temporary folder");
        let dir = tree.path();
        std::fs::create_dir(dir.join("reports")).expect("outputs folder");
        std::fs::write(dir.join("source.txt"), "a").expect("write");
        std::fs::write(dir.join("reports/report.md"), "a").expect("write");
        git(dir, &["init", "-q"]);
        git(dir, &["add", "."]);
        git(dir, &["commit", "-q", "-m", "one"]);
        let clean = commit_of(dir, Some(Path::new("reports")));
        assert_eq!(clean.len(), 40, "a bare hash: {clean}");

        std::fs::write(dir.join("reports/report.md"), "b").expect("write");
        assert_eq!(commit_of(dir, Some(Path::new("reports"))), clean);
        assert_eq!(commit_of(dir, None), format!("{clean}-dirty"));

        // Outputs outside the work tree exclude nothing in it.
        let elsewhere = tempfile::tempdir().expect("temporary folder");
        assert_eq!(
            commit_of(dir, Some(elsewhere.path())),
            format!("{clean}-dirty")
        );

        std::fs::write(dir.join("source.txt"), "b").expect("write");
        assert_eq!(
            commit_of(dir, Some(Path::new("reports"))),
            format!("{clean}-dirty")
        );
        // Run from a folder of the tree, a change outside that folder still counts.
        assert_eq!(
            commit_of(&dir.join("reports"), Some(Path::new("."))),
            format!("{clean}-dirty")
        );
    }
}
