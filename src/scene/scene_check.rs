//! Checks of a scene file before it runs; each error names the key (as a dotted path with
//! indices, e.g. `fluid[0].upper`), its value, what is accepted and the fix.

use sph_core::integrator::IntegratorChoice;
use sph_core::model::DensityMethod;

use super::analytic_flow::AnalyticField;
use super::length::Length;
use super::scene_file::{
    AnalyticFlow, BoundSpec, EquationOfStateKind, FrontOutput, LatticeKind, PressureReference,
    ProfileQuantity, ReferenceSpec, SceneFile, SmoothingRatioSpec, TimeStepSpec,
    WallPressureOutput,
};
use super::wall_pressure::WallPressureObserver;
use crate::usage_error::UsageError;

fn positive(key: &str, value: f64, fix: &str) -> Result<(), UsageError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(UsageError::new(key, value, "a finite number > 0", fix))
    }
}

fn finite(key: &str, value: f64, fix: &str) -> Result<(), UsageError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(UsageError::new(key, value, "a finite number", fix))
    }
}

fn components<T>(
    key: &str,
    values: &[T],
    dimension: usize,
    allow_empty: bool,
) -> Result<(), UsageError> {
    if values.len() == dimension || (allow_empty && values.is_empty()) {
        Ok(())
    } else {
        Err(UsageError::new(
            key,
            format!("{} components", values.len()),
            format!("{dimension} components (the scene's dimension)"),
            format!(
                "give one value per axis, e.g. [{}]",
                vec!["0.0"; dimension].join(", ")
            ),
        ))
    }
}

fn region(
    key: &str,
    lower: &[Length],
    upper: &[Length],
    dimension: usize,
) -> Result<(), UsageError> {
    components(&format!("{key}.lower"), lower, dimension, false)?;
    components(&format!("{key}.upper"), upper, dimension, false)
}

/// The fewest particles across the characteristic length a scene runs with (fewer leave no
/// particle away from a wall's kernel support).
pub const MINIMUM_RESOLUTION: usize = 4;

/// The smallest kernel support a scene runs with, in spacings: 8 neighbours on the lattice.
pub const MINIMUM_SUPPORT_OVER_SPACING: f64 = 1.5;

