//! A scene run's time series (`timeseries.csv`, as LAMMPS `thermo` or DualSPHysics
//! `Run.csv`): the state of the fluid at the first step on or after every multiple of an
//! interval. Sampling never shortens a step, so asking for it does not change the run.

use sph_core::time_step::TimeStepLimit;
use sph_core::{ParticleKind, Particles};

/// One row: when, the step that got there, and the fluid's state.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesRow {
    /// Time, s.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// The last step's length, s (0 before the first).
    pub dt: f64,
    /// What set it.
    pub limit: String,
    /// Σ ½ m |v|² over the fluid, J (per unit depth in 2D).
    pub kinetic_energy: f64,
    /// The largest |v| over the fluid, m/s (a tank at rest: its spurious speed).
    pub max_speed: f64,
    /// Σ m v over the fluid, kg m/s, per axis.
    pub momentum: Vec<f64>,
    /// The largest |ρ/ρ0 − 1| over the fluid.
    pub density_deviation: f64,
    /// Fluid particles in the domain.
    pub fluid_particles: usize,
    /// Fluid particles removed by sinks so far.
    pub removed_particles: usize,
    /// The force on each recorded wall block, N, its D components block after block (NaN
    /// before the first evaluation).
    pub wall_forces: Vec<f64>,
    /// The diagnostic columns the scene asks for (plane forces, row spread), in the
    /// recorder's `extra_names` order.
    pub extra: Vec<f64>,
}

/// Records rows at multiples of `every`.
#[derive(Debug, Clone)]
pub struct SeriesRecorder {
    every: f64,
    /// The wall blocks whose force the rows carry, by name.
    pub wall_names: Vec<String>,
    /// The names of the diagnostic columns after the wall forces.
    pub extra_names: Vec<String>,
    /// The next sample time, s.
    pub next: f64,
    /// Rows so far.
    pub rows: Vec<SeriesRow>,
}

/// The kebab-case name of a step limit, as the outputs write it.
pub fn limit_name(limit: TimeStepLimit) -> &'static str {
    match limit {
        TimeStepLimit::Fixed => "fixed",
        TimeStepLimit::Acoustic => "acoustic",
        TimeStepLimit::Viscous => "viscous",
        TimeStepLimit::Force => "force",
        TimeStepLimit::OutputTime => "output-time",
    }
}

impl SeriesRecorder {
    /// A recorder sampling every `every` seconds, from t = 0, with the force on the wall
    /// blocks `wall_names` (none: no force columns) and the diagnostic columns `extra_names`.
    pub fn new(every: f64, wall_names: Vec<String>, extra_names: Vec<String>) -> Self {
        Self {
            every,
            wall_names,
            extra_names,
            next: 0.0,
            rows: Vec::new(),
        }
    }

    /// Whether a row is due at `time`.
    pub fn due(&self, time: f64) -> bool {
        time >= self.next * (1.0 - 1e-12)
    }

    /// Records the state at `time` after `step` steps (the last of length `dt`, set by
    /// `limit`) with the wall blocks' forces `wall_forces` (D components per block; empty:
    /// not yet evaluated) and the diagnostic columns `extra`, and moves the next sample past
    /// `time`.
    #[allow(clippy::too_many_arguments)]
    pub fn record<const D: usize>(
        &mut self,
        particles: &Particles<D>,
        reference_density: f64,
        time: f64,
        step: u64,
        (dt, limit): (f64, &str),
        removed_particles: usize,
        wall_forces: Vec<f64>,
        extra: Vec<f64>,
    ) {
        debug_assert_eq!(extra.len(), self.extra_names.len());
        let wall_forces = if wall_forces.is_empty() {
            vec![f64::NAN; self.wall_names.len() * D]
        } else {
            wall_forces
        };
        let mut kinetic_energy = 0.0;
        let mut max_speed: f64 = 0.0;
        let mut momentum = vec![0.0; D];
        let mut density_deviation: f64 = 0.0;
        let mut fluid_particles = 0;
        for k in (0..particles.len()).filter(|&k| particles.kind[k] == ParticleKind::Fluid) {
            let (mass, velocity) = (particles.mass[k], particles.velocity[k]);
            kinetic_energy += 0.5 * mass * velocity.norm_squared();
            let speed = velocity.norm();
            max_speed = if speed.is_nan() {
                f64::NAN
            } else {
                max_speed.max(speed)
            };
            for (axis, total) in momentum.iter_mut().enumerate() {
                *total += mass * velocity[axis];
            }
            let deviation = (particles.density[k] / reference_density - 1.0).abs();
            // A NaN density is kept, not dropped by `max`.
            density_deviation = if deviation.is_nan() {
                f64::NAN
            } else {
                density_deviation.max(deviation)
            };
            fluid_particles += 1;
        }
        self.rows.push(SeriesRow {
            time,
            step,
            dt,
            limit: limit.to_string(),
            kinetic_energy,
            max_speed,
            momentum,
            density_deviation,
            fluid_particles,
            removed_particles,
            wall_forces,
            extra,
        });
        self.advance_past(time);
    }

