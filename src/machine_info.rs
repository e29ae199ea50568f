//! The machine, commit and date a report ran on.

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

fn command_output(program: &str, arguments: &[&str]) -> Option<String> {
    let output = Command::new(program).args(arguments).output().ok()?;
    output
        .status
        .success()
        .then(|| String::from_utf8_lossy(&output.stdout).trim().to_string())
        .filter(|text| !text.is_empty())
}

impl MachineInfo {
    /// Reads the current machine.
    pub fn current() -> Self {
        let commit = match command_output("git", &["rev-parse", "HEAD"]) {
            Some(hash) => {
                let dirty =
                    command_output("git", &["status", "--porcelain", "--untracked-files=no"])
                        .is_some();
                if dirty { format!("{hash}-dirty") } else { hash }
            }
            None => "unknown".to_string(),
        };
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