/// Checks what can be checked without building particles.
pub fn check_file(scene: &SceneFile, resolution: usize) -> Result<(), UsageError> {
    let dimension = scene.dimension;
    if dimension != 2 && dimension != 3 {
        return Err(UsageError::new(
            "dimension",
            dimension,
            "2 or 3",
            "set dimension = 2 or dimension = 3",
        ));
    }
    positive(
        "characteristic_length",
        scene.characteristic_length,
        "give the length the resolution divides, in m (channel width, tank width)",
    )?;
    if resolution < MINIMUM_RESOLUTION {
        return Err(UsageError::new(
            "resolution",
            resolution,
            format!("≥ {MINIMUM_RESOLUTION} particles across the characteristic length"),
            "use at least 4 (10 is the coarsest study level)",
        ));
    }
    positive("end_time", scene.end_time, "give the end time in s")?;
    region(
        "domain",
        &scene.domain.lower,
        &scene.domain.upper,
        dimension,
    )?;
    components("domain.periodic", &scene.domain.periodic, dimension, false)?;
    if scene.lattice == LatticeKind::Hexagonal && dimension != 2 {
        return Err(UsageError::new(
            "lattice",
            "\"hexagonal\"",
            "\"square\" in 3D (hexagonal is 2D only)",
            "use lattice = \"square\"",
        ));
    }
    if scene.lattice == LatticeKind::Fcc && dimension != 3 {
        return Err(UsageError::new(
            "lattice",
            "\"fcc\"",
            "\"square\" or \"hexagonal\" in 2D (fcc is 3D only)",
            "use lattice = \"hexagonal\" for the 2D close packing",
        ));
    }
    if scene.fluid.is_empty() {
        return Err(UsageError::new(
            "fluid",
            "[]",
            "at least one [[fluid]] block",
            "add a [[fluid]] table with lower and upper corners",
        ));
    }
    for (index, block) in scene.fluid.iter().enumerate() {
        let key = format!("fluid[{index}]");
        region(&key, &block.lower, &block.upper, dimension)?;
        components(&format!("{key}.velocity"), &block.velocity, dimension, true)?;
        if let Some(flow) = &block.initial {
            analytic_flow(&format!("{key}.initial"), flow, scene)?;
            if block.velocity.iter().any(|&v| v != 0.0) || block.hydrostatic {
                return Err(UsageError::new(
                    format!("{key}.initial"),
                    format!(
                        "\"{}\" with velocity = {:?}, hydrostatic = {}",
                        AnalyticField::kind_name(flow),
                        block.velocity,
                        block.hydrostatic
                    ),
                    "an initial flow alone: it sets the velocity and the density",
                    "remove `velocity` and `hydrostatic` from the block, or the `initial` flow",
                ));
            }
        }
        if let Some(density) = block.density {
            positive(
                &format!("{key}.density"),
                density,
                "ρ of the block in kg/m³",
            )?;
        }
        if !block.spacing.is_empty() {
            if block.spacing.len() != dimension {
                return Err(UsageError::new(
                    format!("{key}.spacing"),
                    format!("{} values", block.spacing.len()),
                    format!("one spacing per axis ({dimension})"),
                    "give e.g. spacing = [\"2 dx\", \"2 dx\"]",
                ));
            }
            if scene.lattice != LatticeKind::Square {
                return Err(UsageError::new(
                    format!("{key}.spacing"),
                    format!(
                        "set on the {} lattice",
                        serde_json::to_string(&scene.lattice).unwrap_or_default()
                    ),
                    "a block's own spacing on the square lattice",
                    "remove the block's spacing, or set lattice = \"square\"",
                ));
            }
        }
        if let Some(perturbation) = block.perturbation
            && !(0.0..0.5).contains(&perturbation.amplitude)
        {
            return Err(UsageError::new(
                format!("{key}.perturbation.amplitude"),
                perturbation.amplitude,
                "a fraction of Δx in [0, 0.5) (particles must not cross each other)",
                "e.g. amplitude = 0.2",
            ));
        }
    }
    for (index, block) in scene.wall.iter().enumerate() {
        let key = format!("wall[{index}]");
        region(&key, &block.lower, &block.upper, dimension)?;
        components(&format!("{key}.velocity"), &block.velocity, dimension, true)?;
        components(
            &format!("{key}.surface_velocity"),
            &block.surface_velocity,
            dimension,
            true,
        )?;
        if let Some(flow) = &block.initial {
            analytic_flow(&format!("{key}.initial"), flow, scene)?;
        }
        if block.velocity.iter().any(|&v| v != 0.0) && !block.surface_velocity.is_empty() {
            return Err(UsageError::new(
                format!("{key}.surface_velocity"),
                format!(
                    "{:?} with velocity = {:?} (`{}`)",
                    block.surface_velocity, block.velocity, block.name
                ),
                "one of the two: `velocity` (the wall moves) or `surface_velocity` (it stays, \
                 its surface moves)",
                "remove one of them",
            ));
        }
        for (cut, cutout) in block.cutouts.iter().enumerate() {
            region(
                &format!("{key}.cutouts[{cut}]"),
                &cutout.lower,
                &cutout.upper,
                dimension,
            )?;
        }
    }
    for (index, sink) in scene.sink.iter().enumerate() {
        region(
            &format!("sink[{index}]"),
            &sink.lower,
            &sink.upper,
            dimension,
        )?;
    }
    let physics = &scene.physics;
    positive(
        "physics.density",
        physics.density,
        "give ρ0 in kg/m³ (water: 1000)",
    )?;
    if let Some(viscosity) = physics.kinematic_viscosity {
        positive(
            "physics.kinematic_viscosity",
            viscosity,
            "give ν in m²/s (water: 1e-6), or omit it for an inviscid scene",
        )?;
    }
    components("physics.body_force", &physics.body_force, dimension, true)?;
    check_equation_of_state(scene)?;
    let scheme = &scene.scheme;
    match scheme.smoothing_ratio {
        SmoothingRatioSpec::Fixed(ratio) => positive(
            "scheme.smoothing_ratio",
            ratio,
            "give h/Δx (1.0 for the quintic spline, 1.3 for LAMMPS's Lucy)",
        )?,
        SmoothingRatioSpec::Ratio(ratio) => positive(
            "scheme.smoothing_ratio",
            ratio.at(resolution),
            "give a positive base and reference_resolution",
        )?,
    }
    let support_over_spacing =
        scheme.kernel.support_factor() * scheme.smoothing_ratio.ratio().at(resolution);
    if support_over_spacing < MINIMUM_SUPPORT_OVER_SPACING {
        return Err(UsageError::new(
            "scheme.smoothing_ratio",
            format!(
                "{} (support {support_over_spacing} Δx)",
                scheme.smoothing_ratio.ratio().at(resolution)
            ),
            format!(
                "h/Δx with the kernel support ≥ {MINIMUM_SUPPORT_OVER_SPACING} Δx (≥ 8 lattice \
                 neighbours; below, the sums see too few particles to mean anything)"
            ),
            format!(
                "h/Δx ≥ {:.3} for {} (1.0 for the quintic spline, 1.3 for Lucy)",
                MINIMUM_SUPPORT_OVER_SPACING / scheme.kernel.support_factor(),
                scheme.kernel.name()
            ),
        ));
    }
    if !(scheme.viscosity_regularisation.is_finite() && scheme.viscosity_regularisation >= 0.0) {
        return Err(UsageError::new(
            "scheme.viscosity_regularisation",
            scheme.viscosity_regularisation,
            "a finite number ≥ 0",
            "0 as LAMMPS, 0.01 as Morris (1997)",
        ));
    }
    if let Some(viscosity) = scheme.artificial_viscosity {
        positive(
            "scheme.artificial_viscosity.alpha",
            viscosity.alpha,
            "α is usually 0.01–1",
        )?;
    }
    if let Some(diffusion) = scheme.density_diffusion {
        if !(diffusion.delta.is_finite() && diffusion.delta >= 0.0) {
            return Err(UsageError::new(
                "scheme.density_diffusion.delta",
                diffusion.delta,
                "a finite number ≥ 0 (0: off)",
                "δ = 0.1 is usual",
            ));
        }
        if diffusion.hydrostatic && scene.physics.body_force.iter().all(|&g| g == 0.0) {
            return Err(UsageError::new(
                "scheme.density_diffusion.hydrostatic",
                "true",
                "true only with a body force (the hydrostatic part it removes is ρ0 g·x)",
                "set physics.body_force (gravity), or drop `hydrostatic` for plain δ-SPH",
            ));
        }
    }
    if let Some(floor) = scheme.density_floor {
        positive(
            "scheme.density_floor",
            floor,
            "the floor in kg/m^D: the reference density for a free surface",
        )?;
        if scheme.density_method != DensityMethod::Continuity {
            return Err(UsageError::new(
                "scheme.density_floor",
                floor,
                "a floor on an integrated density (density_method = \"continuity\")",
                "drop the floor: a summation density is a kernel sum, not integrated",
            ));
        }
    }
    if let Some(shifting) = scheme.shifting {
        positive(
            "scheme.shifting.coefficient",
            shifting.coefficient,
            "A in 1–6 (Skillen et al. 2013), 2 is usual",
        )?;
    }
    if let Some(reinitialisation) = scheme.density_reinitialisation {
        if reinitialisation.every == 0 {
            return Err(UsageError::new(
                "scheme.density_reinitialisation.every",
                0,
                "a whole number of steps ≥ 1",
                "20–30 as Colagrossi & Landrini (2003); omit the table for none",
            ));
        }
        if scheme.density_method != DensityMethod::Continuity {
            return Err(UsageError::new(
                "scheme.density_reinitialisation",
                format!("{{ every = {} }}", reinitialisation.every),
                "a re-initialisation of an integrated density (density_method = \"continuity\")",
                "drop it: a summation density is a kernel sum already",
            ));
        }
    }
    if let Some(pressure) = scheme.background_pressure {
        positive(
            "scheme.background_pressure",
            pressure,
            "p_b in Pa, of the order of the flow's pressure swings (e.g. ρU²)",
        )?;
    }
    if let Some(transport) = scheme.transport_velocity {
        positive(
            "scheme.transport_velocity.background_pressure",
            transport.background_pressure,
            "p_b in Pa: ρ0 c0² as Adami, Hu & Adams (2013)",
        )?;
        if scheme.integrator != IntegratorChoice::KickDriftKick {
            return Err(UsageError::new(
                "scheme.transport_velocity",
                format!(
                    "{{ background_pressure = {} }} with integrator \"{}\"",
                    transport.background_pressure,
                    scheme.integrator.name()
                ),
                "the transport velocity with integrator = \"kick-drift-kick\" (the only one \
                 that drifts with it)",
                "set scheme.integrator = \"kick-drift-kick\", or drop the transport velocity",
            ));
        }
    }
    match scheme.time_step {
        TimeStepSpec::Adaptive {
            acoustic,
            viscous,
            force,
            scale,
        } => {
            positive(
                "scheme.time_step.acoustic",
                acoustic,
                "0.25 (Morris et al. 1997)",
            )?;
            positive(
                "scheme.time_step.viscous",
                viscous,
                "0.125 (Morris et al. 1997)",
            )?;
            positive("scheme.time_step.force", force, "0.25 (Morris et al. 1997)")?;
            positive("scheme.time_step.scale", scale, "1 for the default factors")?;
        }
        TimeStepSpec::Fixed { dt } => positive("scheme.time_step.dt", dt, "give the step in s")?,
        TimeStepSpec::ViscousFraction {
            fraction, interval, ..
        } => {
            positive(
                "scheme.time_step.fraction",
                fraction,
                "0.15 as the LAMMPS deck",
            )?;
            positive(
                "scheme.time_step.interval",
                interval,
                "0.0225 s as the LAMMPS deck",
            )?;
            if physics.kinematic_viscosity.is_none() {
                return Err(UsageError::new(
                    "scheme.time_step.kind",
                    "\"viscous-fraction\"",
                    "a scene with physics.kinematic_viscosity",
                    "give ν or use kind = \"fixed\"",
                ));
            }
        }
    }
    let band = &scene.checks.density_ratio_band;
    if !(band.is_empty() || (band.len() == 2 && band[0] < 1.0 && band[1] > 1.0)) {
        return Err(UsageError::new(
            "checks.density_ratio_band",
            format!("{band:?}"),
            "[] (no check) or [low, high] with low < 1 < high",
            "e.g. [0.5, 1.5]",
        ));
    }
    if let Some(containment) = &scene.checks.containment {
        region(
            "checks.containment",
            &containment.lower,
            &containment.upper,
            dimension,
        )?;
    }
    if let Some(profile) = &scene.output.profile {
        if profile.axis >= dimension || profile.component >= dimension {
            return Err(UsageError::new(
                "output.profile.axis",
                format!("axis {} component {}", profile.axis, profile.component),
                format!("axes 0..{}", dimension - 1),
                "axis 1 (y) across a channel, component 0 (x velocity)",
            ));
        }
        times("output.profile.times", &profile.times, scene.end_time)?;
        if let Some(inside) = &profile.region {
            region(
                "output.profile.region",
                &inside.lower,
                &inside.upper,
                dimension,
            )?;
        }
        if profile.walls.is_some() && profile.bins.is_none() {
            return Err(UsageError::new(
                "output.profile.walls",
                "set",
                "walls with bins (the number density and flow rate are per bin)",
                "add bins = [lower, upper] between the walls",
            ));
        }
        if let Some(ReferenceSpec::Table {
            coordinate_scale,
            value_scale,
            ..
        }) = &profile.reference
        {
            if profile.bins.is_none() {
                return Err(UsageError::new(
                    "output.profile.bins",
                    "none",
                    "bins with a tabulated reference (it is compared with the binned profile at \
                     the table's points)",
                    "add bins = [lower, upper] across the profile",
                ));
            }
            for (key, scale) in [
                ("coordinate_scale", coordinate_scale),
                ("value_scale", value_scale),
            ] {
                if !(scale.is_finite() && *scale != 0.0) {
                    return Err(UsageError::new(
                        format!("output.profile.reference.{key}"),
                        scale,
                        "a finite, non-zero factor",
                        "e.g. the length or speed that makes the data dimensional",
                    ));
                }
            }
        }
        if let Some(bound) = &profile.bound {
            if profile.reference.is_none() {
                return Err(UsageError::new(
                    "output.profile.bound",
                    format!("{} at most {}", bound.norm.name(), bound.at_most),
                    "a bound on the error against a reference",
                    "add output.profile.reference, or remove the bound",
                ));
            }
            check_bound("output.profile.bound", bound, &profile.times)?;
        }
    }
    if let Some(field) = &scene.output.field {
        times("output.field.times", &field.times, scene.end_time)?;
        analytic_flow("output.field.reference", &field.reference, scene)?;
        if let Some(box_) = &field.region {
            region("output.field.region", &box_.lower, &box_.upper, dimension)?;
        }
        let names = AnalyticField::check_names(&field.reference);
        for (name, bound) in &field.bounds {
            if !names.contains(&name.as_str()) {
                return Err(UsageError::new(
                    format!("output.field.bounds.{name}"),
                    "a bound",
                    format!(
                        "a bound on a check of the \"{}\" reference: {}",
                        AnalyticField::kind_name(&field.reference),
                        names.join(", ")
                    ),
                    "name the check the bound is on",
                ));
            }
            check_bound(&format!("output.field.bounds.{name}"), bound, &field.times)?;
        }
    }
    if let Some(drainage) = &scene.output.drainage {
        positive(
            "output.drainage.tank_width",
            drainage.tank_width,
            "inner tank width in m",
        )?;
        positive(
            "output.drainage.hole_height",
            drainage.hole_height,
            "hole height in m",
        )?;
        positive(
            "output.drainage.water_height",
            drainage.water_height,
            "initial water height in m",
        )?;
        positive("output.drainage.gravity", drainage.gravity, "9.81 m/s²")?;
        positive(
            "output.drainage.sample_interval",
            drainage.sample_interval,
            "the interval between recorded heads in s",
        )?;
        if drainage.sample_interval * 3.0 > scene.end_time * (1.0 + 1e-12) {
            return Err(UsageError::new(
                "output.drainage.sample_interval",
                drainage.sample_interval,
                format!(
                    "an interval giving at least three heads before end_time = {} s (a fit of \
                     Torricelli's law needs them)",
                    scene.end_time
                ),
                "e.g. sample_interval = end_time / 100",
            ));
        }
    }
    check_heat(scene)?;
    for (key, front) in [
        ("output.front", &scene.output.front),
        ("output.column", &scene.output.column),
    ] {
        if let Some(front) = front {
            check_front(scene, dimension, key, front)?;
        }
    }
    if let Some(pressure) = &scene.output.wall_pressure {
        check_wall_pressure(scene, dimension, pressure)?;
    }
    times("output.snapshots", &scene.output.snapshots, scene.end_time)?;
    if let Some(series) = &scene.output.series {
        positive(
            "output.series.every",
            series.every,
            "the interval between rows in s, e.g. end_time / 100",
        )?;
        if series.every * 1e7 < scene.end_time {
            return Err(UsageError::new(
                "output.series.every",
                series.every,
                format!("at most 1e7 rows over end_time = {} s", scene.end_time),
                "e.g. every = end_time / 1000",
            ));
        }
        let axis_names = ["x", "y", "z"];
        let accepted = format!(
            "an axis 0 … {} (0 = x, 1 = y{})",
            scene.dimension - 1,
            if scene.dimension == 3 { ", 2 = z" } else { "" }
        );
        if let Some(planes) = &series.planes {
            if planes.normal >= scene.dimension {
                return Err(UsageError::new(
                    "output.series.planes.normal",
                    planes.normal,
                    accepted,
                    "1 for planes y = const across a channel",
                ));
            }
            if planes.at.is_empty() {
                return Err(UsageError::new(
                    "output.series.planes.at",
                    "[]",
                    "one or more coordinates along the normal",
                    "e.g. at = [2.5e-4, 7.5e-4]; omit `planes` for none",
                ));
            }
        }
        if let Some(axis) = series.row_spread {
            if axis >= scene.dimension {
                return Err(UsageError::new(
                    "output.series.row_spread",
                    axis,
                    accepted,
                    "1 for the rows across a channel",
                ));
            }
            if scene.domain.periodic.get(axis).copied().unwrap_or(false) {
                return Err(UsageError::new(
                    "output.series.row_spread",
                    axis,
                    format!(
                        "an axis that is not periodic ({} is: a displacement across it wraps)",
                        axis_names[axis]
                    ),
                    "choose the axis across the walls",
                ));
            }
        }
    }
    Ok(())
}

