//! Error against wall time for every run, with the Pareto front.

use super::LEGEND_FONT;
use super::axis_range::log_range;
use super::legend::{LegendEntry, Mark};
use super::plot_frame::{log_chart, render};
use super::series_style::series_colour;
use crate::VerifyError;
use crate::work_precision::{RunRecord, pareto_front};
use plotters::prelude::*;

/// SVG of error against wall time on log–log axes, `error_label` the y title: one colour per
/// scheme (in order of first appearance), each point labelled with its resolution, the Pareto
/// front as a black line, and failed runs as red crosses along the top edge at their wall time
/// (their error is undefined, but they are shown, not dropped).
pub fn work_precision_plot(
    title: &str,
    records: &[RunRecord],
    error_label: &str,
) -> Result<String, VerifyError> {
    let failed: Vec<&RunRecord> = records
        .iter()
        .filter(|record| {
            record.point().is_none() && record.wall_seconds.is_finite() && record.wall_seconds > 0.0
        })
        .collect();
    let mut schemes: Vec<&str> = Vec::new();
    for record in records {
        if !schemes.contains(&record.scheme.as_str()) {
            schemes.push(&record.scheme);
        }
    }
    let mut legend = vec![LegendEntry::new("Pareto front", BLACK, Mark::Line)];
    legend.extend(
        schemes
            .iter()
            .enumerate()
            .map(|(index, scheme)| LegendEntry::new(*scheme, series_colour(index), Mark::Dot)),
    );
    if !failed.is_empty() {
        legend.push(LegendEntry::new(
            format!("failed ({})", failed.len()),
            RED,
            Mark::Cross,
        ));
    }
    render(&legend, |area| {
        let (x_low, x_high) = log_range(
            records
                .iter()
                .filter_map(RunRecord::point)
                .map(|point| point.0)
                .chain(failed.iter().map(|record| record.wall_seconds)),
        );
        let (y_low, y_high) = log_range(
            records
                .iter()
                .filter_map(RunRecord::point)
                .map(|point| point.1),
        );
        let mut chart = log_chart(
            area,
            title,
            [(x_low, x_high), (y_low, y_high)],
            ["wall time [s]", error_label],
        )?;
        let front: Vec<(f64, f64)> = pareto_front(records)
            .into_iter()
            .filter_map(|index| records[index].point())
            .collect();
        chart.draw_series(LineSeries::new(front, BLACK.stroke_width(2)))?;
        for (index, scheme) in schemes.iter().enumerate() {
            let colour = series_colour(index);
            let points: Vec<(usize, (f64, f64))> = records
                .iter()
                .filter(|record| record.scheme == *scheme)
                .filter_map(|record| record.point().map(|point| (record.resolution, point)))
                .collect();
            chart.draw_series(
                points
                    .iter()
                    .map(|&(_, point)| Circle::new(point, 4, colour.filled())),
            )?;
            // The label sits a few pixels right of and above its marker so both stay readable.
            chart.draw_series(points.iter().map(|&(resolution, point)| {
                EmptyElement::at(point)
                    + Text::new(
                        format!("N={resolution}"),
                        (6, -(LEGEND_FONT as i32) - 2),
                        ("sans-serif", LEGEND_FONT).into_font(),
                    )
            }))?;
        }
        chart.draw_series(failed.iter().map(|record| {
            Cross::new((record.wall_seconds, y_high / 1.05), 6, RED.stroke_width(2))
        }))?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::svg_outline::svg_outline;
    use crate::work_precision::pareto_front;

    fn run(scheme: &str, resolution: usize, seconds: f64, error: Option<f64>) -> RunRecord {
        RunRecord {
            scheme: scheme.to_string(),
            resolution,
            particles: resolution * resolution,
            steps: 1000,
            wall_seconds: seconds,
            error,
            failure: error.is_none().then(|| "non-finite velocity".to_string()),
        }
    }

    #[test]
    fn work_precision_plot_shows_schemes_front_and_failures() {
        let records = vec![
            run("lucy+fixed walls", 20, 0.17, Some(0.161)),
            run("lucy+fixed walls", 40, 1.67, Some(0.077)),
            run("wendland+adami", 40, 2.1, Some(0.01)),
            run("wendland+adami", 80, 30.0, None),
        ];
        // Wall times from 0.17 s to 30 s: ticks below 0.1 s and above it, written alike.
        assert_eq!(pareto_front(&records), vec![0, 1, 2]);
        let svg = work_precision_plot(
            "Channel speed vs error",
            &records,
            "relative L2 error of velocity_x",
        )
        .expect("renders");
        insta::assert_snapshot!(svg_outline(&svg));
    }
}
