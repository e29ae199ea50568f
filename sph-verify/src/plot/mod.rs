//! SVG plots with plotters' SVG backend only: rendered into a `String`, so output is
//! deterministic, needs no system fonts (plotters' built-in text estimate lays out labels,
//! the SVG viewer draws them) and can be written to disk atomically by the caller.
//!
//! Every plot is [`PLOT_WIDTH`] px wide, sized to be read in a paper at one column (85 mm:
//! 1 px ≈ 0.14 mm; plotters writes a font of size s as `font-size` s/1.24, so the tick
//! labels and axis titles, 22 → 17.7 px, print at 2.5 mm ≈ 7 pt, the legend's at 6.8 pt); its
//! legend sits in a strip below the axes, never over the data. Tests snapshot each plot's structure — the texts of
//! its title, tick labels, axis titles and legend — never its SVG bytes.

mod axis_range;
mod axis_ticks;
mod convergence_plot;
mod drainage_plot;
mod labelled_series;
mod legend;
mod plot_frame;
mod profile_plot;
mod series_style;
#[cfg(test)]
mod svg_outline;
mod time_series_plot;
mod work_precision_plot;

pub use convergence_plot::convergence_plot;
pub use drainage_plot::drainage_plot;
pub use labelled_series::LabelledSeries;
pub use profile_plot::{ProfileSample, profile_plot};
pub use time_series_plot::{line_plot, time_series_plot};
pub use work_precision_plot::work_precision_plot;

/// Width of every plot, in SVG pixels.
pub const PLOT_WIDTH: u32 = 600;
/// Height of every plot's axes, title included, in SVG pixels (the legend adds its strip).
pub const CHART_HEIGHT: u32 = 440;
/// Font size of the title, px.
pub(crate) const TITLE_FONT: u32 = 24;
/// Font size of tick labels and axis titles, px.
pub(crate) const AXIS_FONT: u32 = 22;
/// Font size of legend entries, px.
pub(crate) const LEGEND_FONT: u32 = 21;
/// Width of the y tick labels and title, px.
pub(crate) const Y_LABEL_AREA: u32 = 92;
/// Height of the x tick labels and title, px.
pub(crate) const X_LABEL_AREA: u32 = 62;
