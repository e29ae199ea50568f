//! Error against spacing on log–log axes, with slope-1 and slope-2 guide lines.

use super::axis_range::log_range;
use super::series_style::series_colour;
use super::{LabelledSeries, PLOT_SIZE};
use crate::VerifyError;
use crate::table::format_significant;
use plotters::prelude::*;

/// SVG of (spacing, error) series on log–log axes with guides e ∝ h and e ∝ h², both through
/// the coarsest point of the first series so slopes can be read off. Non-positive values
/// cannot be shown on log axes and are skipped.
pub fn convergence_plot(title: &str, series: &[LabelledSeries]) -> Result<String, VerifyError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, PLOT_SIZE).into_drawing_area();
        draw(&root, title, series).map_err(|error| VerifyError::Plot(error.to_string()))?;
    }
    Ok(svg)
}

/// A guide line: legend label, slope and its two end points.
type Guide<'a> = (&'a str, f64, Vec<(f64, f64)>);

fn positive(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    points
        .iter()
        .copied()
        .filter(|&(h, e)| h > 0.0 && e > 0.0 && h.is_finite() && e.is_finite())
        .collect()
}

fn draw(
    root: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    title: &str,
    series: &[LabelledSeries],
) -> Result<(), Box<dyn std::error::Error>> {
    root.fill(&WHITE)?;
    let cleaned: Vec<(&str, Vec<(f64, f64)>)> = series
        .iter()
        .map(|(label, points)| (label.as_str(), positive(points)))
        .collect();
    let (x_low, x_high) = log_range(cleaned.iter().flat_map(|(_, p)| p.iter().map(|q| q.0)));
    // Guides through the coarsest point of the first series, over the plotted spacing range.
    let anchor = cleaned
        .first()
        .and_then(|(_, points)| points.iter().copied().max_by(|a, b| a.0.total_cmp(&b.0)));
    let guides: Vec<Guide<'_>> = anchor
        .map(|(anchor_spacing, anchor_error)| {
            [("slope 1", 1.0), ("slope 2", 2.0)]
                .into_iter()
                .map(|(label, slope)| {
                    let line = [x_low, x_high]
                        .into_iter()
                        .map(|h| (h, anchor_error * (h / anchor_spacing).powf(slope)))
                        .collect();
                    (label, slope, line)
                })
                .collect()
        })
        .unwrap_or_default();
    let (y_low, y_high) = log_range(cleaned.iter().flat_map(|(_, p)| p.iter().map(|q| q.1)));
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d((x_low..x_high).log_scale(), (y_low..y_high).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("spacing")
        .y_desc("error")
        // Log axes get a minor line per sub-decade, which crowds; keep the major lines only.
        .light_line_style(WHITE)
        .x_label_formatter(&|value| format_significant(*value))
        .y_label_formatter(&|value| format_significant(*value))
        .draw()?;
    for (label, slope, line) in guides {
        let grey = if slope == 1.0 {
            RGBColor(120, 120, 120)
        } else {
            RGBColor(180, 180, 180)
        };
        chart
            .draw_series(DashedLineSeries::new(line, 6, 4, grey.stroke_width(1)))?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
    }
    for (index, (label, points)) in cleaned.iter().enumerate() {
        let colour = series_colour(index);
        chart.draw_series(LineSeries::new(
            points.iter().copied(),
            colour.stroke_width(2),
        ))?;
        chart
            .draw_series(
                points
                    .iter()
                    .map(|&point| Circle::new(point, 4, colour.filled())),
            )?
            .label(*label)
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn convergence_plot_renders_with_guides_and_labels() {
        let series = vec![
            (
                "Couette, fixed h/Δx".to_string(),
                vec![(5e-5, 0.028), (2.5e-5, 0.014), (1.25e-5, 0.007)],
            ),
            (
                "Poiseuille".to_string(),
                vec![
                    (5e-5, 0.161),
                    (2.5e-5, 0.077),
                    (1.25e-5, 0.0),
                    (1.25e-5, 0.036),
                ],
            ),
        ];
        let svg = convergence_plot("Channel convergence", &series).expect("renders");
        for label in [
            "Channel convergence",
            "Couette, fixed h/Δx",
            "Poiseuille",
            "slope 1",
            "slope 2",
        ] {
            assert!(svg.contains(label), "missing {label}");
        }
    }
}
