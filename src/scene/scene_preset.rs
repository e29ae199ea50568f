//! A scheme preset on a scene (`sph run couette --scheme lammps`): the preset's numerical
//! choices — kernel, h/Δx, density method, walls, integrator, viscosity regularisation, time
//! step and name — replace the scene's; the scene's other scheme keys (artificial viscosity,
//! density diffusion, shifting, a density floor, …) stay, and `--set scheme.<key>=…` adjusts
//! the result.

use sph_cases::Scheme;
use sph_cases::scheme::SmoothingRatio;

use super::scene_file::SceneFile;
use crate::usage_error::UsageError;

/// `document` with `preset` in its `[scheme]`. `scene` is the scene as overridden (its first
/// profile time, else its end time, is the interval the LAMMPS step divides; where that step
/// is above the adaptive limit — a free surface under gravity — the adaptive step is taken,
/// as the adjustments say).
pub fn with_preset(
    mut document: toml::Table,
    preset: &Scheme,
    scene: &SceneFile,
) -> Result<toml::Table, UsageError> {
    let value = |what: &str, item: Result<toml::Value, toml::ser::Error>| {
        item.map_err(|error| {
            UsageError::message(format!("scheme preset {}: {what}: {error}", preset.name))
        })
    };
    let mut time_step = toml::Table::new();
    if preset.is_lammps() {
        let interval = scene.output_interval();
        time_step.insert("kind".into(), "viscous-fraction".into());
        time_step.insert("fraction".into(), Scheme::LAMMPS_STEP_FRACTION.into());
        time_step.insert("interval".into(), interval.into());
        time_step.insert("or_adaptive".into(), true.into());
    } else {
        let factors = sph_core::time_step::TimeStepFactors::default();
        time_step.insert("kind".into(), "adaptive".into());
        time_step.insert("acoustic".into(), factors.acoustic.into());
        time_step.insert("viscous".into(), factors.viscous.into());
        time_step.insert("force".into(), factors.force.into());
        time_step.insert("scale".into(), preset.time_step_scale.into());
    }
    let smoothing_ratio = match preset.smoothing_ratio {
        SmoothingRatio::Fixed(ratio) => ratio.into(),
        growing => value("smoothing_ratio", toml::Value::try_from(growing))?,
    };
    let entries = [
        ("name", preset.name.clone().into()),
        (
            "kernel",
            value("kernel", toml::Value::try_from(preset.kernel))?,
        ),
        ("smoothing_ratio", smoothing_ratio),
        (
            "density_method",
            value(
                "density_method",
                toml::Value::try_from(preset.density_method),
            )?,
        ),
        (
            "wall_treatment",
            value(
                "wall_treatment",
                toml::Value::try_from(preset.wall_treatment),
            )?,
        ),
        (
            "integrator",
            value("integrator", toml::Value::try_from(preset.integrator))?,
        ),
        (
            "viscosity_regularisation",
            preset.viscosity_regularisation.into(),
        ),
        ("time_step", toml::Value::Table(time_step)),
    ];
    let scheme = document
        .entry("scheme")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let Some(scheme) = scheme.as_table_mut() else {
        return Err(UsageError::message(
            "scene file: `scheme` is not a table; fix: write a [scheme] section".to_string(),
        ));
    };
    for (key, item) in entries {
        scheme.insert(key.to_string(), item);
    }
    Ok(document)
}
