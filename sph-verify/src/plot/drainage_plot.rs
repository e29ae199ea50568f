//! Tank head against time: SPH against Torricelli's closed form, Dopri5 and RK4.

use super::axis_range::linear_range;
use super::legend::{LegendEntry, Mark};
use super::plot_frame::{linear_chart, render};
use super::series_style::series_colour;
use crate::VerifyError;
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
    let (sph_colour, closed_colour, dopri5_colour, rk4_colour) = (
        series_colour(0),
        series_colour(6),
        series_colour(1),
        series_colour(2),
    );
    let legend = [
        LegendEntry::new("SPH", sph_colour, Mark::Dot),
        LegendEntry::new("closed form", closed_colour, Mark::Line),
        LegendEntry::new("Dopri5", dopri5_colour, Mark::Cross),
        LegendEntry::new("RK4", rk4_colour, Mark::Dashed),
    ];
    render(&legend, |area| {
        let all = || {
            [sph, closed_form, dopri5, rk4]
                .into_iter()
                .flat_map(|points| points.iter())
        };
        let (x_low, x_high) = linear_range(all().map(|point| point.0));
        let (y_low, y_high) = linear_range(all().map(|point| point.1));
        let mut chart = linear_chart(
            area,
            title,
            [(x_low, x_high), (y_low, y_high)],
            ["t [s]", "head [m]"],
        )?;
        chart.draw_series(LineSeries::new(
            closed_form.iter().copied(),
            closed_colour.stroke_width(2),
        ))?;
        chart.draw_series(DashedLineSeries::new(
            rk4.iter().copied(),
            8,
            5,
            rk4_colour.stroke_width(2),
        ))?;
        chart.draw_series(
            dopri5
                .iter()
                .map(|&point| Cross::new(point, 4, dopri5_colour.stroke_width(1))),
        )?;
        chart.draw_series(
            sph.iter()
                .map(|&point| Circle::new(point, 3, sph_colour.filled())),
        )?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::Torricelli;
    use crate::plot::svg_outline::svg_outline;

    #[test]
    fn a_drainage_plot_shows_the_four_curves_and_the_head_in_a_power_of_ten() {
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
        insta::assert_snapshot!(svg_outline(&svg));
    }
}
