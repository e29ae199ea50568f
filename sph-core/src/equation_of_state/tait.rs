//! Tait equation of state for water.

/// Tait (Batchelor 1967; Monaghan 1994): p = B((ρ/ρ0)^7 − 1), B = ρ0 c0²/7.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tait {
    /// Reference density ρ0, kg/m^D.
    pub reference_density: f64,
    /// Reference sound speed c0, m/s.
    pub sound_speed: f64,
}

impl Tait {
    /// B = ρ0 c0²/7, Pa.
    pub fn stiffness(&self) -> f64 {
        self.reference_density * self.sound_speed * self.sound_speed / 7.0
    }
    /// p(ρ), Pa. Negative pressures are kept (as LAMMPS does).
    #[inline]
    pub fn pressure(&self, density: f64) -> f64 {
        let ratio = density / self.reference_density;
        let cube = ratio * ratio * ratio;
        self.stiffness() * (cube * cube * ratio - 1.0)
    }
    /// ρ(p), kg/m^D.
    #[inline]
    pub fn density_from_pressure(&self, pressure: f64) -> f64 {
        self.reference_density * (pressure / self.stiffness() + 1.0).max(0.0).powf(1.0 / 7.0)
    }
    /// c(ρ) = c0 (ρ/ρ0)³, m/s.
    #[inline]
    pub fn sound_speed(&self, density: f64) -> f64 {
        let ratio = density / self.reference_density;
        self.sound_speed * ratio * ratio * ratio
    }
}
