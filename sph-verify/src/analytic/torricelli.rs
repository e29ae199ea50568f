//! Torricelli drainage of a tank through a hole: closed form, the same ODE integrated with
//! `ode_solvers` (Dopri5 and RK4), and a least-squares fit of the discharge coefficient.

use super::discharge_fit::DischargeFit;
use super::drainage_ode::DrainageOde;
use crate::VerifyError;
use ode_solvers::{Dopri5, OutputType, Rk4, Vector1};

/// Relative tolerance given to Dopri5; the absolute tolerance is this times the initial head.
const DOPRI5_TOLERANCE: f64 = 1e-12;

/// Samples of the coarse scan that brackets the best discharge coefficient before the golden
/// section search refines it.
const FIT_SCAN_SAMPLES: usize = 400;

/// Torricelli drainage, Torricelli 1643 with a discharge coefficient (paper §2.3):
/// dy/dt = −Cd S √(2g) √y, so y(t) = (√y0 − Cd S √(2g) t/2)², with y the head above the hole
/// and S = hole area / tank cross-section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torricelli {
    /// Head y0 above the hole centre at t = 0, in m.
    pub initial_head: f64,
    /// S = hole area / tank cross-section area (in 2D: hole height / tank width).
    pub area_ratio: f64,
    /// Gravitational acceleration g, in m/s².
    pub gravity: f64,
    /// Discharge coefficient Cd (1 for the ideal law).
    pub discharge_coefficient: f64,
}

impl Torricelli {
    /// k = Cd S √(2g), the constant in dy/dt = −k √y, in √m/s.
    pub fn rate_constant(&self) -> f64 {
        self.discharge_coefficient * self.area_ratio * (2.0 * self.gravity).sqrt()
    }

    /// Head rate dy/dt = −Cd S √(2g) √max(y, 0), in m/s.
    pub fn head_rate(&self, head: f64) -> f64 {
        -self.rate_constant() * head.max(0.0).sqrt()
    }

    /// Closed form y(t) = (√y0 − Cd S √(2g) t/2)², 0 after [`Self::drain_time`]; times before
    /// 0 give the initial head.
    pub fn closed_form(&self, t: f64) -> f64 {
        let root = self.initial_head.sqrt() - self.rate_constant() * t.max(0.0) / 2.0;
        if root <= 0.0 { 0.0 } else { root * root }
    }

    /// Time at which the closed form reaches zero head: t_drain = 2√y0 / (Cd S √(2g)).
    pub fn drain_time(&self) -> f64 {
        2.0 * self.initial_head.sqrt() / self.rate_constant()
    }

    /// Heads at `times` (ascending, ≥ 0) from Dopri5 (Dormand–Prince 4(5), `ode_solvers`) at
    /// relative tolerance 1e-12; negative overshoot at the drain time is reported as 0.
    pub fn dopri5(&self, times: &[f64]) -> Result<Vec<f64>, VerifyError> {
        check_times(times)?;
        let mut head = self.initial_head;
        let mut time = 0.0;
        let mut heads = Vec::with_capacity(times.len());
        for &target in times {
            if target > time {
                let system = DrainageOde {
                    rate_constant: self.rate_constant(),
                };
                let mut solver = Dopri5::new(
                    system,
                    time,
                    target,
                    target - time,
                    Vector1::new(head),
                    DOPRI5_TOLERANCE,
                    DOPRI5_TOLERANCE * self.initial_head,
                );
                // Sparse output stores the accepted steps themselves, the last one at `target`,
                // rather than dense-output interpolants.
                solver.set_output(OutputType::Sparse);
                solver
                    .integrate()
                    .map_err(|error| VerifyError::Integration(error.to_string()))?;
                head = last_head(solver.y_out())?;
                time = target;
            }
            heads.push(head.max(0.0));
        }
        Ok(heads)
    }

