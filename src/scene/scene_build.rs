//! Building a scene at a resolution: particles from the blocks, the domain, the model with
//! only the terms the scene names (`Option` terms), the time-step control and the checks —
//! with the checks that need particles (empty fluid, fluid in a wall, wall thinner than the
//! kernel support, a fixed step above the stability limit).

use std::any::Any;

use sph_cases::{
    FlowSetup, FlowTermChoice, FlowTerms, PreRunSummary, SimulationSetup, ThermalSetup,
    ThermalTermChoice, ThermalTerms,
};
use sph_core::equation_of_state::{EquationOfState, IdealGas, Linear, Tait};
use sph_core::lattice::{cubic_lattice, fcc_lattice, fitted_lattice, hexagonal_lattice, perturb};
use sph_core::model::{DensityMethod, ModelSettings};
use sph_core::neighbor_grid::Domain;
use sph_core::simulation::Stepper;
use sph_core::terms::{
    ArtificialViscosity, BackgroundPressure, DensityDiffusion, EnergyEquation,
    HydrostaticDensityDiffusion, MorrisViscosity, PairTerm, RegularisedHeatConduction,
    TransportVelocity,
};
use sph_core::time_step::{
    TimeStepControl, TimeStepFactors, TimeStepInputs, TimeStepLimit, adaptive_step,
};
use sph_core::{ParticleKind, Particles, Vector};

use super::analytic_flow::AnalyticField;
use super::length::{Length, LengthScale};
use super::scene_file::{
    AnalyticFlow, EquationOfStateKind, LatticeKind, ReferenceSpec, Region, SceneFile, TimeStepSpec,
};
use crate::usage_error::UsageError;

/// A scene built and ready to advance.
pub struct BuiltScene<const D: usize> {
    /// The simulation at t = 0.
    pub simulation: Box<dyn Stepper<D>>,
    /// The pre-run summary.
    pub summary: PreRunSummary,
    /// Fluid particles at the start.
    pub initial_fluid: usize,
    /// The domain.
    pub domain: Domain<D>,
    /// What the build changed from what the scene wrote, one sentence each.
    pub adjustments: Vec<String>,
    /// The wall block of each particle, by its id (`None`: fluid).
    pub wall_block_of_id: Vec<Option<usize>>,
}

/// A corner from lengths, at `spacing`.
pub fn corner<const D: usize>(values: &[Length], scale: LengthScale) -> Vector<D> {
    let mut vector = Vector::<D>::zeros();
    for axis in 0..D {
        vector[axis] = values.get(axis).map_or(0.0, |length| length.at(scale));
    }
    vector
}

fn plain<const D: usize>(values: &[f64]) -> Vector<D> {
    let mut vector = Vector::<D>::zeros();
    for axis in 0..D.min(values.len()) {
        vector[axis] = values[axis];
    }
    vector
}

fn region_box<const D: usize>(region: &Region, scale: LengthScale) -> (Vector<D>, Vector<D>) {
    (corner(&region.lower, scale), corner(&region.upper, scale))
}

fn inside<const D: usize>(position: &Vector<D>, lower: &Vector<D>, upper: &Vector<D>) -> bool {
    (0..D).all(|axis| position[axis] >= lower[axis] && position[axis] < upper[axis])
}

/// The equation of state the scene names.
pub fn equation_of_state(scene: &SceneFile) -> EquationOfState {
    let spec = &scene.physics.equation_of_state;
    let tait = Tait {
        reference_density: scene.physics.density,
        sound_speed: spec.reference_sound_speed(),
    };
    match spec.kind {
        EquationOfStateKind::Tait => EquationOfState::Tait(tait),
        EquationOfStateKind::TaitNonNegative => EquationOfState::TaitNonNegative(tait),
        EquationOfStateKind::Linear => EquationOfState::Linear(Linear {
            reference_density: scene.physics.density,
            sound_speed: spec.reference_sound_speed(),
        }),
        EquationOfStateKind::IdealGas => EquationOfState::IdealGas(IdealGas {
            adiabatic_index: spec.adiabatic_index.unwrap_or(f64::NAN),
        }),
    }
}

/// Whether the scene is a gas (an ideal gas with the energy equation).
pub fn is_gas(scene: &SceneFile) -> bool {
    scene.physics.equation_of_state.kind == EquationOfStateKind::IdealGas
}

/// Whether the scene runs the thermal term set (heat, or a gas's energy equation).
pub fn is_thermal(scene: &SceneFile) -> bool {
    scene.physics.heat.is_some() || is_gas(scene)
}

/// The largest sound speed of the scene at rest: a liquid's c0, a gas's largest √(γ p/ρ)
/// over its blocks.
pub fn sound_speed_scale(scene: &SceneFile) -> f64 {
    let spec = &scene.physics.equation_of_state;
    if !is_gas(scene) {
        return spec.reference_sound_speed();
    }
    let gamma = spec.adiabatic_index.unwrap_or(f64::NAN);
    scene
        .fluid
        .iter()
        .map(|block| {
            let density = block.density.unwrap_or(scene.physics.density);
            (gamma * block.pressure.unwrap_or(0.0) / density).sqrt()
        })
        .fold(0.0, f64::max)
}

