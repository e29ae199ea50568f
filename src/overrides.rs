//! `--set key=value` overrides: a dotted key into a TOML document (a scheme, a case's
//! parameters, a scene), checked against the keys that exist, with errors that name the key,
//! the value, what is accepted, the nearest key and the fix. Values travel as TOML, which
//! holds every float (NaN and ±∞ included), so an override is never lost on the way; every
//! float is then checked finite (lengths may be `inf`) before the one deserialisation.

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
                "key=value, e.g. scheme.kernel=lucy or end_time=0.5",
                "write the key, an equals sign and the value",
            )),
        }
    }

    /// The value as TOML: TOML syntax for numbers (`nan` and `inf` included), booleans,
    /// arrays and inline tables, a plain string otherwise.
    pub fn toml_value(&self) -> toml::Value {
        toml::from_str::<toml::Table>(&format!("value = {}", self.value))
            .ok()
            .and_then(|mut table| table.remove("value"))
            .unwrap_or_else(|| toml::Value::String(self.value.clone()))
    }
}

/// Every dotted leaf key of `value`: arrays and scalars are leaves, and an array of tables
/// is a leaf with its elements' keys below it (`fluid` and `fluid[0].velocity`).
pub fn leaf_keys(value: &Value, prefix: &str, out: &mut Vec<String>) {
    match value {
        Value::Object(map) => {
            for (key, child) in map {
                let path = if prefix.is_empty() {
                    key.clone()
                } else {
                    format!("{prefix}.{key}")
                };
                match child {
                    Value::Object(_) => leaf_keys(child, &path, out),
                    Value::Array(items) => {
                        out.push(path.clone());
                        for (index, item) in items.iter().enumerate() {
                            if item.is_object() {
                                leaf_keys(item, &format!("{path}[{index}]"), out);
                            }
                        }
                    }
                    _ => out.push(path),
                }
            }
        }
        _ => out.push(prefix.to_string()),
    }
}

/// A path segment as a key and, for `name[index]`, the element's index.
pub fn segment_parts(segment: &str) -> (&str, Option<usize>) {
    segment
        .strip_suffix(']')
        .and_then(|rest| rest.split_once('['))
        .and_then(|(name, index)| Some((name, Some(index.parse().ok()?))))
        .unwrap_or((segment, None))
}

/// The dotted keys a serialisable value has (absent options included, as leaves).
pub fn accepted_keys<T: Serialize>(target: &T, prefix: &str) -> Vec<String> {
    let mut keys = Vec::new();
    if let Ok(value) = serde_json::to_value(target) {
        leaf_keys(&value, prefix, &mut keys);
    }
    keys
}

/// Sets each `(path, override)` in `document` (a path is dotted from the document's root),
/// after checking the path against `accepted` (dotted keys; a path may also go below an
/// accepted leaf that is an absent table, e.g. `scheme.artificial_viscosity.alpha`). Each
/// override is checked as it is applied (the document must still deserialise as `T`), so the
/// error names the key that broke it. `shown` turns a path into the key as the user wrote it.
pub fn apply_to_document<T: DeserializeOwned>(
    document: toml::Table,
    accepted: &[String],
    overrides: &[(&str, &Override)],
    shown: impl Fn(&str) -> String,
) -> Result<toml::Table, UsageError> {
    let original = document.clone();
    let mut document = document;
    for (path, item) in overrides {
        let known = accepted.iter().any(|key| {
            key == path
                || path
                    .strip_prefix(key.as_str())
                    .is_some_and(|rest| rest.starts_with('.'))
                || key
                    .strip_prefix(*path)
                    .is_some_and(|rest| rest.starts_with('.'))
        });
        if !known {
            return Err(unknown_key(path, item, accepted, &shown));
        }
        set_path(&mut document, path, item.toml_value());
    }
    let Err(together) = T::deserialize(toml::Value::Table(document.clone())) else {
        return Ok(document);
    };
    // Name the override that breaks the document on its own (overrides that only work
    // together, such as a new time-step kind and its dt, are checked together).
    let rejected = |path: &str, item: &Override, error: String| {
        UsageError::new(
            shown(path),
            &item.value,
            format!(
                "a value of the right type ({})",
                error.trim_end().replace('\n', " ")
            ),
            format!(
                "see the accepted values, e.g. `sph run … --set {}=…`",
                shown(path)
            ),
        )
    };
    for (path, item) in overrides {
        let mut alone = original.clone();
        set_path(&mut alone, path, item.toml_value());
        if let Err(error) = T::deserialize(toml::Value::Table(alone)) {
            return Err(rejected(path, item, error.to_string()));
        }
    }
    let keys: Vec<String> = overrides.iter().map(|(path, _)| shown(path)).collect();
    Err(UsageError::new(
        keys.join(", "),
        "(together)",
        format!(
            "values of the right type ({})",
            together.to_string().trim_end()
        ),
        "check the values of these --set keys together",
    ))
}