/// Heat: 2D, positive material constants, a temperature for every fluid block, and only the
/// terms the thermal set has; a temperature profile or no pressure gradient only with heat.
fn check_heat(scene: &SceneFile) -> Result<(), UsageError> {
    let scheme = &scene.scheme;
    let temperature_profile = scene
        .output
        .profile
        .as_ref()
        .is_some_and(|profile| profile.quantity == ProfileQuantity::Temperature);
    let Some(heat) = scene.physics.heat else {
        let without = |key: String, value: String| {
            UsageError::new(
                key,
                value,
                "only with physics.heat",
                "add physics.heat = { heat_capacity, conductivity }, or remove this key",
            )
        };
        if let Some(index) = scene
            .fluid
            .iter()
            .position(|block| block.temperature.is_some())
        {
            return Err(without(format!("fluid[{index}].temperature"), "set".into()));
        }
        if !scheme.pressure_gradient {
            return Err(without("scheme.pressure_gradient".into(), "false".into()));
        }
        if temperature_profile {
            return Err(without(
                "output.profile.quantity".into(),
                "\"temperature\"".into(),
            ));
        }
        return Ok(());
    };
    if scene.dimension != 2 {
        return Err(UsageError::new(
            "physics.heat",
            format!("in a {}D scene", scene.dimension),
            "heat in 2D scenes",
            "set dimension = 2, or remove physics.heat",
        ));
    }
    positive(
        "physics.heat.heat_capacity",
        heat.heat_capacity,
        "c_v in J/(kg K)",
    )?;
    positive(
        "physics.heat.conductivity",
        heat.conductivity,
        "κ in W/(m K)",
    )?;
    positive(
        "scheme.conduction_regularisation",
        scheme.conduction_regularisation,
        "η²/h², 0.01 as Cleary & Monaghan (1999)",
    )?;
    if let Some(index) = scene
        .fluid
        .iter()
        .position(|block| block.temperature.is_none())
    {
        return Err(UsageError::new(
            format!("fluid[{index}].temperature"),
            "missing",
            "a temperature in K for every fluid block of a scene with heat",
            "add temperature = … to the block",
        ));
    }
    thermal_set_only(scene, "physics.heat", "physics.heat")
}