/// The terms the scene names; the ones it does not name are `None` and add nothing.
pub fn scene_terms<const D: usize>(scene: &SceneFile) -> FlowTerms<D> {
    let scheme = &scene.scheme;
    let sound_speed = scene.physics.equation_of_state.reference_sound_speed();
    FlowTermChoice {
        continuity: scheme.density_method == DensityMethod::Continuity,
        viscosity: scene
            .physics
            .kinematic_viscosity
            .map(|viscosity| MorrisViscosity {
                dynamic_viscosity: scene.physics.density * viscosity,
                regularisation: scheme.viscosity_regularisation,
            }),
        artificial_viscosity: scheme.artificial_viscosity.map(|spec| ArtificialViscosity {
            alpha: spec.alpha,
            epsilon: spec.epsilon,
        }),
        density_diffusion: scheme
            .density_diffusion_on()
            .filter(|spec| !spec.hydrostatic)
            .map(|spec| DensityDiffusion {
                delta: spec.delta,
                sound_speed,
            }),
        hydrostatic_density_diffusion: scheme
            .density_diffusion_on()
            .filter(|spec| spec.hydrostatic)
            .map(|spec| HydrostaticDensityDiffusion {
                delta: spec.delta,
                sound_speed,
                gravity: plain::<D>(&scene.physics.body_force),
            }),
        background_pressure: scheme
            .background_pressure
            .map(|pressure| BackgroundPressure { pressure }),
        transport_velocity: scheme.transport_velocity.map(|spec| TransportVelocity {
            background_pressure: spec.background_pressure,
        }),
        kernel_gradient_correction: scheme.kernel_gradient_correction,
    }
    .terms()
}

/// The terms of a scene with heat or a gas: continuity (or summation), the pressure gradient
/// unless switched off, artificial viscosity if named, a gas's energy equation (with the
/// viscosity's heating) and the conduction term of heat.
pub fn thermal_terms(scene: &SceneFile) -> ThermalTerms {
    let scheme = &scene.scheme;
    let artificial_viscosity = scheme.artificial_viscosity.map(|spec| ArtificialViscosity {
        alpha: spec.alpha,
        epsilon: spec.epsilon,
    });
    ThermalTermChoice {
        continuity: scheme.density_method == DensityMethod::Continuity,
        pressure_gradient: scheme.pressure_gradient,
        artificial_viscosity,
        energy: is_gas(scene).then_some(EnergyEquation {
            artificial_viscosity,
        }),
        heat_conduction: scene.physics.heat.map(|heat| RegularisedHeatConduction {
            conductivity: heat.conductivity,
            heat_capacity: heat.heat_capacity,
            regularisation: scheme.conduction_regularisation,
        }),
    }
    .terms()
}

/// The scene's simulation of `terms`, its step set later (once checked against the stability
/// limit).
fn simulation_setup<const D: usize, T>(
    scene: &SceneFile,
    smoothing_length: f64,
    terms: T,
    settings: ModelSettings<D>,
    domain: Domain<D>,
    particles: Particles<D>,
) -> SimulationSetup<D, T> {
    SimulationSetup {
        kernel: scene.scheme.kernel,
        smoothing_length,
        terms,
        settings,
        domain,
        particles,
        integrator: scene.scheme.integrator,
        time_step: TimeStepControl::Fixed(f64::NAN),
    }
}

