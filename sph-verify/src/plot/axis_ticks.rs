//! Tick positions and labels of one axis, chosen so that every label on an axis is written the
//! same way: on a linear axis the same number of decimals, with a common power of ten moved
//! into the axis title (`velocity [10⁻⁵ m/s]`, ticks `0.0 0.5 … 2.5`); on a logarithmic axis
//! ticks at powers of ten, or at 1-2-5 steps (1-2-…-9 when the axis spans less than a decade),
//! written as plain decimals or all as powers of ten.

/// The ticks of one axis and how to write them.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AxisTicks {
    /// Tick positions, in data units, ascending.
    pub values: Vec<f64>,
    /// Linear axes: decimals of the scaled labels. Log axes: unused.
    decimals: usize,
    /// The power of ten the labels are divided by and the title shows (0: none).
    exponent: i32,
    /// Whether the axis is logarithmic.
    logarithmic: bool,
}

/// About this many ticks on a linear axis.
const LINEAR_TICKS: f64 = 5.0;
/// Log ticks from this value up to [`PLAIN_BELOW`] are written as plain decimals.
const PLAIN_FROM: f64 = 1e-4;
/// See [`PLAIN_FROM`].
const PLAIN_BELOW: f64 = 1e4;
/// At most this many ticks on a logarithmic axis.
const MOST_LOG_TICKS: usize = 7;

impl AxisTicks {
    /// Ticks at a 1-2-5 step across [low, high] (`low < high`).
    pub(crate) fn linear(low: f64, high: f64) -> Self {
        let raw = (high - low) / LINEAR_TICKS;
        let magnitude = 10f64.powf(raw.log10().floor());
        let step = magnitude
            * match raw / magnitude {
                normalised if normalised < 1.5 => 1.0,
                normalised if normalised < 3.5 => 2.0,
                normalised if normalised < 7.5 => 5.0,
                _ => 10.0,
            };
        let first = (low / step - 1e-9).ceil() as i64;
        let last = (high / step + 1e-9).floor() as i64;
        let values: Vec<f64> = (first..=last).map(|k| k as f64 * step).collect();
        let largest = values
            .iter()
            .fold(0.0_f64, |largest, v| largest.max(v.abs()));
        // A common power of ten when plain decimals would need more than 3 leading zeros
        // or 5 digits.
        let exponent = if largest >= 1e4 || (largest > 0.0 && largest < 1e-2) {
            largest.log10().floor() as i32
        } else {
            0
        };
        let scaled_step = step / 10f64.powi(exponent);
        let decimals = (-(scaled_step.log10() + 1e-9).floor()).max(0.0) as usize;
        AxisTicks {
            values,
            decimals,
            exponent,
            logarithmic: false,
        }
    }

