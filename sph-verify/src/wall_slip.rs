//! What a channel's steady profile says about its walls: the least-squares parabola through
//! the particles' velocities and where it reaches the walls' speed (the slip length: how far
//! past the wall the fluid behaves as if the wall were), the number density of the particles
//! across the channel relative to the bulk (the layering SPH walls leave in the first rows),
//! and the flow rate against the reference's.

use nalgebra::{Matrix3, Vector3};

use crate::binning::Bin;
use crate::error::VerifyError;

/// u(y) = c0 + c1 s + c2 s², s = (y − centre) / scale (centred and scaled, so that the normal
/// equations stay well conditioned at any width).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parabola {
    /// Coefficients c0, c1, c2.
    pub coefficients: [f64; 3],
    /// The centre of the coordinates, m.
    pub centre: f64,
    /// Their scale, m.
    pub scale: f64,
}

impl Parabola {
    /// The least-squares parabola through (`coordinates`, `values`).
    pub fn fit(coordinates: &[f64], values: &[f64]) -> Result<Self, VerifyError> {
        if coordinates.len() != values.len() {
            return Err(VerifyError::LengthMismatch {
                what: "coordinates",
                left: coordinates.len(),
                right_name: "values",
                right: values.len(),
            });
        }
        if coordinates.len() < 3 {
            return Err(VerifyError::TooFewPoints {
                what: "a parabola fit",
                needed: 3,
                got: coordinates.len(),
            });
        }
        let (low, high) = coordinates
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), &y| {
                (low.min(y), high.max(y))
            });
        let centre = 0.5 * (low + high);
        let scale = 0.5 * (high - low);
        if !(scale > 0.0 && scale.is_finite()) {
            return Err(VerifyError::InvalidParameter {
                parameter: "coordinates",
                value: high - low,
                expected: "finite coordinates spread over a positive range",
            });
        }
        let mut normal = Matrix3::<f64>::zeros();
        let mut right = Vector3::<f64>::zeros();
        for (&y, &u) in coordinates.iter().zip(values) {
            let s = (y - centre) / scale;
            let basis = Vector3::new(1.0, s, s * s);
            normal += basis * basis.transpose();
            right += basis * u;
        }
        let solution = normal
            .lu()
            .solve(&right)
            .ok_or(VerifyError::InvalidParameter {
                parameter: "coordinates",
                value: high - low,
                expected: "points at three or more distinct coordinates",
            })?;
        Ok(Self {
            coefficients: [solution[0], solution[1], solution[2]],
            centre,
            scale,
        })
    }

    /// u at `y`.
    pub fn value(&self, y: f64) -> f64 {
        let s = (y - self.centre) / self.scale;
        let [c0, c1, c2] = self.coefficients;
        c0 + s * (c1 + s * c2)
    }

    /// The two coordinates where u = `speed`, lower first (`None` when it never does or the
    /// fit is not curved).
    pub fn crossings(&self, speed: f64) -> Option<(f64, f64)> {
        let [c0, c1, c2] = self.coefficients;
        let a = c0 - speed;
        if c2 == 0.0 {
            return None;
        }
        let discriminant = c1 * c1 - 4.0 * c2 * a;
        if discriminant < 0.0 {
            return None;
        }
        let root = discriminant.sqrt();
        // The numerically stable pair of roots.
        let q = -0.5 * (c1 + c1.signum() * root);
        let (s1, s2) = if q == 0.0 {
            (0.0, 0.0)
        } else {
            (q / c2, a / q)
        };
        let (low, high) = (s1.min(s2), s1.max(s2));
        Some((
            self.centre + self.scale * low,
            self.centre + self.scale * high,
        ))
    }
}

/// Slip lengths at a channel's two walls (at rest), in units of `spacing`: how far outside
/// the wall the fitted parabola reaches zero (positive: the fluid slips; negative: it
/// sticks short of the wall).
pub fn slip_lengths(
    fit: &Parabola,
    lower_wall: f64,
    upper_wall: f64,
    spacing: f64,
) -> Option<(f64, f64)> {
    let (low, high) = fit.crossings(0.0)?;
    Some(((lower_wall - low) / spacing, (high - upper_wall) / spacing))
}

