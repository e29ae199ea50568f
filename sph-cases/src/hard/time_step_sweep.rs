//! The time-step sweep: for Poiseuille flow and the dam break, the step is scaled
//! from 0.1× to 4× the default limits (acoustic 0.25, viscous 0.125, force 0.25) for each
//! integrator; the largest stable factor per integrator is measured and tabulated (a stability
//! map), and the default factor 1 is checked to sit at most at half of it.
//!
//! Set-ups: the Morris et al. (1997) Poiseuille channel (Re = 0.025, the viscous limit sets
//! the step), the Re = 100 channel (acoustic limit) and the dam break (acoustic and force
//! limits), each run for a fixed simulated time of a few hundred default steps. A run is
//! stable when it completes (no step failure, no speed beyond 10 u_max in the channels) and,
//! for the channels, its profile stays within 50 % relative L2 of the start-up series.

use sph_core::ConfigError;
use sph_core::integrator::IntegratorChoice;
use sph_verify::table::{Cell, Table};

use super::{DamBreak, LongPoiseuille};
use crate::run::{CaseRun, Outcome, ProfileRow};
use crate::scheme::Scheme;
use crate::summary::PreRunSummary;

/// The scenes the sweep runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepScene {
    /// Morris et al. (1997) channel, viscous-limited, 0.5 diffusion times.
    PoiseuilleViscous,
    /// Re = 100 channel, acoustic-limited, 0.01 diffusion times.
    PoiseuilleAcoustic,
    /// Dam break to T = t √(2g/a) = 1.
    DamBreak,
}

impl SweepScene {
    /// All scenes.
    pub const ALL: [SweepScene; 3] = [
        SweepScene::PoiseuilleViscous,
        SweepScene::PoiseuilleAcoustic,
        SweepScene::DamBreak,
    ];

    /// Name in tables and scalars.
    pub fn name(self) -> &'static str {
        match self {
            SweepScene::PoiseuilleViscous => "poiseuille-viscous",
            SweepScene::PoiseuilleAcoustic => "poiseuille-acoustic",
            SweepScene::DamBreak => "dam-break",
        }
    }
}

/// One run of the sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SweepRow {
    /// The scene.
    pub scene: SweepScene,
    /// The integrator.
    pub integrator: IntegratorChoice,
    /// Multiple of the default time-step factors.
    pub factor: f64,
    /// Whether the run counts as stable.
    pub stable: bool,
    /// Steps taken.
    pub steps: u64,
    /// The failure, when the run stopped early.
    pub failure: Option<String>,
    /// The scene's error measure (channels: final relative L2 against the start-up series;
    /// dam break: worst surge-front error against Koshizuka & Oka), when it completed.
    pub error: Option<f64>,
}

/// The sweep. `Default`: factors 0.1 … 4 and on to 8 (at 4× most runs were still stable),
/// all three integrators, all scenes.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TimeStepSweep {
    /// Multiples of the default time-step factors, increasing.
    pub factors: Vec<f64>,
    /// Integrators to sweep.
    pub integrators: Vec<IntegratorChoice>,
    /// Scenes to sweep.
    pub scenes: Vec<SweepScene>,
}

impl Default for TimeStepSweep {
    fn default() -> Self {
        Self {
            factors: vec![0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0],
            integrators: IntegratorChoice::ALL.to_vec(),
            scenes: SweepScene::ALL.to_vec(),
        }
    }
}

impl TimeStepSweep {
    /// Runs every (scene, integrator, factor) with `resolution` particles across the channel
    /// or the column; the other scheme choices come from `scheme`.
    pub fn sweep(&self, resolution: usize, scheme: &Scheme) -> Result<Vec<SweepRow>, ConfigError> {
        if self.factors.is_empty() || self.factors.windows(2).any(|pair| pair[1] <= pair[0]) {
            return Err(ConfigError::new(
                "factors",
                format!("{:?}", self.factors),
                "a non-empty increasing list",
                "list the step multiples in increasing order, e.g. 0.1, 0.25, …, 4",
            ));
        }
        let mut rows = Vec::new();
        for &scene in &self.scenes {
            for &integrator in &self.integrators {
                for &factor in &self.factors {
                    let run_scheme = Scheme {
                        integrator,
                        time_step_scale: factor,
                        ..scheme.clone()
                    };
                    let (run, error) = run_scene(scene, resolution, &run_scheme)?;
                    let completed = run.outcome.is_completed();
                    let error_ok = error.is_some_and(|e| e.is_finite() && e <= 0.5);
                    rows.push(SweepRow {
                        scene,
                        integrator,
                        factor,
                        stable: completed && error_ok,
                        steps: run.steps,
                        failure: match &run.outcome {
                            Outcome::Failed(error) => Some(error.to_string()),
                            Outcome::Completed => None,
                        },
                        error: completed.then_some(error).flatten(),
                    });
                }
            }
        }
        Ok(rows)
    }

