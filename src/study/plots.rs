//! The SVGs of a study: profiles against the reference, convergence (log–log), work
//! precision, and drainage height against time.

use sph_verify::ProfileReference;
use sph_verify::plot::{
    LabelledSeries, ProfileSample, convergence_plot, drainage_plot, line_plot, profile_plot,
    time_series_plot, work_precision_plot,
};
use sph_verify::work_precision::RunRecord;

use super::convergence_tables::SchemeRuns;
use crate::run_folder::RunResult;
use crate::scene::scene_file::{ReferenceSpec, SceneFile};

/// Velocity profiles of `run` against the reference at each sample time: the binned profile
/// where the run has one, else the per-particle values.
pub fn channel_profile_svg(run: &RunResult, title: &str) -> Option<String> {
    let observable = if run
        .profiles
        .iter()
        .any(|row| row.observable == "velocity_x_binned")
    {
        "velocity_x_binned"
    } else {
        "velocity_x"
    };
    let mut times: Vec<f64> = Vec::new();
    for row in run
        .profiles
        .iter()
        .filter(|row| row.observable == observable)
    {
        if !times.contains(&row.time) {
            times.push(row.time);
        }
    }
    if times.is_empty() {
        return None;
    }
    let smooth = smooth_reference(run);
    let samples: Vec<ProfileSample> = times
        .into_iter()
        .map(|time| {
            let mut points: Vec<(f64, f64, Option<f64>)> = run
                .profiles
                .iter()
                .filter(|row| row.observable == observable && row.time == time)
                .filter_map(|row| Some((row.coordinate?, row.value, row.reference)))
                .collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            let reference = match &smooth {
                Some((reference, (low, high))) => (0..=REFERENCE_POINTS)
                    .map(|k| low + (high - low) * k as f64 / REFERENCE_POINTS as f64)
                    .map(|y| (y, reference.value(y, time)))
                    .collect(),
                None => points
                    .iter()
                    .filter_map(|&(y, _, exact)| Some((y, exact?)))
                    .collect(),
            };
            ProfileSample {
                label: format!("t = {time} s"),
                measured: points.iter().map(|&(y, u, _)| (y, u)).collect(),
                reference,
            }
        })
        .collect();
    profile_plot(
        title,
        &samples,
        ["SPH", "analytic"],
        ["y [m]", "velocity x [m/s]"],
    )
    .ok()
}

/// A channel's density across it at the run's last wall sample (`output.profile.walls`): the
/// particles per Δx bin and the mean SPH density per bin, each over the bulk's; `None` without
/// those rows.
pub fn channel_density_svg(run: &RunResult, title: &str) -> Option<String> {
    let last = run
        .profiles
        .iter()
        .filter(|row| row.observable == "number_density")
        .map(|row| row.time)
        .fold(None, |last: Option<f64>, time| {
            Some(last.map_or(time, |l| l.max(time)))
        })?;
    let series: Vec<LabelledSeries> = [
        ("number_density", "particles per bin / bulk"),
        ("density_over_bulk", "SPH density / bulk"),
    ]
    .into_iter()
    .map(|(observable, label)| {
        let mut points: Vec<(f64, f64)> = run
            .profiles
            .iter()
            .filter(|row| row.observable == observable && row.time == last)
            .filter_map(|row| Some((row.coordinate?, row.value)))
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        (label.to_string(), points)
    })
    .collect();
    line_plot(
        &format!("{title}, t = {last} s"),
        &series,
        ["y [m]", "over the bulk's"],
    )
    .ok()
}

/// Points on which a smooth reference curve is drawn.
const REFERENCE_POINTS: usize = 200;

