//! `--set key=value` overrides: a dotted key into a serde value (a scheme, a case's
//! parameters, a scene), checked against the keys that exist, with errors that name the key,
//! the value, what is accepted and the fix.

use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::usage_error::UsageError;

/// One `--set key=value`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Override {
    /// Dotted key, e.g. `scheme.kernel` or `case.lid_speed`.
    pub key: String,
    /// The value as typed; parsed as a TOML value (numbers, booleans, arrays), else a string.
    pub value: String,
}

impl Override {
    /// Parses `key=value`.
    pub fn parse(text: &str) -> Result<Self, UsageError> {
        match text.split_once('=') {
            Some((key, value)) if !key.trim().is_empty() => Ok(Self {
                key: key.trim().to_string(),
                value: value.trim().to_string(),
            }),
            _ => Err(UsageError::new(
                "--set",
                format!("`{text}`"),
                "key=value, e.g. scheme.kernel=lucy or case.lid_speed=5e-5",
                "write the key, an equals sign and the value",
            )),
        }
    }

    /// The value as JSON: TOML syntax for numbers, booleans and arrays, a plain string
    /// otherwise.
    pub fn json_value(&self) -> Value {
        let parsed = toml::from_str::<toml::Table>(&format!("value = {}", self.value))
            .ok()
            .and_then(|table| table.get("value").cloned())
            .and_then(|value| serde_json::to_value(value).ok());
        parsed.unwrap_or_else(|| Value::String(self.value.clone()))
    }

    /// The key with `prefix.` removed, when it starts with it.
    pub fn strip_prefix<'a>(&'a self, prefix: &str) -> Option<&'a str> {
        self.key
            .strip_prefix(prefix)
            .and_then(|rest| rest.strip_prefix('.'))
    }
}

/// Every dotted leaf key of `value` (objects only; arrays and scalars are leaves).
pub fn leaf_keys(value: &Value, prefix: &str, out: &mut Vec<String>) {
    match value {
        Value::Object(map) => {
            for (key, child) in map {
                let path = if prefix.is_empty() {
                    key.clone()
                } else {
                    format!("{prefix}.{key}")
                };
                if child.is_object() {
                    leaf_keys(child, &path, out);
                } else {
                    out.push(path);
                }
            }
        }
        _ => out.push(prefix.to_string()),
    }
}

/// Applies the overrides whose key is `prefix.<path>` to `target`; the rest are left for
/// other targets. Unknown paths and values the type rejects are usage errors.
pub fn apply_overrides<T: Serialize + DeserializeOwned>(
    target: &T,
    prefix: &str,
    overrides: &[Override],
) -> Result<T, UsageError> {
    let mut value = serde_json::to_value(target)
        .map_err(|error| UsageError::message(format!("internal: {error}")))?;
    let mut changed = false;
    for item in overrides {
        let Some(path) = item.strip_prefix(prefix) else {
            continue;
        };
        set_path(&mut value, prefix, path, item)?;
        changed = true;
        // Check each override as it is applied, so the error names the key that broke it.
        serde_json::from_value::<T>(value.clone()).map_err(|error| {
            UsageError::new(
                &item.key,
                &item.value,
                format!("a value of the right type ({error})"),
                format!(
                    "see the accepted values above, e.g. `sph run … --set {}=…`",
                    item.key
                ),
            )
        })?;
    }
    if !changed {
        return serde_json::from_value(value)
            .map_err(|error| UsageError::message(format!("internal: {error}")));
    }
    serde_json::from_value(value).map_err(|error| UsageError::message(error.to_string()))
}

fn set_path(root: &mut Value, prefix: &str, path: &str, item: &Override) -> Result<(), UsageError> {
    let mut accepted = Vec::new();
    leaf_keys(root, prefix, &mut accepted);
    let unknown = || {
        UsageError::new(
            &item.key,
            &item.value,
            format!("one of the keys {}", accepted.join(", ")),
            "check the spelling of the key",
        )
    };
    let mut node = &mut *root;
    let segments: Vec<&str> = path.split('.').collect();
    for (index, segment) in segments.iter().enumerate() {
        let last = index + 1 == segments.len();
        let Value::Object(map) = node else {
            return Err(unknown());
        };
        let Some(child) = map.get_mut(*segment) else {
            return Err(unknown());
        };
        if last {
            let new_value = item.json_value();
            *child = shorthand(child, new_value);
            return Ok(());
        }
        node = child;
    }
    Err(unknown())
}

/// A number given for an externally tagged enum holding one number (e.g. `smoothing_ratio
/// = 1.3` for `{"fixed": 1.3}`) keeps the tag when it is the only one the value has.
fn shorthand(current: &Value, new_value: Value) -> Value {
    if let (Value::Object(map), Value::Number(_)) = (current, &new_value)
        && map.len() == 1
        && let Some((tag, Value::Number(_))) = map.iter().next()
    {
        let mut replaced = serde_json::Map::new();
        replaced.insert(tag.clone(), new_value);
        return Value::Object(replaced);
    }
    new_value
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_cases::Scheme;

    fn set(text: &str) -> Override {
        Override::parse(text).expect("key=value")
    }

    #[test]
    fn a_scheme_field_is_overridden_by_its_dotted_key() {
        let scheme = apply_overrides(
            &Scheme::adami(),
            "scheme",
            &[set("scheme.kernel=lucy"), set("scheme.time_step_scale=0.5")],
        )
        .expect("valid keys");
        assert_eq!(scheme.kernel, sph_core::kernel::KernelChoice::Lucy);
        assert_eq!(scheme.time_step_scale, 0.5);
    }

    #[test]
    fn a_number_for_a_fixed_smoothing_ratio_keeps_the_tag() {
        let scheme = apply_overrides(
            &Scheme::adami(),
            "scheme",
            &[set("scheme.smoothing_ratio=1.3")],
        )
        .expect("shorthand");
        assert_eq!(
            scheme.smoothing_ratio,
            sph_cases::scheme::SmoothingRatio::Fixed(1.3)
        );
    }

    #[test]
    fn an_unknown_key_is_named_with_the_accepted_keys() {
        let error = apply_overrides(&Scheme::adami(), "scheme", &[set("scheme.kernl=lucy")])
            .expect_err("unknown key");
        assert!(error.message.contains("scheme.kernl"), "{error}");
        assert!(error.message.contains("scheme.kernel"), "{error}");
    }

    #[test]
    fn a_bad_value_names_the_key_and_the_accepted_values() {
        let error = apply_overrides(&Scheme::adami(), "scheme", &[set("scheme.kernel=gauss")])
            .expect_err("bad variant");
        assert!(error.message.contains("scheme.kernel"), "{error}");
        assert!(error.message.contains("lucy"), "{error}");
    }
}
