//! Standard output that never panics: `println!` panics when the reader has gone (`sph list
//! | head -1`, a `--plan` piped into `sed`) or the device is full, after the run's files are
//! written. Informational lines ([`outln!`]) are dropped once standard output fails; output
//! that is the product (`sph study --plan`) uses [`try_line`] and reports the failure.

use std::fmt::Arguments;
use std::io::Write;

/// Writes one line to standard output, ignoring a reader that has gone or a full device.
pub fn line(arguments: Arguments<'_>) {
    let _ = try_line(arguments);
}

/// Writes one line to standard output.
pub fn try_line(arguments: Arguments<'_>) -> std::io::Result<()> {
    let mut stdout = std::io::stdout().lock();
    stdout.write_fmt(arguments)?;
    stdout.write_all(b"\n")?;
    stdout.flush()
}

/// `println!` that never panics (see the module doc).
macro_rules! outln {
    () => {
        $crate::standard_output::line(format_args!(""))
    };
    ($($argument:tt)*) => {
        $crate::standard_output::line(format_args!($($argument)*))
    };
}