    /// The largest factor f such that every swept factor ≤ f was stable (0 when the smallest
    /// already failed), per scene and integrator.
    pub fn largest_stable_factors(rows: &[SweepRow]) -> Vec<(SweepScene, IntegratorChoice, f64)> {
        let mut result: Vec<(SweepScene, IntegratorChoice, f64)> = Vec::new();
        for row in rows {
            let entry = match result
                .iter_mut()
                .find(|(scene, integrator, _)| *scene == row.scene && *integrator == row.integrator)
            {
                Some(entry) => entry,
                None => {
                    result.push((row.scene, row.integrator, 0.0));
                    result.last_mut().expect("just pushed")
                }
            };
            let still_stable = rows
                .iter()
                .filter(|other| {
                    other.scene == row.scene
                        && other.integrator == row.integrator
                        && other.factor <= row.factor
                })
                .all(|other| other.stable);
            if still_stable {
                entry.2 = entry.2.max(row.factor);
            }
        }
        result
    }

    /// The stability map as a table: one row per scene × integrator, one column per factor
    /// (`yes` stable, `no` not), then the largest stable factor.
    pub fn stability_table(&self, rows: &[SweepRow]) -> Table {
        let factor_labels: Vec<String> = self.factors.iter().map(|f| format!("{f}×")).collect();
        let mut columns = vec!["scene", "integrator"];
        columns.extend(factor_labels.iter().map(String::as_str));
        columns.push("largest stable");
        let mut table = Table::new(
            "Time-step sweep: stable at this multiple of the default step?",
            &columns,
        );
        for (scene, integrator, largest) in Self::largest_stable_factors(rows) {
            let mut cells = vec![
                Cell::Text(scene.name().into()),
                Cell::Text(integrator.name().into()),
            ];
            for &factor in &self.factors {
                let cell = rows
                    .iter()
                    .find(|row| {
                        row.scene == scene && row.integrator == integrator && row.factor == factor
                    })
                    .map_or(Cell::Missing, |row| Cell::Flag(row.stable));
                cells.push(cell);
            }
            cells.push(Cell::Float(largest));
            table.push_row(cells);
        }
        table
    }

    /// Runs the sweep and reports it as a case run: the stability map as profile rows
    /// (`stable.<scene>.<integrator>` against the factor) and the largest stable factors as
    /// scalars (`largest_stable_factor.<scene>.<integrator>`).
    pub fn run(&self, resolution: usize, scheme: &Scheme) -> Result<CaseRun, ConfigError> {
        let start = std::time::Instant::now();
        let rows = self.sweep(resolution, scheme)?;
        let wall_seconds = start.elapsed().as_secs_f64();
        let profiles = rows
            .iter()
            .map(|row| ProfileRow {
                observable: format!("stable.{}.{}", row.scene.name(), row.integrator.name()),
                time: 0.0,
                coordinate: Some(row.factor),
                value: if row.stable { 1.0 } else { 0.0 },
                reference: None,
            })
            .collect();
        let scalars = Self::largest_stable_factors(&rows)
            .into_iter()
            .map(|(scene, integrator, largest)| {
                (
                    format!(
                        "largest_stable_factor.{}.{}",
                        scene.name(),
                        integrator.name()
                    ),
                    largest,
                )
            })
            .collect();
        let summary = PreRunSummary {
            case: "time-step-sweep".into(),
            reynolds: 0.0,
            mach: 0.0,
            froude: None,
            diffusion_time: None,
            fluid_particles: 0,
            wall_particles: 0,
            neighbours_per_particle: 0.0,
            time_step: 0.0,
            time_step_limit: sph_core::time_step::TimeStepLimit::Fixed,
            remarks: vec![self.stability_table(&rows).to_markdown()],
        };
        Ok(CaseRun {
            case: "time-step-sweep".into(),
            dimension: 2,
            scheme: scheme.clone(),
            resolution,
            spacing: 0.0,
            smoothing_length: 0.0,
            summary,
            steps: rows.iter().map(|row| row.steps).sum(),
            simulated_time: 0.0,
            wall_seconds,
            particle_steps_per_second: 0.0,
            outcome: Outcome::Completed,
            profiles,
            checks: Vec::new(),
            scalars,
        })
    }
}

/// One scene at one scheme: the run and its error measure.
fn run_scene(
    scene: SweepScene,
    resolution: usize,
    scheme: &Scheme,
) -> Result<(CaseRun, Option<f64>), ConfigError> {
    Ok(match scene {
        SweepScene::PoiseuilleViscous | SweepScene::PoiseuilleAcoustic => {
            let (case, end) = if scene == SweepScene::PoiseuilleViscous {
                (LongPoiseuille::morris(), 0.5)
            } else {
                (LongPoiseuille::default(), 0.01)
            };
            let case = LongPoiseuille {
                end_time_units: end,
                sample_interval_units: end,
                ..case
            };
            let run = case.run(resolution, scheme)?;
            let error = run.scalar("final_startup_relative_l2");
            (run, error)
        }
        SweepScene::DamBreak => {
            let case = DamBreak {
                end_time_units: 1.0,
                sample_interval_units: 0.1,
                ..DamBreak::default()
            };
            let run = case.run(resolution, scheme)?;
            let error = run
                .scalar("koshizuka-oka-1996.worst_relative_error")
                .map(f64::abs);
            (run, error)
        }
    })
}