/// Builds `scene` at `spacing` with its kernel at `smoothing_length`.
pub fn build_scene<const D: usize>(
    scene: &SceneFile,
    spacing: f64,
    smoothing_length: f64,
) -> Result<BuiltScene<D>, UsageError> {
    let support_radius = scene.scheme.kernel.support_factor() * smoothing_length;
    // Domain: periodic lengths rounded to whole spacings.
    let scale = LengthScale::new(spacing, support_radius);
    let lower = corner::<D>(&scene.domain.lower, scale);
    let mut upper = corner::<D>(&scene.domain.upper, scale);
    let mut periodic = [false; D];
    let mut adjustments = Vec::new();
    for axis in 0..D {
        periodic[axis] = scene.domain.periodic[axis];
        if !(lower[axis].is_finite() && upper[axis].is_finite() && upper[axis] > lower[axis]) {
            return Err(UsageError::new(
                format!("domain.upper[{axis}]"),
                format!("{} (lower {})", upper[axis], lower[axis]),
                "finite bounds with upper > lower",
                "give the box's corners in m (or m ± multiples of dx)",
            ));
        }
        if periodic[axis] {
            // Whole spacings, and at least 2 supports + Δx so minimum images are unique.
            let support_cells = (support_radius / spacing - 1e-9).ceil();
            let cells = ((upper[axis] - lower[axis]) / spacing)
                .round()
                .max(2.0 * support_cells + 1.0);
            let written = upper[axis] - lower[axis];
            upper[axis] = lower[axis] + cells * spacing;
            let length = upper[axis] - lower[axis];
            if (length - written).abs() > 1e-9 * written.abs().max(spacing) {
                adjustments.push(format!(
                    "periodic length along axis {axis} (domain.upper[{axis}]) {written:.6e} m \
                     runs as {length:.6e} m: {cells} whole spacings of Δx = {spacing:.4e} m, at \
                     least two kernel supports + Δx"
                ));
            }
        }
    }
    let domain = Domain {
        lower,
        upper,
        periodic,
    };
    let clamp = |(mut block_lower, mut block_upper): (Vector<D>, Vector<D>)| {
        for axis in 0..D {
            block_lower[axis] = block_lower[axis].max(lower[axis]);
            block_upper[axis] = block_upper[axis].min(upper[axis]);
        }
        (block_lower, block_upper)
    };
    // Points of a block and the volume each stands for (Δx^D on the square lattice; on the
    // hexagonal lattice the rows and columns are fitted to the block, so every block face is
    // half a row from its first row, and the area per point is the fitted cell's).
    let fill = |block_lower: Vector<D>, block_upper: Vector<D>| -> (Vec<Vector<D>>, f64) {
        match scene.lattice {
            LatticeKind::Square => (
                cubic_lattice(block_lower, block_upper, spacing),
                spacing.powi(D as i32),
            ),
            LatticeKind::Hexagonal => {
                let low = Vector::<2>::new(block_lower[0], block_lower[1]);
                let high = Vector::<2>::new(block_upper[0], block_upper[1]);
                let lattice = hexagonal_lattice(low, high, spacing, periodic[1]);
                let points = lattice
                    .points
                    .into_iter()
                    .map(|point| {
                        let mut vector = Vector::<D>::zeros();
                        vector[0] = point[0];
                        vector[1] = point[1];
                        vector
                    })
                    .collect();
                (points, lattice.area_per_point)
            }
            LatticeKind::Fcc => {
                // 3D only (the scene's check).
                let corner = |v: Vector<D>| {
                    Vector::<3>::from_fn(|axis, _| v.get(axis).copied().unwrap_or(0.0))
                };
                let axes: [bool; 3] =
                    std::array::from_fn(|axis| periodic.get(axis).copied().unwrap_or(false));
                let lattice = fcc_lattice(corner(block_lower), corner(block_upper), spacing, axes);
                let points = lattice
                    .points
                    .into_iter()
                    .map(|point| Vector::<D>::from_fn(|axis, _| point[axis]))
                    .collect();
                (points, lattice.volume_per_point)
            }
        }
    };

    // What the hexagonal fit did to a block, said in the adjustments.
    let fit_note = |label: &str, sites: usize, volume: f64| {
        let kind = match scene.lattice {
            LatticeKind::Square => None,
            LatticeKind::Hexagonal => Some("hexagonal lattice fitted to the block"),
            LatticeKind::Fcc => Some("fcc lattice fitted to the block"),
        };
        kind.filter(|_| sites > 0).map(|kind| {
            format!(
                "{label}: {kind}, {sites} sites of {:.4} Δx^{D} each",
                volume / spacing.powi(D as i32)
            )
        })
    };
    let density = scene.physics.density;
    let body_force = plain::<D>(&scene.physics.body_force);
    let eos = equation_of_state(scene);
    let mut particles = Particles::<D>::new();
    let mut block_of = Vec::new();
    // The free-fall speed over the tallest hydrostatic block, √(2 g H): a column's collapse.
    let mut fall_speed: f64 = 0.0;
    for (index, block) in scene.fluid.iter().enumerate() {
        let (block_lower, block_upper) =
            clamp((corner(&block.lower, scale), corner(&block.upper, scale)));
        let velocity = plain::<D>(&block.velocity);
        let (mut points, volume) = if block.spacing.is_empty() {
            fill(block_lower, block_upper)
        } else {
            let block_spacing = corner::<D>(&block.spacing, scale);
            if let Some(axis) =
                (0..D).find(|&axis| !(block_spacing[axis].is_finite() && block_spacing[axis] > 0.0))
            {
                return Err(UsageError::new(
                    format!("fluid[{index}].spacing[{axis}]"),
                    format!("{:.4e} m", block_spacing[axis]),
                    "a positive spacing",
                    "give the block's spacing in m or as multiples of dx, e.g. \"2 dx\"",
                ));
            }
            let (points, widths) = fitted_lattice(block_lower, block_upper, block_spacing);
            (points, widths.iter().product())
        };
        if let Some(perturbation) = block.perturbation {
            perturb(
                &mut points,
                perturbation.amplitude,
                spacing,
                perturbation.seed,
            );
            points.iter_mut().for_each(|point| domain.wrap(point));
        }
        adjustments.extend(fit_note(
            &format!("fluid[{index}] `{}`", block.name),
            points.len(),
            volume,
        ));
        let block_density = block.density.unwrap_or(density);
        let mass = block_density * volume;
        // A gas block's internal energy from its pressure, e = p/((γ − 1)ρ).
        let gas_energy = match (&eos, block.pressure) {
            (EquationOfState::IdealGas(gas), Some(pressure)) => {
                Some(pressure / ((gas.adiabatic_index - 1.0) * block_density))
            }
            _ => None,
        };
        if block.hydrostatic {
            let height = block_upper[1] - block_lower[1];
            fall_speed = fall_speed.max((2.0 * body_force[1].abs() * height).sqrt());
        }
        if let Some(AnalyticFlow::Hydrostatic { surface, .. }) = block.initial {
            let height = (surface - block_lower[1]).max(0.0);
            fall_speed = fall_speed.max((2.0 * body_force[1].abs() * height).sqrt());
        }
        if points.is_empty() {
            return Err(UsageError::new(
                format!("fluid[{index}]"),
                format!(
                    "lower {:?} upper {:?} (inside the domain)",
                    block_lower.as_slice(),
                    block_upper.as_slice()
                ),
                format!("a box at least one spacing Δx = {spacing:.4e} m wide on every axis"),
                "enlarge the block or raise the resolution: it holds no particle",
            ));
        }
        for position in points {
            let (velocity, particle_density, mass) = if let Some(flow) = &block.initial {
                // The flow's velocity, the density of its pressure, volume Δx^D.
                let flow = AnalyticField::new(flow, scene);
                let particle_density = eos
                    .density_from_pressure(flow.pressure(density, position.as_slice(), 0.0), 0.0);
                let velocity =
                    Vector::<D>::from_column_slice(&flow.velocity(position.as_slice(), 0.0));
                (velocity, particle_density, particle_density * volume)
            } else if block.hydrostatic {
                // p = ρ0 g (surface − y) along the vertical axis (1), free surface at the top.
                let gravity = -body_force[1];
                let pressure = density * gravity * (block_upper[1] - position[1]);
                (velocity, eos.density_from_pressure(pressure, 0.0), mass)
            } else {
                (velocity, block_density, mass)
            };
            particles.push(
                position,
                velocity,
                particle_density,
                mass,
                ParticleKind::Fluid,
            );
            if let (Some(heat), Some(temperature)) = (scene.physics.heat, block.temperature) {
                *particles.energy.last_mut().expect("just pushed") =
                    heat.heat_capacity * temperature;
            }
            if let Some(energy) = gas_energy {
                *particles.energy.last_mut().expect("just pushed") = energy;
            }
            block_of.push(index);
        }
    }
    let fluid_count = particles.len();
    for (index, block) in scene.wall.iter().enumerate() {
        let (block_lower, block_upper) =
            clamp((corner(&block.lower, scale), corner(&block.upper, scale)));
        // A wall moves with its velocity; a surface velocity is seen, not followed.
        let (velocity, kind) = if block.surface_velocity.is_empty() {
            (plain::<D>(&block.velocity), ParticleKind::Wall)
        } else {
            (
                plain::<D>(&block.surface_velocity),
                ParticleKind::AnchoredWall,
            )
        };
        let moving = plain::<D>(&block.velocity);
        // Along a bounded axis a moving wall must stay in the domain.
        for axis in (0..D).filter(|&axis| !periodic[axis] && moving[axis] != 0.0) {
            let travel = moving[axis] * scene.end_time;
            if block_lower[axis] + travel < lower[axis] || block_upper[axis] + travel > upper[axis]
            {
                return Err(UsageError::new(
                    format!("wall[{index}].velocity"),
                    format!("{:?} m/s (`{}`)", block.velocity, block.name),
                    format!(
                        "a wall that stays in the domain until end_time: along the bounded axis \
                         {axis} it moves {travel:.4e} m and leaves [{:.4e}, {:.4e}] m",
                        lower[axis], upper[axis]
                    ),
                    "a wall moves with its velocity: for a wall that stays in place while its \
                     surface moves (a cavity lid, a belt) write `surface_velocity` instead; or \
                     make the axis of its motion periodic (a sliding lid)",
                ));
            }
        }
        let cutouts: Vec<(Vector<D>, Vector<D>)> = block
            .cutouts
            .iter()
            .map(|cutout| region_box(cutout, scale))
            .collect();
        let (points, volume) = fill(block_lower, block_upper);
        adjustments.extend(fit_note(
            &format!("wall[{index}] `{}`", block.name),
            points.len(),
            volume,
        ));
        let flow = block
            .initial
            .as_ref()
            .map(|flow| AnalyticField::new(flow, scene));
        for position in points {
            if cutouts
                .iter()
                .any(|(low, high)| inside(&position, low, high))
            {
                continue;
            }
            // A flow's pressure sets the particle's density (and with it its mass).
            let particle_density = flow.as_ref().map_or(density, |flow| {
                eos.density_from_pressure(flow.pressure(density, position.as_slice(), 0.0), 0.0)
            });
            particles.push(
                position,
                velocity,
                particle_density,
                particle_density * volume,
                kind,
            );
            block_of.push(index);
        }
    }
    check_overlap(scene, &particles, &block_of, fluid_count, scale, clamp)?;
    if let Some(profile) = &scene.output.profile
        && let Some([bin_lower, bin_upper]) = &profile.bins
    {
        let (low, high) = (bin_lower.at(scale), bin_upper.at(scale));
        let axis = profile.axis;
        if !(low < high && low >= lower[axis] && high <= upper[axis]) {
            return Err(UsageError::new(
                "output.profile.bins",
                format!("[{low:.4e}, {high:.4e}] m"),
                format!(
                    "increasing bounds inside the domain along axis {axis}, [{:.4e}, {:.4e}] m",
                    lower[axis], upper[axis]
                ),
                "bin across the fluid, e.g. bins = [0.0, 1e-3] for a 1 mm channel",
            ));
        }
    }
    check_wall_thickness(scene, scale, support_radius)?;

    let settings = ModelSettings {
        equation_of_state: eos,
        density_method: scene.scheme.density_method,
        wall_treatment: scene.scheme.wall_treatment,
        body_force,
        wall_acceleration: Vector::<D>::zeros(),
        heat_capacity: scene.physics.heat.map_or(1.0, |heat| heat.heat_capacity),
        density_floor: scene.scheme.density_floor,
    };
    let (mut simulation, diffusivity) = match is_thermal(scene) {
        false => {
            let terms = scene_terms::<D>(scene);
            let diffusivity = PairTerm::<D>::diffusivity(&terms, density);
            let setup: FlowSetup<D> =
                simulation_setup(scene, smoothing_length, terms, settings, domain, particles);
            (setup.build()?, diffusivity)
        }
        // With heat or a gas the scene is 2D (its check): the thermal term set is built in 2D
        // only.
        true => {
            let terms = thermal_terms(scene);
            let diffusivity = PairTerm::<2>::diffusivity(&terms, density);
            let setup: Box<dyn Any> = Box::new(simulation_setup(
                scene,
                smoothing_length,
                terms,
                settings,
                domain,
                particles,
            ));
            let setup = setup
                .downcast::<ThermalSetup<2>>()
                .expect("a thermal scene is 2D");
            let built: Box<dyn Any> = Box::new(setup.build()?);
            let simulation = built
                .downcast::<Box<dyn Stepper<D>>>()
                .expect("a thermal scene is 2D");
            (*simulation, diffusivity)
        }
    };
    let neighbours = simulation.mean_neighbour_count();
    let particles = simulation.particles();
    let time_step = match scene.scheme.time_step {
        TimeStepSpec::Adaptive {
            acoustic,
            viscous,
            force,
            scale,
        } => TimeStepControl::Adaptive(
            TimeStepFactors {
                acoustic,
                viscous,
                force,
            }
            .scaled(scale),
        ),
        TimeStepSpec::Fixed { dt } => TimeStepControl::Fixed(dt),
        TimeStepSpec::ViscousFraction {
            fraction, interval, ..
        } => {
            let viscosity = scene.physics.kinematic_viscosity.unwrap_or(1.0);
            TimeStepControl::Fixed(sph_cases::Scheme::viscous_fraction_step(
                fraction, interval, spacing, viscosity,
            ))
        }
    };
    // A fixed step above the default adaptive limit at the start is rejected.
    let sound_speed = sound_speed_scale(scene);
    let max_speed = particles
        .velocity
        .iter()
        .map(|velocity| velocity.norm())
        .fold(0.0, f64::max);
    let (limit_step, limit) = adaptive_step(
        TimeStepInputs {
            smoothing_length,
            sound_speed,
            max_speed,
            diffusivity,
            max_acceleration: body_force.norm(),
        },
        TimeStepFactors::default(),
    );
    let or_adaptive = matches!(
        scene.scheme.time_step,
        TimeStepSpec::ViscousFraction {
            or_adaptive: true,
            ..
        }
    );
    let mut time_step = time_step;
    if let TimeStepControl::Fixed(dt) = time_step
        && dt > limit_step * (1.0 + 1e-9)
        && or_adaptive
    {
        adjustments.push(format!(
            "the viscous-fraction step dt = {dt:.4e} s is above the {limit:?} limit {limit_step:.4e} s \
             at the start: the adaptive step (default factors) is taken instead"
        ));
        time_step = TimeStepControl::Adaptive(TimeStepFactors::default());
    }
    if let TimeStepControl::Fixed(dt) = time_step
        && dt > limit_step * (1.0 + 1e-9)
    {
        return Err(UsageError::new(
            "scheme.time_step",
            format!("dt = {dt:.4e} s"),
            format!("dt ≤ {limit_step:.4e} s (the {limit:?} stability limit at this resolution)"),
            "lower dt (or the fraction), or use kind = \"adaptive\"",
        ));
    }
    let initial_fluid = particles.fluid_count();
    let wall_particles = particles.wall_count();
    simulation.set_time_step(time_step);
    let checks = simulation.checks_mut();
    checks.density_ratio_band = match scene.checks.density_ratio_band.as_slice() {
        [low, high] => Some((*low, *high)),
        _ => None,
    };
    checks.containment = scene
        .checks
        .containment
        .as_ref()
        .map(|region| region_box::<D>(region, scale));
    *simulation.sinks_mut() = scene
        .sink
        .iter()
        .map(|region| {
            let (lower, upper) = region_box::<D>(region, scale);
            sph_core::boundary::Sink { lower, upper }
        })
        .collect();
    if is_gas(scene) {
        // A gas has no reference sound speed: the fields are filled once so the first step
        // sees each particle's c.
        simulation.evaluate_rates();
    }
    let (first_step, first_limit) = simulation.proposed_step();
    let summary = pre_run_summary(
        scene,
        fall_speed,
        initial_fluid,
        wall_particles,
        neighbours,
        first_step,
        first_limit,
    );
    let mut summary = summary;
    check_mach(scene, fall_speed, &mut summary)?;
    summary.remarks.extend(adjustments.iter().cloned());
    if scene
        .output
        .series
        .as_ref()
        .is_some_and(|series| series.wall_forces)
    {
        simulation.record_wall_forces();
    }
    let wall_block_of_id = block_of
        .iter()
        .enumerate()
        .map(|(id, &block)| (id >= fluid_count).then_some(block))
        .collect();
    Ok(BuiltScene {
        simulation,
        summary,
        initial_fluid,
        domain,
        adjustments,
        wall_block_of_id,
    })
}