    /// Heads at `times` (ascending, ≥ 0) from classical RK4 (`ode_solvers`) with steps of at
    /// most `step` seconds, shortened so each requested time is hit exactly.
    pub fn rk4(&self, times: &[f64], step: f64) -> Result<Vec<f64>, VerifyError> {
        check_times(times)?;
        if !(step > 0.0 && step.is_finite()) {
            return Err(VerifyError::InvalidParameter {
                parameter: "step",
                value: step,
                expected: "a positive finite time step",
            });
        }
        let mut head = self.initial_head;
        let mut time = 0.0;
        let mut heads = Vec::with_capacity(times.len());
        for &target in times {
            if target > time {
                let steps = ((target - time) / step).ceil().max(1.0);
                let exact_step = (target - time) / steps;
                let system = DrainageOde {
                    rate_constant: self.rate_constant(),
                };
                // Ending half a step early makes the solver's ceil() take exactly `steps` steps.
                let mut solver = Rk4::new(
                    system,
                    time,
                    Vector1::new(head),
                    time + exact_step * (steps - 0.5),
                    exact_step,
                );
                solver
                    .integrate()
                    .map_err(|error| VerifyError::Integration(error.to_string()))?;
                head = last_head(solver.y_out())?;
                time = target;
            }
            heads.push(head.max(0.0));
        }
        Ok(heads)
    }

    /// Least-squares discharge coefficient with y0, S and g fixed: minimises
    /// Σ (y_i − y(t_i; Cd))² over the points from the start up to (not including) the first
    /// head below `fit_until_head`. A coarse scan of Cd ∈ [0, max(2, 3 Cd_guess)] (Cd_guess
    /// from least squares on √y) brackets the minimum, golden-section search refines it.
    /// `self.discharge_coefficient` is ignored.
    pub fn fit_discharge_coefficient(
        &self,
        times: &[f64],
        heads: &[f64],
        fit_until_head: f64,
    ) -> Result<DischargeFit, VerifyError> {
        if times.len() != heads.len() {
            return Err(VerifyError::LengthMismatch {
                what: "times",
                left: times.len(),
                right_name: "heads",
                right: heads.len(),
            });
        }
        let window: Vec<(f64, f64)> = times
            .iter()
            .zip(heads)
            .map(|(&time, &head)| (time, head))
            .take_while(|&(_, head)| head >= fit_until_head)
            .collect();
        if window.is_empty() {
            return Err(VerifyError::TooFewPoints {
                what: "discharge coefficient fit (points with head ≥ fit_until_head)",
                needed: 1,
                got: 0,
            });
        }
        let unit_rate = self.area_ratio * (2.0 * self.gravity).sqrt();
        let sum_of_squares = |discharge_coefficient: f64| -> f64 {
            let model = Self {
                discharge_coefficient,
                ..*self
            };
            window
                .iter()
                .map(|&(time, head)| (head - model.closed_form(time)).powi(2))
                .sum()
        };
        // Least squares on √y = √y0 − (k/2) t gives a starting guess in closed form.
        let root_initial = self.initial_head.sqrt();
        let (numerator, denominator) =
            window
                .iter()
                .fold((0.0, 0.0), |(numerator, denominator), &(time, head)| {
                    (
                        numerator + time * (root_initial - head.max(0.0).sqrt()),
                        denominator + time * time,
                    )
                });
        let guess = if denominator > 0.0 {
            (2.0 * numerator / denominator / unit_rate).max(0.0)
        } else {
            0.0
        };
        let upper = (3.0 * guess).max(2.0);
        let spacing = upper / FIT_SCAN_SAMPLES as f64;
        let best_sample = (0..=FIT_SCAN_SAMPLES)
            .map(|index| index as f64 * spacing)
            .min_by(|a, b| sum_of_squares(*a).total_cmp(&sum_of_squares(*b)))
            .unwrap_or(0.0);
        let discharge_coefficient = golden_section_minimum(
            sum_of_squares,
            (best_sample - spacing).max(0.0),
            best_sample + spacing,
        );
        let model = Self {
            discharge_coefficient,
            ..*self
        };
        let residuals: Vec<f64> = window
            .iter()
            .map(|&(time, head)| head - model.closed_form(time))
            .collect();
        let rms_residual =
            (residuals.iter().map(|r| r * r).sum::<f64>() / residuals.len() as f64).sqrt();
        let max_residual = residuals.iter().fold(0.0_f64, |max, r| max.max(r.abs()));
        Ok(DischargeFit {
            discharge_coefficient,
            rms_residual,
            max_residual,
            points: residuals.len(),
        })
    }
}