    /// Ticks across [low, high] (`0 < low < high`) on a logarithmic axis: the powers of ten
    /// when at least three lie inside (every second or third when there are many), else the
    /// 1-2-5 values (1-3 when those are too many, every second of 1, 2, …, 9 when too few).
    pub(crate) fn logarithmic(low: f64, high: f64) -> Self {
        let inside = |mantissas: &[f64]| -> Vec<f64> {
            let first = low.log10().floor() as i32;
            let last = high.log10().ceil() as i32;
            (first..=last)
                .flat_map(|power| mantissas.iter().map(move |m| m * 10f64.powi(power)))
                .filter(|value| *value >= low * (1.0 - 1e-9) && *value <= high * (1.0 + 1e-9))
                .collect()
        };
        let powers = inside(&[1.0]);
        let steps = inside(&[1.0, 2.0, 5.0]);
        let values = if powers.len() > MOST_LOG_TICKS {
            let every = powers.len().div_ceil(MOST_LOG_TICKS);
            powers.into_iter().step_by(every).collect()
        } else if powers.len() >= 3 {
            powers
        } else if steps.len() > MOST_LOG_TICKS {
            inside(&[1.0, 3.0])
        } else if steps.len() >= 3 {
            steps
        } else {
            let all = inside(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
            // Every second when that still leaves three, so the labels have room.
            if all.len() > 5 {
                all.into_iter().step_by(2).collect()
            } else {
                all
            }
        };
        // Within three decades of values plain decimals would not write (spacings of 1e-5 m),
        // the smallest tick's power of ten goes into the title and the labels stay short.
        let plain = values
            .iter()
            .all(|tick| (PLAIN_FROM * (1.0 - 1e-9)..PLAIN_BELOW).contains(tick));
        let smallest = values.first().copied().unwrap_or(low);
        let largest = values.last().copied().unwrap_or(high);
        let exponent = if !plain && largest / smallest < 1e3 {
            (smallest.log10() + 1e-9).floor() as i32
        } else {
            0
        };
        AxisTicks {
            values,
            decimals: 0,
            exponent,
            logarithmic: true,
        }
    }

    /// The label of the tick at `value`.
    pub(crate) fn label(&self, value: f64) -> String {
        if self.logarithmic {
            return self.log_label(value);
        }
        let scaled = value / 10f64.powi(self.exponent);
        // No "-0.0" for a tick that is zero up to rounding.
        let scaled = if scaled.abs() < 0.5 * 10f64.powi(-(self.decimals as i32)) {
            0.0
        } else {
            scaled
        };
        format!("{scaled:.*}", self.decimals)
    }

    /// The axis title with the labels' common power of ten: inside the unit's brackets
    /// (`u [m/s]` → `u [10⁻⁵ m/s]`), else appended (`error` → `error (×10⁻³)`).
    pub(crate) fn title(&self, title: &str) -> String {
        if self.exponent == 0 {
            return title.to_string();
        }
        let power = format!("10{}", superscript(self.exponent));
        match title.rfind('[') {
            Some(open) if title.ends_with(']') => {
                format!("{}[{power} {}", &title[..open], &title[open + 1..])
            }
            _ => format!("{title} (×{power})"),
        }
    }

    /// A log tick: a plain decimal when every tick of the axis is one of 0.0001 … 9999, or
    /// when the axis's power of ten is in its title; else `m×10ⁿ` (`10ⁿ` for m = 1), the same
    /// way for the whole axis.
    fn log_label(&self, value: f64) -> String {
        let plain = self
            .values
            .iter()
            .all(|tick| (PLAIN_FROM * (1.0 - 1e-9)..PLAIN_BELOW).contains(tick));
        let value = value / 10f64.powi(self.exponent);
        let power = (value.log10() + 1e-9).floor() as i32;
        let mantissa = (value / 10f64.powi(power)).round();
        if plain || self.exponent != 0 {
            let decimals = (-power).max(0) as usize;
            format!("{:.*}", decimals, mantissa * 10f64.powi(power))
        } else if mantissa == 1.0 {
            format!("10{}", superscript(power))
        } else {
            format!("{mantissa}×10{}", superscript(power))
        }
    }
}

/// `exponent` in superscript digits (`-5` → `⁻⁵`).
fn superscript(exponent: i32) -> String {
    exponent
        .to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(ticks: &AxisTicks) -> Vec<String> {
        ticks
            .values
            .iter()
            .map(|&value| ticks.label(value))
            .collect()
    }

    #[test]
    fn a_small_linear_axis_moves_its_power_of_ten_into_the_title() {
        let ticks = AxisTicks::linear(-1.3e-6, 2.63e-5);
        assert_eq!(labels(&ticks), ["0.0", "0.5", "1.0", "1.5", "2.0", "2.5"]);
        assert_eq!(ticks.title("velocity x [m/s]"), "velocity x [10⁻⁵ m/s]");
        assert_eq!(ticks.title("error"), "error (×10⁻⁵)");
    }

    #[test]
    fn linear_labels_of_one_axis_share_their_decimals_and_have_no_negative_zero() {
        let ticks = AxisTicks::linear(-0.05, 1.05);
        assert_eq!(labels(&ticks), ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        assert_eq!(ticks.title("y [m]"), "y [m]");
        let ticks = AxisTicks::linear(-3.0e-4, 1.0e-4);
        assert_eq!(labels(&ticks), ["-3", "-2", "-1", "0", "1"]);
        assert_eq!(ticks.title("x [m]"), "x [10⁻⁴ m]");
    }

    #[test]
    fn a_log_axis_inside_one_decade_still_gets_several_ticks() {
        // Wall times from 0.03 s to 0.4 s: the only power of ten inside is 0.1.
        let ticks = AxisTicks::logarithmic(0.03, 0.4);
        assert_eq!(labels(&ticks), ["0.05", "0.1", "0.2"]);
        let narrow = AxisTicks::logarithmic(0.0041, 0.0098);
        assert_eq!(
            labels(&narrow),
            ["0.005", "0.006", "0.007", "0.008", "0.009"]
        );
    }

    #[test]
    fn a_log_axis_of_small_values_over_a_decade_puts_its_power_of_ten_in_the_title() {
        // Spacings of 20, 40 and 80 particles across a millimetre.
        let ticks = AxisTicks::logarithmic(1.25e-5 / 1.3, 5e-5 * 1.3);
        assert_eq!(labels(&ticks), ["1", "2", "5"]);
        assert_eq!(ticks.title("Δx [m]"), "Δx [10⁻⁵ m]");
        // Less than half a decade: every second of 1 … 9, still three or more.
        let narrow = AxisTicks::logarithmic(3.8e-5, 1.3e-4);
        assert_eq!(labels(&narrow), ["4", "6", "8", "10"]);
    }

    #[test]
    fn a_log_axis_over_many_decades_writes_every_tick_as_a_power_of_ten() {
        let ticks = AxisTicks::logarithmic(3e-6, 0.2);
        assert_eq!(labels(&ticks), ["10⁻⁵", "10⁻⁴", "10⁻³", "10⁻²", "10⁻¹"]);
        // Two powers of ten inside and eight 1-2-5 values: 1 and 3 of each decade.
        let errors = AxisTicks::logarithmic(1.5e-4, 0.065);
        assert_eq!(
            labels(&errors),
            ["0.0003", "0.001", "0.003", "0.01", "0.03"]
        );
        let many = AxisTicks::logarithmic(1e-12, 1.0);
        assert!(many.values.len() <= MOST_LOG_TICKS, "{:?}", many.values);
    }
}