    /// Moves the next sample time past `time` (by whole intervals, so that the samples stay
    /// on the multiples of the interval).
    fn advance_past(&mut self, time: f64) {
        while self.next <= time * (1.0 + 1e-12) {
            self.next += self.every;
        }
    }

    /// The rows as CSV with a header (floats at full precision).
    pub fn to_csv(&self, dimension: usize) -> String {
        let axes = ["x", "y", "z"];
        let mut text = String::from("time,step,dt,dt_limit,kinetic_energy,max_speed");
        for axis in &axes[..dimension] {
            text.push_str(&format!(",momentum_{axis}"));
        }
        text.push_str(",max_density_deviation,fluid_particles,removed_particles");
        for name in &self.wall_names {
            for axis in &axes[..dimension] {
                text.push_str(&format!(",wall_force_{name}_{axis}"));
            }
        }
        for name in &self.extra_names {
            text.push_str(&format!(",{name}"));
        }
        text.push('\n');
        for row in &self.rows {
            // `{:?}`: the shortest text that reads back to the same bits, in exponent form
            // for very small or large values.
            text.push_str(&format!(
                "{:?},{},{:?},{},{:?},{:?}",
                row.time, row.step, row.dt, row.limit, row.kinetic_energy, row.max_speed
            ));
            for value in &row.momentum {
                text.push_str(&format!(",{value:?}"));
            }
            text.push_str(&format!(
                ",{:?},{},{}",
                row.density_deviation, row.fluid_particles, row.removed_particles
            ));
            for value in row.wall_forces.iter().chain(&row.extra) {
                text.push_str(&format!(",{value:?}"));
            }
            text.push('\n');
        }
        text
    }

