//! Scene files (TOML): a new scene described without recompiling — domain and periodic axes,
//! fluid and wall blocks, sinks, lattice, physics, scheme, checks and outputs. Only the terms a
//! scene names are built ([`sph_cases::FlowTerms`]). [`SceneRun`] reads, checks and runs
//! one, with progress, snapshots, checkpoints, Ctrl-C and resume.

pub mod analytic_flow;
pub mod front;
pub mod length;
pub mod observation;
pub mod pool;
pub mod reference_table;
pub mod scene_build;
pub mod scene_check;
pub mod scene_driver;
pub mod scene_file;
pub mod scene_preset;
pub mod series_diagnostics;
pub mod time_series;
pub mod wall_pressure;

use anyhow::Result;
use sph_cases::Scheme;

use crate::checkpoint::Checkpoint;
use crate::overrides::{Override, accepted_keys, apply_to_document, check_finite, deserialize};
use crate::run_folder::RunResult;
use crate::run_spec::RunSpec;
use crate::usage_error::UsageError;
use scene_file::{ReferenceSpec, SceneFile, TimeStepSpec};

/// Options of a scene run beyond the spec.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunControls {
    /// Extra snapshot times, s.
    pub snapshots: Vec<f64>,
    /// Write a checkpoint every this much simulated time, s.
    pub checkpoint_every: Option<f64>,
    /// Stop (as Ctrl-C does) once the simulated time reaches this, s.
    pub stop_after: Option<f64>,
    /// No progress output.
    pub quiet: bool,
    /// The run's token (written to its checkpoints and summary).
    pub run_id: String,
}

/// A scene file read, checked and ready to run.
#[derive(Debug, Clone)]
pub struct SceneRun {
    /// The run it belongs to.
    pub spec: RunSpec,
    /// The scene file's text.
    pub text: String,
    /// The scene after overrides.
    pub scene: SceneFile,
    /// Particles across the characteristic length.
    pub resolution: usize,
    /// Δx, m.
    pub spacing: f64,
    /// h, m.
    pub smoothing_length: f64,
    /// The scheme as the case crate describes it.
    pub scheme: Scheme,
    /// The profile's tabulated reference, read from its file.
    pub reference_table: Option<reference_table::ReferenceTable>,
    /// The data sets of `output.front`, read, in order.
    pub front_tables: Vec<reference_table::ReferenceTable>,
    /// The data sets of `output.column`, read, in order.
    pub column_tables: Vec<reference_table::ReferenceTable>,
}

/// What to do with a built scene.
enum Action<'a> {
    Check,
    Run(&'a RunControls, Option<&'a Checkpoint>),
}

/// The text of the scene `spec` names: a shipped scene's, or the file's.
pub fn scene_text(spec: &RunSpec) -> Result<String, UsageError> {
    if let Some(file) = shipped_scene(spec) {
        return Ok(file.text.to_string());
    }
    std::fs::read_to_string(&spec.target).map_err(|error| {
        UsageError::new(
            "scene file",
            &spec.target,
            "a readable TOML file",
            format!("check the path ({error})"),
        )
    })
}

impl SceneRun {
    /// Reads and checks the scene of `spec` (builds its particles, runs nothing).
    pub fn prepare(spec: &RunSpec) -> Result<Self, UsageError> {
        Self::from_text(spec, scene_text(spec)?)
    }