/// Fluid on a wall site: a fluid particle inside a wall block (outside its cutouts), or a
/// wall particle inside a fluid block. Made on the blocks' boxes, so it holds for every
/// lattice and costs one pass over the particles per block.
fn check_overlap<const D: usize>(
    scene: &SceneFile,
    particles: &Particles<D>,
    block_of: &[usize],
    fluid_count: usize,
    scale: LengthScale,
    clamp: impl Fn((Vector<D>, Vector<D>)) -> (Vector<D>, Vector<D>),
) -> Result<(), UsageError> {
    // A point on a block's face belongs to neither side.
    let margin = 1e-9 * scale.spacing;
    let strictly_inside = |position: &Vector<D>, lower: &Vector<D>, upper: &Vector<D>| {
        (0..D).all(|axis| {
            position[axis] > lower[axis] + margin && position[axis] < upper[axis] - margin
        })
    };
    // Each wall block's box and its cutouts.
    type Boxed<const D: usize> = (Vector<D>, Vector<D>);
    let walls: Vec<(Boxed<D>, Vec<Boxed<D>>)> = scene
        .wall
        .iter()
        .map(|block| {
            (
                clamp((corner(&block.lower, scale), corner(&block.upper, scale))),
                block
                    .cutouts
                    .iter()
                    .map(|cutout| region_box(cutout, scale))
                    .collect(),
            )
        })
        .collect();
    let overlap = |fluid_block: usize, wall_block: usize, position: &Vector<D>| {
        UsageError::new(
            format!("fluid[{fluid_block}]"),
            format!("a particle at {:?}", position.as_slice()),
            format!(
                "fluid outside every wall block (it overlaps wall[{wall_block}] `{}`)",
                scene.wall[wall_block].name
            ),
            "move the fluid block's bounds to the wall's face, or cut the fluid out of the wall",
        )
    };
    for fluid in 0..fluid_count {
        let position = &particles.position[fluid];
        for (wall_block, ((lower, upper), cutouts)) in walls.iter().enumerate() {
            if strictly_inside(position, lower, upper)
                && !cutouts
                    .iter()
                    .any(|(low, high)| inside(position, low, high))
            {
                return Err(overlap(block_of[fluid], wall_block, position));
            }
        }
    }
    let fluids: Vec<(Vector<D>, Vector<D>)> = scene
        .fluid
        .iter()
        .map(|block| clamp((corner(&block.lower, scale), corner(&block.upper, scale))))
        .collect();
    for wall in fluid_count..particles.len() {
        let position = &particles.position[wall];
        for (fluid_block, (lower, upper)) in fluids.iter().enumerate() {
            if strictly_inside(position, lower, upper) {
                return Err(overlap(fluid_block, block_of[wall], position));
            }
        }
    }
    Ok(())
}

