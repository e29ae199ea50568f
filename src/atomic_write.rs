//! Atomic file writes: the content goes to a temporary file in the same folder, which is then
//! renamed over the target, so a reader (or an interrupted run) never sees half a file.

use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{Context, Result};

/// Writes `contents` to `path` atomically (temporary file in the same folder + rename),
/// creating the parent folder if needed.
pub fn write_atomic(path: &Path, contents: impl AsRef<[u8]>) -> Result<()> {
    let folder = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(folder)
        .with_context(|| format!("creating folder {}", folder.display()))?;
    let file_name = path
        .file_name()
        .map(|name| name.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_string());
    // Unique per process and per call, so parallel runs never share a temporary file.
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let serial = COUNTER.fetch_add(1, Ordering::Relaxed);
    let temporary = folder.join(format!(".{file_name}.{}.{serial}.tmp", std::process::id()));
    let written = (|| -> Result<()> {
        let mut file = std::fs::File::create(&temporary)
            .with_context(|| format!("creating {}", temporary.display()))?;
        file.write_all(contents.as_ref())
            .with_context(|| format!("writing {}", temporary.display()))?;
        file.sync_all()
            .with_context(|| format!("flushing {}", temporary.display()))?;
        std::fs::rename(&temporary, path)
            .with_context(|| format!("renaming {} to {}", temporary.display(), path.display()))
    })();
    if written.is_err() {
        // A full disk or a vanished folder: leave no half-written temporary behind.
        let _ = std::fs::remove_file(&temporary);
    }
    written?;
    Ok(())
}