    /// Parses, overrides and checks `text` as the scene of `spec`.
    pub fn from_text(spec: &RunSpec, text: String) -> Result<Self, UsageError> {
        let parse_error = |error: String| {
            UsageError::message(format!(
                "scene file {}: {}; fix: see scenes/*.toml and docs/sph-tool.md (\"Scene files\") for the keys",
                spec.target,
                error.trim_end()
            ))
        };
        // The file as written (serde's messages then carry line numbers), then the overrides
        // on the TOML document and one deserialisation: no value is lost on the way.
        let scene: SceneFile = toml::from_str(&text)
            .map_err(|error: toml::de::Error| parse_error(error.to_string()))?;
        let document: toml::Table = toml::from_str(&text)
            .map_err(|error: toml::de::Error| parse_error(error.to_string()))?;
        let all_overrides = spec.all_overrides();
        let overrides: Vec<(&str, &Override)> = all_overrides
            .iter()
            .map(|item| (item.key.as_str(), item))
            .collect();
        // A scheme preset replaces the scene's numerical choices; it is laid on the scene as
        // overridden outside its scheme (its profile times set the LAMMPS step's interval),
        // then every override adjusts it (a `scheme.*` key may exist only under the preset).
        let (document, accepted) = match preset_of(spec)? {
            None => (document, accepted_keys(&scene, "")),
            Some(preset) => {
                let outside_scheme: Vec<(&str, &Override)> = overrides
                    .iter()
                    .copied()
                    .filter(|(key, _)| !key.starts_with("scheme."))
                    .collect();
                let overridden = apply_to_document::<SceneFile>(
                    document.clone(),
                    &accepted_keys(&scene, ""),
                    &outside_scheme,
                    str::to_string,
                )?;
                let overridden: SceneFile = deserialize(overridden, &parse_error)?;
                let document = scene_preset::with_preset(document, &preset, &overridden)?;
                let preset_scene: SceneFile = deserialize(document.clone(), &parse_error)?;
                (document, accepted_keys(&preset_scene, ""))
            }
        };
        let document =
            apply_to_document::<SceneFile>(document, &accepted, &overrides, str::to_string)?;
        check_finite(&document, &|path| path.to_string(), &is_length_slot)?;
        let mut scene: SceneFile = deserialize(document, &parse_error)?;
        scene.resolve_defaults();
        let resolution = spec.resolution.unwrap_or(scene.resolution);
        scene_check::check_file(&scene, resolution)?;
        let spacing = scene.characteristic_length / resolution as f64;
        let smoothing_ratio = scene.scheme.smoothing_ratio.ratio();
        let smoothing_length = smoothing_ratio.at(resolution) * spacing;
        let support = scene.scheme.kernel.support_factor() * smoothing_length;
        if let Some(particles) =
            scene_build::particle_estimate(&scene, length::LengthScale::new(spacing, support))
        {
            crate::run_estimate::check_memory(
                "--resolution",
                resolution,
                particles,
                crate::run_estimate::neighbours_within(scene.dimension, support / spacing),
            )?;
        }
        let time_step_scale = match scene.scheme.time_step {
            TimeStepSpec::Adaptive { scale, .. } => scale,
            _ => 1.0,
        };
        let scheme = Scheme {
            name: scene.scheme.name.clone(),
            kernel: scene.scheme.kernel,
            smoothing_ratio,
            wall_treatment: scene.scheme.wall_treatment,
            integrator: scene.scheme.integrator,
            density_method: scene.scheme.density_method,
            viscosity_regularisation: scene.scheme.viscosity_regularisation,
            time_step_scale,
        };
        let reference_table = match scene
            .output
            .profile
            .as_ref()
            .and_then(|profile| profile.reference.as_ref())
        {
            Some(ReferenceSpec::Table {
                path,
                coordinate,
                value,
                coordinate_scale,
                value_scale,
                ..
            }) => Some(reference_table::ReferenceTable::read(
                "output.profile.reference",
                &reference_table::TableSource::of(spec, path, shipped_scene(spec).is_some()),
                (coordinate, *coordinate_scale),
                (value, *value_scale),
                None,
            )?),
            _ => None,
        };
        let read_tables = |key: &str, output: Option<&scene_file::FrontOutput>| {
            let mut tables = Vec::new();
            for (index, data) in output
                .iter()
                .flat_map(|front| front.data.iter())
                .enumerate()
            {
                tables.push(reference_table::ReferenceTable::read(
                    &format!("{key}.data[{index}]"),
                    &reference_table::TableSource::of(
                        spec,
                        &data.path,
                        shipped_scene(spec).is_some(),
                    ),
                    (&data.time, data.time_scale),
                    (&data.value, data.value_scale),
                    data.select
                        .as_ref()
                        .map(|select| (select.column.as_str(), select.value.as_str())),
                )?);
            }
            Ok::<_, UsageError>(tables)
        };
        let front_tables = read_tables("output.front", scene.output.front.as_ref())?;
        let column_tables = read_tables("output.column", scene.output.column.as_ref())?;
        let run = Self {
            spec: spec.clone(),
            front_tables,
            column_tables,
            text,
            scene,
            resolution,
            spacing,
            smoothing_length,
            scheme,
            reference_table,
        };
        match run.dispatch(Action::Check) {
            Ok(_) => Ok(run),
            Err(error) => match error.downcast::<UsageError>() {
                Ok(usage) => Err(usage),
                Err(other) => Err(UsageError::message(other.to_string())),
            },
        }
    }

