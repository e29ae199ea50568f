//! Stop requests: the first Ctrl-C, SIGTERM or SIGHUP (what a batch system's time limit and
//! `timeout` send) asks the running scene to stop cleanly (checkpoint and summary with what
//! was measured, exit 130); a second one aborts at once without writing, with its own exit
//! code ([`crate::EXIT_ABORTED`]), so a script can tell the two apart. The flag is
//! process-wide.

use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);
static INSTALLED: OnceLock<bool> = OnceLock::new();

/// Installs the handler once (later calls do nothing).
pub fn install() {
    INSTALLED.get_or_init(|| {
        ctrlc::set_handler(|| {
            if INTERRUPTED.swap(true, Ordering::SeqCst) {
                eprintln!("\nabort: stopped at once; nothing more written");
                std::process::exit(i32::from(crate::EXIT_ABORTED));
            }
            eprintln!(
                "\nstop requested (Ctrl-C, SIGTERM or SIGHUP): stopping at the next checkpoint \
                 step; a second one aborts without writing"
            );
        })
        .is_ok()
    });
}

/// Whether a stop was requested.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}
