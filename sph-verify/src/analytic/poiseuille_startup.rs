//! Start-up of plane Poiseuille flow: fluid at rest between two fixed walls at y = 0 and
//! y = width, driven from t = 0 by a uniform body force along the channel.

use super::SERIES_TOLERANCE;
use crate::ProfileReference;
use std::f64::consts::PI;

/// Body-force-driven start-up flow, Morris, Fox & Zhu 1997 (J. Comput. Phys. 136, eq. 21):
/// u(y,t) = F y (L−y)/(2ν) − Σₙ 4FL²/(νπ³(2n+1)³) sin((2n+1)πy/L) exp(−(2n+1)²π²νt/L²), n ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoiseuilleStartup {
    /// Distance between the walls at y = 0 and y = width, in m.
    pub width: f64,
    /// Body force per unit mass F along the channel, in m/s².
    pub body_force: f64,
    /// Kinematic viscosity ν, in m²/s.
    pub kinematic_viscosity: f64,
}

impl PoiseuilleStartup {
    /// The set-up of Morris, Fox & Zhu 1997: width 1e-3 m, F = 2e-4 m/s², ν = 1e-6 m²/s
    /// (steady centre speed 2.5e-5 m/s).
    pub fn morris_1997() -> Self {
        Self {
            width: 1e-3,
            body_force: 2e-4,
            kinematic_viscosity: 1e-6,
        }
    }

    /// Steady parabola u(y) = F y (L − y) / (2ν).
    pub fn steady(&self, y: f64) -> f64 {
        self.body_force * y * (self.width - y) / (2.0 * self.kinematic_viscosity)
    }

    /// Steady centre speed u_max = F L² / (8ν).
    pub fn centre_speed_steady(&self) -> f64 {
        self.body_force * self.width * self.width / (8.0 * self.kinematic_viscosity)
    }

    /// Velocity u(y, t) for 0 ≤ y ≤ width; 0 (the initial condition) at t ≤ 0. The series
    /// stops at the first term whose bound 4FL²/(νπ³k³) exp(−k²π²νt/L²) falls below
    /// [`SERIES_TOLERANCE`] × u_max, so at most about 5000 terms even as t → 0.
    pub fn velocity(&self, y: f64, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let decay = self.kinematic_viscosity * PI * PI * t / (self.width * self.width);
        let amplitude = 4.0 * self.body_force * self.width * self.width
            / (self.kinematic_viscosity * PI.powi(3));
        let threshold = SERIES_TOLERANCE * self.centre_speed_steady();
        let mut sum = self.steady(y);
        let mut k = 1.0_f64; // k = 2n + 1
        loop {
            let bound = amplitude / (k * k * k) * (-k * k * decay).exp();
            sum -= bound * (k * PI * y / self.width).sin();
            // A NaN bound (a NaN parameter) ends the series too: its sum is NaN.
            if bound.is_nan() || bound < threshold {
                break;
            }
            k += 2.0;
        }
        sum
    }
}

impl ProfileReference for PoiseuilleStartup {
    fn value(&self, coordinate: f64, time: f64) -> f64 {
        self.velocity(coordinate, time)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nan_parameter_gives_a_nan_velocity_and_ends_the_series() {
        let flow = PoiseuilleStartup {
            width: 1e-3,
            body_force: f64::NAN,
            kinematic_viscosity: 1e-6,
        };
        assert!(flow.velocity(5e-4, 0.1).is_nan());
    }

    fn flow() -> PoiseuilleStartup {
        PoiseuilleStartup::morris_1997()
    }

    fn sample_heights() -> Vec<f64> {
        (1..20).map(|i| f64::from(i) * 0.05e-3).collect()
    }

    #[test]
    fn steady_centre_speed_is_the_published_value() {
        // Morris, Fox & Zhu 1997 quote u_max = 2.5e-5 m/s for this set-up.
        assert!((flow().centre_speed_steady() - 2.5e-5).abs() < 1e-18);
        assert!((flow().steady(0.5e-3) - 2.5e-5).abs() < 1e-18);
    }

    #[test]
    fn poiseuille_series_meets_initial_condition() {
        let flow = flow();
        for y in sample_heights() {
            assert_eq!(flow.velocity(y, 0.0), 0.0);
            // Far from the walls (10 diffusion lengths √(νt)) the fluid accelerates freely.
            let t = 1e-4;
            if (0.2e-3..=0.8e-3).contains(&y) {
                let free = flow.body_force * t;
                assert!((flow.velocity(y, t) - free).abs() < 1e-9 * flow.centre_speed_steady());
            }
        }
    }

    #[test]
    fn poiseuille_series_meets_wall_conditions() {
        let flow = flow();
        for t in [1e-3, 0.05, 0.5] {
            assert!(flow.velocity(0.0, t).abs() < 1e-15);
            assert!(flow.velocity(flow.width, t).abs() < 1e-11 * flow.centre_speed_steady());
        }
    }

    #[test]
    fn poiseuille_series_reaches_steady_limit() {
        let flow = flow();
        for y in sample_heights() {
            let difference = flow.velocity(y, 5.0) - flow.steady(y);
            assert!(difference.abs() < 1e-12 * flow.centre_speed_steady());
        }
    }

    #[test]
    fn poiseuille_series_satisfies_momentum_equation() {
        let flow = flow();
        let dy = 2e-7;
        for t in [0.01, 0.0225, 0.1125, 0.5] {
            let dt = 1e-3 * t;
            for y in sample_heights() {
                let time_derivative =
                    (flow.velocity(y, t + dt) - flow.velocity(y, t - dt)) / (2.0 * dt);
                let curvature = (flow.velocity(y + dy, t) - 2.0 * flow.velocity(y, t)
                    + flow.velocity(y - dy, t))
                    / (dy * dy);
                let residual =
                    time_derivative - flow.kinematic_viscosity * curvature - flow.body_force;
                assert!(
                    residual.abs() < 1e-4 * flow.body_force,
                    "t={t} y={y} residual {residual}"
                );
            }
        }
    }
}
