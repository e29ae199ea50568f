//! The pressure in a rectangular liquid column the instant its side is released (Penney &
//! Thornhill 1952, Phil. Trans. R. Soc. A 244, 285–311): at t = 0⁺ the liquid is still at rest
//! but accelerates, the pressure is harmonic (incompressible flow, ∇·a = 0 with a = g − ∇p/ρ),
//! zero on the free faces and carries the weight where a wall stops the acceleration.

/// A column of width `width` (the released face at x = width, a wall at x = 0) and height
/// `height` (a floor at y = 0, the top y = height free), under gravity −`gravity` ŷ:
///
/// ∇²p = 0 in 0 < x < a, 0 < y < H; p = 0 on x = a and on y = H; ∂p/∂x = 0 on x = 0 (the wall
/// stops the horizontal acceleration); ∂p/∂y = −ρ g on y = 0 (the floor carries the weight).
///
/// Two series solve it, each converging fast away from one of the free faces:
///
/// - in the height's eigenfunctions, kₙ = (2n+1)π/(2H) (the hydrostatic pressure less the
///   release's relief, which decays as e^{−kₙ(a−x)} from the free face):
///   p = ρg [(H − y) − Σₙ 2/(H kₙ²) cosh(kₙx)/cosh(kₙa) cos(kₙy)];
/// - in the width's, μₘ = (2m+1)π/(2a) (decaying as e^{−μₘ y} from the floor):
///   p = ρg Σₘ 2(−1)ᵐ/(a μₘ²) cos(μₘx) sinh(μₘ(H − y))/cosh(μₘH).
///
/// [`ReleasedColumn::pressure`] sums the one whose terms fall faster at the point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReleasedColumn {
    /// a, m.
    pub width: f64,
    /// H, m.
    pub height: f64,
    /// ρ, kg/m³.
    pub density: f64,
    /// g, m/s² (positive).
    pub gravity: f64,
}

/// The terms stop when the next one's bound falls below this fraction of ρ g H.
const TOLERANCE: f64 = 1e-10;
/// At most this many terms (reached only within about 1e-5 H of the corner where the free
/// face meets the floor; the remaining error there is below 2H/(π² · terms) of ρ g H).
const MOST_TERMS: usize = 200_000;

impl ReleasedColumn {
    /// p(x, y), Pa; a point outside the column is taken at the nearest point of it.
    pub fn pressure(&self, x: f64, y: f64) -> f64 {
        let (a, height) = (self.width, self.height);
        let x = x.clamp(0.0, a);
        let y = y.clamp(0.0, height);
        if x >= a || y >= height {
            return 0.0; // the free faces
        }
        let scale = self.density * self.gravity;
        // Decay per term: e^{−π(a−x)/H} for the first series, e^{−πy/a} for the second.
        let first_rate = std::f64::consts::PI * (a - x) / height;
        let second_rate = std::f64::consts::PI * y / a;
        if first_rate >= second_rate {
            scale * (height - y - self.relief(x, y))
        } else {
            scale * self.floor_series(x, y)
        }
    }

    /// Σₙ 2/(H kₙ²) cosh(kₙx)/cosh(kₙa) cos(kₙy), m.
    fn relief(&self, x: f64, y: f64) -> f64 {
        let (a, height) = (self.width, self.height);
        let mut sum = 0.0;
        for n in 0..MOST_TERMS {
            let k = (2 * n + 1) as f64 * std::f64::consts::PI / (2.0 * height);
            // cosh(kx)/cosh(ka) = e^{−k(a−x)} (1 + e^{−2kx}) / (1 + e^{−2ka}), overflow-free.
            let ratio =
                (-k * (a - x)).exp() * (1.0 + (-2.0 * k * x).exp()) / (1.0 + (-2.0 * k * a).exp());
            let bound = 2.0 / (height * k * k) * ratio;
            sum += bound * (k * y).cos();
            if bound < TOLERANCE * height {
                break;
            }
        }
        sum
    }

