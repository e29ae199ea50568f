//! The surge front of a dam break, read from the particles as the experiments read it (the
//! leading edge of the water tongue on the floor), or as the rightmost fluid particle; and the
//! height of the residual column at the back wall.

use serde::{Deserialize, Serialize};
use sph_cases::ProfileRow;
use sph_core::{ParticleKind, Particles};
use sph_verify::convergence::least_squares_slope;
use sph_verify::norms::ErrorNorms;

use super::observation::{check_summary, signed_largest};
use super::reference_table::ReferenceTable;
use super::scene_file::FrontOutput;
use crate::named_scalars::NamedScalars;
use crate::run_summary::CheckSummary;

/// How the surge front Z is read from the particles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrontDefinition {
    /// What the experiments measured: the leading edge of the water tongue on the floor. The
    /// fluid particles of the first two layers (centre below 2Δx) are walked in x from the back
    /// wall; the front is the last one reached without a gap wider than 2Δx, plus Δx/2. A
    /// droplet thrown ahead of the tongue, or a particle off the floor, does not count.
    FloorTongue,
    /// The rightmost fluid particle anywhere, plus Δx/2.
    RightmostParticle,
    /// The height of the column at the back wall (x = 0), as Martin & Moyce read it: the fluid
    /// particles of the first two columns (centre left of 2Δx) are walked up from the floor;
    /// the top is the last one reached without a gap wider than 2Δx, plus Δx/2.
    BackWallColumn,
}

impl FrontDefinition {
    /// Z (m) of `particles` on a lattice of `spacing`.
    pub fn front(self, particles: &Particles<2>, spacing: f64) -> f64 {
        let fluid = (0..particles.len()).filter(|&k| particles.kind[k] == ParticleKind::Fluid);
        match self {
            FrontDefinition::RightmostParticle => {
                fluid
                    .map(|k| particles.position[k][0])
                    .fold(f64::NEG_INFINITY, f64::max)
                    + 0.5 * spacing
            }
            FrontDefinition::FloorTongue => {
                let floor = fluid
                    .filter(|&k| particles.position[k][1] < 2.0 * spacing)
                    .map(|k| particles.position[k][0]);
                connected_edge(floor.collect(), spacing)
            }
            FrontDefinition::BackWallColumn => {
                let wall = fluid
                    .filter(|&k| particles.position[k][0] < 2.0 * spacing)
                    .map(|k| particles.position[k][1]);
                connected_edge(wall.collect(), spacing)
            }
        }
    }

    /// Whether it reads a front along the floor (not a column's height).
    pub fn is_floor_front(self) -> bool {
        self != FrontDefinition::BackWallColumn
    }
}

/// The last of `coordinates`, walked up from the smallest, reached without a gap wider than
/// 2 `spacing`, plus `spacing`/2 (NaN for none).
fn connected_edge(mut coordinates: Vec<f64>, spacing: f64) -> f64 {
    coordinates.sort_by(f64::total_cmp);
    let Some(&first) = coordinates.first() else {
        return f64::NAN;
    };
    let mut edge = first;
    for &x in &coordinates[1..] {
        if x - edge > 2.0 * spacing {
            break;
        }
        edge = x;
    }
    edge + 0.5 * spacing
}

/// Records a front (or a column's height) at every multiple of its interval and compares it
/// with its data sets at the end (from the rows it wrote, so a resumed run compares the same
/// samples).
pub struct FrontObserver {
    spec: FrontOutput,
    tables: Vec<ReferenceTable>,
    spacing: f64,
    /// The rows' observable and the prefix of the checks and scalars: `front` or `column`.
    pub observable: &'static str,
    /// Sample times, s.
    pub times: Vec<f64>,
}

impl FrontObserver {
    /// The observer of `spec` (rows `observable`) with its data sets' `tables` (in order), up
    /// to `end_time`.
    pub fn new(
        spec: &FrontOutput,
        observable: &'static str,
        tables: &[ReferenceTable],
        spacing: f64,
        end_time: f64,
    ) -> Self {
        Self {
            spec: spec.clone(),
            tables: tables.to_vec(),
            spacing,
            observable,
            times: Self::sample_times(spec, end_time),
        }
    }

    /// The sample times of `spec` up to `end_time`: every multiple of its interval.
    pub fn sample_times(spec: &FrontOutput, end_time: f64) -> Vec<f64> {
        let samples = (end_time / spec.every * (1.0 + 1e-12)).floor() as usize;
        (1..=samples).map(|k| k as f64 * spec.every).collect()
    }

    /// Whether `time` is a sample time.
    pub fn samples_at(&self, time: f64) -> bool {
        self.times.contains(&time)
    }

    /// The front at `time` as a row.
    pub fn record(&self, particles: &Particles<2>, time: f64, rows: &mut Vec<ProfileRow>) {
        rows.push(ProfileRow {
            observable: self.observable.into(),
            time,
            coordinate: None,
            value: self.spec.definition.front(particles, self.spacing),
            reference: None,
        });
    }

