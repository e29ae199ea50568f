//! Ctrl-C: the first press asks the running scene to stop cleanly (checkpoint and summary
//! with what was measured); the flag is process-wide.

use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);
static INSTALLED: OnceLock<bool> = OnceLock::new();

/// Installs the handler once (later calls do nothing).
pub fn install() {
    INSTALLED.get_or_init(|| {
        ctrlc::set_handler(|| {
            if INTERRUPTED.swap(true, Ordering::SeqCst) {
                // A second Ctrl-C: stop at once.
                std::process::exit(130);
            }
            eprintln!("\ninterrupt: stopping at the next checkpoint step (Ctrl-C again to abort)");
        })
        .is_ok()
    });
}

/// Whether Ctrl-C was pressed.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}
