//! Linear (isothermal) equation of state.

/// Morris, Fox & Zhu (1997): p = c0²(ρ − ρ0).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Linear {
    /// Reference density ρ0, kg/m^D.
    pub reference_density: f64,
    /// Sound speed c0, m/s.
    pub sound_speed: f64,
}

impl Linear {
    /// p(ρ), Pa.
    #[inline]
    pub fn pressure(&self, density: f64) -> f64 {
        self.sound_speed * self.sound_speed * (density - self.reference_density)
    }
    /// ρ(p), kg/m^D.
    #[inline]
    pub fn density_from_pressure(&self, pressure: f64) -> f64 {
        self.reference_density + pressure / (self.sound_speed * self.sound_speed)
    }
}
