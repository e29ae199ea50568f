//! `Length`: a scene coordinate in metres, optionally plus multiples of the particle spacing
//! Δx (`dx`) or of the kernel support rounded up to whole spacings (`support`), so one scene
//! file works at every resolution and kernel: `1e-3`, `"-4 dx"`, `"1e-3 + 3 dx"`,
//! `"-1 support"`, `"inf"`.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The unit of one term of a [`Length`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LengthUnit {
    /// Metres.
    Metre,
    /// The particle spacing Δx.
    Spacing,
    /// The kernel support radius rounded up to whole spacings, ⌈support/Δx⌉·Δx (a wall
    /// thick enough for the kernel).
    SupportLayers,
}

/// What the units of a [`Length`] are worth at one resolution and kernel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LengthScale {
    /// Δx, m.
    pub spacing: f64,
    /// ⌈support/Δx⌉·Δx, m.
    pub support_layers: f64,
}

impl LengthScale {
    /// The scale at `spacing` for a kernel of support radius `support`.
    pub fn new(spacing: f64, support: f64) -> Self {
        let layers = (support / spacing - 1e-9).ceil();
        Self {
            spacing,
            support_layers: layers * spacing,
        }
    }
}

/// A sum of terms in metres, spacings and support layers, evaluated left to right as written
/// (so `"a + 3 dx"` is `a + 3.0·Δx`, bit for bit what a case computes).
#[derive(Debug, Clone, PartialEq)]
pub struct Length {
    /// The terms in order: (coefficient, unit).
    pub terms: Vec<(f64, LengthUnit)>,
    /// The text as written (for messages and serialisation).
    pub text: String,
}

impl Length {
    /// A plain length in metres.
    pub fn metres(value: f64) -> Self {
        Self {
            terms: vec![(value, LengthUnit::Metre)],
            text: value.to_string(),
        }
    }

    /// Parses `number [dx | support] (± number [dx | support])*`; `inf` and `-inf` are
    /// numbers; a bare unit means one of it.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut terms = Vec::new();
        let compact: String = text.chars().filter(|c| !c.is_whitespace()).collect();
        let bytes = compact.as_bytes();
        let mut position = 0;
        let mut sign = 1.0;
        if compact.is_empty() {
            return Err("an empty length".to_string());
        }
        while position < bytes.len() {
            // A sign between terms (the first term may have one too).
            if bytes[position] == b'+' || bytes[position] == b'-' {
                if bytes[position] == b'-' {
                    sign = -sign;
                }
                position += 1;
                continue;
            }
            // The longest prefix that parses as a number.
            let rest = &compact[position..];
            let mut end = 0;
            let mut value = None;
            for candidate in (1..=rest.len()).rev() {
                if !rest.is_char_boundary(candidate) {
                    continue;
                }
                let prefix = &rest[..candidate];
                let implicit_one = prefix == "dx" || prefix == "support";
                if let Ok(number) = prefix.parse::<f64>() {
                    if number.is_nan() {
                        return Err("NaN is not a length".to_string());
                    }
                    value = Some(number);
                    end = candidate;
                    break;
                }
                if implicit_one {
                    value = Some(1.0);
                    end = 0;
                    break;
                }
            }
            let Some(number) = value else {
                return Err(format!(
                    "`{rest}` is not a number, `<number> dx` or `<number> support`"
                ));
            };
            position += end;
            let unit = if compact[position..].starts_with("dx") {
                position += 2;
                LengthUnit::Spacing
            } else if compact[position..].starts_with("support") {
                position += "support".len();
                LengthUnit::SupportLayers
            } else {
                LengthUnit::Metre
            };
            terms.push((sign * number, unit));
            sign = 1.0;
            if position < bytes.len() && bytes[position] != b'+' && bytes[position] != b'-' {
                return Err(format!(
                    "unexpected `{}` after a term",
                    &compact[position..]
                ));
            }
        }
        if terms.is_empty() {
            return Err(format!("`{text}` has no terms"));
        }
        Ok(Self {
            terms,
            text: text.to_string(),
        })
    }

    /// The length in metres at `scale`.
    pub fn at(&self, scale: LengthScale) -> f64 {
        let mut terms = self.terms.iter();
        let value = |&(coefficient, unit): &(f64, LengthUnit)| match unit {
            LengthUnit::Metre => coefficient,
            LengthUnit::Spacing => coefficient * scale.spacing,
            LengthUnit::SupportLayers => coefficient * scale.support_layers,
        };
        let first = terms.next().map_or(0.0, value);
        terms.fold(first, |sum, term| sum + value(term))
    }
}

impl Serialize for Length {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self.terms.as_slice() {
            [(value, LengthUnit::Metre)] if value.is_finite() => serializer.serialize_f64(*value),
            _ => serializer.serialize_str(&self.text),
        }
    }
}

impl<'de> Deserialize<'de> for Length {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Number(f64),
            Text(String),
        }
        match Raw::deserialize(deserializer).map_err(|_| {
            serde::de::Error::custom(
                "expected a length: a number in metres or a string like \"1e-3 + 3 dx\"",
            )
        })? {
            Raw::Number(value) if value.is_nan() => Err(serde::de::Error::custom(
                "NaN is not a length: write metres, \"inf\", or e.g. \"1e-3 + 3 dx\"",
            )),
            Raw::Number(value) => Ok(Length::metres(value)),
            Raw::Text(text) => Length::parse(&text).map_err(|reason| {
                serde::de::Error::custom(format!(
                    "invalid length \"{text}\": {reason}; write metres, optionally ± \
                     multiples of the spacing or the support, e.g. \"1e-3 + 3 dx\" or \
                     \"-1 support\""
                ))
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_in_metres_spacings_and_supports_evaluate_left_to_right() {
        let spacing = 1e-4;
        // Lucy at h = 1.3 Δx: support 2.6 Δx, three whole layers.
        let scale = LengthScale::new(spacing, 2.6 * spacing);
        let at = |text: &str| Length::parse(text).expect("valid").at(scale);
        assert_eq!(at("1e-3 + 3 dx"), 1e-3 + 3.0 * spacing);
        assert_eq!(at("-4dx"), -(4.0 * spacing));
        assert_eq!(at("1.05e-3 - 1 dx"), 1.05e-3 - spacing);
        assert_eq!(at("-0.5 dx"), -0.5 * spacing);
        assert_eq!(at("inf"), f64::INFINITY);
        assert_eq!(at("-inf"), f64::NEG_INFINITY);
        assert_eq!(at("dx"), spacing);
        assert_eq!(at("1e-3 + 1 support"), 1e-3 + 3.0 * spacing);
        assert_eq!(at("-support"), -(3.0 * spacing));
        assert!(Length::parse("3 dy").is_err());
        assert!(Length::parse("").is_err());
        assert!(Length::parse("nan").is_err());
        assert!(Length::parse("1e-3 + nan dx").is_err());
    }
}
