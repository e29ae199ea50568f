//! The analytic flows a scene names, for an initial state and a reference field.

use sph_verify::analytic::TaylorGreen;

use super::scene_file::{AnalyticFlow, SceneFile};

/// An [`AnalyticFlow`] with the scene's viscosity, evaluated at a particle's position.
#[derive(Debug, Clone, Copy)]
pub enum AnalyticField {
    /// The Taylor–Green vortex.
    TaylorGreen(TaylorGreen),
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
        }
    }

    /// The velocity at `position` (as many components as it has) and time `t`, m/s.
    pub fn velocity(&self, position: &[f64], t: f64) -> Vec<f64> {
        match self {
            AnalyticField::TaylorGreen(flow) => flow.velocity(position[0], position[1], t).to_vec(),
        }
    }

    /// The pressure at `position` and time `t` in a fluid of `density`, Pa.
    pub fn pressure(&self, density: f64, position: &[f64], t: f64) -> f64 {
        match self {
            AnalyticField::TaylorGreen(flow) => flow.pressure(density, position[0], position[1], t),
        }
    }

    /// The kinetic energy at `t` relative to t = 0.
    pub fn kinetic_energy_ratio(&self, t: f64) -> f64 {
        match self {
            AnalyticField::TaylorGreen(flow) => flow.kinetic_energy_ratio(t),
        }
    }

    /// The flow's `kind` as a scene file spells it.
    pub fn kind_name(spec: &AnalyticFlow) -> &'static str {
        match spec {
            AnalyticFlow::TaylorGreen { .. } => "taylor-green",
        }
    }

    /// The flow's speed scale, m/s.
    pub fn speed(spec: &AnalyticFlow) -> f64 {
        match *spec {
            AnalyticFlow::TaylorGreen { velocity_scale, .. } => velocity_scale.abs(),
        }
    }

    /// The dimensions the flow is written for.
    pub fn dimension(spec: &AnalyticFlow) -> usize {
        match spec {
            AnalyticFlow::TaylorGreen { .. } => 2,
        }
    }
}
