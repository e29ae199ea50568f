//! Hydrostatic pressure in still water under gravity.

use crate::ProfileReference;

/// Hydrostatic gauge pressure p(y) = ρ g (y_surface − y) below the free surface, 0 above it
/// (Pascal's law; e.g. Batchelor 1967 §1.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydrostatic {
    /// Density ρ, in kg/m³.
    pub density: f64,
    /// Gravitational acceleration g (acting along −y), in m/s².
    pub gravity: f64,
    /// Height of the free surface, in m.
    pub surface_height: f64,
}

impl Hydrostatic {
    /// Gauge pressure p(y) = ρ g max(y_surface − y, 0), in Pa.
    pub fn pressure(&self, y: f64) -> f64 {
        self.density * self.gravity * (self.surface_height - y).max(0.0)
    }
}

impl ProfileReference for Hydrostatic {
    /// The pressure at height `coordinate`; still water does not change in time.
    fn value(&self, coordinate: f64, _time: f64) -> f64 {
        self.pressure(coordinate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hydrostatic_pressure_balances_gravity() {
        let water = Hydrostatic {
            density: 1000.0,
            gravity: 9.81,
            surface_height: 1e-3,
        };
        // dp/dy = −ρ g everywhere below the surface.
        for y in [0.0, 0.2e-3, 0.5e-3, 0.9e-3] {
            let dy = 1e-6;
            let gradient = (water.pressure(y + dy) - water.pressure(y - dy)) / (2.0 * dy);
            assert!((gradient + 1000.0 * 9.81).abs() < 1e-6);
        }
        assert_eq!(water.pressure(1e-3), 0.0);
        assert_eq!(water.pressure(2e-3), 0.0);
        // 1 mm of water weighs 9.81 Pa.
        assert!((water.pressure(0.0) - 9.81).abs() < 1e-12);
    }
}