/// A bound's times are sample times of its observation and its value a number ≥ 0.
fn check_bound(key: &str, bound: &BoundSpec, sample_times: &[f64]) -> Result<(), UsageError> {
    if let Some(time) = bound.times.iter().find(|t| !sample_times.contains(t)) {
        let observation = key.rsplit_once('.').map_or(key, |(head, _)| head);
        return Err(UsageError::new(
            format!("{key}.times"),
            time,
            format!("sample times of {observation}: {sample_times:?}"),
            format!("list times from {observation}.times, or omit for all of them"),
        ));
    }
    if !(bound.at_most.is_finite() && bound.at_most >= 0.0) {
        return Err(UsageError::new(
            format!("{key}.at_most"),
            bound.at_most,
            "a finite number ≥ 0",
            "e.g. 0.02 for a 2 % relative error",
        ));
    }
    Ok(())
}

/// An analytic flow of the scene's dimension with positive scales (a column at rest: under a
/// body force along −y).
fn analytic_flow(key: &str, flow: &AnalyticFlow, scene: &SceneFile) -> Result<(), UsageError> {
    let dimension = scene.dimension;
    if let Some(written) = AnalyticField::dimension(flow)
        && written != dimension
    {
        return Err(UsageError::new(
            format!("{key}.kind"),
            format!("\"{}\"", AnalyticField::kind_name(flow)),
            format!("a flow of the scene's dimension {dimension} (this one is {written}D)"),
            "set `dimension` to the flow's, or name another flow",
        ));
    }
    match *flow {
        AnalyticFlow::TaylorGreen {
            velocity_scale,
            length,
        } => {
            positive(&format!("{key}.velocity_scale"), velocity_scale, "U in m/s")?;
            positive(&format!("{key}.length"), length, "the box side L in m")
        }
        AnalyticFlow::ShockTube {
            interface,
            adiabatic_index,
            left,
            right,
        } => {
            finite(
                &format!("{key}.interface"),
                interface,
                "x of the diaphragm in m",
            )?;
            if !(adiabatic_index.is_finite() && adiabatic_index > 1.0) {
                return Err(UsageError::new(
                    format!("{key}.adiabatic_index"),
                    adiabatic_index,
                    "γ > 1",
                    "1.4 for air",
                ));
            }
            for (side, state) in [("left", left), ("right", right)] {
                positive(
                    &format!("{key}.{side}.density"),
                    state.density,
                    "ρ in kg/m³",
                )?;
                positive(&format!("{key}.{side}.pressure"), state.pressure, "p in Pa")?;
                finite(
                    &format!("{key}.{side}.velocity"),
                    state.velocity,
                    "u in m/s",
                )?;
            }
            Ok(())
        }
        AnalyticFlow::Hydrostatic { surface, floor } => {
            finite(
                &format!("{key}.surface"),
                surface,
                "the free surface's height in m",
            )?;
            if let Some(floor) = floor {
                finite(&format!("{key}.floor"), floor, "the floor's height in m")?;
            }
            let force = &scene.physics.body_force;
            let downward = force.get(1).is_some_and(|&g| g < 0.0)
                && force
                    .iter()
                    .enumerate()
                    .all(|(axis, &g)| axis == 1 || g == 0.0);
            if !downward {
                return Err(UsageError::new(
                    format!("{key}.kind"),
                    "\"hydrostatic\"",
                    "a scene whose physics.body_force points along −y (gravity)",
                    "set physics.body_force = [0.0, -9.81] (2D) or [0.0, -9.81, 0.0] (3D)",
                ));
            }
            Ok(())
        }
    }
}

