//! The exact solution of the Riemann problem for the Euler equations of an ideal gas, with
//! Sod's shock tube as the default.

use super::gas_state::GasState;
use super::star_state::StarState;
use crate::VerifyError;

/// Exact Riemann solver for the 1D Euler equations of an ideal gas, Toro 2009 ("Riemann
/// Solvers and Numerical Methods for Fluid Dynamics", ch. 4): Newton iteration on
/// f_L(p) + f_R(p) + u_R − u_L = 0 for p*, then sampling of the self-similar solution in x/t.
/// Default: Sod 1978, (ρ, u, p) = (1, 0, 1) left and (0.125, 0, 0.1) right, γ = 1.4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SodShockTube {
    /// Ratio of specific heats γ.
    pub gamma: f64,
    /// State left of the interface at t = 0.
    pub left: GasState,
    /// State right of the interface at t = 0.
    pub right: GasState,
    /// Position x0 of the initial discontinuity.
    pub interface: f64,
}

impl Default for SodShockTube {
    /// Sod's tube on [0, 1] with the diaphragm at x0 = 0.5.
    fn default() -> Self {
        Self::sod(0.5)
    }
}

impl SodShockTube {
    /// Sod's test (Sod 1978, Toro test 1) with the diaphragm at `interface`.
    pub fn sod(interface: f64) -> Self {
        Self {
            gamma: 1.4,
            left: GasState {
                density: 1.0,
                velocity: 0.0,
                pressure: 1.0,
            },
            right: GasState {
                density: 0.125,
                velocity: 0.0,
                pressure: 0.1,
            },
            interface,
        }
    }