    /// Σₘ 2(−1)ᵐ/(a μₘ²) cos(μₘx) sinh(μₘ(H − y))/cosh(μₘH), m.
    fn floor_series(&self, x: f64, y: f64) -> f64 {
        let (a, height) = (self.width, self.height);
        let mut sum = 0.0;
        for m in 0..MOST_TERMS {
            let mu = (2 * m + 1) as f64 * std::f64::consts::PI / (2.0 * a);
            // sinh(μ(H−y))/cosh(μH) = e^{−μy} (1 − e^{−2μ(H−y)}) / (1 + e^{−2μH}).
            let ratio = (-mu * y).exp() * (1.0 - (-2.0 * mu * (height - y)).exp())
                / (1.0 + (-2.0 * mu * height).exp());
            let bound = 2.0 / (a * mu * mu) * ratio;
            let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
            sum += sign * bound * (mu * x).cos();
            if bound < TOLERANCE * height {
                break;
            }
        }
        sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The five-point finite-difference solution on an `nx` × `ny` grid of cells (nodes at the
    /// cell corners), by successive over-relaxation: the Neumann walls by mirrored ghost
    /// nodes (∂p/∂x = 0 at x = 0; p₋₁ = p₁ + 2Δy ρg at y = 0), the free faces held at zero.
    fn finite_difference(column: &ReleasedColumn, nx: usize, ny: usize) -> Vec<Vec<f64>> {
        let (dx, dy) = (column.width / nx as f64, column.height / ny as f64);
        let rho_g = column.density * column.gravity;
        // Start from the hydrostatic field (zero on the released face).
        let mut p: Vec<Vec<f64>> = (0..=nx)
            .map(|i| {
                (0..=ny)
                    .map(|j| {
                        if i == nx {
                            0.0
                        } else {
                            rho_g * (column.height - j as f64 * dy)
                        }
                    })
                    .collect()
            })
            .collect();
        let (cx, cy) = (1.0 / (dx * dx), 1.0 / (dy * dy));
        let omega = 2.0 / (1.0 + (std::f64::consts::PI / nx.max(ny) as f64).sin());
        for _ in 0..200_000 {
            let mut largest: f64 = 0.0;
            for i in 0..nx {
                for j in 0..ny {
                    let west = if i == 0 { p[1][j] } else { p[i - 1][j] };
                    let south = if j == 0 {
                        p[i][1] + 2.0 * dy * rho_g
                    } else {
                        p[i][j - 1]
                    };
                    let target = (cx * (west + p[i + 1][j]) + cy * (south + p[i][j + 1]))
                        / (2.0 * (cx + cy));
                    let change = omega * (target - p[i][j]);
                    p[i][j] += change;
                    largest = largest.max(change.abs());
                }
            }
            if largest < 1e-13 * rho_g * column.height {
                break;
            }
        }
        p
    }

    fn column() -> ReleasedColumn {
        ReleasedColumn {
            width: 1.0,
            height: 2.0,
            density: 1000.0,
            gravity: 9.81,
        }
    }

    #[test]
    fn the_series_matches_a_finite_difference_solve_to_its_second_order_error() {
        let column = column();
        let scale = column.density * column.gravity * column.height;
        // The difference halves twice per halving of the grid (second order); at the finer
        // grid it is a small fraction of ρ g H away from the corner where the face meets the
        // floor.
        let mut errors = Vec::new();
        for cells in [20, 40] {
            let p = finite_difference(&column, cells, 2 * cells);
            let (dx, dy) = (
                column.width / cells as f64,
                column.height / (2 * cells) as f64,
            );
            let mut worst: f64 = 0.0;
            for (i, row) in p.iter().enumerate() {
                for (j, &value) in row.iter().enumerate() {
                    let (x, y) = (i as f64 * dx, j as f64 * dy);
                    if (column.width - x).hypot(y) < 0.25 {
                        continue;
                    }
                    worst = worst.max((column.pressure(x, y) - value).abs() / scale);
                }
            }
            errors.push(worst);
        }
        assert!(errors[1] < 5e-4, "{errors:?}");
        let order = (errors[0] / errors[1]).log2();
        assert!((1.7..2.5).contains(&order), "order {order} from {errors:?}");
    }

    #[test]
    fn the_two_series_agree_and_the_boundary_conditions_hold() {
        let column = column();
        let scale = column.density * column.gravity * column.height;
        for &(x, y) in &[(0.0, 0.0), (0.3, 0.4), (0.7, 1.1), (0.5, 1.9), (0.95, 0.05)] {
            let first = column.density * column.gravity * (column.height - y - column.relief(x, y));
            let second = column.density * column.gravity * column.floor_series(x, y);
            assert!(
                (first - second).abs() < 1e-6 * scale,
                "({x}, {y}): {first} {second}"
            );
        }
        let step = 1e-5;
        for k in 0..=10 {
            let s = k as f64 / 10.0;
            // Zero on the free faces.
            assert!(column.pressure(column.width, s * column.height).abs() < 1e-6 * scale);
            assert!(column.pressure(s * column.width, column.height).abs() < 1e-6 * scale);
            // The walls' conditions, by one-sided differences.
            let y = 0.05 + 1.9 * s;
            let dpdx = (column.pressure(step, y) - column.pressure(0.0, y)) / step;
            assert!(
                dpdx.abs() < 1e-3 * column.density * column.gravity,
                "{dpdx}"
            );
            let x = 0.9 * s;
            let dpdy = (column.pressure(x, step) - column.pressure(x, 0.0)) / step;
            let weight = column.density * column.gravity;
            assert!((dpdy + weight).abs() < 1e-3 * weight, "x = {x}: {dpdy}");
        }
    }

    #[test]
    fn the_release_relieves_the_floor_below_the_hydrostatic_pressure_everywhere() {
        // A harmonic function below its hydrostatic boundary data is below it inside; the
        // relief is largest at the released face (zero there) and smallest at the wall.
        let column = column();
        let weight = column.density * column.gravity;
        let mut previous = f64::INFINITY;
        for k in 0..=20 {
            let x = k as f64 / 20.0 * column.width;
            let floor = column.pressure(x, 0.0);
            assert!(
                floor < weight * column.height && floor >= 0.0,
                "{x}: {floor}"
            );
            assert!(
                floor <= previous,
                "the floor pressure falls towards the face"
            );
            previous = floor;
        }
    }
}
