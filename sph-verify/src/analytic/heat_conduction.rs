//! One-dimensional heat conduction from a temperature step in an infinite medium.

use super::error_function::error_function_complement;
use crate::ProfileReference;

/// Temperature step in an infinite slab, Carslaw & Jaeger 1959 §2.4:
/// T(x,t) = T_L + (T_R − T_L) · ½ erfc(−(x − x0) / (2√(αt))), solving ∂T/∂t = α ∂²T/∂x².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeatConduction {
    /// Temperature for x < x0 at t = 0 (and far left for all t).
    pub left_temperature: f64,
    /// Temperature for x > x0 at t = 0 (and far right for all t).
    pub right_temperature: f64,
    /// Thermal diffusivity α, in m²/s.
    pub diffusivity: f64,
    /// Position x0 of the initial step.
    pub interface: f64,
}

impl HeatConduction {
    /// Temperature at `x` and `t`; at t ≤ 0 the step itself, with the mean at x = x0.
    pub fn temperature(&self, x: f64, t: f64) -> f64 {
        let jump = self.right_temperature - self.left_temperature;
        if t <= 0.0 {
            return if x < self.interface {
                self.left_temperature
            } else if x > self.interface {
                self.right_temperature
            } else {
                self.left_temperature + 0.5 * jump
            };
        }
        let similarity = (x - self.interface) / (2.0 * (self.diffusivity * t).sqrt());
        self.left_temperature + jump * 0.5 * error_function_complement(-similarity)
    }
}

/// A hot layer `lower < x < upper` in a slab periodic with `length`, diffusing:
/// T = T_c + (T_h − T_c) Σₖ [Φ(x − lower − kL) − Φ(x − upper − kL)] over the images
/// k = −1, 0, 1, Φ the unit [`HeatConduction`] step (exact while the fronts' reach, a few
/// √(αt), stays below L).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicHotLayer {
    /// The slab's period L, m.
    pub length: f64,
    /// The layer's lower face at t = 0, m.
    pub lower: f64,
    /// The layer's upper face at t = 0, m.
    pub upper: f64,
    /// Temperature outside the layer at t = 0, K.
    pub cold_temperature: f64,
    /// Temperature inside it at t = 0, K.
    pub hot_temperature: f64,
    /// Thermal diffusivity α, m²/s.
    pub diffusivity: f64,
}

impl PeriodicHotLayer {
    /// Temperature at `x` and `t`.
    pub fn temperature(&self, x: f64, t: f64) -> f64 {
        let step = |interface: f64| HeatConduction {
            left_temperature: 0.0,
            right_temperature: 1.0,
            diffusivity: self.diffusivity,
            interface,
        };
        let mut fraction = 0.0;
        for image in [-1.0, 0.0, 1.0] {
            let shift = image * self.length;
            fraction += step(self.lower + shift).temperature(x, t)
                - step(self.upper + shift).temperature(x, t);
        }
        self.cold_temperature + (self.hot_temperature - self.cold_temperature) * fraction
    }
}

impl ProfileReference for PeriodicHotLayer {
    fn value(&self, coordinate: f64, time: f64) -> f64 {
        self.temperature(coordinate, time)
    }
}

impl ProfileReference for HeatConduction {
    fn value(&self, coordinate: f64, time: f64) -> f64 {
        self.temperature(coordinate, time)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step() -> HeatConduction {
        HeatConduction {
            left_temperature: 300.0,
            right_temperature: 400.0,
            diffusivity: 1e-5,
            interface: 0.0,
        }
    }

    #[test]
    fn heat_solution_meets_initial_step_and_far_field() {
        let step = step();
        assert_eq!(step.temperature(-1e-3, 0.0), 300.0);
        assert_eq!(step.temperature(1e-3, 0.0), 400.0);
        assert_eq!(step.temperature(0.0, 0.0), 350.0);
        // Very early the step is still sharp a few diffusion lengths away.
        assert!((step.temperature(-1e-3, 1e-6) - 300.0).abs() < 1e-12);
        // The interface holds the mean temperature for all t.
        assert!((step.temperature(0.0, 10.0) - 350.0).abs() < 1e-12);
    }

    #[test]
    fn heat_solution_satisfies_diffusion_equation() {
        let step = step();
        let dx = 1e-5;
        for t in [0.5, 2.0, 10.0] {
            let dt = 1e-3 * t;
            for x in [-0.02, -0.005, 0.0, 0.003, 0.011] {
                let time_derivative =
                    (step.temperature(x, t + dt) - step.temperature(x, t - dt)) / (2.0 * dt);
                let curvature = (step.temperature(x + dx, t) - 2.0 * step.temperature(x, t)
                    + step.temperature(x - dx, t))
                    / (dx * dx);
                let residual = time_derivative - step.diffusivity * curvature;
                // Scale: ΔT / t, the size of ∂T/∂t at the interface.
                assert!(residual.abs() < 1e-4 * 100.0 / t, "t={t} x={x}: {residual}");
            }
        }
    }

    #[test]
    fn heat_flowing_right_equals_heat_lost_left() {
        // ∫ (T − T_step) dx = 0: the step's antisymmetry conserves heat.
        let step = step();
        let (t, cells, half_width) = (5.0, 20_000, 0.05);
        let mut excess = 0.0;
        for i in 0..cells {
            let x = -half_width + (f64::from(i) + 0.5) * 2.0 * half_width / f64::from(cells);
            let initial = if x < 0.0 { 300.0 } else { 400.0 };
            excess += (step.temperature(x, t) - initial) * 2.0 * half_width / f64::from(cells);
        }
        assert!(excess.abs() < 1e-9);
    }
}
