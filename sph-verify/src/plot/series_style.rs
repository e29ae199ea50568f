//! The fixed colour sequence of plotted series, so plots look the same run after run.

use plotters::style::RGBColor;

/// Colour-blind-friendly colours (Wong 2011, Nature Methods 8:441), cycled by series index.
const SERIES_COLOURS: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// The colour of series number `index`.
pub(crate) fn series_colour(index: usize) -> RGBColor {
    SERIES_COLOURS[index % SERIES_COLOURS.len()]
}