    /// The star region: p* by Newton iteration to 1e-14 relative change (Toro §4.3.2, start
    /// from the PVRS guess), u* = (u_L + u_R)/2 + (f_R(p*) − f_L(p*))/2, and the densities
    /// each side of the contact from the shock (Rankine–Hugoniot) or isentropic relation.
    /// Errors on non-positive states and on data that would create vacuum.
    pub fn star_state(&self) -> Result<StarState, VerifyError> {
        for (parameter, value) in [
            ("left.density", self.left.density),
            ("left.pressure", self.left.pressure),
            ("right.density", self.right.density),
            ("right.pressure", self.right.pressure),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(VerifyError::InvalidParameter {
                    parameter,
                    value,
                    expected: "a positive finite density and pressure",
                });
            }
        }
        if self.gamma.is_nan() || self.gamma <= 1.0 {
            return Err(VerifyError::InvalidParameter {
                parameter: "gamma",
                value: self.gamma,
                expected: "gamma > 1",
            });
        }
        let gamma = self.gamma;
        let (left, right) = (self.left, self.right);
        let (left_sound, right_sound) = (left.sound_speed(gamma), right.sound_speed(gamma));
        let velocity_jump = right.velocity - left.velocity;
        let vacuum_limit = 2.0 * (left_sound + right_sound) / (gamma - 1.0);
        if velocity_jump >= vacuum_limit {
            return Err(VerifyError::InvalidParameter {
                parameter: "right.velocity - left.velocity",
                value: velocity_jump,
                expected: "less than 2 (c_L + c_R)/(γ − 1): these states create vacuum",
            });
        }
        let primitive_guess = 0.5 * (left.pressure + right.pressure)
            - 0.125 * velocity_jump * (left.density + right.density) * (left_sound + right_sound);
        let mut pressure = primitive_guess.max(1e-8 * left.pressure.min(right.pressure));
        for _ in 0..100 {
            let (left_value, left_slope) = pressure_function(pressure, left, gamma);
            let (right_value, right_slope) = pressure_function(pressure, right, gamma);
            let next =
                pressure - (left_value + right_value + velocity_jump) / (left_slope + right_slope);
            let next = next.max(1e-8 * pressure);
            let change = 2.0 * (next - pressure).abs() / (next + pressure);
            pressure = next;
            if change < 1e-14 {
                break;
            }
        }
        let (left_value, _) = pressure_function(pressure, left, gamma);
        let (right_value, _) = pressure_function(pressure, right, gamma);
        Ok(StarState {
            pressure,
            velocity: 0.5 * (left.velocity + right.velocity) + 0.5 * (right_value - left_value),
            density_left: star_density(pressure, left, gamma),
            density_right: star_density(pressure, right, gamma),
        })
    }

    /// Speed of the right-moving shock S_R = u_R + c_R √((γ+1)/(2γ) p*/p_R + (γ−1)/(2γ))
    /// (Toro eq. 4.59), or `None` when the right wave is a rarefaction or the data are invalid.
    pub fn right_shock_speed(&self) -> Option<f64> {
        let star = self.star_state().ok()?;
        (star.pressure > self.right.pressure)
            .then(|| shock_speed(star.pressure, self.right, self.gamma, 1.0))
    }

    /// Speed of the left-moving shock S_L = u_L − c_L √((γ+1)/(2γ) p*/p_L + (γ−1)/(2γ))
    /// (Toro eq. 4.52), or `None` when the left wave is a rarefaction or the data are invalid.
    pub fn left_shock_speed(&self) -> Option<f64> {
        let star = self.star_state().ok()?;
        (star.pressure > self.left.pressure)
            .then(|| shock_speed(star.pressure, self.left, self.gamma, -1.0))
    }

    /// (density, velocity, pressure) at position `x` and time `t` (Toro §4.5 sampling in
    /// x/t); the initial discontinuity at t ≤ 0 (left state at x < x0, right state at x ≥ x0);
    /// NaN for invalid or vacuum-creating data (see [`Self::star_state`]).
    pub fn state(&self, x: f64, t: f64) -> (f64, f64, f64) {
        let chosen = if t <= 0.0 {
            if x < self.interface {
                self.left
            } else {
                self.right
            }
        } else {
            match self.star_state() {
                Ok(star) => self.sample(star, (x - self.interface) / t),
                Err(_) => GasState {
                    density: f64::NAN,
                    velocity: f64::NAN,
                    pressure: f64::NAN,
                },
            }
        };
        (chosen.density, chosen.velocity, chosen.pressure)
    }

    /// The solution along the ray x/t = `speed` (Toro 2009 §4.5, Fig. 4.14).
    fn sample(&self, star: StarState, speed: f64) -> GasState {
        let gamma = self.gamma;
        if speed <= star.velocity {
            self.sample_side(star, speed, self.left, star.density_left, -1.0, gamma)
        } else {
            self.sample_side(star, speed, self.right, star.density_right, 1.0, gamma)
        }
    }

    /// One side of the contact; `direction` is −1 for the left wave, +1 for the right wave,
    /// so a single body serves both mirror-image cases.
    fn sample_side(
        &self,
        star: StarState,
        speed: f64,
        outer: GasState,
        star_density: f64,
        direction: f64,
        gamma: f64,
    ) -> GasState {
        let star_side = GasState {
            density: star_density,
            velocity: star.velocity,
            pressure: star.pressure,
        };
        // `beyond(a, b)` is "a lies further out than b" on this side of the contact.
        let beyond = |a: f64, b: f64| if direction < 0.0 { a <= b } else { a >= b };
        if star.pressure > outer.pressure {
            let shock = shock_speed(star.pressure, outer, gamma, direction);
            return if beyond(speed, shock) {
                outer
            } else {
                star_side
            };
        }
        let outer_sound = outer.sound_speed(gamma);
        let head = outer.velocity + direction * outer_sound;
        if beyond(speed, head) {
            return outer;
        }
        let star_sound =
            outer_sound * (star.pressure / outer.pressure).powf((gamma - 1.0) / (2.0 * gamma));
        let tail = star.velocity + direction * star_sound;
        if !beyond(speed, tail) {
            return star_side;
        }
        // Inside the fan (Toro eqs. 4.56 and 4.63).
        let factor = 2.0 / (gamma + 1.0);
        let velocity =
            factor * (-direction * outer_sound + 0.5 * (gamma - 1.0) * outer.velocity + speed);
        let sound =
            factor * (outer_sound - direction * 0.5 * (gamma - 1.0) * (outer.velocity - speed));
        let ratio = sound / outer_sound;
        GasState {
            density: outer.density * ratio.powf(2.0 / (gamma - 1.0)),
            velocity,
            pressure: outer.pressure * ratio.powf(2.0 * gamma / (gamma - 1.0)),
        }
    }
}

/// f_K(p) and f_K'(p) of Toro eqs. 4.6–4.7: shock branch for p > p_K, rarefaction otherwise.
fn pressure_function(pressure: f64, state: GasState, gamma: f64) -> (f64, f64) {
    if pressure > state.pressure {
        let a = 2.0 / ((gamma + 1.0) * state.density);
        let b = (gamma - 1.0) / (gamma + 1.0) * state.pressure;
        let root = (a / (pressure + b)).sqrt();
        let value = (pressure - state.pressure) * root;
        let slope = root * (1.0 - (pressure - state.pressure) / (2.0 * (b + pressure)));
        (value, slope)
    } else {
        let sound = state.sound_speed(gamma);
        let ratio = pressure / state.pressure;
        let value = 2.0 * sound / (gamma - 1.0) * (ratio.powf((gamma - 1.0) / (2.0 * gamma)) - 1.0);
        let slope = ratio.powf(-(gamma + 1.0) / (2.0 * gamma)) / (state.density * sound);
        (value, slope)
    }
}

