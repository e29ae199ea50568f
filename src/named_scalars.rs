//! `NamedScalars`: a run's named scalar results (a discharge coefficient, a slip length, the
//! particles a sink removed), kept in the order the observers wrote them and written to
//! `summary.json` as one JSON object, name → value, counts as integers.

use std::fmt;

use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// One scalar result: a count of things (particles, data points) or a measured real number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ScalarValue {
    /// A count, written as a JSON integer.
    Count(u64),
    /// A real number, written as a JSON number (`null` when it is not finite: JSON has no NaN).
    Real(f64),
}

impl ScalarValue {
    /// The value as a real number.
    pub fn as_f64(self) -> f64 {
        match self {
            ScalarValue::Count(count) => count as f64,
            ScalarValue::Real(value) => value,
        }
    }
}

impl From<usize> for ScalarValue {
    fn from(count: usize) -> Self {
        ScalarValue::Count(count as u64)
    }
}

impl From<f64> for ScalarValue {
    fn from(value: f64) -> Self {
        ScalarValue::Real(value)
    }
}

impl fmt::Display for ScalarValue {
    /// A count as an integer, a real number with the formatter's precision.
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ScalarValue::Count(count) => write!(formatter, "{count}"),
            ScalarValue::Real(value) => fmt::Display::fmt(value, formatter),
        }
    }
}

impl Serialize for ScalarValue {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match *self {
            ScalarValue::Count(count) => serializer.serialize_u64(count),
            ScalarValue::Real(value) => serializer.serialize_f64(value),
        }
    }
}

impl<'de> Deserialize<'de> for ScalarValue {
    /// A JSON integer is a count, any other number real, `null` NaN (how serde_json writes a
    /// NaN).
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ValueVisitor;
        impl<'de> Visitor<'de> for ValueVisitor {
            type Value = ScalarValue;
            fn expecting(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
                formatter.write_str("a number or null")
            }
            fn visit_u64<E: de::Error>(self, count: u64) -> Result<ScalarValue, E> {
                Ok(ScalarValue::Count(count))
            }
            fn visit_i64<E: de::Error>(self, value: i64) -> Result<ScalarValue, E> {
                Ok(u64::try_from(value)
                    .map(ScalarValue::Count)
                    .unwrap_or(ScalarValue::Real(value as f64)))
            }
            fn visit_f64<E: de::Error>(self, value: f64) -> Result<ScalarValue, E> {
                Ok(ScalarValue::Real(value))
            }
            fn visit_unit<E: de::Error>(self) -> Result<ScalarValue, E> {
                Ok(ScalarValue::Real(f64::NAN))
            }
            fn visit_none<E: de::Error>(self) -> Result<ScalarValue, E> {
                Ok(ScalarValue::Real(f64::NAN))
            }
        }
        deserializer.deserialize_any(ValueVisitor)
    }
}

/// A run's named scalars in the order they were recorded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NamedScalars(Vec<(String, ScalarValue)>);

impl NamedScalars {
    /// Records `value` under `name`.
    pub fn push(&mut self, name: impl Into<String>, value: impl Into<ScalarValue>) {
        self.0.push((name.into(), value.into()));
    }

    /// The value named `name`, as a real number.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.0
            .iter()
            .find(|(key, _)| key == name)
            .map(|(_, value)| value.as_f64())
    }

    /// Each (name, value) in the order recorded.
    pub fn iter(&self) -> impl Iterator<Item = (&str, ScalarValue)> {
        self.0.iter().map(|(name, value)| (name.as_str(), *value))
    }
}

impl Serialize for NamedScalars {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (name, value) in &self.0 {
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for NamedScalars {
    /// The object `{name: value}`, or the list of `[name, value]` pairs that summaries written
    /// before the object form hold, so `sph report --collect` reads older run folders too.
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ScalarsVisitor;
        impl<'de> Visitor<'de> for ScalarsVisitor {
            type Value = NamedScalars;
            fn expecting(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
                formatter.write_str("an object of name → number, or a list of [name, number]")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<NamedScalars, A::Error> {
                let mut scalars = NamedScalars::default();
                while let Some((name, value)) = map.next_entry::<String, ScalarValue>()? {
                    scalars.push(name, value);
                }
                Ok(scalars)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut list: A) -> Result<NamedScalars, A::Error> {
                let mut scalars = NamedScalars::default();
                while let Some((name, value)) = list.next_element::<(String, ScalarValue)>()? {
                    scalars.push(name, value);
                }
                Ok(scalars)
            }
        }
        deserializer.deserialize_any(ScalarsVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example() -> NamedScalars {
        let mut scalars = NamedScalars::default();
        scalars.push("removed_particles", 1234_usize);
        scalars.push("discharge_coefficient", 0.61);
        scalars.push("a_nan", f64::NAN);
        scalars
    }

    #[test]
    fn scalars_are_written_as_an_object_with_counts_as_integers() {
        let json = serde_json::to_string(&example()).expect("JSON");
        assert_eq!(
            json,
            r#"{"removed_particles":1234,"discharge_coefficient":0.61,"a_nan":null}"#
        );
    }

    #[test]
    fn scalars_read_back_keep_their_order_kind_and_nan() {
        let json = serde_json::to_string(&example()).expect("JSON");
        let back: NamedScalars = serde_json::from_str(&json).expect("read");
        let names: Vec<&str> = back.iter().map(|(name, _)| name).collect();
        assert_eq!(
            names,
            ["removed_particles", "discharge_coefficient", "a_nan"]
        );
        assert_eq!(back.0[0].1, ScalarValue::Count(1234));
        assert_eq!(back.get("discharge_coefficient"), Some(0.61));
        assert!(back.get("a_nan").is_some_and(f64::is_nan));
        assert_eq!(back.get("absent"), None);
    }

    #[test]
    fn summaries_written_as_a_list_of_pairs_still_read() {
        let old =
            r#"[["removed_particles", 12.0], ["discharge_coefficient", 0.6], ["gone", null]]"#;
        let scalars: NamedScalars = serde_json::from_str(old).expect("read");
        assert_eq!(scalars.get("removed_particles"), Some(12.0));
        assert_eq!(scalars.get("discharge_coefficient"), Some(0.6));
        assert!(scalars.get("gone").is_some_and(f64::is_nan));
    }

    #[test]
    fn a_count_prints_as_an_integer_and_a_real_with_the_asked_precision() {
        assert_eq!(format!("{:.3}", ScalarValue::Count(7)), "7");
        assert_eq!(format!("{:.3}", ScalarValue::Real(0.5)), "0.500");
    }
}
