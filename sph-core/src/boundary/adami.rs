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

/// [`extrapolate_wall_values`] over any neighbour structure.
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
    scratch.resize(n, WallValues::of_no_fluid(Vector::<D>::zeros()));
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
                let mut sums = WallSums::default();
                neighbors.visit_neighbors(i, state.position, |j, offset, r2| {
                    if state.kind[j] != ParticleKind::Fluid {
                        return;
                    }
                    let weight = kernel.value(r2.sqrt());
                    sums.add(
                        j,
                        offset,
                        weight,
                        fields,
                        state.velocity,
                        &effective_gravity,
                    );
                });
                *values = sums.values(state.velocity[i]);
            });
    }
    for i in 0..n {
        if state.kind[i].is_wall() {
            set_wall_fields(i, scratch[i], settings, state, fields);
        }
    }
}

/// The sums of eq. 27–28 over one wall particle's fluid neighbours, added in ascending j.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WallSums<const D: usize> {
    weight: f64,
    pressure: f64,
    hydrostatic: f64,
    velocity: Vector<D>,
}

impl<const D: usize> Default for WallSums<D> {
    fn default() -> Self {
        Self {
            weight: 0.0,
            pressure: 0.0,
            hydrostatic: 0.0,
            velocity: Vector::<D>::zeros(),
        }
    }
}

impl<const D: usize> WallSums<D> {
    /// Adds fluid neighbour j at `offset` = r_wf = x_w − x_f with kernel value `weight`.
    #[inline(always)]
    pub(crate) fn add(
        &mut self,
        j: usize,
        offset: Vector<D>,
        weight: f64,
        fields: &ParticleFields<D>,
        velocity: &[Vector<D>],
        effective_gravity: &Vector<D>,
    ) {
        self.weight += weight;
        self.pressure += fields.pressure[j] * weight;
        self.hydrostatic += fields.density[j] * effective_gravity.dot(&offset) * weight;
        self.velocity += velocity[j] * weight;
    }

    /// The wall particle's values, given its own velocity.
    #[inline(always)]
    pub(crate) fn values(self, own_velocity: Vector<D>) -> WallValues<D> {
        if self.weight > 0.0 {
            WallValues {
                pressure: (self.pressure + self.hydrostatic) / self.weight,
                viscous_velocity: own_velocity * 2.0 - self.velocity / self.weight,
            }
        } else {
            WallValues::of_no_fluid(own_velocity)
        }
    }
}

impl<const D: usize> WallValues<D> {
    /// A wall particle with no fluid in reach: p = 0, its own velocity.
    pub(crate) fn of_no_fluid(own_velocity: Vector<D>) -> Self {
        Self {
            pressure: 0.0,
            viscous_velocity: own_velocity,
        }
    }
}

/// Wall particle i's fields from its extrapolated `values`: pressure (floored), density from
/// the equation of state, p/ρ², sound speed and the velocity viscosity sees.
#[inline(always)]
pub(crate) fn set_wall_fields<const D: usize>(
    i: usize,
    values: WallValues<D>,
    settings: &ModelSettings<D>,
    state: &StateView<'_, D>,
    fields: &mut ParticleFields<D>,
) {
    let eos = settings.equation_of_state;
    // A wall must not pull fluid in where the fluid's own equation cannot (clipped Tait).
    let pressure = eos.apply_pressure_floor(values.pressure);
    let density = eos.density_from_pressure(pressure, state.energy[i]);
    fields.pressure[i] = pressure;
    fields.density[i] = density;
    fields.pressure_over_density_squared[i] = pressure / (density * density);
    fields.sound_speed[i] = eos.sound_speed(density, state.energy[i]);
    fields.viscous_velocity[i] = values.viscous_velocity;
}
