//! One file per subcommand.

pub mod list;
pub mod report;
pub mod resume;
pub mod run;
pub mod score;
pub mod study;