/// The flow speed a scene sets up: its reference's speed (a lid, a channel's peak, a
/// drainage jet), its initial fluid velocities (an analytic flow's scale), its wall velocities
/// and `fall_speed` (a hydrostatic column's), whichever is largest.
fn speed_scale(scene: &SceneFile, fall_speed: f64) -> f64 {
    let norm = |values: &[f64]| values.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut speed: f64 = fall_speed;
    for block in &scene.fluid {
        speed = speed.max(norm(&block.velocity));
        if let Some(flow) = &block.initial {
            speed = speed.max(AnalyticField::speed(flow));
        }
    }
    if let Some(field) = &scene.output.field {
        speed = speed.max(AnalyticField::speed(&field.reference));
    }
    for block in &scene.wall {
        speed = speed
            .max(norm(&block.velocity))
            .max(norm(&block.surface_velocity));
    }
    if let Some(profile) = &scene.output.profile {
        match &profile.reference {
            Some(ReferenceSpec::CouetteStartup { lid_speed, .. }) => {
                speed = speed.max(lid_speed.abs());
            }
            Some(ReferenceSpec::PoiseuilleStartup {
                width,
                body_force,
                kinematic_viscosity,
            }) => {
                speed = speed.max((body_force * width * width / (8.0 * kinematic_viscosity)).abs());
            }
            Some(ReferenceSpec::Table { .. } | ReferenceSpec::PeriodicHotLayer { .. }) | None => {}
        }
    }
    if let Some(drainage) = &scene.output.drainage {
        speed = speed.max(
            (2.0 * drainage.gravity * drainage.water_height)
                .abs()
                .sqrt(),
        );
    }
    speed
}

