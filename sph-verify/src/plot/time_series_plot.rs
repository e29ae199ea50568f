//! One quantity of a run's time series (kinetic energy, the largest density deviation)
//! against time, a line per run; and any quantity against any coordinate, a line per series
//! (a channel's density across it).

use super::LabelledSeries;
use super::axis_range::linear_range;
use super::legend::{LegendEntry, Mark};
use super::plot_frame::{linear_chart, render};
use super::series_style::series_colour;
use crate::VerifyError;
use plotters::prelude::*;

/// SVG of each (label, (t, value) points) series as a line against time, `y_title` naming
/// the quantity and its unit; non-finite values are left out.
pub fn time_series_plot(
    title: &str,
    series: &[LabelledSeries],
    y_title: &str,
) -> Result<String, VerifyError> {
    line_plot(title, series, ["t [s]", y_title])
}

/// SVG of each (label, (x, y) points) series as a line, the axes titled `axis_titles`;
/// non-finite values are left out.
pub fn line_plot(
    title: &str,
    series: &[LabelledSeries],
    axis_titles: [&str; 2],
) -> Result<String, VerifyError> {
    let legend: Vec<LegendEntry> = series
        .iter()
        .enumerate()
        .map(|(index, (label, _))| {
            LegendEntry::new(label.as_str(), series_colour(index), Mark::Line)
        })
        .collect();
    let finite = |points: &[(f64, f64)]| -> Vec<(f64, f64)> {
        points
            .iter()
            .copied()
            .filter(|(time, value)| time.is_finite() && value.is_finite())
            .collect()
    };
    let cleaned: Vec<Vec<(f64, f64)>> = series.iter().map(|(_, points)| finite(points)).collect();
    render(&legend, |area| {
        let all = || cleaned.iter().flatten();
        let mut chart = linear_chart(
            area,
            title,
            [
                linear_range(all().map(|point| point.0)),
                linear_range(all().map(|point| point.1)),
            ],
            axis_titles,
        )?;
        for (index, points) in cleaned.iter().enumerate() {
            chart.draw_series(LineSeries::new(
                points.iter().copied(),
                series_colour(index).stroke_width(2),
            ))?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::svg_outline::svg_outline;

    #[test]
    fn a_time_series_plot_has_a_line_per_run_and_its_quantity_on_the_y_axis() {
        // A decaying kinetic energy, E0 e^(−t/τ), for two runs.
        let decay = |energy: f64, rate: f64| -> Vec<(f64, f64)> {
            (0..=50)
                .map(|k| f64::from(k) * 0.1)
                .map(|t| (t, energy * (-rate * t).exp()))
                .collect()
        };
        let series = vec![
            ("adami N = 20".to_string(), decay(2.4e-3, 0.3)),
            ("lammps N = 20".to_string(), {
                let mut points = decay(2.4e-3, 0.5);
                points.push((5.1, f64::NAN));
                points
            }),
        ];
        let svg = time_series_plot(
            "still water: kinetic energy",
            &series,
            "kinetic energy [J/m]",
        )
        .expect("renders");
        insta::assert_snapshot!(svg_outline(&svg));
    }
}
