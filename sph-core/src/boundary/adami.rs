//! Adami, Hu & Adams (2012) wall values: extrapolated pressure and no-slip velocity.

use rayon::prelude::*;

use crate::dimension::Vector;
use crate::integrator::StateView;
use crate::kernel::Kernel;
use crate::model::ModelSettings;
use crate::neighbor_grid::{NeighborGrid, NeighborVisitor};
use crate::particles::ParticleKind;
use crate::terms::ParticleFields;

/// Values a wall particle takes from the fluid around it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallValues<const D: usize> {
    /// Extrapolated pressure, Pa.
    pub pressure: f64,
    /// Mirrored velocity seen by viscosity, m/s.
    pub viscous_velocity: Vector<D>,
}

/// Adami et al. (2012) eq. 27–28 and 22:
/// p_w = (Σ_f p_f W_wf + (g − a_w)·Σ_f ρ_f r_wf W_wf) / Σ_f W_wf, ρ_w = EOS⁻¹(p_w),
/// v_w(viscous) = 2 v_w − Σ_f v_f W_wf / Σ_f W_wf. A wall particle with no fluid in reach keeps
/// p = 0 and its own velocity.
pub fn extrapolate_wall_values<const D: usize, K: Kernel<D>>(
    grid: &NeighborGrid<D>,
    kernel: &K,
    state: &StateView<'_, D>,
    settings: &ModelSettings<D>,
    fields: &mut ParticleFields<D>,
    scratch: &mut Vec<WallValues<D>>,
) {
    extrapolate_wall_values_with(grid, kernel, state, settings, fields, scratch);
}

/// [`extrapolate_wall_values`] over any neighbour structure (the model's neighbour list).
pub(crate) fn extrapolate_wall_values_with<const D: usize, K: Kernel<D>, N: NeighborVisitor<D>>(
    neighbors: &N,
    kernel: &K,
    state: &StateView<'_, D>,
    settings: &ModelSettings<D>,
    fields: &mut ParticleFields<D>,
    scratch: &mut Vec<WallValues<D>>,
) {
    let n = state.position.len();
    let effective_gravity = settings.body_force - settings.wall_acceleration;
    scratch.resize(
        n,
        WallValues {
            pressure: 0.0,
            viscous_velocity: Vector::<D>::zeros(),
        },
    );
    {
        let fields: &ParticleFields<D> = fields;
        scratch
            .par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each(|(i, values)| {
                if !state.kind[i].is_wall() {
                    return;
                }
                let mut weight_sum = 0.0;
                let mut pressure_sum = 0.0;
                let mut hydrostatic_sum = 0.0;
                let mut velocity_sum = Vector::<D>::zeros();
                neighbors.visit_neighbors(i, state.position, |j, offset, r2| {
                    if state.kind[j] != ParticleKind::Fluid {
                        return;
                    }
                    let weight = kernel.value(r2.sqrt());
                    weight_sum += weight;
                    pressure_sum += fields.pressure[j] * weight;
                    // offset = x_w − x_f = r_wf.
                    hydrostatic_sum += fields.density[j] * effective_gravity.dot(&offset) * weight;
                    velocity_sum += state.velocity[j] * weight;
                });
                *values = if weight_sum > 0.0 {
                    WallValues {
                        pressure: (pressure_sum + hydrostatic_sum) / weight_sum,
                        viscous_velocity: state.velocity[i] * 2.0 - velocity_sum / weight_sum,
                    }
                } else {
                    WallValues {
                        pressure: 0.0,
                        viscous_velocity: state.velocity[i],
                    }
                };
            });
    }
    let eos = settings.equation_of_state;
    for i in 0..n {
        if !state.kind[i].is_wall() {
            continue;
        }
        let values = scratch[i];
        // A wall must not pull fluid in where the fluid's own equation cannot (clipped Tait).
        let pressure = eos.apply_pressure_floor(values.pressure);
        let density = eos.density_from_pressure(pressure, state.energy[i]);
        fields.pressure[i] = pressure;
        fields.density[i] = density;
        fields.pressure_over_density_squared[i] = pressure / (density * density);
        fields.sound_speed[i] = eos.sound_speed(density, state.energy[i]);
        fields.viscous_velocity[i] = values.viscous_velocity;
    }
}
