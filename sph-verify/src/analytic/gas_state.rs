//! A primitive state of an ideal gas: density, velocity, pressure.

/// Primitive variables (ρ, u, p) of a one-dimensional ideal-gas state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasState {
    /// Density ρ.
    pub density: f64,
    /// Velocity u along the tube.
    pub velocity: f64,
    /// Pressure p.
    pub pressure: f64,
}

impl GasState {
    /// Speed of sound c = √(γ p / ρ) for the ratio of specific heats `gamma`.
    pub fn sound_speed(&self, gamma: f64) -> f64 {
        (gamma * self.pressure / self.density).sqrt()
    }
}
