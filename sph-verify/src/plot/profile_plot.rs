//! Profiles (for example velocity across a channel) from SPH against reference curves.

use super::axis_range::linear_range;
use super::legend::{LegendEntry, Mark};
use super::plot_frame::{linear_chart, render};
use super::series_style::series_colour;
use crate::VerifyError;
use plotters::prelude::*;

/// One sample of a profile plot, drawn in one colour: its label (`t = 0.0225 s`), the
/// measured points (markers) and the reference curve (a line; give it densely, over the whole
/// width, so it is drawn smooth to the walls).
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileSample {
    /// The legend label of the sample.
    pub label: String,
    /// Measured (coordinate, value) points.
    pub measured: Vec<(f64, f64)>,
    /// Reference (coordinate, value) points, in order along the coordinate.
    pub reference: Vec<(f64, f64)>,
}

/// SVG of profile samples, each in its colour: measured values as markers, the reference as a
/// line. The legend names each sample once and the two kinds once (`names`: what the markers
/// and the lines are, e.g. `["SPH", "analytic"]`); `axes` are the x and y titles.
pub fn profile_plot(
    title: &str,
    samples: &[ProfileSample],
    names: [&str; 2],
    axes: [&str; 2],
) -> Result<String, VerifyError> {
    let mut legend: Vec<LegendEntry> = samples
        .iter()
        .enumerate()
        .map(|(index, sample)| {
            LegendEntry::new(
                sample.label.as_str(),
                series_colour(index),
                Mark::LineAndDot,
            )
        })
        .collect();
    if !samples.is_empty() {
        let grey = RGBColor(90, 90, 90);
        legend.push(LegendEntry::new(names[0], grey, Mark::Dot));
        legend.push(LegendEntry::new(names[1], grey, Mark::Line));
    }
    render(&legend, |area| {
        let all = || {
            samples
                .iter()
                .flat_map(|sample| sample.measured.iter().chain(&sample.reference))
        };
        let (x_low, x_high) = linear_range(all().map(|point| point.0));
        let (y_low, y_high) = linear_range(all().map(|point| point.1));
        let mut chart = linear_chart(area, title, [(x_low, x_high), (y_low, y_high)], axes)?;
        for (index, sample) in samples.iter().enumerate() {
            let colour = series_colour(index);
            chart.draw_series(LineSeries::new(
                sample.reference.iter().copied(),
                colour.stroke_width(2),
            ))?;
            chart.draw_series(
                sample
                    .measured
                    .iter()
                    .map(|&point| Circle::new(point, 3, colour.filled())),
            )?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ProfileReference;
    use crate::analytic::PoiseuilleStartup;
    use crate::plot::PLOT_WIDTH;
    use crate::plot::svg_outline::{smallest_font_at_one_column_in_points, svg_outline};

    /// The Poiseuille start-up at three times: 20 particle rows, the series on 101 points.
    fn poiseuille_samples() -> Vec<ProfileSample> {
        let series = PoiseuilleStartup {
            width: 1e-3,
            body_force: 2e-4,
            kinematic_viscosity: 1e-6,
        };
        [0.0225, 0.1125, 1.125]
            .into_iter()
            .map(|time| ProfileSample {
                label: format!("t = {time} s"),
                measured: (0..20)
                    .map(|k| (f64::from(k) + 0.5) * 5e-5)
                    .map(|y| (y, 1.02 * series.value(y, time)))
                    .collect(),
                reference: (0..=100)
                    .map(|k| f64::from(k) * 1e-5)
                    .map(|y| (y, series.value(y, time)))
                    .collect(),
            })
            .collect()
    }

    fn poiseuille_plot() -> String {
        profile_plot(
            "Poiseuille start-up",
            &poiseuille_samples(),
            ["SPH", "analytic"],
            ["y [m]", "velocity x [m/s]"],
        )
        .expect("renders")
    }

    #[test]
    fn a_profile_plot_names_each_sample_once_with_ticks_written_alike() {
        insta::assert_snapshot!(svg_outline(&poiseuille_plot()));
    }

    #[test]
    fn a_profile_plot_renders_the_same_bytes_twice_and_reads_at_one_column() {
        let svg = poiseuille_plot();
        assert_eq!(svg, poiseuille_plot());
        let points = smallest_font_at_one_column_in_points(&svg, PLOT_WIDTH);
        assert!(points >= 6.5, "smallest text {points:.1} pt at 85 mm");
    }

    #[test]
    fn profile_plot_renders_without_data() {
        let svg = profile_plot("empty", &[], ["SPH", "analytic"], ["x", "y"]).expect("renders");
        assert!(svg.contains("empty"));
    }
}