    /// Rows read back from [`SeriesRecorder::to_csv`] (a checkpoint's copy), with the next
    /// sample time after the last of them. Columns are found by their names (a copy written
    /// before `max_speed` was recorded reads it as NaN); a column of no known name is a
    /// diagnostic column.
    pub fn from_csv(every: f64, text: &str) -> Option<Self> {
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next()?.split(',').collect();
        let column = |name: &str| header.iter().position(|&h| h == name);
        let forces: Vec<usize> = (0..header.len())
            .filter(|&k| header[k].starts_with("wall_force_"))
            .collect();
        let mut wall_names: Vec<String> = Vec::new();
        for &k in &forces {
            let name = header[k]["wall_force_".len()..]
                .rsplit_once('_')
                .map_or("", |(name, _)| name);
            if wall_names.last().map(String::as_str) != Some(name) {
                wall_names.push(name.to_string());
            }
        }
        const KNOWN: [&str; 12] = [
            "time",
            "step",
            "dt",
            "dt_limit",
            "kinetic_energy",
            "max_speed",
            "momentum_x",
            "momentum_y",
            "momentum_z",
            "max_density_deviation",
            "fluid_particles",
            "removed_particles",
        ];
        let extra: Vec<usize> = (0..header.len())
            .filter(|&k| !KNOWN.contains(&header[k]) && !header[k].starts_with("wall_force_"))
            .collect();
        let extra_names = extra.iter().map(|&k| header[k].to_string()).collect();
        let mut recorder = Self::new(every, wall_names, extra_names);
        let momentum: Vec<usize> = ["momentum_x", "momentum_y", "momentum_z"]
            .iter()
            .filter_map(|name| column(name))
            .collect();
        let (time, step, dt, limit, energy, deviation, fluid, removed) = (
            column("time")?,
            column("step")?,
            column("dt")?,
            column("dt_limit")?,
            column("kinetic_energy")?,
            column("max_density_deviation")?,
            column("fluid_particles")?,
            column("removed_particles")?,
        );
        let speed = column("max_speed");
        for line in lines {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != header.len() {
                return None;
            }
            let number = |k: usize| fields[k].parse::<f64>().ok();
            recorder.rows.push(SeriesRow {
                time: number(time)?,
                step: fields[step].parse().ok()?,
                dt: number(dt)?,
                limit: fields[limit].to_string(),
                kinetic_energy: number(energy)?,
                max_speed: match speed {
                    Some(k) => number(k)?,
                    None => f64::NAN,
                },
                momentum: momentum
                    .iter()
                    .map(|&k| number(k))
                    .collect::<Option<Vec<f64>>>()?,
                density_deviation: number(deviation)?,
                fluid_particles: fields[fluid].parse().ok()?,
                removed_particles: fields[removed].parse().ok()?,
                wall_forces: forces
                    .iter()
                    .map(|&k| number(k))
                    .collect::<Option<Vec<f64>>>()?,
                extra: extra
                    .iter()
                    .map(|&k| number(k))
                    .collect::<Option<Vec<f64>>>()?,
            });
        }
        if let Some(last) = recorder.rows.last().map(|row| row.time) {
            recorder.advance_past(last);
        }
        Some(recorder)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_core::Vector;

    fn two_fluid_and_a_wall() -> Particles<2> {
        let mut particles = Particles::<2>::new();
        let at = Vector::<2>::zeros();
        particles.push(
            at,
            Vector::<2>::new(1.0, 0.0),
            1010.0,
            2.0,
            ParticleKind::Fluid,
        );
        particles.push(
            at,
            Vector::<2>::new(0.0, -2.0),
            990.0,
            1.0,
            ParticleKind::Fluid,
        );
        particles.push(
            at,
            Vector::<2>::new(5.0, 5.0),
            1000.0,
            9.0,
            ParticleKind::Wall,
        );
        particles
    }

    #[test]
    fn a_row_sums_the_fluid_alone_and_the_csv_reads_back() {
        let particles = two_fluid_and_a_wall();
        let mut recorder = SeriesRecorder::new(
            0.1,
            vec!["lid".to_string()],
            vec!["row_spread_y".to_string()],
        );
        assert!(recorder.due(0.0));
        recorder.record(
            &particles,
            1000.0,
            0.0,
            0,
            (0.0, "acoustic"),
            0,
            Vec::new(),
            vec![0.0],
        );
        assert!(!recorder.due(0.05) && recorder.due(0.1));
        recorder.record(
            &particles,
            1000.0,
            0.13,
            7,
            (0.02, "viscous"),
            3,
            vec![0.5, -2.0],
            vec![1.25],
        );
        // The next sample is the first multiple of 0.1 past 0.13.
        assert!(!recorder.due(0.19) && recorder.due(0.2));
        let row = &recorder.rows[0];
        // ½·2·1² + ½·1·2² = 3; momentum (2, −2); |990/1000 − 1| = |1010/1000 − 1| = 0.01.
        assert_eq!(row.kinetic_energy, 3.0);
        assert_eq!(row.max_speed, 2.0, "the fluid's, not the wall's");
        assert_eq!(row.momentum, vec![2.0, -2.0]);
        assert!((row.density_deviation - 0.01).abs() < 1e-15);
        assert_eq!(row.fluid_particles, 2);
        let text = recorder.to_csv(2);
        assert!(
            text.starts_with(
                "time,step,dt,dt_limit,kinetic_energy,max_speed,momentum_x,momentum_y,"
            )
        );
        assert!(
            text.lines()
                .next()
                .expect("header")
                .ends_with(",wall_force_lid_x,wall_force_lid_y,row_spread_y")
        );
        // Before the first evaluation the forces are unknown (NaN), then the block's sums.
        assert!(recorder.rows[0].wall_forces.iter().all(|f| f.is_nan()));
        assert_eq!(recorder.rows[1].wall_forces, [0.5, -2.0]);
        let back = SeriesRecorder::from_csv(0.1, &text).expect("reads back");
        assert_eq!(back.wall_names, ["lid"]);
        assert_eq!(back.extra_names, ["row_spread_y"]);
        assert_eq!(back.to_csv(2), text, "the same bits, NaN included");
        assert_eq!(back.rows[1], recorder.rows[1]);
        assert_eq!(back.next, recorder.next);
    }
}
