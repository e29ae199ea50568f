//! Error against wall time for every run, with the Pareto front.

use super::PLOT_SIZE;
use super::axis_range::log_range;
use super::series_style::series_colour;
use crate::VerifyError;
use crate::table::format_significant;
use crate::work_precision::{RunRecord, pareto_front};
use plotters::prelude::*;

/// SVG of error against wall time on log–log axes: one colour per scheme (in order of first
/// appearance), each point labelled with its resolution, the Pareto front as a black line,
/// and failed runs as red crosses along the top edge at their wall time (their error is
/// undefined, but they are shown, not dropped).
pub fn work_precision_plot(title: &str, records: &[RunRecord]) -> Result<String, VerifyError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, PLOT_SIZE).into_drawing_area();
        draw(&root, title, records).map_err(|error| VerifyError::Plot(error.to_string()))?;
    }
    Ok(svg)
}

fn draw(
    root: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    title: &str,
    records: &[RunRecord],
) -> Result<(), Box<dyn std::error::Error>> {
    root.fill(&WHITE)?;
    let failed: Vec<&RunRecord> = records
        .iter()
        .filter(|record| {
            record.point().is_none() && record.wall_seconds.is_finite() && record.wall_seconds > 0.0
        })
        .collect();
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
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d((x_low..x_high).log_scale(), (y_low..y_high).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("wall time [s]")
        .y_desc("error")
        // Log axes get a minor line per sub-decade, which crowds; keep the major lines only.
        .light_line_style(WHITE)
        .x_label_formatter(&|value| format_significant(*value))
        .y_label_formatter(&|value| format_significant(*value))
        .draw()?;
    let front: Vec<(f64, f64)> = pareto_front(records)
        .into_iter()
        .filter_map(|index| records[index].point())
        .collect();
    chart
        .draw_series(LineSeries::new(front, BLACK.stroke_width(2)))?
        .label("Pareto front")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    let mut schemes: Vec<&str> = Vec::new();
    for record in records {
        if !schemes.contains(&record.scheme.as_str()) {
            schemes.push(&record.scheme);
        }
    }
    for (index, scheme) in schemes.iter().enumerate() {
        let colour = series_colour(index);
        let points: Vec<(usize, (f64, f64))> = records
            .iter()
            .filter(|record| record.scheme == *scheme)
            .filter_map(|record| record.point().map(|point| (record.resolution, point)))
            .collect();
        chart
            .draw_series(
                points
                    .iter()
                    .map(|&(_, point)| Circle::new(point, 4, colour.filled())),
            )?
            .label(*scheme)
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
        // The label sits a few pixels right of and above its marker so both stay readable.
        chart.draw_series(points.iter().map(|&(resolution, point)| {
            EmptyElement::at(point)
                + Text::new(
                    format!("N={resolution}"),
                    (6, -14),
                    ("sans-serif", 12).into_font(),
                )
        }))?;
    }
    if !failed.is_empty() {
        chart
            .draw_series(failed.iter().map(|record| {
                Cross::new((record.wall_seconds, y_high / 1.05), 6, RED.stroke_width(2))
            }))?
            .label(format!("failed ({})", failed.len()))
            .legend(|(x, y)| Cross::new((x + 10, y), 5, RED.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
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
        assert_eq!(pareto_front(&records), vec![0, 1, 2]);
        let svg = work_precision_plot("Channel speed vs error", &records).expect("renders");
        for label in [
            "Channel speed vs error",
            "lucy+fixed walls",
            "wendland+adami",
            "Pareto front",
            "failed (1)",
            "N=40",
        ] {
            assert!(svg.contains(label), "missing {label}");
        }
    }
}