/// The equation of state's constants for its kind: a liquid's sound speed, a gas's γ and the
/// pressure of every fluid block (and only what the gas's term set holds).
fn check_equation_of_state(scene: &SceneFile) -> Result<(), UsageError> {
    let spec = &scene.physics.equation_of_state;
    let gas = spec.kind == EquationOfStateKind::IdealGas;
    if !gas {
        let Some(sound_speed) = spec.sound_speed else {
            return Err(UsageError::new(
                "physics.equation_of_state.sound_speed",
                "missing",
                "c0 in m/s for a liquid's equation of state",
                "add sound_speed = …, at least 10 × the largest flow speed",
            ));
        };
        positive(
            "physics.equation_of_state.sound_speed",
            sound_speed,
            "give c0 in m/s, at least 10 × the largest flow speed",
        )?;
        if let Some(index) = scene
            .fluid
            .iter()
            .position(|block| block.pressure.is_some())
        {
            return Err(UsageError::new(
                format!("fluid[{index}].pressure"),
                "set",
                "an initial pressure only for an ideal gas (it sets the internal energy)",
                "a liquid's pressure follows from its density: set the block's `density`, or \
                 remove `pressure`",
            ));
        }
        if spec.adiabatic_index.is_some() {
            return Err(UsageError::new(
                "physics.equation_of_state.adiabatic_index",
                "set",
                "γ only with kind = \"ideal-gas\"",
                "remove it, or set kind = \"ideal-gas\"",
            ));
        }
        return Ok(());
    }
    if spec.sound_speed.is_some() {
        return Err(UsageError::new(
            "physics.equation_of_state.sound_speed",
            "set",
            "no sound speed for an ideal gas: it is √(γ p/ρ) of the state",
            "remove sound_speed",
        ));
    }
    let gamma = spec.adiabatic_index.unwrap_or(f64::NAN);
    if !(gamma.is_finite() && gamma > 1.0) {
        return Err(UsageError::new(
            "physics.equation_of_state.adiabatic_index",
            spec.adiabatic_index
                .map_or("missing".to_string(), |g| g.to_string()),
            "γ > 1 for an ideal gas",
            "e.g. adiabatic_index = 1.4 (air)",
        ));
    }
    if scene.dimension != 2 {
        return Err(UsageError::new(
            "physics.equation_of_state.kind",
            format!("\"ideal-gas\" in a {}D scene", scene.dimension),
            "a gas in 2D scenes (the energy equation's term set is built in 2D)",
            "set dimension = 2 (a quasi-1D strip is periodic across)",
        ));
    }
    for (index, block) in scene.fluid.iter().enumerate() {
        let key = format!("fluid[{index}]");
        match block.pressure {
            None => {
                return Err(UsageError::new(
                    format!("{key}.pressure"),
                    "missing",
                    "an initial pressure in Pa for every block of an ideal gas",
                    "add pressure = … to the block",
                ));
            }
            Some(pressure) => positive(&format!("{key}.pressure"), pressure, "p in Pa")?,
        }
        if block.hydrostatic || block.initial.is_some() || block.temperature.is_some() {
            return Err(UsageError::new(
                format!("{key}.pressure"),
                "with hydrostatic, initial or temperature",
                "a gas block's uniform state: density, velocity and pressure",
                "remove hydrostatic, initial and temperature from the block",
            ));
        }
    }
    thermal_set_only(scene, "an ideal gas", "physics.equation_of_state.kind")
}

