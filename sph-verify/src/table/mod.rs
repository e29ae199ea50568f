//! Tables of typed cells, rendered to markdown (3 significant digits, for reports and
//! snapshot tests) and to CSV (full precision, for further analysis).

mod cell;
mod significant_digits;
#[allow(clippy::module_inception)]
mod table;

pub use cell::Cell;
pub use significant_digits::format_significant;
pub use table::Table;
