//! Ideal-gas equation of state (for the shock tube).

/// Ideal gas: p = (γ − 1) ρ e, c = √(γ (γ − 1) e).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IdealGas {
    /// Adiabatic index γ.
    pub adiabatic_index: f64,
}

impl IdealGas {
    /// p(ρ, e), Pa.
    #[inline]
    pub fn pressure(&self, density: f64, energy: f64) -> f64 {
        (self.adiabatic_index - 1.0) * density * energy
    }
    /// ρ(p, e), kg/m^D.
    #[inline]
    pub fn density_from_pressure(&self, pressure: f64, energy: f64) -> f64 {
        pressure / ((self.adiabatic_index - 1.0) * energy.max(f64::MIN_POSITIVE))
    }
    /// c(e), m/s.
    #[inline]
    pub fn sound_speed(&self, energy: f64) -> f64 {
        (self.adiabatic_index * (self.adiabatic_index - 1.0) * energy.max(0.0)).sqrt()
    }
}