/// Keys the thermal term set (continuity, pressure gradient, artificial viscosity, energy,
/// conduction) has no term for are refused for a scene that needs it (`why`).
fn thermal_set_only(scene: &SceneFile, why: &str, cause: &str) -> Result<(), UsageError> {
    let scheme = &scene.scheme;
    for (key, named) in [
        (
            "physics.kinematic_viscosity",
            scene.physics.kinematic_viscosity.is_some(),
        ),
        (
            "scheme.density_diffusion",
            scheme.density_diffusion_on().is_some(),
        ),
        (
            "scheme.background_pressure",
            scheme.background_pressure.is_some(),
        ),
        (
            "scheme.transport_velocity",
            scheme.transport_velocity.is_some(),
        ),
        (
            "scheme.kernel_gradient_correction",
            scheme.kernel_gradient_correction,
        ),
    ] {
        if named {
            return Err(UsageError::new(
                key,
                "set",
                format!(
                    "with {why} only continuity or summation density, the pressure gradient, \
                     artificial viscosity, the energy equation and conduction (the thermal \
                     term set)"
                ),
                format!("remove the key, or {cause}"),
            ));
        }
    }
    Ok(())
}

fn times(key: &str, values: &[f64], end_time: f64) -> Result<(), UsageError> {
    let increasing = values.windows(2).all(|pair| pair[1] > pair[0]);
    let in_range = values
        .iter()
        .all(|&time| time.is_finite() && time > 0.0 && time <= end_time * (1.0 + 1e-12));
    if increasing && in_range {
        Ok(())
    } else {
        Err(UsageError::new(
            key,
            format!("{values:?}"),
            format!("increasing times in (0, end_time = {end_time}] s"),
            "list the times in seconds in increasing order, none after end_time",
        ))
    }
}