    /// Per data set, at `time` (the run's end): the check `<observable>:<name>` over the data
    /// points inside the sampled times (on the data's clock when it has one) and up to
    /// `up_to`, the speed's check, and the scalars.
    pub fn finish(
        &self,
        time: f64,
        rows: &[ProfileRow],
        checks: &mut Vec<CheckSummary>,
        scalars: &mut NamedScalars,
    ) {
        let (mut times, mut fronts) = (Vec::new(), Vec::new());
        for row in rows.iter().filter(|row| row.observable == self.observable) {
            times.push(row.time);
            fronts.push(row.value);
        }
        for (data, table) in self.spec.data.iter().zip(&self.tables) {
            let prefix = format!("{}.{}", self.observable, data.name);
            let mut shifted = times.clone();
            if let Some(clock) = data.clock {
                let shift = crossing(&times, &fronts, clock.value * data.value_scale)
                    .map_or(f64::NAN, |crossed| clock.time * data.time_scale - crossed);
                scalars.push(format!("{prefix}.clock_shift"), shift);
                shifted.iter_mut().for_each(|t| *t += shift);
            }
            let (pairs, _) = if shifted.iter().all(|t| t.is_finite()) {
                table.compare(&shifted, &fronts)
            } else {
                (Vec::new(), 0)
            };
            let pairs: Vec<(f64, f64)> = pairs
                .into_iter()
                .filter(|&(_, reference)| data.up_to.is_none_or(|limit| reference <= limit))
                .collect();
            let worst = signed_largest(
                pairs
                    .iter()
                    .map(|&(value, reference)| value / reference - 1.0),
            );
            scalars.push(format!("{prefix}.worst_relative_error"), worst);
            scalars.push(format!("{prefix}.points_compared"), pairs.len());
            // The check is on Z / Z_data against 1: its linf is the worst relative error at
            // a point, whatever the range the data span.
            let (values, references): (Vec<f64>, Vec<f64>) = pairs
                .into_iter()
                .map(|(value, reference)| (value / reference, 1.0))
                .unzip();
            if let Ok(norms) = ErrorNorms::compute(&values, &references) {
                let name = format!("{}:{}", self.observable, data.name);
                checks.push(check_summary(&name, time, &norms, data.bound.as_ref()));
            }
            if let Some([lower, upper]) = data.speed_over {
                let inside = |value: f64| (lower..=upper).contains(&(value / data.value_scale));
                let in_data: (Vec<f64>, Vec<f64>) = table
                    .coordinates
                    .iter()
                    .zip(&table.values)
                    .filter(|&(_, &value)| inside(value))
                    .map(|(&t, &value)| (t, value))
                    .unzip();
                // The run's samples up to its first one past the range (a front that later
                // dips back into it, at the far wall, is not the surge).
                let past = fronts
                    .iter()
                    .position(|&value| value / data.value_scale > upper)
                    .unwrap_or(fronts.len());
                let in_run: (Vec<f64>, Vec<f64>) = times[..past]
                    .iter()
                    .zip(&fronts[..past])
                    .filter(|&(_, &value)| inside(value))
                    .map(|(&t, &value)| (t, value))
                    .unzip();
                let unit = data.time_scale / data.value_scale;
                let slope = |(xs, ys): &(Vec<f64>, Vec<f64>)| {
                    least_squares_slope(xs, ys).unwrap_or(f64::NAN) * unit
                };
                let (speed, reference) = (slope(&in_run), slope(&in_data));
                scalars.push(format!("{prefix}.speed"), speed);
                scalars.push(format!("{prefix}.speed_reference"), reference);
                if let Ok(norms) = ErrorNorms::compute(&[speed], &[reference]) {
                    let name = format!("{}_speed:{}", self.observable, data.name);
                    checks.push(check_summary(
                        &name,
                        time,
                        &norms,
                        data.speed_bound.as_ref(),
                    ));
                }
            }
        }
    }
}

/// The first time the samples (`times`, `values`) reach `level`, linear between samples;
/// `None` if they never do (or start at or past it).
fn crossing(times: &[f64], values: &[f64], level: f64) -> Option<f64> {
    let k = values.iter().position(|&value| value >= level)?;
    if k == 0 {
        return None;
    }
    let (t0, t1, v0, v1) = (times[k - 1], times[k], values[k - 1], values[k]);
    Some(t0 + (level - v0) / (v1 - v0) * (t1 - t0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_core::Vector;

    #[test]
    fn a_crossing_is_interpolated_and_a_slope_is_the_least_squares_one() {
        let times = [0.0, 1.0, 2.0, 3.0];
        let values = [1.0, 2.0, 4.0, 5.0];
        assert_eq!(crossing(&times, &values, 3.0), Some(1.5));
        assert_eq!(crossing(&times, &values, 0.5), None);
        assert_eq!(crossing(&times, &values, 6.0), None);
        let slope = least_squares_slope(&times, &values).expect("a slope");
        assert!((slope - 1.4).abs() < 1e-12);
        assert_eq!(least_squares_slope(&[1.0], &[2.0]), None);
    }

    #[test]
    fn a_column_is_read_up_the_back_wall_and_stops_at_a_gap() {
        let spacing = 0.1;
        let mut particles = Particles::<2>::new();
        // A column of ten rows at the wall, a droplet 5 spacings above it, a particle away
        // from the wall higher still.
        for row in 0..10 {
            let y = (row as f64 + 0.5) * spacing;
            particles.push(
                Vector::<2>::new(0.05, y),
                Vector::<2>::zeros(),
                1.0,
                1.0,
                ParticleKind::Fluid,
            );
        }
        for (x, y) in [(0.05, 1.45), (0.5, 2.0)] {
            particles.push(
                Vector::<2>::new(x, y),
                Vector::<2>::zeros(),
                1.0,
                1.0,
                ParticleKind::Fluid,
            );
        }
        let top = FrontDefinition::BackWallColumn.front(&particles, spacing);
        assert!((top - 1.0).abs() < 1e-12, "{top}");
    }
}
