//! The one rule by which every float in a markdown table is printed.

/// Formats `value` at 3 significant digits with a fixed rule, so rendered tables are stable:
/// 0 → `0`; 0.01 ≤ |x| < 1000 (after rounding) → plain decimals (`0.0123`, `1.20`, `123`);
/// anything else → Rust exponent form with 2 decimals (`1.23e-4`, `4.56e6`); NaN → `NaN`,
/// ±∞ → `inf` / `-inf`. Trailing zeros are kept so every cell shows 3 digits.
pub fn format_significant(value: f64) -> String {
    if value.is_nan() {
        return "NaN".to_string();
    }
    if value.is_infinite() {
        return if value > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    if value == 0.0 {
        return "0".to_string();
    }
    // The exponent after rounding to 3 digits decides the form (999.7 becomes 1.00e3).
    let scientific = format!("{value:.2e}");
    let exponent: i32 = scientific
        .split_once('e')
        .and_then(|(_, exponent)| exponent.parse().ok())
        .unwrap_or(0);
    if (-2..3).contains(&exponent) {
        let decimals = usize::try_from(2 - exponent).unwrap_or(0);
        format!("{value:.decimals$}")
    } else {
        scientific
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_print_at_three_significant_digits() {
        let cases = [
            (0.0, "0"),
            (1.0, "1.00"),
            (-1.234_56, "-1.23"),
            (12.345, "12.3"),
            (123.45, "123"),
            (999.7, "1.00e3"),
            (1234.5, "1.23e3"),
            (0.012_345, "0.0123"),
            (0.009_999, "0.0100"),
            (0.009_876, "9.88e-3"),
            (0.000_123_4, "1.23e-4"),
            (2.5e-5, "2.50e-5"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (value, expected) in cases {
            assert_eq!(format_significant(value), expected, "{value}");
        }
    }
}
