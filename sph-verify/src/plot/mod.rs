//! SVG plots with plotters' SVG backend only: rendered into a `String`, so output is
//! deterministic, needs no system fonts (plotters' built-in text estimate lays out labels,
//! the SVG viewer draws them) and can be written to disk atomically by the caller.
//! Tests check that each plot renders and carries its labels; SVG bytes are never snapshotted.

mod axis_range;
mod convergence_plot;
mod drainage_plot;
mod labelled_series;
mod profile_plot;
mod series_style;
mod work_precision_plot;

pub use convergence_plot::convergence_plot;
pub use drainage_plot::drainage_plot;
pub use labelled_series::LabelledSeries;
pub use profile_plot::profile_plot;
pub use work_precision_plot::work_precision_plot;

/// Size of every plot, in SVG pixels.
pub const PLOT_SIZE: (u32, u32) = (800, 560);