/// The particles per bin over the mean per bin of the bulk (the bins whose centres lie in
/// the middle half of [lower, upper]); NaN for every bin when the bulk is empty.
pub fn number_density(bins: &[Bin], lower: f64, upper: f64) -> Vec<f64> {
    let quarter = 0.25 * (upper - lower);
    let bulk: Vec<f64> = bins
        .iter()
        .filter(|bin| bin.centre >= lower + quarter && bin.centre <= upper - quarter)
        .map(|bin| bin.count as f64)
        .collect();
    let mean = bulk.iter().sum::<f64>() / bulk.len() as f64;
    bins.iter()
        .map(|bin| {
            if mean > 0.0 {
                bin.count as f64 / mean
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// The mean of each bin over the mean of the bulk bins' means (the middle half of
/// [lower, upper]): the SPH density across the channel relative to the bulk's; NaN for an
/// empty bin.
pub fn bulk_ratio(bins: &[Bin], lower: f64, upper: f64) -> Vec<f64> {
    let quarter = 0.25 * (upper - lower);
    let bulk: Vec<f64> = bins
        .iter()
        .filter(|bin| {
            bin.count > 0 && bin.centre >= lower + quarter && bin.centre <= upper - quarter
        })
        .map(|bin| bin.mean)
        .collect();
    let mean = bulk.iter().sum::<f64>() / bulk.len() as f64;
    bins.iter().map(|bin| bin.mean / mean).collect()
}

/// The layering amplitude at each wall: the largest |n/n_bulk − 1| over the `rows` bins next
/// to the lower and to the upper wall.
pub fn layering_amplitudes(density: &[f64], rows: usize) -> (f64, f64) {
    let rows = rows.min(density.len());
    let largest = |values: &[f64]| {
        values
            .iter()
            .map(|ratio| (ratio - 1.0).abs())
            .fold(0.0, f64::max)
    };
    (
        largest(&density[..rows]),
        largest(&density[density.len() - rows..]),
    )
}

/// ∫ `profile` from `lower` to `upper` by the composite Gauss–Legendre rule with two points
/// on each of `intervals` intervals (exact for a cubic on each).
pub fn integrate(profile: impl Fn(f64) -> f64, lower: f64, upper: f64, intervals: usize) -> f64 {
    let width = (upper - lower) / intervals as f64;
    let offset = 0.5 * width / 3.0_f64.sqrt();
    (0..intervals)
        .map(|k| {
            let middle = lower + (k as f64 + 0.5) * width;
            0.5 * width * (profile(middle - offset) + profile(middle + offset))
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Coordinates of a lattice of `n` rows across [0, 1] (half a spacing from each wall).
    fn rows(n: usize) -> Vec<f64> {
        (0..n).map(|k| (k as f64 + 0.5) / n as f64).collect()
    }

    #[test]
    fn a_no_slip_parabola_has_zero_slip_at_both_walls() {
        let y = rows(40);
        let u: Vec<f64> = y.iter().map(|y| 3.0 * y * (1.0 - y)).collect();
        let fit = Parabola::fit(&y, &u).expect("fit");
        let (lower, upper) = slip_lengths(&fit, 0.0, 1.0, 1.0 / 40.0).expect("crossings");
        assert!(
            lower.abs() < 1e-10 && upper.abs() < 1e-10,
            "{lower} {upper}"
        );
        assert!((fit.value(0.5) - 0.75).abs() < 1e-13);
    }

    #[test]
    fn a_profile_that_vanishes_outside_the_walls_slips_by_that_distance() {
        // u = F/(2ν) (y + a)(L + b − y): zero at y = −a and y = L + b.
        let (a, b, spacing) = (0.0125, 0.02, 1.0 / 40.0);
        let y = rows(40);
        let u: Vec<f64> = y.iter().map(|y| (y + a) * (1.0 + b - y)).collect();
        let fit = Parabola::fit(&y, &u).expect("fit");
        let (lower, upper) = slip_lengths(&fit, 0.0, 1.0, spacing).expect("crossings");
        assert!((lower - a / spacing).abs() < 1e-9, "{lower}");
        assert!((upper - b / spacing).abs() < 1e-9, "{upper}");
    }

    #[test]
    fn layering_is_the_number_density_of_the_wall_rows_against_the_bulk() {
        let bin = |centre: f64, count: usize| Bin {
            centre,
            mean: 0.0,
            count,
        };
        let counts = [12, 8, 10, 10, 10, 10, 10, 10, 9, 13];
        let bins: Vec<Bin> = counts
            .iter()
            .enumerate()
            .map(|(k, &count)| bin((k as f64 + 0.5) / 10.0, count))
            .collect();
        let density = number_density(&bins, 0.0, 1.0);
        assert_eq!(density[0], 1.2);
        assert_eq!(density[9], 1.3);
        let (lower, upper) = layering_amplitudes(&density, 3);
        assert!((lower - 0.2).abs() < 1e-12 && (upper - 0.3).abs() < 1e-12);
        // The same bins' means over the bulk's.
        let means: Vec<Bin> = bins
            .iter()
            .map(|bin| Bin {
                mean: bin.count as f64 * 100.0,
                ..*bin
            })
            .collect();
        assert_eq!(bulk_ratio(&means, 0.0, 1.0), density);
    }

    #[test]
    fn the_flow_rate_of_a_parabola_is_integrated_exactly() {
        let flow = integrate(|y| 6.0 * y * (1.0 - y), 0.0, 1.0, 3);
        assert!((flow - 1.0).abs() < 1e-14, "{flow}");
    }
}