/// The checks of a front's (or a column's) output `key`.
fn check_front(
    scene: &SceneFile,
    dimension: usize,
    key: &str,
    front: &FrontOutput,
) -> Result<(), UsageError> {
    let floor = key == "output.front";
    if front.definition.is_floor_front() != floor {
        return Err(UsageError::new(
            format!("{key}.definition"),
            serde_json::to_string(&front.definition).unwrap_or_default(),
            if floor {
                "floor-tongue or rightmost-particle"
            } else {
                "back-wall-column"
            },
            "a front is read along the floor, a column up the back wall",
        ));
    }
    if dimension != 2 {
        return Err(UsageError::new(
            key,
            format!("in a {dimension}D scene"),
            "a front in 2D (along x, over the floor y = 0)",
            format!("remove {key}, or set dimension = 2"),
        ));
    }
    positive(
        &format!("{key}.every"),
        front.every,
        "the interval between samples in s, e.g. end_time / 100",
    )?;
    if front.every * 3.0 > scene.end_time * (1.0 + 1e-12) || front.every * 1e6 < scene.end_time {
        return Err(UsageError::new(
            format!("{key}.every"),
            front.every,
            format!(
                "an interval giving 3 to 1e6 samples before end_time = {} s",
                scene.end_time
            ),
            "e.g. every = end_time / 100",
        ));
    }
    for (index, data) in front.data.iter().enumerate() {
        let key = format!("{key}.data[{index}]");
        for (field, scale) in [
            ("time_scale", data.time_scale),
            ("value_scale", data.value_scale),
        ] {
            if !(scale.is_finite() && scale != 0.0) {
                return Err(UsageError::new(
                    format!("{key}.{field}"),
                    scale,
                    "a finite, non-zero factor",
                    "e.g. the time or length unit of nondimensional data",
                ));
            }
        }
        if let Some(limit) = data.up_to {
            positive(&format!("{key}.up_to"), limit, "a position in m")?;
        }
        if let Some(bound) = &data.bound {
            // The check is made once, at the end of the run.
            check_bound(&format!("{key}.bound"), bound, &[])?;
        }
        if let Some(clock) = data.clock
            && !(clock.time.is_finite() && clock.value.is_finite())
        {
            return Err(UsageError::new(
                format!("{key}.clock"),
                format!("time = {}, value = {}", clock.time, clock.value),
                "finite numbers in the data's units",
                "give where the data's clock puts the front, e.g. { time = 1.19, value = 1.44 }",
            ));
        }
        if let Some([lower, upper]) = data.speed_over
            && !(lower.is_finite() && upper.is_finite() && lower < upper)
        {
            return Err(UsageError::new(
                format!("{key}.speed_over"),
                format!("[{lower}, {upper}]"),
                "an increasing pair of positions in the data's units",
                "e.g. speed_over = [5.0, 9.0]",
            ));
        }
        if let Some(bound) = &data.speed_bound {
            check_bound(&format!("{key}.speed_bound"), bound, &[])?;
        }
    }
    Ok(())
}

