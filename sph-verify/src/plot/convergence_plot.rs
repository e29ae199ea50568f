//! Error against spacing on log–log axes, with slope-1 and slope-2 guide lines.

use super::LabelledSeries;
use super::axis_range::log_range;
use super::legend::{LegendEntry, Mark};
use super::plot_frame::{log_chart, render};
use super::series_style::series_colour;
use crate::VerifyError;
use plotters::prelude::*;

/// Points along each guide.
const GUIDE_POINTS: usize = 200;

/// Colours of the slope-1 and slope-2 guides.
const GUIDE_COLOURS: [RGBColor; 2] = [RGBColor(80, 80, 80), RGBColor(150, 150, 150)];

/// SVG of (spacing, error) series on log–log axes, `error_label` the y title (which norm of
/// what), with dashed guides e ∝ Δx and e ∝ Δx² through the finest point of the best series
/// (the smallest error at the finest spacing), so a slope is read beside the data it judges.
/// Non-positive values cannot be shown on log axes and are skipped.
pub fn convergence_plot(
    title: &str,
    series: &[LabelledSeries],
    error_label: &str,
) -> Result<String, VerifyError> {
    let cleaned: Vec<(&str, Vec<(f64, f64)>)> = series
        .iter()
        .map(|(label, points)| (label.as_str(), positive(points)))
        .collect();
    let anchor = guide_anchor(&cleaned);
    let mut legend: Vec<LegendEntry> = cleaned
        .iter()
        .enumerate()
        .map(|(index, (label, _))| LegendEntry::new(*label, series_colour(index), Mark::LineAndDot))
        .collect();
    if anchor.is_some() {
        legend.push(LegendEntry::new("slope 1", GUIDE_COLOURS[0], Mark::Dashed));
        legend.push(LegendEntry::new("slope 2", GUIDE_COLOURS[1], Mark::Dashed));
    }
    render(&legend, |area| {
        let spacings = || cleaned.iter().flat_map(|(_, p)| p.iter().map(|q| q.0));
        let errors = || cleaned.iter().flat_map(|(_, p)| p.iter().map(|q| q.1));
        let (x_low, x_high) = log_range(spacings());
        let (y_low, y_high) = log_range(errors());
        let mut chart = log_chart(
            area,
            title,
            [(x_low, x_high), (y_low, y_high)],
            ["particle spacing Δx [m]", error_label],
        )?;
        if let Some((spacing, error)) = anchor {
            for (slope, colour) in [1.0, 2.0].into_iter().zip(GUIDE_COLOURS) {
                let guide = |h: f64| error * (h / spacing).powf(slope);
                // Only the part inside the axes: Δx where the guide meets the y limits.
                let meets = |e: f64| spacing * (e / error).powf(1.0 / slope);
                let from = x_low.max(meets(y_low));
                let to = x_high.min(meets(y_high));
                if from < to {
                    // Points evenly spaced in log Δx: a dash joins neighbours in data units,
                    // so close points keep the dashed guide straight on the log axes.
                    let points = (0..=GUIDE_POINTS).map(|k| {
                        let h = from * (to / from).powf(k as f64 / GUIDE_POINTS as f64);
                        (h, guide(h))
                    });
                    chart.draw_series(DashedLineSeries::new(
                        points,
                        7,
                        5,
                        colour.stroke_width(2),
                    ))?;
                }
            }
        }
        for (index, (_, points)) in cleaned.iter().enumerate() {
            let colour = series_colour(index);
            chart.draw_series(LineSeries::new(
                points.iter().copied(),
                colour.stroke_width(2),
            ))?;
            chart.draw_series(
                points
                    .iter()
                    .map(|&point| Circle::new(point, 4, colour.filled())),
            )?;
        }
        Ok(())
    })
}

fn positive(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    points
        .iter()
        .copied()
        .filter(|&(h, e)| h > 0.0 && e > 0.0 && h.is_finite() && e.is_finite())
        .collect()
}

/// The finest point of the series whose finest point has the smallest error.
fn guide_anchor(series: &[(&str, Vec<(f64, f64)>)]) -> Option<(f64, f64)> {
    series
        .iter()
        .filter_map(|(_, points)| points.iter().copied().min_by(|a, b| a.0.total_cmp(&b.0)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::PLOT_WIDTH;
    use crate::plot::svg_outline::{smallest_font_at_one_column_in_points, svg_outline};

    fn channel_series() -> Vec<LabelledSeries> {
        vec![
            (
                "lammps (fixed h/Δx)".to_string(),
                vec![
                    (5e-5, 0.161),
                    (2.5e-5, 0.077),
                    (1.25e-5, 0.0),
                    (1.25e-5, 0.036),
                ],
            ),
            (
                "adami (fixed h/Δx)".to_string(),
                vec![(5e-5, 0.028), (2.5e-5, 0.014), (1.25e-5, 0.007)],
            ),
        ]
    }

    #[test]
    fn a_convergence_plot_has_several_ticks_a_named_error_and_dashed_guides() {
        let svg = convergence_plot(
            "Channel convergence",
            &channel_series(),
            "relative L2 error of velocity_x at t = 1.125 s",
        )
        .expect("renders");
        insta::assert_snapshot!(svg_outline(&svg));
        let points = smallest_font_at_one_column_in_points(&svg, PLOT_WIDTH);
        assert!(points >= 6.5, "smallest text {points:.1} pt at 85 mm");
    }

    #[test]
    fn the_guides_go_through_the_finest_point_of_the_best_series() {
        let series = channel_series();
        let cleaned: Vec<(&str, Vec<(f64, f64)>)> = series
            .iter()
            .map(|(label, points)| (label.as_str(), positive(points)))
            .collect();
        assert_eq!(guide_anchor(&cleaned), Some((1.25e-5, 0.007)));
        assert_eq!(guide_anchor(&[]), None);
    }
}