/// Weakly compressible SPH holds the density within ≈ Ma² of ρ0: a Mach number of 1 or more
/// is refused; above 0.3 (density variations ≈ 10 %) it is remarked on as a warning.
fn check_mach(
    scene: &SceneFile,
    fall_speed: f64,
    summary: &mut PreRunSummary,
) -> Result<(), UsageError> {
    let sound_speed = sound_speed_scale(scene);
    let speed = speed_scale(scene, fall_speed);
    if speed <= 0.0 {
        return Ok(());
    }
    let mach = speed / sound_speed;
    if !summary.mach.is_finite() || mach > summary.mach {
        summary.mach = mach;
    }
    // A gas is compressible by design: its Mach number is told, not bounded.
    if is_gas(scene) {
        return Ok(());
    }
    if mach >= 1.0 {
        return Err(UsageError::new(
            "physics.equation_of_state.sound_speed",
            sound_speed,
            format!(
                "c0 ≥ 10 × the flow speed {speed:.4e} m/s (Mach {mach:.3e}: weakly compressible \
                 SPH needs Mach ≪ 1)"
            ),
            format!("raise the sound speed, e.g. to {:.3e} m/s", 10.0 * speed),
        ));
    }
    if mach > 0.3 {
        summary.remarks.push(format!(
            "warning: Mach {mach:.3} > 0.3: the density may vary by ≈ Ma² = {:.1} %; raise \
             physics.equation_of_state.sound_speed to ≥ {:.3e} m/s for ≤ 1 %",
            100.0 * mach * mach,
            10.0 * speed
        ));
    }
    Ok(())
}

