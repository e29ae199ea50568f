//! The decaying Taylor–Green vortex in a doubly periodic square box.

use std::f64::consts::PI;

/// Taylor–Green vortex, Taylor & Green 1937 (2D exact Navier–Stokes solution), k = 2π/L:
/// u = U sin(kx) cos(ky) e^(−2νk²t), v = −U cos(kx) sin(ky) e^(−2νk²t),
/// p = ρU²/4 (cos 2kx + cos 2ky) e^(−4νk²t).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaylorGreen {
    /// Velocity amplitude U, in m/s.
    pub velocity_scale: f64,
    /// Side L of the periodic box, in m.
    pub length: f64,
    /// Kinematic viscosity ν, in m²/s.
    pub kinematic_viscosity: f64,
}

impl TaylorGreen {
    fn wavenumber(&self) -> f64 {
        2.0 * PI / self.length
    }

    /// Velocity decay rate 2νk² = 8π²ν/L², in 1/s.
    pub fn velocity_decay_rate(&self) -> f64 {
        2.0 * self.kinematic_viscosity * self.wavenumber().powi(2)
    }

    /// Velocity [u, v] at (x, y) and time t, in m/s.
    pub fn velocity(&self, x: f64, y: f64, t: f64) -> [f64; 2] {
        let k = self.wavenumber();
        let amplitude = self.velocity_scale * (-self.velocity_decay_rate() * t).exp();
        [
            amplitude * (k * x).sin() * (k * y).cos(),
            -amplitude * (k * x).cos() * (k * y).sin(),
        ]
    }

    /// Pressure p = ρU²/4 (cos 2kx + cos 2ky) e^(−4νk²t) for a fluid of `density`, in Pa.
    pub fn pressure(&self, density: f64, x: f64, y: f64, t: f64) -> f64 {
        let k = self.wavenumber();
        density * self.velocity_scale.powi(2) / 4.0
            * ((2.0 * k * x).cos() + (2.0 * k * y).cos())
            * (-2.0 * self.velocity_decay_rate() * t).exp()
    }

    /// Kinetic energy relative to t = 0: E(t)/E(0) = e^(−4νk²t).
    pub fn kinetic_energy_ratio(&self, t: f64) -> f64 {
        (-2.0 * self.velocity_decay_rate() * t).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vortex() -> TaylorGreen {
        TaylorGreen {
            velocity_scale: 1.0,
            length: 1.0,
            kinematic_viscosity: 0.01,
        }
    }

    fn sample_points() -> Vec<(f64, f64)> {
        vec![(0.1, 0.2), (0.37, 0.81), (0.5, 0.05), (0.93, 0.66)]
    }

    #[test]
    fn taylor_green_velocity_is_divergence_free() {
        let vortex = vortex();
        let d = 1e-5;
        for (x, y) in sample_points() {
            let divergence = (vortex.velocity(x + d, y, 0.3)[0]
                - vortex.velocity(x - d, y, 0.3)[0]
                + vortex.velocity(x, y + d, 0.3)[1]
                - vortex.velocity(x, y - d, 0.3)[1])
                / (2.0 * d);
            assert!(divergence.abs() < 1e-8);
        }
    }

    #[test]
    fn taylor_green_satisfies_navier_stokes() {
        // ∂u/∂t + (u·∇)u = −∇p/ρ + ν∇²u, checked by central differences.
        let vortex = vortex();
        let density = 1000.0;
        let (d, dt, t) = (1e-4, 1e-4, 0.4);
        for (x, y) in sample_points() {
            let u = vortex.velocity(x, y, t);
            let velocity = |x: f64, y: f64, t: f64| vortex.velocity(x, y, t);
            for component in 0..2 {
                let time_derivative = (velocity(x, y, t + dt)[component]
                    - velocity(x, y, t - dt)[component])
                    / (2.0 * dt);
                let d_dx = (velocity(x + d, y, t)[component] - velocity(x - d, y, t)[component])
                    / (2.0 * d);
                let d_dy = (velocity(x, y + d, t)[component] - velocity(x, y - d, t)[component])
                    / (2.0 * d);
                let laplacian = (velocity(x + d, y, t)[component]
                    + velocity(x - d, y, t)[component]
                    + velocity(x, y + d, t)[component]
                    + velocity(x, y - d, t)[component]
                    - 4.0 * u[component])
                    / (d * d);
                let pressure_gradient = if component == 0 {
                    (vortex.pressure(density, x + d, y, t) - vortex.pressure(density, x - d, y, t))
                        / (2.0 * d)
                } else {
                    (vortex.pressure(density, x, y + d, t) - vortex.pressure(density, x, y - d, t))
                        / (2.0 * d)
                };
                let residual =
                    time_derivative + u[0] * d_dx + u[1] * d_dy + pressure_gradient / density
                        - vortex.kinematic_viscosity * laplacian;
                assert!(residual.abs() < 1e-5, "component {component}: {residual}");
            }
        }
    }

    #[test]
    fn kinetic_energy_decays_as_integrated_velocity_squared() {
        // Mean of |u|² over a periodic grid, compared at two times, against the closed rate.
        let vortex = vortex();
        let points = 32;
        let mean_square = |t: f64| {
            let mut sum = 0.0;
            for i in 0..points {
                for j in 0..points {
                    let x = (f64::from(i) + 0.5) / f64::from(points);
                    let y = (f64::from(j) + 0.5) / f64::from(points);
                    let [u, v] = vortex.velocity(x, y, t);
                    sum += u * u + v * v;
                }
            }
            sum
        };
        let ratio = mean_square(2.0) / mean_square(0.0);
        assert!((ratio - vortex.kinetic_energy_ratio(2.0)).abs() < 1e-12);
        assert!(
            (vortex.kinetic_energy_ratio(1.0) - (-16.0 * PI * PI * 0.01_f64).exp()).abs() < 1e-15
        );
    }
}