/// Deserialises the document once; `wrap` turns serde's message into the usage error.
pub fn deserialize<T: DeserializeOwned>(
    document: toml::Table,
    wrap: &dyn Fn(String) -> UsageError,
) -> Result<T, UsageError> {
    T::deserialize(toml::Value::Table(document))
        .map_err(|error| wrap(error.to_string().trim_end().to_string()))
}

fn unknown_key(
    path: &str,
    item: &Override,
    accepted: &[String],
    shown: &dyn Fn(&str) -> String,
) -> UsageError {
    let segments: Vec<&str> = path.split('.').collect();
    // An element that does not exist: name the ones that do.
    for depth in 0..segments.len() {
        let (name, Some(_)) = segment_parts(segments[depth]) else {
            continue;
        };
        let element = segments[..=depth].join(".");
        if accepted
            .iter()
            .any(|key| key.starts_with(&format!("{element}.")))
        {
            continue;
        }
        let array = [&segments[..depth], &[name]].concat().join(".");
        let count = (0..)
            .take_while(|index| {
                accepted
                    .iter()
                    .any(|key| key.starts_with(&format!("{array}[{index}].")))
            })
            .count();
        return UsageError::new(
            shown(path),
            &item.value,
            format!(
                "an element that exists: {count} in `{}`{}",
                shown(&array),
                if count > 0 {
                    format!(" (indices 0 to {})", count - 1)
                } else {
                    String::new()
                }
            ),
            "use an existing index, or add the block to the scene file",
        );
    }
    // The keys of the deepest table of the path that exists (siblings, not all keys).
    let mut parent = segments.len().saturating_sub(1);
    let siblings = loop {
        let head = segments[..parent].join(".");
        let found: Vec<String> = accepted
            .iter()
            .filter(|key| head.is_empty() || key.starts_with(&format!("{head}.")))
            .map(|key| shown(key))
            .collect();
        if !found.is_empty() || parent == 0 {
            break found;
        }
        parent -= 1;
    };
    let nearest = accepted
        .iter()
        .map(|key| (strsim::levenshtein(key, path), key))
        .min_by_key(|(distance, _)| *distance)
        .filter(|(distance, key)| *distance <= 2.max(key.len() / 3));
    // Else the keys that end in the same name (`case.lid_speed` on a scene:
    // `output.profile.reference.lid_speed`).
    let last = path.rsplit('.').next().unwrap_or(path);
    let same_name: Vec<String> = accepted
        .iter()
        .filter(|key| key.rsplit('.').next() == Some(last) && key.as_str() != path)
        .map(|key| format!("`{}`", shown(key)))
        .collect();
    let fix = match nearest {
        Some((_, key)) => format!("did you mean `{}`?", shown(key)),
        None if !same_name.is_empty() => format!("did you mean {}?", same_name.join(" or ")),
        None => "check the spelling of the key".to_string(),
    };
    UsageError::new(
        shown(path),
        &item.value,
        format!("one of the keys {}", siblings.join(", ")),
        fix,
    )
}

