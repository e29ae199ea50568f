//! `profiles.csv`: `observable,time,coordinate,value,reference`, one row per sample, empty
//! cells for a missing coordinate (scalar series) or reference; floats at full precision.

use anyhow::{Context, Result, bail};
use sph_cases::ProfileRow;

/// The header row.
pub const PROFILE_COLUMNS: [&str; 5] = ["observable", "time", "coordinate", "value", "reference"];

/// The rows as CSV text.
pub fn profiles_to_csv(rows: &[ProfileRow]) -> Result<String> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.write_record(PROFILE_COLUMNS)?;
    let optional = |value: Option<f64>| value.map(|v| v.to_string()).unwrap_or_default();
    for row in rows {
        writer.write_record([
            row.observable.clone(),
            row.time.to_string(),
            optional(row.coordinate),
            row.value.to_string(),
            optional(row.reference),
        ])?;
    }
    let bytes = writer.into_inner().context("finishing profiles.csv")?;
    Ok(String::from_utf8(bytes)?)
}

/// Reads rows written by [`profiles_to_csv`].
pub fn profiles_from_csv(text: &str) -> Result<Vec<ProfileRow>> {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = reader.headers()?.iter().map(str::to_string).collect();
    if header != PROFILE_COLUMNS {
        bail!(
            "profiles.csv header is {header:?}, expected {}",
            PROFILE_COLUMNS.join(",")
        );
    }
    let mut rows = Vec::new();
    for (index, record) in reader.records().enumerate() {
        let record = record?;
        let line = index + 2;
        let number = |column: usize| -> Result<Option<f64>> {
            let field = record.get(column).unwrap_or("").trim();
            if field.is_empty() {
                return Ok(None);
            }
            field
                .parse::<f64>()
                .map(Some)
                .with_context(|| format!("profiles.csv line {line}: `{field}` is not a number"))
        };
        let required = |column: usize| -> Result<f64> {
            number(column)?.with_context(|| {
                format!(
                    "profiles.csv line {line}: `{}` is empty",
                    PROFILE_COLUMNS[column]
                )
            })
        };
        rows.push(ProfileRow {
            observable: record.get(0).unwrap_or("").to_string(),
            time: required(1)?,
            coordinate: number(2)?,
            value: required(3)?,
            reference: number(4)?,
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_round_trip_through_csv_with_empty_cells() {
        let rows = vec![
            ProfileRow {
                observable: "velocity_x".into(),
                time: 0.0225,
                coordinate: Some(5e-5),
                value: 1.234_567_890_123e-6,
                reference: Some(1.2e-6),
            },
            ProfileRow {
                observable: "head".into(),
                time: 0.005,
                coordinate: None,
                value: 9e-4,
                reference: None,
            },
        ];
        let text = profiles_to_csv(&rows).expect("writes");
        assert!(text.starts_with("observable,time,coordinate,value,reference\n"));
        assert!(text.contains("head,0.005,,0.0009,\n"), "{text}");
        assert_eq!(profiles_from_csv(&text).expect("reads"), rows);
    }
}