/// The checks of a wall-pressure output.
fn check_wall_pressure(
    scene: &SceneFile,
    dimension: usize,
    pressure: &WallPressureOutput,
) -> Result<(), UsageError> {
    let key = "output.wall_pressure";
    if dimension != 2 {
        return Err(UsageError::new(
            key,
            format!("in a {dimension}D scene"),
            "a wall pressure in 2D (the released column is a 2D field)",
            "remove output.wall_pressure, or set dimension = 2",
        ));
    }
    positive(
        &format!("{key}.every"),
        pressure.every,
        "the interval between samples in s",
    )?;
    let [from, to] = pressure.window;
    if !(from.is_finite() && to.is_finite() && 0.0 <= from && from < to && to <= scene.end_time) {
        return Err(UsageError::new(
            format!("{key}.window"),
            format!("[{from}, {to}]"),
            format!("0 ≤ from < to ≤ end_time = {} s", scene.end_time),
            "give the times the average runs over",
        ));
    }
    let samples = WallPressureObserver::sample_times(pressure).len();
    if !(2..=100_000).contains(&samples) {
        return Err(UsageError::new(
            format!("{key}.every"),
            pressure.every,
            format!("an interval giving 2 to 100 000 samples inside the window [{from}, {to}] s"),
            "e.g. every = (to − from) / 40",
        ));
    }
    let PressureReference::ReleasedColumn { width, height } = pressure.reference;
    positive(
        &format!("{key}.reference.width"),
        width,
        "the column's width in m",
    )?;
    positive(
        &format!("{key}.reference.height"),
        height,
        "the column's height in m",
    )?;
    if scene.physics.body_force.iter().all(|&g| g == 0.0) {
        return Err(UsageError::new(
            "physics.body_force",
            "zero",
            "gravity, for a released column's pressure",
            "set physics.body_force, or remove output.wall_pressure",
        ));
    }
    if pressure.probes.is_empty() {
        return Err(UsageError::new(
            format!("{key}.probes"),
            "none",
            "at least one line of points",
            "add [[output.wall_pressure.probes]] with name, from, to and points",
        ));
    }
    for (index, probe) in pressure.probes.iter().enumerate() {
        let probe_key = format!("{key}.probes[{index}]");
        for (field, end) in [("from", &probe.from), ("to", &probe.to)] {
            if end.len() != 2 {
                return Err(UsageError::new(
                    format!("{probe_key}.{field}"),
                    format!("{} coordinates", end.len()),
                    "two coordinates (x, y)",
                    "give the point as [x, y]",
                ));
            }
        }
        if probe.points < 2 {
            return Err(UsageError::new(
                format!("{probe_key}.points"),
                probe.points,
                "at least 2 (both ends)",
                "e.g. points = 21",
            ));
        }
    }
    if let Some(bound) = &pressure.bound {
        check_bound(&format!("{key}.bound"), bound, &[])?;
    }
    Ok(())
}