/// Sets `path` (dotted) in `table` to `value`, creating the tables on the way. A number
/// given for a table holding one number (e.g. `smoothing_ratio = 1.3` for `{ fixed = 1.3 }`)
/// keeps the table's key.
fn set_path(table: &mut toml::Table, path: &str, value: toml::Value) {
    let (head, last) = match path.rsplit_once('.') {
        Some((head, last)) => (Some(head), last),
        None => (None, path),
    };
    let mut node = table;
    if let Some(head) = head {
        for segment in head.split('.') {
            let (key, index) = segment_parts(segment);
            let entry = node
                .entry(key.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            // An element of an array of tables (the accepted keys name only those that
            // exist).
            let element = match (index, &*entry) {
                (Some(index), toml::Value::Array(items)) if index < items.len() => Some(index),
                _ => None,
            };
            let entry = match (element, entry) {
                (Some(index), toml::Value::Array(items)) => &mut items[index],
                (_, entry) => entry,
            };
            if !entry.is_table() {
                *entry = toml::Value::Table(toml::Table::new());
            }
            let toml::Value::Table(child) = entry else {
                unreachable!("made a table just above")
            };
            node = child;
        }
    }
    if let (key, Some(index)) = segment_parts(last)
        && let Some(toml::Value::Array(items)) = node.get_mut(key)
        && index < items.len()
    {
        items[index] = value;
        return;
    }
    let value = match (node.get(last), &value) {
        (Some(toml::Value::Table(current)), toml::Value::Float(_) | toml::Value::Integer(_))
            if current.len() == 1
                && current.values().all(|inner| {
                    matches!(inner, toml::Value::Float(_) | toml::Value::Integer(_))
                }) =>
        {
            let tag = current.keys().next().cloned().unwrap_or_default();
            let mut replaced = toml::Table::new();
            replaced.insert(tag, value);
            toml::Value::Table(replaced)
        }
        _ => value,
    };
    node.insert(last.to_string(), value);
}

/// Refuses a NaN anywhere in `document`, and ±∞ except where `infinite_allowed(path)` (a
/// length, where `inf` means "to the domain's edge"). Paths are dotted with indices
/// (`fluid[0].lower[1]`); `shown` turns one into the key as the user wrote it.
pub fn check_finite(
    document: &toml::Table,
    shown: &dyn Fn(&str) -> String,
    infinite_allowed: &dyn Fn(&str) -> bool,
) -> Result<(), UsageError> {
    fn walk(
        value: &toml::Value,
        path: &str,
        shown: &dyn Fn(&str) -> String,
        infinite_allowed: &dyn Fn(&str) -> bool,
    ) -> Result<(), UsageError> {
        match value {
            toml::Value::Float(number) if number.is_nan() => Err(UsageError::new(
                shown(path),
                "nan",
                "a number (NaN is never a valid parameter)",
                "give the value in SI units",
            )),
            toml::Value::Float(number) if number.is_infinite() && !infinite_allowed(path) => {
                Err(UsageError::new(
                    shown(path),
                    number,
                    "a finite number",
                    "give the value in SI units (only lengths may be \"inf\")",
                ))
            }
            toml::Value::Table(table) => {
                for (key, child) in table {
                    let child_path = if path.is_empty() {
                        key.clone()
                    } else {
                        format!("{path}.{key}")
                    };
                    walk(child, &child_path, shown, infinite_allowed)?;
                }
                Ok(())
            }
            toml::Value::Array(items) => {
                for (index, child) in items.iter().enumerate() {
                    walk(child, &format!("{path}[{index}]"), shown, infinite_allowed)?;
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
    for (key, value) in document {
        walk(value, key, shown, infinite_allowed)?;
    }
    Ok(())
}

/// The value at a dotted key of [`leaf_keys`] (`fluid[0].velocity`), if it is there.
pub fn value_at<'a>(value: &'a Value, key: &str) -> Option<&'a Value> {
    key.split('.').try_fold(value, |node, segment| {
        let (name, index) = segment_parts(segment);
        let child = node.get(name)?;
        match index {
            Some(index) => child.get(index),
            None => Some(child),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_cases::Scheme;

    fn set(text: &str) -> Override {
        Override::parse(text).expect("key=value")
    }

    /// Applies the overrides whose key is `prefix.<path>` to `target` (a struct, as the scene
    /// applies them to its document); the rest are left for other targets. Unknown paths, non-finite numbers and values the type rejects are usage
    /// errors naming the key (as the user wrote it).
    pub fn apply_overrides<T: Serialize + DeserializeOwned>(
        target: &T,
        prefix: &str,
        overrides: &[Override],
    ) -> Result<T, UsageError> {
        let relevant: Vec<(&str, &Override)> = overrides
            .iter()
            .filter_map(|item| {
                let path = item.key.strip_prefix(prefix)?.strip_prefix('.')?;
                Some((path, item))
            })
            .collect();
        let document = match toml::Value::try_from(target) {
            Ok(toml::Value::Table(table)) => table,
            Ok(_) => return Err(UsageError::message("internal: parameters are not a table")),
            Err(error) => return Err(UsageError::message(format!("internal: {error}"))),
        };
        let accepted = accepted_keys(target, "");
        let document = apply_to_document::<T>(document, &accepted, &relevant, |path| {
            format!("{prefix}.{path}")
        })?;
        check_finite(&document, &|path| format!("{prefix}.{path}"), &|_| false)?;
        deserialize(document, &|error| {
            UsageError::message(format!("invalid {prefix} parameters: {error}"))
        })
    }

    #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
    struct Block {
        name: String,
        velocity: Vec<f64>,
        extra: Option<f64>,
    }

    #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
    struct Blocks {
        block: Vec<Block>,
    }

    #[test]
    fn an_element_of_an_array_of_tables_is_overridden_by_its_index_and_only_one_that_exists() {
        let block = |name: &str| Block {
            name: name.into(),
            velocity: vec![0.0, 0.0],
            extra: None,
        };
        let blocks = Blocks {
            block: vec![block("first"), block("second")],
        };
        let changed = apply_overrides(
            &blocks,
            "scene",
            &[
                set("scene.block[1].velocity=[1.0, 2.0]"),
                set("scene.block[0].extra=3.0"),
            ],
        )
        .expect("both elements exist");
        assert_eq!(changed.block[0].velocity, vec![0.0, 0.0]);
        assert_eq!(changed.block[0].extra, Some(3.0));
        assert_eq!(changed.block[1].velocity, vec![1.0, 2.0]);
        assert_eq!(changed.block[1].name, "second");
        let whole = apply_overrides(
            &blocks,
            "scene",
            &[set(
                "scene.block[0]={ name = \"only\", velocity = [5.0, 6.0] }",
            )],
        )
        .expect("a whole element");
        assert_eq!(whole.block[0].name, "only");
        assert_eq!(whole.block.len(), 2);
        let error = apply_overrides(
            &blocks,
            "scene",
            &[set("scene.block[2].velocity=[1.0, 2.0]")],
        )
        .expect_err("no third block");
        assert!(
            error.to_string().contains("scene.block[2].velocity"),
            "{error}"
        );
        assert!(error.to_string().contains("indices 0 to 1"), "{error}");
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
    fn an_unknown_key_is_named_with_its_siblings_and_the_nearest_key() {
        let error = apply_overrides(&Scheme::adami(), "scheme", &[set("scheme.kernl=lucy")])
            .expect_err("unknown key");
        assert!(error.message.contains("scheme.kernl"), "{error}");
        assert!(
            error.message.contains("did you mean `scheme.kernel`"),
            "{error}"
        );
    }

    #[test]
    fn a_bad_value_names_the_key_and_the_accepted_values() {
        let error = apply_overrides(&Scheme::adami(), "scheme", &[set("scheme.kernel=gauss")])
            .expect_err("bad variant");
        assert!(error.message.contains("lucy"), "{error}");
    }

    #[test]
    fn a_nan_override_is_refused_with_its_key_not_dropped() {
        let error = apply_overrides(
            &Scheme::adami(),
            "scheme",
            &[set("scheme.viscosity_regularisation=nan")],
        )
        .expect_err("NaN refused");
        assert!(
            error.message.contains("scheme.viscosity_regularisation"),
            "{error}"
        );
        let error = apply_overrides(
            &Scheme::adami(),
            "scheme",
            &[set("scheme.time_step_scale=inf")],
        )
        .expect_err("inf refused");
        assert!(error.message.contains("scheme.time_step_scale"), "{error}");
    }

    #[test]
    fn a_float_survives_the_override_path_bit_for_bit() {
        let scheme = apply_overrides(
            &Scheme::adami(),
            "scheme",
            &[set("scheme.time_step_scale=1.2345678901234567")],
        )
        .expect("valid");
        assert_eq!(scheme.time_step_scale, 1.2345678901234567);
        assert_eq!(
            scheme,
            Scheme {
                time_step_scale: 1.2345678901234567,
                ..Scheme::adami()
            }
        );
    }
}