/// The run's analytic profile reference and the span it is drawn over (the whole channel),
/// read from the scene as run; `None` for a tabulated reference or a scene that does not
/// read back (the plot then joins the reference values at the samples).
fn smooth_reference(
    run: &RunResult,
) -> Option<(Box<dyn ProfileReference + Send + Sync>, (f64, f64))> {
    let mut scene: SceneFile = serde_json::from_value(run.summary.parameters.clone()).ok()?;
    scene.resolve_defaults();
    let spec = scene.output.profile?.reference?;
    let span = match spec {
        ReferenceSpec::CouetteStartup { width, .. }
        | ReferenceSpec::PoiseuilleStartup { width, .. } => (0.0, width),
        ReferenceSpec::PeriodicHotLayer { length, .. } => (0.0, length),
        ReferenceSpec::Table { .. } => return None,
    };
    Some((crate::scene::observation::reference(&spec)?, span))
}

/// Drainage head against time: SPH, Torricelli closed form, Dopri5 and RK4.
pub fn drainage_svg(run: &RunResult, title: &str) -> Option<String> {
    let sph = run.series("head");
    if sph.is_empty() {
        return None;
    }
    let closed_form: Vec<(f64, f64)> = run
        .profiles
        .iter()
        .filter(|row| row.observable == "head")
        .filter_map(|row| Some((row.time, row.reference?)))
        .collect();
    drainage_plot(
        title,
        &sph,
        &closed_form,
        &run.series("head_dopri5"),
        &run.series("head_rk4"),
    )
    .ok()
}

/// Headline error (`error_label`: which norm of what) against Δx for every scheme.
pub fn convergence_svg(
    groups: &[SchemeRuns<'_>],
    title: &str,
    error_label: &str,
) -> Option<String> {
    let series: Vec<LabelledSeries> = groups
        .iter()
        .filter_map(|group| {
            let study = group.study()?;
            let points: Vec<(f64, f64)> = study
                .sorted_rows()
                .iter()
                .map(|row| (row.spacing, row.error))
                .collect();
            (!points.is_empty()).then(|| {
                (
                    format!("{} ({})", group.scheme, study.refinement.name()),
                    points,
                )
            })
        })
        .collect();
    if series.is_empty() {
        return None;
    }
    convergence_plot(title, &series, error_label).ok()
}

/// Error (`error_label`: which norm of what) against wall time, Pareto front, failed runs
/// marked.
pub fn work_precision_svg(records: &[RunRecord], title: &str, error_label: &str) -> Option<String> {
    work_precision_plot(title, records, error_label).ok()
}

/// One column of time series of `runs` (label, run) against time, `y_title` naming it; `None`
/// when no run's `timeseries.csv` has the column.
pub fn time_series_svg(
    runs: &[(String, &RunResult)],
    column: &str,
    title: &str,
    y_title: &str,
) -> Option<String> {
    let series: Vec<LabelledSeries> = runs
        .iter()
        .filter_map(|(label, run)| {
            let points = series_column(run.timeseries.as_deref()?, column)?;
            Some((label.clone(), points))
        })
        .collect();
    if series.is_empty() {
        return None;
    }
    time_series_plot(title, &series, y_title).ok()
}

/// The (time, `column`) points of a `timeseries.csv` text; `None` without that column. A
/// value that does not read as a number is NaN (the plot leaves it out).
fn series_column(text: &str, column: &str) -> Option<Vec<(f64, f64)>> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next()?.split(',').collect();
    let time = header.iter().position(|name| *name == "time")?;
    let value = header.iter().position(|name| *name == column)?;
    let number = |field: Option<&str>| field.and_then(|f| f.parse().ok()).unwrap_or(f64::NAN);
    Some(
        lines
            .filter(|line| !line.trim().is_empty())
            .map(|line| {
                let fields: Vec<&str> = line.split(',').collect();
                (
                    number(fields.get(time).copied()),
                    number(fields.get(value).copied()),
                )
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_time_series_column_reads_by_its_header_name() {
        let text = "time,step,kinetic_energy,max_density_deviation\n\
                    0.0,0,0.0,0.0\n\
                    0.1,31,7.9e-4,NaN\n";
        let points = series_column(text, "kinetic_energy").expect("column");
        assert_eq!(points, [(0.0, 0.0), (0.1, 7.9e-4)]);
        let deviation = series_column(text, "max_density_deviation").expect("column");
        assert!(deviation[1].1.is_nan());
        assert_eq!(series_column(text, "momentum_z"), None);
    }
}