    /// Runs it to the end (or until stopped), writing snapshots and checkpoints on the way.
    pub fn run(&self, controls: &RunControls) -> Result<RunResult> {
        self.check_controls(controls)?;
        self.dispatch(Action::Run(controls, None))?
            .ok_or_else(|| anyhow::anyhow!("the scene produced no result"))
    }

    /// Refuses run controls this run cannot honour: snapshot times outside (0, end time].
    pub fn check_controls(&self, controls: &RunControls) -> Result<(), UsageError> {
        let end_time = self.scene.end_time;
        if let Some(&bad) = controls
            .snapshots
            .iter()
            .find(|time| !(time.is_finite() && **time > 0.0 && **time <= end_time))
        {
            return Err(UsageError::new(
                "--snapshots",
                bad,
                format!("times in (0, end_time = {end_time}] s"),
                "give snapshot times within the run, e.g. --snapshots 0.1,0.5",
            ));
        }
        Ok(())
    }

    /// Continues from `checkpoint`.
    pub fn resume(&self, controls: &RunControls, checkpoint: &Checkpoint) -> Result<RunResult> {
        self.dispatch(Action::Run(controls, Some(checkpoint)))?
            .ok_or_else(|| anyhow::anyhow!("the scene produced no result"))
    }

    fn dispatch(&self, action: Action<'_>) -> Result<Option<RunResult>> {
        match self.scene.dimension {
            3 => self.act::<3>(action),
            _ => self.act::<2>(action),
        }
    }

    fn act<const D: usize>(&self, action: Action<'_>) -> Result<Option<RunResult>> {
        let built =
            scene_build::build_scene::<D>(&self.scene, self.spacing, self.smoothing_length)?;
        match action {
            Action::Check => {
                crate::run_estimate::check_steps(
                    built.simulation.particles().len() as f64,
                    built.summary.time_step,
                    built.summary.time_step_limit,
                    self.scene.end_time,
                )?;
                Ok(None)
            }
            Action::Run(controls, checkpoint) => {
                scene_driver::drive(self, built, controls, checkpoint).map(Some)
            }
        }
    }
}

/// The scheme preset `spec` lays on its scene; `None`: the scene's own scheme.
fn preset_of(spec: &RunSpec) -> Result<Option<Scheme>, UsageError> {
    spec.preset_key()
        .map(crate::scheme_preset::preset)
        .transpose()
}

/// The shipped scene `spec` runs by name (not a file on disk).
fn shipped_scene(spec: &RunSpec) -> Option<&'static crate::shipped_scenes::ShippedFile> {
    crate::shipped_scenes::scene(&spec.target)
        .filter(|_| !std::path::Path::new(&spec.target).is_file())
}

/// Whether a dotted path (`fluid[0].upper[1]`) is a coordinate of a box, where `inf` means
/// "to the domain's edge".
fn is_length_slot(path: &str) -> bool {
    let Some(open) = path.rfind('[') else {
        return false;
    };
    let field = path[..open].rsplit('.').next().unwrap_or("");
    matches!(field, "lower" | "upper" | "bins")
}
