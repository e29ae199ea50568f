//! The error function erf and its complement erfc, to about 1e-15 relative accuracy, because
//! `f64::erf` is not stable in Rust's standard library.

use std::f64::consts::PI;

/// Below this |x| erf is summed by its Taylor series; above it erfc comes from its continued
/// fraction, which keeps erfc accurate relative to its own (tiny) size far out.
const SERIES_LIMIT: f64 = 2.0;

/// erf(x) = 2/√π ∫₀ˣ e^(−s²) ds (Abramowitz & Stegun 7.1.1): Taylor series 7.1.5 for
/// |x| < 2, 1 − erfc(x) beyond.
pub fn error_function(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x.abs() < SERIES_LIMIT {
        taylor_series(x)
    } else if x > 0.0 {
        1.0 - continued_fraction_complement(x)
    } else {
        continued_fraction_complement(-x) - 1.0
    }
}

/// erfc(x) = 1 − erf(x) (Abramowitz & Stegun 7.1.2), accurate relative to its own value for
/// large positive x through the continued fraction 7.1.14.
pub fn error_function_complement(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x.abs() < SERIES_LIMIT {
        1.0 - taylor_series(x)
    } else if x > 0.0 {
        continued_fraction_complement(x)
    } else {
        2.0 - continued_fraction_complement(-x)
    }
}

/// erf(x) = 2/√π Σ (−1)ⁿ x^(2n+1) / (n! (2n+1)), summed until the terms stop mattering.
fn taylor_series(x: f64) -> f64 {
    let x_squared = x * x;
    let mut power_term = x; // (−1)ⁿ x^(2n+1) / n!
    let mut sum = x;
    let mut n = 0.0;
    loop {
        n += 1.0;
        power_term *= -x_squared / n;
        let term = power_term / (2.0 * n + 1.0);
        sum += term;
        if term.abs() <= 1e-17 * sum.abs() {
            break;
        }
    }
    2.0 / PI.sqrt() * sum
}

/// erfc(x) = e^(−x²)/√π · 1/(x + ½/(x + 1/(x + (3/2)/(x + …)))) for x ≥ 2, evaluated with the
/// modified Lentz algorithm.
fn continued_fraction_complement(x: f64) -> f64 {
    if x > 27.3 {
        // e^(−x²) underflows to zero beyond this point.
        return 0.0;
    }
    let tiny = 1e-300;
    let mut fraction = x;
    let mut numerator_ratio = fraction; // Lentz's C
    let mut denominator_ratio = 0.0; // Lentz's D
    for j in 1..10_000 {
        let partial_numerator = f64::from(j) / 2.0;
        denominator_ratio = x + partial_numerator * denominator_ratio;
        if denominator_ratio.abs() < tiny {
            denominator_ratio = tiny;
        }
        denominator_ratio = 1.0 / denominator_ratio;
        numerator_ratio = x + partial_numerator / numerator_ratio;
        if numerator_ratio.abs() < tiny {
            numerator_ratio = tiny;
        }
        let change = numerator_ratio * denominator_ratio;
        fraction *= change;
        if (change - 1.0).abs() < 1e-16 {
            break;
        }
    }
    (-x * x).exp() / (PI.sqrt() * fraction)
}

#[cfg(test)]
mod tests {
    use super::*;

    // Reference values from Abramowitz & Stegun Table 7.1 and standard tables (16 digits).
    #[test]
    fn error_function_matches_tabulated_values() {
        let table = [
            (0.0, 0.0),
            (0.1, 0.1124629160182849),
            (0.5, 0.5204998778130465),
            (1.0, 0.8427007929497149),
            (1.5, 0.9661051464753108),
            (2.0, 0.9953222650189527),
            (3.0, 0.9999779095030014),
        ];
        for (x, expected) in table {
            assert!((error_function(x) - expected).abs() < 2e-15, "erf({x})");
            assert!((error_function(-x) + expected).abs() < 2e-15, "erf(-{x})");
        }
    }

    #[test]
    fn error_function_complement_is_relatively_accurate_in_the_tail() {
        let table = [
            (1.9, 7.2095707647425325e-3),
            (2.5, 4.069520174449589e-4),
            (3.0, 2.209049699858544e-5),
            (5.0, 1.537459794428035e-12),
            (10.0, 2.088487583762545e-45),
        ];
        for (x, expected) in table {
            let relative = (error_function_complement(x) - expected).abs() / expected;
            assert!(relative < 1e-11, "erfc({x}) relative error {relative}");
        }
        assert!((error_function_complement(-3.0) - (2.0 - 2.209049699858544e-5)).abs() < 1e-15);
    }
}
