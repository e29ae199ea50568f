//! Profiles (for example velocity across a channel) from SPH against reference curves.

use super::axis_range::linear_range;
use super::series_style::series_colour;
use super::{LabelledSeries, PLOT_SIZE};
use crate::VerifyError;
use crate::table::format_significant;
use plotters::prelude::*;

/// SVG of SPH profiles as markers and reference profiles as lines, one colour per series
/// index (pair SPH series i with reference series i to share a colour), e.g. velocity
/// against y at several times.
pub fn profile_plot(
    title: &str,
    series_sph: &[LabelledSeries],
    series_reference: &[LabelledSeries],
    x_label: &str,
    y_label: &str,
) -> Result<String, VerifyError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, PLOT_SIZE).into_drawing_area();
        draw(&root, title, series_sph, series_reference, x_label, y_label)
            .map_err(|error| VerifyError::Plot(error.to_string()))?;
    }
    Ok(svg)
}

fn draw(
    root: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    title: &str,
    series_sph: &[LabelledSeries],
    series_reference: &[LabelledSeries],
    x_label: &str,
    y_label: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    root.fill(&WHITE)?;
    let all = || {
        series_sph
            .iter()
            .chain(series_reference)
            .flat_map(|(_, points)| points.iter())
    };
    let (x_low, x_high) = linear_range(all().map(|point| point.0));
    let (y_low, y_high) = linear_range(all().map(|point| point.1));
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x_low..x_high, y_low..y_high)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&|value| format_significant(*value))
        .y_label_formatter(&|value| format_significant(*value))
        .draw()?;
    for (index, (label, points)) in series_reference.iter().enumerate() {
        let colour = series_colour(index);
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                colour.stroke_width(2),
            ))?
            .label(label.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
    }
    for (index, (label, points)) in series_sph.iter().enumerate() {
        let colour = series_colour(index);
        chart
            .draw_series(
                points
                    .iter()
                    .map(|&point| Circle::new(point, 3, colour.filled())),
            )?
            .label(label.as_str())
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, colour.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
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
    fn profile_plot_renders_with_its_labels() {
        let sph = vec![(
            "SPH t = 0.0225 s".to_string(),
            vec![(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)],
        )];
        let reference = vec![(
            "series t = 0.0225 s".to_string(),
            (0..=20)
                .map(|i| f64::from(i) / 20.0)
                .map(|y| (y, 4.0 * y * (1.0 - y)))
                .collect(),
        )];
        let svg = profile_plot("Poiseuille start-up", &sph, &reference, "y [m]", "u [m/s]")
            .expect("renders");
        assert!(svg.starts_with("<svg"));
        for label in [
            "Poiseuille start-up",
            "SPH t = 0.0225 s",
            "series t = 0.0225 s",
            "y [m]",
            "u [m/s]",
        ] {
            assert!(svg.contains(label), "missing {label}");
        }
        // Same input, same bytes.
        let again = profile_plot("Poiseuille start-up", &sph, &reference, "y [m]", "u [m/s]")
            .expect("renders");
        assert_eq!(svg, again);
    }

    #[test]
    fn profile_plot_renders_without_data() {
        let svg = profile_plot("empty", &[], &[], "x", "y").expect("renders");
        assert!(svg.contains("empty"));
    }
}