/// Each wall block must be at least one kernel support thick: a box wall on its thinnest
/// bounded axis, a wall with cutouts on each side of its first cutout (the enclosed space).
fn check_wall_thickness(
    scene: &SceneFile,
    scale: LengthScale,
    support: f64,
) -> Result<(), UsageError> {
    let spacing = scale.spacing;
    let dimension = scene.dimension;
    for (index, block) in scene.wall.iter().enumerate() {
        let lower: Vec<f64> = block.lower.iter().map(|length| length.at(scale)).collect();
        let upper: Vec<f64> = block.upper.iter().map(|length| length.at(scale)).collect();
        let mut thickness = f64::INFINITY;
        match block.cutouts.first() {
            None => {
                for axis in 0..dimension {
                    if !scene.domain.periodic[axis] {
                        thickness = thickness.min(upper[axis] - lower[axis]);
                    }
                }
            }
            Some(interior) => {
                for axis in 0..dimension {
                    let inner_lower = interior.lower[axis].at(scale);
                    let inner_upper = interior.upper[axis].at(scale);
                    if inner_lower > lower[axis] {
                        thickness = thickness.min(inner_lower - lower[axis]);
                    }
                    if inner_upper < upper[axis] {
                        thickness = thickness.min(upper[axis] - inner_upper);
                    }
                }
            }
        }
        if thickness < support * (1.0 - 1e-9) {
            let layers = (support / spacing - 1e-9).ceil();
            return Err(UsageError::new(
                format!("wall[{index}]"),
                format!("`{}` {thickness:.4e} m thick", block.name),
                format!(
                    "at least the kernel support {support:.4e} m ({layers} layers of Δx = {spacing:.4e} m)"
                ),
                format!(
                    "make the wall \"{layers} dx\" thick, or \"1 support\" to follow the kernel"
                ),
            ));
        }
    }
    Ok(())
}

