//! Equations of state: pressure from density (and, for a gas, internal energy).

mod ideal_gas;
mod linear;
mod tait;

pub use ideal_gas::IdealGas;
pub use linear::Linear;
pub use tait::Tait;

/// The equation of state of a scene. Evaluated once per particle per rate evaluation, never
/// in the pair loop, so an enum costs nothing measurable.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum EquationOfState {
    /// Tait (Batchelor 1967; Monaghan 1994): p = B((ρ/ρ0)^7 − 1), B = ρ0 c0²/7.
    Tait(Tait),
    /// Tait with negative pressure clipped to zero: p = max(0, B((ρ/ρ0)^7 − 1)). For free
    /// surfaces, where tension would glue fluid to walls (the films LAMMPS leaves in the tank).
    TaitNonNegative(Tait),
    /// Linear (Morris et al. 1997): p = c0²(ρ − ρ0).
    Linear(Linear),
    /// Ideal gas: p = (γ − 1) ρ e.
    IdealGas(IdealGas),
}

/// Where [`EquationOfState::fill_fields`] writes, one entry per particle (all as long as
/// `pressure`).
pub(crate) struct StateFields<'a> {
    pub(crate) pressure: &'a mut [f64],
    pub(crate) pressure_over_density_squared: &'a mut [f64],
    pub(crate) sound_speed: &'a mut [f64],
    pub(crate) inverse_density: &'a mut [f64],
}

impl EquationOfState {
    /// Every particle's pressure p, p/ρ², sound speed and 1/ρ from its `density` and `energy`:
    /// the match on the equation is made once, outside the loop, so that the loop of a Tait
    /// liquid vectorises (its divisions and products side by side in vector lanes; per
    /// particle, with the match inside, it was a few per cent of a small channel's step). The
    /// same operations per particle as [`EquationOfState::pressure`] and
    /// [`EquationOfState::sound_speed`]: the same bits.
    #[inline]
    pub(crate) fn fill_fields(&self, density: &[f64], energy: &[f64], out: StateFields<'_>) {
        match self {
            EquationOfState::Tait(eos) => {
                fill(
                    density,
                    energy,
                    out,
                    |d, _| eos.pressure(d),
                    |d, _| eos.sound_speed(d),
                );
            }
            EquationOfState::TaitNonNegative(eos) => fill(
                density,
                energy,
                out,
                |d, _| eos.pressure(d).max(0.0),
                |d, _| eos.sound_speed(d),
            ),
            _ => fill(
                density,
                energy,
                out,
                |d, e| self.pressure(d, e),
                |d, e| self.sound_speed(d, e),
            ),
        }
    }

    /// Pressure, Pa.
    #[inline]
    pub fn pressure(&self, density: f64, energy: f64) -> f64 {
        match self {
            EquationOfState::Tait(eos) => eos.pressure(density),
            EquationOfState::TaitNonNegative(eos) => eos.pressure(density).max(0.0),
            EquationOfState::Linear(eos) => eos.pressure(density),
            EquationOfState::IdealGas(eos) => eos.pressure(density, energy),
        }
    }

    /// Density giving `pressure` (inverse, used for extrapolated wall pressure), kg/m^D.
    #[inline]
    pub fn density_from_pressure(&self, pressure: f64, energy: f64) -> f64 {
        match self {
            EquationOfState::Tait(eos) | EquationOfState::TaitNonNegative(eos) => {
                eos.density_from_pressure(pressure)
            }
            EquationOfState::Linear(eos) => eos.density_from_pressure(pressure),
            EquationOfState::IdealGas(eos) => eos.density_from_pressure(pressure, energy),
        }
    }

    /// Applies the equation's pressure floor to a pressure obtained otherwise (an extrapolated
    /// wall pressure): clipped Tait keeps it ≥ 0, the others leave it as it is.
    #[inline]
    pub fn apply_pressure_floor(&self, pressure: f64) -> f64 {
        match self {
            EquationOfState::TaitNonNegative(_) => pressure.max(0.0),
            _ => pressure,
        }
    }

    /// Local sound speed, m/s.
    #[inline]
    pub fn sound_speed(&self, density: f64, energy: f64) -> f64 {
        match self {
            EquationOfState::Tait(eos) | EquationOfState::TaitNonNegative(eos) => {
                eos.sound_speed(density)
            }
            EquationOfState::Linear(eos) => eos.sound_speed,
            EquationOfState::IdealGas(eos) => eos.sound_speed(energy),
        }
    }

    /// Reference density for liquids (the density band check is relative to it); `None` for a gas.
    pub fn reference_density(&self) -> Option<f64> {
        match self {
            EquationOfState::Tait(eos) | EquationOfState::TaitNonNegative(eos) => {
                Some(eos.reference_density)
            }
            EquationOfState::Linear(eos) => Some(eos.reference_density),
            EquationOfState::IdealGas(_) => None,
        }
    }

    /// Reference sound speed for liquids, m/s (for the time step); `None` for a gas.
    pub fn reference_sound_speed(&self) -> Option<f64> {
        match self {
            EquationOfState::Tait(eos) | EquationOfState::TaitNonNegative(eos) => {
                Some(eos.sound_speed)
            }
            EquationOfState::Linear(eos) => Some(eos.sound_speed),
            EquationOfState::IdealGas(_) => None,
        }
    }
}

/// The loop of [`EquationOfState::fill_fields`] for one equation's `pressure` and
/// `sound_speed`, every slice cut to one length (one bounds check serves them all).
#[inline(always)]
fn fill(
    density: &[f64],
    energy: &[f64],
    out: StateFields<'_>,
    pressure: impl Fn(f64, f64) -> f64,
    sound_speed: impl Fn(f64, f64) -> f64,
) {
    let n = out.pressure.len();
    let (density, energy) = (&density[..n], &energy[..n]);
    let pressure_over_density_squared = &mut out.pressure_over_density_squared[..n];
    let sound_speeds = &mut out.sound_speed[..n];
    let inverse_density = &mut out.inverse_density[..n];
    for k in 0..n {
        let (density, energy) = (density[k], energy[k]);
        let p = pressure(density, energy);
        out.pressure[k] = p;
        pressure_over_density_squared[k] = p / (density * density);
        sound_speeds[k] = sound_speed(density, energy);
        inverse_density[k] = 1.0 / density;
    }
}
