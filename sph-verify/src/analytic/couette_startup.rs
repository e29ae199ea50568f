//! Start-up of plane Couette flow: fluid at rest between a fixed wall at y = 0 and a lid at
//! y = width that starts moving impulsively at t = 0.

use super::SERIES_TOLERANCE;
use super::error_function::error_function_complement;
use crate::ProfileReference;
use std::f64::consts::PI;

/// Diffusion numbers ν t / L² below this use the image series (fast at small t); above it the
/// Fourier series (fast at large t). Both need under ten terms at the switch.
const IMAGE_SERIES_LIMIT: f64 = 0.05;

/// Impulsively started Couette flow, Morris, Fox & Zhu 1997 (J. Comput. Phys. 136, eq. 22):
/// u(y,t) = V y/L + Σₙ 2V/(nπ) (−1)ⁿ sin(nπy/L) exp(−ν n²π² t/L²), n ≥ 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouetteStartup {
    /// Distance between the fixed wall (y = 0) and the lid (y = width), in m.
    pub width: f64,
    /// Speed of the lid for t > 0, in m/s.
    pub lid_speed: f64,
    /// Kinematic viscosity ν, in m²/s.
    pub kinematic_viscosity: f64,
}

impl CouetteStartup {
    /// The set-up of Morris, Fox & Zhu 1997: width 1e-3 m, lid 2.5e-5 m/s, ν = 1e-6 m²/s.
    pub fn morris_1997() -> Self {
        Self {
            width: 1e-3,
            lid_speed: 2.5e-5,
            kinematic_viscosity: 1e-6,
        }
    }

    /// Steady linear profile u(y) = V y / L.
    pub fn steady(&self, y: f64) -> f64 {
        self.lid_speed * y / self.width
    }

    /// Velocity u(y, t) for 0 ≤ y ≤ width; at t ≤ 0 the initial condition exactly (rest in
    /// the fluid, the lid speed at y ≥ width). Summed to [`SERIES_TOLERANCE`] × lid speed by
    /// whichever of [`Self::fourier_series`] and [`Self::image_series`] converges faster.
    pub fn velocity(&self, y: f64, t: f64) -> f64 {
        if t <= 0.0 {
            return if y >= self.width { self.lid_speed } else { 0.0 };
        }
        if self.kinematic_viscosity * t / (self.width * self.width) < IMAGE_SERIES_LIMIT {
            self.image_series(y, t)
        } else {
            self.fourier_series(y, t)
        }
    }

    /// The Fourier series of Morris, Fox & Zhu 1997 eq. 22, summed until the term bound
    /// 2V/(nπ) exp(−ν n²π² t/L²) falls below [`SERIES_TOLERANCE`] × V; needs t > 0 (slow
    /// for ν t / L² ≪ 1).
    pub fn fourier_series(&self, y: f64, t: f64) -> f64 {
        let decay = self.kinematic_viscosity * PI * PI * t / (self.width * self.width);
        let mut sum = self.steady(y);
        let mut n = 1.0_f64;
        let mut sign = -1.0; // (−1)ⁿ
        loop {
            let bound = 2.0 / (n * PI) * (-n * n * decay).exp();
            sum += self.lid_speed * bound * sign * (n * PI * y / self.width).sin();
            // A NaN bound (a NaN parameter) ends the series too: its sum is NaN.
            if bound.is_nan() || bound < SERIES_TOLERANCE {
                break;
            }
            n += 1.0;
            sign = -sign;
        }
        sum
    }

    /// The same solution by the method of images for the diffusion equation (Carslaw &
    /// Jaeger 1959 §2.5): u = V Σₖ [erfc(((2k+1)L − y)/(2√(νt))) − erfc(((2k+1)L + y)/(2√(νt)))],
    /// k ≥ 0, summed until the leading erfc falls below [`SERIES_TOLERANCE`]; needs t > 0.
    pub fn image_series(&self, y: f64, t: f64) -> f64 {
        let diffusion_length = 2.0 * (self.kinematic_viscosity * t).sqrt();
        let mut sum = 0.0;
        let mut k = 0.0_f64;
        loop {
            let offset = (2.0 * k + 1.0) * self.width;
            let leading = error_function_complement((offset - y) / diffusion_length);
            let trailing = error_function_complement((offset + y) / diffusion_length);
            sum += leading - trailing;
            if leading.is_nan() || leading < SERIES_TOLERANCE {
                break;
            }
            k += 1.0;
        }
        self.lid_speed * sum
    }
}

impl ProfileReference for CouetteStartup {
    fn value(&self, coordinate: f64, time: f64) -> f64 {
        self.velocity(coordinate, time)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flow() -> CouetteStartup {
        CouetteStartup::morris_1997()
    }

    fn sample_heights() -> Vec<f64> {
        (1..20).map(|i| f64::from(i) * 0.05e-3).collect()
    }

    #[test]
    fn couette_series_meets_initial_condition() {
        let flow = flow();
        for y in sample_heights() {
            assert_eq!(flow.velocity(y, 0.0), 0.0);
            // At a tiny time the fluid away from the lid has not moved yet.
            if y < 0.9e-3 {
                assert!(flow.velocity(y, 1e-6).abs() < 1e-12 * flow.lid_speed);
            }
        }
        assert_eq!(flow.velocity(flow.width, 0.0), flow.lid_speed);
    }

    #[test]
    fn couette_series_meets_boundary_conditions() {
        let flow = flow();
        for t in [1e-4, 0.01, 0.05, 0.3, 2.0] {
            assert!(flow.velocity(0.0, t).abs() < 1e-12 * flow.lid_speed);
            let at_lid = flow.velocity(flow.width, t);
            assert!(
                (at_lid - flow.lid_speed).abs() < 1e-11 * flow.lid_speed,
                "t={t}"
            );
        }
    }

    #[test]
    fn couette_series_reaches_steady_limit() {
        let flow = flow();
        // exp(−π² ν t / L²) at t = 5 s is 4e-22: the transient is gone.
        for y in sample_heights() {
            assert!((flow.velocity(y, 5.0) - flow.steady(y)).abs() < 1e-13 * flow.lid_speed);
        }
    }

    #[test]
    fn fourier_and_image_series_agree() {
        let flow = flow();
        for t in [0.005, 0.02, 0.05, 0.1, 0.3] {
            for y in sample_heights() {
                let fourier = flow.fourier_series(y, t);
                let images = flow.image_series(y, t);
                assert!(
                    (fourier - images).abs() < 1e-11 * flow.lid_speed,
                    "t={t} y={y}: {fourier} vs {images}"
                );
            }
        }
    }

    #[test]
    fn couette_series_satisfies_diffusion_equation() {
        let flow = flow();
        let dy = 2e-7;
        for t in [0.01, 0.0225, 0.05, 0.2] {
            let dt = 1e-3 * t;
            for y in sample_heights() {
                let time_derivative =
                    (flow.velocity(y, t + dt) - flow.velocity(y, t - dt)) / (2.0 * dt);
                let curvature = (flow.velocity(y + dy, t) - 2.0 * flow.velocity(y, t)
                    + flow.velocity(y - dy, t))
                    / (dy * dy);
                let residual = time_derivative - flow.kinematic_viscosity * curvature;
                // Scale V ν / L² = 2.5e-5 m/s²; central differences leave about 1e-5 of it.
                let scale = flow.lid_speed * flow.kinematic_viscosity / flow.width.powi(2);
                assert!(
                    residual.abs() < 1e-4 * scale,
                    "t={t} y={y} residual {residual}"
                );
            }
        }
    }
}
