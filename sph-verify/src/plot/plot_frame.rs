//! What every plot shares: the SVG canvas with the axes above and the legend strip below,
//! the chart's title and label areas, and linear or logarithmic axes drawn with
//! [`AxisTicks`].

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::axis_ticks::AxisTicks;
use super::legend::{LegendEntry, draw_legend, legend_height};
use super::{AXIS_FONT, CHART_HEIGHT, PLOT_WIDTH, TITLE_FONT, X_LABEL_AREA, Y_LABEL_AREA};
use crate::VerifyError;

/// The plotting result of a drawing step.
pub(crate) type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// The SVG of a plot: `draw` draws the axes and data in the upper area, the legend of
/// `legend` goes in the strip below.
pub(crate) fn render(
    legend: &[LegendEntry],
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> DrawResult,
) -> Result<String, VerifyError> {
    let mut svg = String::new();
    {
        let size = (PLOT_WIDTH, CHART_HEIGHT + legend_height(legend));
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let drawn = (|| -> DrawResult {
            root.fill(&WHITE)?;
            let (axes, strip) = root.split_vertically(CHART_HEIGHT);
            draw(&axes)?;
            draw_legend(&strip, legend)?;
            root.present()?;
            Ok(())
        })();
        drawn.map_err(|error| VerifyError::Plot(error.to_string()))?;
    }
    Ok(svg)
}

/// A chart builder on `area` with the title and the label areas every plot uses.
fn chart_builder<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    title: &str,
) -> ChartBuilder<'a, 'b, SVGBackend<'b>> {
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(title, ("sans-serif", TITLE_FONT))
        .margin(10)
        .margin_right(24)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA);
    builder
}

/// A chart on linear axes over `ranges` (x, then y) with the axis `titles`, axes drawn.
pub(crate) fn linear_chart<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    title: &str,
    [(x_low, x_high), (y_low, y_high)]: [(f64, f64); 2],
    titles: [&str; 2],
) -> ChartResult<'a, 'b, RangedCoordf64> {
    let x = TickedAxis::new(x_low..x_high, AxisTicks::linear(x_low, x_high));
    let y = TickedAxis::new(y_low..y_high, AxisTicks::linear(y_low, y_high));
    chart_with_axes(area, title, (x, y), titles)
}

/// A chart on logarithmic axes over `ranges` (x, then y, both positive) with the axis
/// `titles`, axes drawn.
pub(crate) fn log_chart<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    title: &str,
    [(x_low, x_high), (y_low, y_high)]: [(f64, f64); 2],
    titles: [&str; 2],
) -> ChartResult<'a, 'b, LogCoord<f64>> {
    let x = TickedAxis::new(
        (x_low..x_high).log_scale(),
        AxisTicks::logarithmic(x_low, x_high),
    );
    let y = TickedAxis::new(
        (y_low..y_high).log_scale(),
        AxisTicks::logarithmic(y_low, y_high),
    );
    chart_with_axes(area, title, (x, y), titles)
}

/// A chart with both axes of coordinate kind `R`, ticks written by [`AxisTicks`].
pub(crate) type ChartResult<'a, 'b, R> = Result<
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<TickedAxis<R>, TickedAxis<R>>>,
    Box<dyn std::error::Error>,
>;

/// Builds the chart on `area` and draws its axes: ticks and labels from the axes' ticks, the
/// titles (with the labels' power of ten when they carry one), grid lines at the ticks only.
fn chart_with_axes<'a, 'b, R>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    title: &str,
    (x, y): (TickedAxis<R>, TickedAxis<R>),
    [x_title, y_title]: [&str; 2],
) -> ChartResult<'a, 'b, R>
where
    R: Ranged<ValueType = f64>,
{
    let (x_ticks, y_ticks) = (x.ticks.clone(), y.ticks.clone());
    let mut chart = chart_builder(area, title).build_cartesian_2d(x, y)?;
    let x_label = |value: &f64| x_ticks.label(*value);
    let y_label = |value: &f64| y_ticks.label(*value);
    chart
        .configure_mesh()
        .x_desc(x_ticks.title(x_title))
        .y_desc(y_ticks.title(y_title))
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .label_style(("sans-serif", AXIS_FONT))
        .axis_desc_style(("sans-serif", AXIS_FONT))
        .bold_line_style(BLACK.mix(0.15))
        .draw()?;
    Ok(chart)
}

/// An axis (linear or logarithmic) whose ticks are exactly the given values, so that the
/// labels are [`AxisTicks::label`]'s and not plotters' own choice.
pub(crate) struct TickedAxis<R> {
    inner: R,
    ticks: AxisTicks,
}

impl<R: Ranged<ValueType = f64>> TickedAxis<R> {
    /// `axis` with ticks at `ticks.values`.
    pub(crate) fn new<A>(axis: A, ticks: AxisTicks) -> Self
    where
        A: AsRangedCoord<CoordDescType = R> + Into<R>,
    {
        TickedAxis {
            inner: axis.into(),
            ticks,
        }
    }
}

impl<R: Ranged<ValueType = f64>> Ranged for TickedAxis<R> {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    /// The ticks as the bold points (labels and grid lines), no light points.
    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.values.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.inner.range()
    }

    fn axis_pixel_range(&self, limit: (i32, i32)) -> Range<i32> {
        self.inner.axis_pixel_range(limit)
    }
}