impl Torricelli {
    /// The discharge coefficient the drain shows while its head is within `lower..=upper`:
    /// Torricelli's law makes √y fall linearly in time, √y(t) = √y(t₀) − (Cd S √(2g)/2)(t − t₀),
    /// so the least-squares slope of √y against t over the samples in the band gives
    /// Cd = −2 slope / (S √(2g)), with no assumption about where the drain started. A drain
    /// whose coefficient changes with the head (an orifice at low jet Reynolds number) shows a
    /// different value in each band, which a single fitted Cd cannot follow. `None` with fewer
    /// than three samples in the band. `self.discharge_coefficient` is ignored.
    pub fn local_discharge_coefficient(
        &self,
        times: &[f64],
        heads: &[f64],
        lower: f64,
        upper: f64,
    ) -> Option<LocalDischarge> {
        let band: Vec<(f64, f64)> = times
            .iter()
            .zip(heads)
            .filter(|&(_, &head)| (lower..=upper).contains(&head))
            .map(|(&time, &head)| (time, head.sqrt()))
            .collect();
        if band.len() < 3 {
            return None;
        }
        let count = band.len() as f64;
        let mean_time = band.iter().map(|point| point.0).sum::<f64>() / count;
        let mean_root = band.iter().map(|point| point.1).sum::<f64>() / count;
        let (covariance, variance) = band.iter().fold((0.0, 0.0), |(c, v), &(time, root)| {
            let dt = time - mean_time;
            (c + dt * (root - mean_root), v + dt * dt)
        });
        if variance <= 0.0 {
            return None;
        }
        let slope = covariance / variance;
        Some(LocalDischarge {
            discharge_coefficient: -2.0 * slope / (self.area_ratio * (2.0 * self.gravity).sqrt()),
            mean_head: band.iter().map(|point| point.1 * point.1).sum::<f64>() / count,
            mean_time,
            points: band.len(),
        })
    }
}

/// A drain's discharge coefficient over one band of heads
/// ([`Torricelli::local_discharge_coefficient`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalDischarge {
    /// Cd from the slope of √y against t in the band.
    pub discharge_coefficient: f64,
    /// The mean head of the band's samples, m.
    pub mean_head: f64,
    /// The mean time of the band's samples, s.
    pub mean_time: f64,
    /// Samples in the band.
    pub points: usize,
}

/// Times must be finite, ≥ 0 and ascending, because the integrators march forward from t = 0.
fn check_times(times: &[f64]) -> Result<(), VerifyError> {
    let mut previous = 0.0;
    for &time in times {
        if !(time.is_finite() && time >= previous) {
            return Err(VerifyError::InvalidParameter {
                parameter: "times",
                value: time,
                expected: "finite, non-negative, ascending times",
            });
        }
        previous = time;
    }
    Ok(())
}

fn last_head(states: &[Vector1<f64>]) -> Result<f64, VerifyError> {
    states
        .last()
        .map(|state| state[0])
        .ok_or_else(|| VerifyError::Integration("the solver returned no states".to_string()))
}