fn pre_run_summary(
    scene: &SceneFile,
    fall_speed: f64,
    fluid_particles: usize,
    wall_particles: usize,
    neighbours: f64,
    time_step: f64,
    time_step_limit: TimeStepLimit,
) -> PreRunSummary {
    let sound_speed = sound_speed_scale(scene);
    let viscosity = scene.physics.kinematic_viscosity.unwrap_or(f64::NAN);
    let (reynolds, mach, froude, diffusion_time, mut remarks) =
        match (&scene.output.profile, &scene.output.drainage) {
            (Some(profile), _) if profile.reference.is_some() => {
                let (speed, width) = match profile.reference.as_ref() {
                    Some(ReferenceSpec::CouetteStartup {
                        width, lid_speed, ..
                    }) => (*lid_speed, *width),
                    Some(ReferenceSpec::PoiseuilleStartup {
                        width,
                        body_force,
                        kinematic_viscosity,
                    }) => (
                        body_force * width * width / (8.0 * kinematic_viscosity),
                        *width,
                    ),
                    // Data, a temperature: the scene's own speed (a lid's) across its length.
                    Some(ReferenceSpec::Table { .. } | ReferenceSpec::PeriodicHotLayer { .. })
                    | None => (speed_scale(scene, fall_speed), scene.characteristic_length),
                };
                (
                    speed * width / viscosity,
                    speed / sound_speed,
                    None,
                    viscosity.is_finite().then(|| width * width / viscosity),
                    Vec::new(),
                )
            }
            (_, Some(drainage)) => {
                let head = drainage.water_height - 0.5 * drainage.hole_height;
                let jet = (2.0 * drainage.gravity * head).sqrt();
                (
                    jet * drainage.hole_height / viscosity,
                    jet / sound_speed,
                    Some(jet / (drainage.gravity * drainage.water_height).sqrt()),
                    None,
                    vec!["Reynolds number of the jet √(2 g y0)·hole/ν".to_string()],
                )
            }
            // Otherwise the scene's own speed (an initial flow's, a wall's) across its length.
            _ => {
                let (speed, length) = (speed_scale(scene, fall_speed), scene.characteristic_length);
                if speed > 0.0 {
                    (
                        speed * length / viscosity,
                        speed / sound_speed,
                        None,
                        viscosity.is_finite().then(|| length * length / viscosity),
                        Vec::new(),
                    )
                } else {
                    (f64::NAN, f64::NAN, None, None, Vec::new())
                }
            }
        };
    let mut terms = Vec::new();
    match is_thermal(scene) {
        false => PairTerm::<2>::names(&scene_terms::<2>(scene), &mut terms),
        true => PairTerm::<2>::names(&thermal_terms(scene), &mut terms),
    }
    remarks.push(format!("scene terms: {}", terms.join(", ")));
    PreRunSummary {
        case: scene.name.clone(),
        reynolds,
        mach,
        froude,
        diffusion_time,
        fluid_particles,
        wall_particles,
        neighbours_per_particle: neighbours,
        time_step,
        time_step_limit,
        remarks,
    }
}

/// An estimate of the particles `scene` holds at `scale`, made from its blocks before any is
/// built (each fluid block, each wall block less its first cutout, clipped to the domain, at
/// one particle per Δx^D). `None` when the domain is not a finite box (the build refuses it).
pub fn particle_estimate(scene: &SceneFile, scale: LengthScale) -> Option<f64> {
    let dimension = scene.dimension;
    let evaluate = |values: &[Length]| -> Vec<f64> {
        (0..dimension)
            .map(|axis| values.get(axis).map_or(0.0, |length| length.at(scale)))
            .collect()
    };
    let lower = evaluate(&scene.domain.lower);
    let mut upper = evaluate(&scene.domain.upper);
    if (0..dimension).any(|axis| !(lower[axis].is_finite() && upper[axis].is_finite())) {
        return None;
    }
    // As the build rounds them: at least two supports + Δx along a periodic axis.
    let support_cells = (scale.support_layers / scale.spacing).round();
    for axis in 0..dimension {
        if scene.domain.periodic.get(axis).copied().unwrap_or(false) {
            let cells = ((upper[axis] - lower[axis]) / scale.spacing)
                .round()
                .max(2.0 * support_cells + 1.0);
            upper[axis] = lower[axis] + cells * scale.spacing;
        }
    }
    let cells = |low: &[f64], high: &[f64]| -> f64 {
        (0..dimension)
            .map(|axis| {
                let extent = high[axis].min(upper[axis]) - low[axis].max(lower[axis]);
                (extent / scale.spacing).max(0.0)
            })
            .product()
    };
    let mut total = 0.0;
    for block in &scene.fluid {
        // A block of its own spacing holds one particle per cell of that spacing.
        let per_cell: f64 = evaluate(&block.spacing)
            .iter()
            .take(block.spacing.len())
            .map(|spacing| scale.spacing / spacing)
            .product();
        total += cells(&evaluate(&block.lower), &evaluate(&block.upper)) * per_cell;
    }
    for block in &scene.wall {
        let (low, high) = (evaluate(&block.lower), evaluate(&block.upper));
        let mut wall = cells(&low, &high);
        if let Some(inner) = block.cutouts.first() {
            let clipped = |values: &[f64]| -> Vec<f64> {
                (0..dimension)
                    .map(|axis| values[axis].clamp(low[axis], high[axis]))
                    .collect()
            };
            wall -= cells(
                &clipped(&evaluate(&inner.lower)),
                &clipped(&evaluate(&inner.upper)),
            );
        }
        total += wall.max(0.0);
    }
    Some(total)
}
