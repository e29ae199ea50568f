//! Tank head against time: SPH against Torricelli's closed form, Dopri5 and RK4.

use super::PLOT_SIZE;
use super::axis_range::linear_range;
use super::series_style::series_colour;
use crate::VerifyError;
use crate::table::format_significant;
use plotters::prelude::*;

/// SVG of the drainage head against time: SPH as markers, the closed form as a line, Dopri5
/// as crosses and RK4 as a dashed line, so agreement of the three references is visible.
pub fn drainage_plot(
    title: &str,
    sph: &[(f64, f64)],
    closed_form: &[(f64, f64)],
    dopri5: &[(f64, f64)],
    rk4: &[(f64, f64)],
) -> Result<String, VerifyError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, PLOT_SIZE).into_drawing_area();
        draw(&root, title, [sph, closed_form, dopri5, rk4])
            .map_err(|error| VerifyError::Plot(error.to_string()))?;
    }
    Ok(svg)
}

fn draw(
    root: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    title: &str,
    [sph, closed_form, dopri5, rk4]: [&[(f64, f64)]; 4],
) -> Result<(), Box<dyn std::error::Error>> {
    root.fill(&WHITE)?;
    let all = || {
        [sph, closed_form, dopri5, rk4]
            .into_iter()
            .flat_map(|points| points.iter())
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
        .x_desc("t [s]")
        .y_desc("head [m]")
        .x_label_formatter(&|value| format_significant(*value))
        .y_label_formatter(&|value| format_significant(*value))
        .draw()?;
    let (sph_colour, closed_colour, dopri5_colour, rk4_colour) = (
        series_colour(0),
        series_colour(6),
        series_colour(1),
        series_colour(2),
    );
    chart
        .draw_series(LineSeries::new(
            closed_form.iter().copied(),
            closed_colour.stroke_width(2),
        ))?
        .label("closed form")
        .legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 20, y)], closed_colour.stroke_width(2))
        });
    chart
        .draw_series(DashedLineSeries::new(
            rk4.iter().copied(),
            8,
            5,
            rk4_colour.stroke_width(2),
        ))?
        .label("RK4")
        .legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 20, y)], rk4_colour.stroke_width(2))
        });
    chart
        .draw_series(
            dopri5
                .iter()
                .map(|&point| Cross::new(point, 4, dopri5_colour.stroke_width(1))),
        )?
        .label("Dopri5")
        .legend(move |(x, y)| Cross::new((x + 10, y), 4, dopri5_colour.stroke_width(1)));
    chart
        .draw_series(
            sph.iter()
                .map(|&point| Circle::new(point, 3, sph_colour.filled())),
        )?
        .label("SPH")
        .legend(move |(x, y)| Circle::new((x + 10, y), 3, sph_colour.filled()));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::Torricelli;

    #[test]
    fn drainage_plot_renders_all_four_curves() {
        let law = Torricelli {
            initial_head: 0.95e-3,
            area_ratio: 0.0952,
            gravity: 9.81,
            discharge_coefficient: 0.289,
        };
        let times: Vec<f64> = (0..=40).map(|i| f64::from(i) * 0.01).collect();
        let closed: Vec<(f64, f64)> = times.iter().map(|&t| (t, law.closed_form(t))).collect();
        let dopri5: Vec<(f64, f64)> = times
            .iter()
            .copied()
            .zip(law.dopri5(&times).expect("valid"))
            .collect();
        let rk4: Vec<(f64, f64)> = times
            .iter()
            .copied()
            .zip(law.rk4(&times, 1e-3).expect("valid"))
            .collect();
        let sph = [
            (0.02, 8.68e-4),
            (0.05, 7.48e-4),
            (0.1, 5.78e-4),
            (0.2, 3.36e-4),
        ];
        let svg =
            drainage_plot("Tank drainage N=42", &sph, &closed, &dopri5, &rk4).expect("renders");
        for label in [
            "Tank drainage N=42",
            "SPH",
            "closed form",
            "Dopri5",
            "RK4",
            "t [s]",
            "head [m]",
        ] {
            assert!(svg.contains(label), "missing {label}");
        }
    }
}
