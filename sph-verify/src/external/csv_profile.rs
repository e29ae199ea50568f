//! Reading a (coordinate, value) profile from CSV text.

use crate::VerifyError;

/// Reads a profile from CSV text: a header row (names are not checked), then rows whose first
/// two fields are the coordinate and the value; further fields are ignored, blank lines are
/// skipped, surrounding spaces are trimmed. Errors name the line and what was expected.
pub fn read_csv_profile(text: &str) -> Result<Vec<(f64, f64)>, VerifyError> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let mut points = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|error| VerifyError::Parse {
            line: error
                .position()
                .map_or(0, |position| position.line() as usize),
            expected: "a CSV record".to_string(),
            found: error.to_string(),
        })?;
        let line = record
            .position()
            .map_or(0, |position| position.line() as usize);
        let number = |index: usize, name: &str| -> Result<f64, VerifyError> {
            let field = record.get(index).ok_or_else(|| VerifyError::Parse {
                line,
                expected: format!("2 fields `coordinate,value`, missing the {name}"),
                found: record.iter().collect::<Vec<_>>().join(","),
            })?;
            field.parse::<f64>().map_err(|_| VerifyError::Parse {
                line,
                expected: format!("a number for the {name}"),
                found: field.to_string(),
            })
        };
        points.push((number(0, "coordinate")?, number(1, "value")?));
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_profile_is_read_with_header_and_spaces() {
        let text = "y, u, extra\n0.0, 1.5, x\n 2.5e-4 ,-3e-6\n";
        assert_eq!(
            read_csv_profile(text).expect("valid"),
            vec![(0.0, 1.5), (2.5e-4, -3e-6)]
        );
    }

    #[test]
    fn csv_errors_name_the_line() {
        let error = read_csv_profile("y,u\n0.1,0.2\n0.3,abc\n").expect_err("bad value");
        assert_eq!(
            error,
            VerifyError::Parse {
                line: 3,
                expected: "a number for the value".to_string(),
                found: "abc".to_string()
            }
        );
        let missing = read_csv_profile("y,u\n0.1\n").expect_err("one field");
        assert!(
            matches!(missing, VerifyError::Parse { line: 2, .. }),
            "{missing}"
        );
    }
}
