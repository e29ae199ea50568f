//! The legend of a plot, drawn in its own strip below the axes so it never covers data: one
//! entry per series kind, laid out in as many columns as the plot's width holds.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{LEGEND_FONT, PLOT_WIDTH, Y_LABEL_AREA};

/// How a legend entry is drawn: as its series is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Mark {
    /// A solid line.
    Line,
    /// A dashed line.
    Dashed,
    /// A filled circle.
    Dot,
    /// A cross.
    Cross,
    /// A solid line through a filled circle.
    LineAndDot,
}

/// One legend entry.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegendEntry {
    /// Its text.
    pub label: String,
    /// Its colour.
    pub colour: RGBColor,
    /// Its mark.
    pub mark: Mark,
}

impl LegendEntry {
    /// An entry `label` drawn as `mark` in `colour`.
    pub(crate) fn new(label: impl Into<String>, colour: RGBColor, mark: Mark) -> Self {
        LegendEntry {
            label: label.into(),
            colour,
            mark,
        }
    }
}

/// Width of an entry's mark, px.
const MARK_WIDTH: i32 = 28;
/// Space between the mark and the text, and after the text, px.
const GAP: i32 = 8;
/// Height of one legend row, px.
const ROW_HEIGHT: i32 = (LEGEND_FONT as i32 * 3) / 2;

/// (columns, rows, column width) of the legend of `entries`: the widest entry sets the
/// column width (text width estimated at 0.6 em a character of the font as written, which
/// is plotters' size / 1.24).
fn layout(entries: &[LegendEntry]) -> (usize, usize, i32) {
    let widest = entries
        .iter()
        .map(|entry| entry.label.chars().count())
        .max()
        .unwrap_or(0) as f64;
    let column =
        MARK_WIDTH + 2 * GAP + (widest * 0.6 * f64::from(LEGEND_FONT) / 1.24).ceil() as i32;
    let available = (PLOT_WIDTH - Y_LABEL_AREA) as i32;
    let columns = (available / column.max(1)).clamp(1, entries.len().max(1) as i32) as usize;
    (columns, entries.len().div_ceil(columns), column)
}

/// Height of the strip the legend of `entries` needs, px (0 without entries).
pub(crate) fn legend_height(entries: &[LegendEntry]) -> u32 {
    if entries.is_empty() {
        return 0;
    }
    let (_, rows, _) = layout(entries);
    (rows as i32 * ROW_HEIGHT + GAP) as u32
}

/// Draws the legend of `entries` in `area`, column by column under the axes.
pub(crate) fn draw_legend(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    entries: &[LegendEntry],
) -> Result<(), Box<dyn std::error::Error>> {
    let (columns, _, column) = layout(entries);
    for (index, entry) in entries.iter().enumerate() {
        let left = Y_LABEL_AREA as i32 + (index % columns) as i32 * column;
        let middle = (index / columns) as i32 * ROW_HEIGHT + ROW_HEIGHT / 2;
        let line = |from: i32, to: i32| {
            PathElement::new(
                vec![(left + from, middle), (left + to, middle)],
                entry.colour.stroke_width(2),
            )
        };
        match entry.mark {
            Mark::Line => area.draw(&line(0, MARK_WIDTH))?,
            Mark::Dashed => {
                for start in (0..MARK_WIDTH).step_by(10) {
                    area.draw(&line(start, (start + 6).min(MARK_WIDTH)))?;
                }
            }
            Mark::Dot => area.draw(&Circle::new(
                (left + MARK_WIDTH / 2, middle),
                4,
                entry.colour.filled(),
            ))?,
            Mark::Cross => area.draw(&Cross::new(
                (left + MARK_WIDTH / 2, middle),
                5,
                entry.colour.stroke_width(2),
            ))?,
            Mark::LineAndDot => {
                area.draw(&line(0, MARK_WIDTH))?;
                area.draw(&Circle::new(
                    (left + MARK_WIDTH / 2, middle),
                    4,
                    entry.colour.filled(),
                ))?;
            }
        }
        area.draw(&Text::new(
            entry.label.clone(),
            (left + MARK_WIDTH + GAP, middle - LEGEND_FONT as i32 / 2),
            ("sans-serif", LEGEND_FONT).into_font(),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(labels: &[&str]) -> Vec<LegendEntry> {
        labels
            .iter()
            .map(|label| LegendEntry::new(*label, BLACK, Mark::Line))
            .collect()
    }

    #[test]
    fn short_entries_share_rows_and_long_ones_take_a_row_each() {
        let short = entries(&["t = 0.0225 s", "t = 0.045 s", "t = 0.1125 s", "SPH"]);
        let (columns, rows, _) = layout(&short);
        assert!(columns >= 2 && rows <= 2, "{columns} × {rows}");
        let long = entries(&[
            "adami-wendland-c2 (growing-ratio) and a little more",
            "lammps (fixed-ratio) and another long description",
        ]);
        assert_eq!(layout(&long).0, 1);
        assert_eq!(legend_height(&[]), 0);
        assert!(legend_height(&long) > legend_height(&long[..1]));
    }
}