/// Golden-section search for the minimum of a unimodal `function` on [lower, upper], to a
/// bracket of 1e-12 of its starting width.
fn golden_section_minimum(function: impl Fn(f64) -> f64, lower: f64, upper: f64) -> f64 {
    let inverse_golden_ratio = (5.0_f64.sqrt() - 1.0) / 2.0;
    let (mut low, mut high) = (lower, upper);
    let tolerance = 1e-12 * (upper - lower).abs().max(f64::MIN_POSITIVE);
    let mut left = high - inverse_golden_ratio * (high - low);
    let mut right = low + inverse_golden_ratio * (high - low);
    let (mut left_value, mut right_value) = (function(left), function(right));
    while high - low > tolerance {
        if left_value <= right_value {
            high = right;
            right = left;
            right_value = left_value;
            left = high - inverse_golden_ratio * (high - low);
            left_value = function(left);
        } else {
            low = left;
            left = right;
            left_value = right_value;
            right = low + inverse_golden_ratio * (high - low);
            right_value = function(right);
        }
    }
    (low + high) / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's tank (§3.3): y0 = 0.95e-3 m, S = 0.0952, g = 9.81 m/s².
    fn tank(discharge_coefficient: f64) -> Torricelli {
        Torricelli {
            initial_head: 0.95e-3,
            area_ratio: 0.0952,
            gravity: 9.81,
            discharge_coefficient,
        }
    }

    #[test]
    fn ideal_drain_time_matches_the_quoted_value() {
        // lammps-sph-measured.md §4: "The ideal drain time (Cd = 1) is 0.146 s."
        assert!((tank(1.0).drain_time() - 0.146).abs() < 0.0005);
    }

    #[test]
    fn closed_form_satisfies_the_drainage_ode() {
        let law = tank(0.6);
        for fraction in [0.0, 0.1, 0.4, 0.8, 0.95] {
            let t = fraction * law.drain_time();
            let dt = 1e-7;
            let derivative = (law.closed_form(t + dt) - law.closed_form((t - dt).max(0.0)))
                / (t + dt - (t - dt).max(0.0));
            let expected = law.head_rate(law.closed_form(t));
            assert!(
                (derivative - expected).abs() < 1e-6 * expected.abs(),
                "t={t}"
            );
        }
        assert_eq!(law.closed_form(0.0), law.initial_head);
        assert_eq!(law.closed_form(1.5 * law.drain_time()), 0.0);
    }

    #[test]
    fn dopri5_agrees_with_closed_form() {
        let law = tank(0.4);
        let times: Vec<f64> = (0..=50)
            .map(|i| f64::from(i) * 0.018 * law.drain_time())
            .collect();
        let heads = law.dopri5(&times).expect("valid times");
        for (&t, &head) in times.iter().zip(&heads) {
            let exact = law.closed_form(t);
            assert!(
                (head - exact).abs() <= 1e-8 * exact,
                "t={t}: {head} vs {exact}"
            );
        }
    }

    #[test]
    fn dopri5_stays_drained_after_the_drain_time() {
        let law = tank(1.0);
        let times = [
            0.5 * law.drain_time(),
            1.2 * law.drain_time(),
            2.0 * law.drain_time(),
        ];
        let heads = law.dopri5(&times).expect("valid times");
        assert!(heads[1] < 1e-9 * law.initial_head && heads[2] < 1e-9 * law.initial_head);
    }

    #[test]
    fn rk4_agrees_with_closed_form_and_converges_at_fourth_order() {
        let law = tank(0.4);
        let times: Vec<f64> = (1..=9)
            .map(|i| f64::from(i) * 0.1 * law.drain_time())
            .collect();
        let max_error = |step: f64| {
            let heads = law.rk4(&times, step).expect("valid step");
            times
                .iter()
                .zip(&heads)
                .map(|(&t, &head)| (head - law.closed_form(t)).abs() / law.initial_head)
                .fold(0.0, f64::max)
        };
        let coarse = max_error(law.drain_time() / 20.0);
        let fine = max_error(law.drain_time() / 40.0);
        assert!(fine < 1e-6, "RK4 error {fine}");
        // The closed form is a quadratic in t, so RK4 is exact up to rounding away from the
        // drain time; either the error is at rounding level or it falls as h⁴.
        assert!(
            fine < 1e-12 || coarse / fine > 10.0,
            "coarse {coarse}, fine {fine}"
        );
    }

    #[test]
    fn dopri5_and_rk4_agree_with_each_other() {
        let law = tank(0.289);
        let times: Vec<f64> = (0..=60).map(|i| f64::from(i) * 0.01).collect();
        let dopri5 = law.dopri5(&times).expect("valid times");
        let rk4 = law.rk4(&times, 1e-4).expect("valid step");
        for ((&t, a), b) in times.iter().zip(&dopri5).zip(&rk4) {
            // RK4 at a fixed step loses accuracy as √y turns stiff near the drain time.
            assert!((a - b).abs() < 1e-8 * law.initial_head, "t={t}: {a} vs {b}");
        }
    }

    #[test]
    fn discharge_fit_recovers_a_known_coefficient() {
        let truth = tank(0.289);
        let times: Vec<f64> = (1..=80).map(|i| f64::from(i) * 0.005).collect();
        let heads: Vec<f64> = times.iter().map(|&t| truth.closed_form(t)).collect();
        let fit = tank(1.0)
            .fit_discharge_coefficient(&times, &heads, 2.0e-4)
            .expect("enough points");
        assert!((fit.discharge_coefficient - 0.289).abs() < 1e-8, "{fit:?}");
        assert!(fit.rms_residual < 1e-12 && fit.max_residual < 1e-12);
        // The window stops at the first head below 2e-4 m.
        assert_eq!(
            fit.points,
            heads.iter().take_while(|&&h| h >= 2.0e-4).count()
        );
    }

    #[test]
    fn discharge_fit_reports_misfit_of_a_wrong_shape() {
        // A linear drain is not Torricelli-shaped: the fit must say so through its residuals.
        let law = tank(1.0);
        let times: Vec<f64> = (0..=40).map(|i| f64::from(i) * 0.005).collect();
        let heads: Vec<f64> = times
            .iter()
            .map(|&t| law.initial_head * (1.0 - 4.0 * t))
            .collect();
        let fit = law
            .fit_discharge_coefficient(&times, &heads, 0.0)
            .expect("points");
        assert!(fit.max_residual > 1e-2 * law.initial_head);
        assert!(fit.rms_residual <= fit.max_residual);
    }

    #[test]
    fn local_discharge_coefficient_recovers_each_segment_of_a_drain_whose_coefficient_changes() {
        // A drain at Cd = 0.6 down to half its head, then at Cd = 0.3: the closed form of each
        // segment, the second started where the first left off.
        let first = tank(0.6);
        let half = 0.5 * first.initial_head;
        let switch = 2.0 * (first.initial_head.sqrt() - half.sqrt()) / first.rate_constant();
        let second = Torricelli {
            initial_head: half,
            ..tank(0.3)
        };
        let times: Vec<f64> = (0..=120).map(|i| f64::from(i) * 0.002).collect();
        let heads: Vec<f64> = times
            .iter()
            .map(|&t| {
                if t <= switch {
                    first.closed_form(t)
                } else {
                    second.closed_form(t - switch)
                }
            })
            .collect();
        let law = tank(1.0);
        let upper = law
            .local_discharge_coefficient(&times, &heads, half * 1.001, 1.0)
            .expect("samples above half");
        let lower = law
            .local_discharge_coefficient(&times, &heads, 0.1 * half, half * 0.999)
            .expect("samples below half");
        assert!(
            (upper.discharge_coefficient - 0.6).abs() < 1e-9,
            "{upper:?}"
        );
        assert!(
            (lower.discharge_coefficient - 0.3).abs() < 1e-9,
            "{lower:?}"
        );
        assert!(upper.mean_head > half && lower.mean_head < half);
        assert!(upper.mean_time < switch && lower.mean_time > switch);
        // Fewer than three samples: no estimate.
        assert!(
            law.local_discharge_coefficient(&times, &heads, 2.0, 3.0)
                .is_none()
        );
    }

    #[test]
    fn discharge_fit_rejects_mismatched_lengths() {
        let result = tank(1.0).fit_discharge_coefficient(&[0.0, 1.0], &[1.0], 0.0);
        assert!(matches!(result, Err(VerifyError::LengthMismatch { .. })));
    }
}
