//! The analytic flows a scene names, for an initial state and a reference field.

use sph_verify::analytic::{GasState, Hydrostatic, SodShockTube, TaylorGreen};

use super::scene_file::{AnalyticFlow, GasStateSpec, SceneFile};

/// An [`AnalyticFlow`] with the scene's viscosity, evaluated at a particle's position.
#[derive(Debug, Clone, Copy)]
pub enum AnalyticField {
    /// The Taylor–Green vortex.
    TaylorGreen(TaylorGreen),
    /// The Riemann problem of an ideal gas along x.
    ShockTube(SodShockTube),
    /// Water at rest under gravity along −y, the pressure held below `floor`.
    Hydrostatic {
        /// The column.
        column: Hydrostatic,
        /// The height below which the pressure stays the one at it.
        floor: f64,
    },
}

fn gas_state(spec: GasStateSpec) -> GasState {
    GasState {
        density: spec.density,
        velocity: spec.velocity,
        pressure: spec.pressure,
    }
}

impl AnalyticField {
    /// The flow `spec` in `scene` (its kinematic viscosity; none is zero).
    pub fn new(spec: &AnalyticFlow, scene: &SceneFile) -> Self {
        let kinematic_viscosity = scene.physics.kinematic_viscosity.unwrap_or(0.0);
        match *spec {
            AnalyticFlow::TaylorGreen {
                velocity_scale,
                length,
            } => AnalyticField::TaylorGreen(TaylorGreen {
                velocity_scale,
                length,
                kinematic_viscosity,
            }),
            AnalyticFlow::ShockTube { .. } => {
                AnalyticField::ShockTube(Self::shock_tube(spec).expect("a shock tube"))
            }
            AnalyticFlow::Hydrostatic { surface, floor } => AnalyticField::Hydrostatic {
                column: Hydrostatic {
                    density: scene.physics.density,
                    gravity: -scene.physics.body_force.get(1).copied().unwrap_or(0.0),
                    surface_height: surface,
                },
                floor: floor.unwrap_or(f64::NEG_INFINITY),
            },
        }
    }

    /// The velocity at `position` (as many components as it has) and time `t`, m/s.
    pub fn velocity(&self, position: &[f64], t: f64) -> Vec<f64> {
        match self {
            AnalyticField::TaylorGreen(flow) => flow.velocity(position[0], position[1], t).to_vec(),
            AnalyticField::ShockTube(tube) => {
                let mut velocity = vec![0.0; position.len()];
                velocity[0] = tube.state(position[0], t).1;
                velocity
            }
            AnalyticField::Hydrostatic { .. } => vec![0.0; position.len()],
        }
    }

    /// The pressure at `position` and time `t` in a fluid of `density`, Pa.
    pub fn pressure(&self, density: f64, position: &[f64], t: f64) -> f64 {
        match self {
            AnalyticField::TaylorGreen(flow) => flow.pressure(density, position[0], position[1], t),
            AnalyticField::ShockTube(tube) => tube.state(position[0], t).2,
            AnalyticField::Hydrostatic { column, floor } => {
                column.pressure(position[1].max(*floor))
            }
        }
    }

    /// A gas flow's (density, velocity along x, pressure) at `position` and time `t`, from one
    /// sampling of its solution; `None` for a liquid's flow.
    pub fn gas_state(&self, position: &[f64], t: f64) -> Option<[f64; 3]> {
        match self {
            AnalyticField::TaylorGreen(_) | AnalyticField::Hydrostatic { .. } => None,
            AnalyticField::ShockTube(tube) => {
                let (density, velocity, pressure) = tube.state(position[0], t);
                Some([density, velocity, pressure])
            }
        }
    }

    /// The checks the field observer makes against the flow, by name.
    pub fn check_names(spec: &AnalyticFlow) -> &'static [&'static str] {
        match spec {
            AnalyticFlow::TaylorGreen { .. } => &["velocity", "kinetic_energy_ratio"],
            AnalyticFlow::ShockTube { .. } => &["density", "velocity_x", "pressure"],
            AnalyticFlow::Hydrostatic { .. } => &["pressure"],
        }
    }

    /// The kinetic energy at `t` relative to t = 0 (NaN where the flow does not decay).
    pub fn kinetic_energy_ratio(&self, t: f64) -> f64 {
        match self {
            AnalyticField::TaylorGreen(flow) => flow.kinetic_energy_ratio(t),
            AnalyticField::ShockTube(_) | AnalyticField::Hydrostatic { .. } => f64::NAN,
        }
    }

    /// The flow's `kind` as a scene file spells it.
    pub fn kind_name(spec: &AnalyticFlow) -> &'static str {
        match spec {
            AnalyticFlow::TaylorGreen { .. } => "taylor-green",
            AnalyticFlow::ShockTube { .. } => "shock-tube",
            AnalyticFlow::Hydrostatic { .. } => "hydrostatic",
        }
    }

    /// The flow's speed scale, m/s.
    pub fn speed(spec: &AnalyticFlow) -> f64 {
        match *spec {
            AnalyticFlow::TaylorGreen { velocity_scale, .. } => velocity_scale.abs(),
            // The fastest of the states and the star region's speed (the gas behind a wave).
            AnalyticFlow::ShockTube { .. } => {
                let tube = Self::shock_tube(spec).expect("a shock tube");
                let star = tube.star_state().map_or(0.0, |star| star.velocity.abs());
                star.max(tube.left.velocity.abs())
                    .max(tube.right.velocity.abs())
            }
            // At rest: its speed scale is the free fall a block of it gives (the scene's).
            AnalyticFlow::Hydrostatic { .. } => 0.0,
        }
    }

    /// The dimensions the flow is written for (a shock tube: a quasi-1D strip or slab in
    /// any).
    pub fn dimension(spec: &AnalyticFlow) -> Option<usize> {
        match spec {
            AnalyticFlow::TaylorGreen { .. } => Some(2),
            AnalyticFlow::ShockTube { .. } | AnalyticFlow::Hydrostatic { .. } => None,
        }
    }

    /// The Riemann problem a shock tube names (its parameters need no scene); `None` for
    /// another flow.
    fn shock_tube(spec: &AnalyticFlow) -> Option<SodShockTube> {
        match *spec {
            AnalyticFlow::ShockTube {
                interface,
                adiabatic_index,
                left,
                right,
            } => Some(SodShockTube {
                gamma: adiabatic_index,
                left: gas_state(left),
                right: gas_state(right),
                interface,
            }),
            AnalyticFlow::TaylorGreen { .. } | AnalyticFlow::Hydrostatic { .. } => None,
        }
    }
}