/// Density behind the wave facing `state`: shock (Toro 4.50) or isentropic rarefaction (4.53).
fn star_density(pressure: f64, state: GasState, gamma: f64) -> f64 {
    let ratio = pressure / state.pressure;
    if pressure > state.pressure {
        let g = (gamma - 1.0) / (gamma + 1.0);
        state.density * (ratio + g) / (g * ratio + 1.0)
    } else {
        state.density * ratio.powf(1.0 / gamma)
    }
}

/// Shock speed u_K + direction · c_K √((γ+1)/(2γ) p*/p_K + (γ−1)/(2γ)) (Toro 4.52, 4.59).
fn shock_speed(pressure: f64, state: GasState, gamma: f64, direction: f64) -> f64 {
    let ratio = pressure / state.pressure;
    state.velocity
        + direction
            * state.sound_speed(gamma)
            * ((gamma + 1.0) / (2.0 * gamma) * ratio + (gamma - 1.0) / (2.0 * gamma)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sod_star_state_matches_toro_table() {
        // Toro 2009, Table 4.3, test 1: p* = 0.30313, u* = 0.92745, ρ*L = 0.42632, ρ*R = 0.26557.
        let star = SodShockTube::default()
            .star_state()
            .expect("valid Sod data");
        assert!((star.pressure - 0.30313).abs() < 5e-6);
        assert!((star.velocity - 0.92745).abs() < 5e-6);
        assert!((star.density_left - 0.42632).abs() < 5e-6);
        assert!((star.density_right - 0.26557).abs() < 5e-6);
    }

    #[test]
    fn sod_shock_satisfies_rankine_hugoniot() {
        let tube = SodShockTube::default();
        let gamma = tube.gamma;
        let speed = tube.right_shock_speed().expect("Sod has a right shock");
        let t = 0.2;
        let shock = tube.interface + speed * t;
        let (ahead, behind) = (tube.state(shock + 1e-9, t), tube.state(shock - 1e-9, t));
        let fluxes = |(density, velocity, pressure): (f64, f64, f64)| {
            let energy = pressure / (gamma - 1.0) + 0.5 * density * velocity * velocity;
            [
                density * (velocity - speed),
                density * velocity * (velocity - speed) + pressure,
                energy * (velocity - speed) + pressure * velocity,
            ]
        };
        let (flux_ahead, flux_behind) = (fluxes(ahead), fluxes(behind));
        for (a, b) in flux_ahead.iter().zip(&flux_behind) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        assert!(behind.2 > ahead.2, "pressure jumps up across the shock");
    }

    #[test]
    fn sod_solution_conserves_mass_momentum_and_energy() {
        // On [0, 1] with closed ends far from the waves: mass and energy stay at their initial
        // totals and momentum grows by (p_L − p_R) t.
        let tube = SodShockTube::default();
        let (t, cells) = (0.2, 100_000);
        let (mut mass, mut momentum, mut energy) = (0.0, 0.0, 0.0);
        for i in 0..cells {
            let x = (f64::from(i) + 0.5) / f64::from(cells);
            let (density, velocity, pressure) = tube.state(x, t);
            mass += density / f64::from(cells);
            momentum += density * velocity / f64::from(cells);
            energy += (pressure / 0.4 + 0.5 * density * velocity * velocity) / f64::from(cells);
        }
        assert!((mass - 0.5625).abs() < 1e-5, "mass {mass}");
        assert!((momentum - 0.9 * t).abs() < 1e-5, "momentum {momentum}");
        assert!((energy - 1.375).abs() < 1e-5, "energy {energy}");
    }

    #[test]
    fn rarefaction_fan_is_continuous_and_isentropic() {
        let tube = SodShockTube::default();
        let t = 0.2;
        let entropy = |(density, _, pressure): (f64, f64, f64)| pressure / density.powf(1.4);
        let initial = entropy(tube.state(0.0, t));
        let c_left = tube.left.sound_speed(1.4);
        for speed in [-c_left + 1e-9, -0.9, -0.5, -0.1] {
            let x = tube.interface + speed * t;
            assert!((entropy(tube.state(x, t)) - initial).abs() < 1e-12);
        }
        let head = tube.interface - c_left * t;
        let (just_outside, just_inside) =
            (tube.state(head - 1e-10, t), tube.state(head + 1e-10, t));
        assert!((just_outside.0 - just_inside.0).abs() < 1e-8);
    }

    #[test]
    fn initial_condition_is_the_diaphragm() {
        let tube = SodShockTube::default();
        assert_eq!(tube.state(0.3, 0.0), (1.0, 0.0, 1.0));
        assert_eq!(tube.state(0.7, 0.0), (0.125, 0.0, 0.1));
    }

    #[test]
    fn vacuum_generating_data_are_rejected() {
        let mut tube = SodShockTube::default();
        tube.left.velocity = -10.0;
        tube.right.velocity = 10.0;
        assert!(tube.star_state().is_err());
        assert!(tube.state(0.5, 0.1).0.is_nan());
    }
}
