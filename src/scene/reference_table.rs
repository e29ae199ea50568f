//! A reference profile tabulated in a CSV file (published data): two named columns, scaled
//! to the scene's units, and the comparison of a binned profile with it at the table's
//! points.

use std::path::{Path, PathBuf};

use crate::usage_error::UsageError;

/// The points of a tabulated profile, ascending in the coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceTable {
    /// The file read.
    pub path: PathBuf,
    /// Coordinates, m (scaled), ascending.
    pub coordinates: Vec<f64>,
    /// Values (scaled), one per coordinate.
    pub values: Vec<f64>,
}

/// The table's file for a scene at `scene_path`: `path` as written when absolute, else
/// relative to the scene file's folder.
pub fn resolve(scene_path: &str, path: &str) -> PathBuf {
    let path = Path::new(path);
    if path.is_absolute() {
        return path.to_path_buf();
    }
    Path::new(scene_path)
        .parent()
        .map_or_else(|| path.to_path_buf(), |folder| folder.join(path))
}

/// Where a table's text comes from: a file beside the scene, or the data shipped with a
/// scene run by name.
#[derive(Debug, Clone, PartialEq)]
pub enum TableSource {
    /// A file on disk.
    File(PathBuf),
    /// A shipped data file (path relative to `scenes/`); `None` when there is no such file.
    Shipped(String, Option<&'static str>),
}

impl TableSource {
    /// The source of the table at `path` for the scene `spec` runs (`shipped`: a scene run by
    /// name).
    pub fn of(spec: &crate::run_spec::RunSpec, path: &str, shipped: bool) -> Self {
        if shipped {
            let text = crate::shipped_scenes::data(path).map(|file| file.text);
            TableSource::Shipped(format!("scenes/{path}"), text)
        } else {
            TableSource::File(resolve(&spec.target, path))
        }
    }

    fn shown(&self) -> String {
        match self {
            TableSource::File(path) => path.display().to_string(),
            TableSource::Shipped(path, _) => path.clone(),
        }
    }
}

impl ReferenceTable {
    /// Reads `file` (header row, `#` comment lines), taking the columns `coordinate` and
    /// `value`, each multiplied by its scale, of the rows whose column `select.0` holds
    /// `select.1` (all rows without a selection). `key` names the scene's entry in messages.
    pub fn read(
        key: &str,
        source: &TableSource,
        (coordinate, coordinate_scale): (&str, f64),
        (value, value_scale): (&str, f64),
        select: Option<(&str, &str)>,
    ) -> Result<Self, UsageError> {
        let shown = source.shown();
        let unreadable = |error: String| {
            UsageError::new(
                format!("{key}.path"),
                &shown,
                "a readable CSV file (relative to the scene file)",
                format!("check the path ({error})"),
            )
        };
        let text = match source {
            TableSource::File(path) => {
                std::fs::read_to_string(path).map_err(|error| unreadable(error.to_string()))?
            }
            TableSource::Shipped(_, Some(text)) => text.to_string(),
            TableSource::Shipped(_, None) => {
                return Err(unreadable("no such file ships with the scenes".into()));
            }
        };
        let mut reader = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let headers = reader
            .headers()
            .map_err(|error| {
                UsageError::new(
                    format!("{key}.path"),
                    &shown,
                    "a CSV file whose first row names its columns",
                    format!("add a header row ({error})"),
                )
            })?
            .clone();
        let column = |field: &str, name: &str| {
            headers.iter().position(|h| h == name).ok_or_else(|| {
                let names: Vec<&str> = headers.iter().collect();
                UsageError::new(
                    format!("{key}.{field}"),
                    name,
                    format!("a column of {shown}: {}", names.join(", ")),
                    "name one of the file's columns",
                )
            })
        };
        let (coordinate_column, value_column) =
            (column("coordinate", coordinate)?, column("value", value)?);
        let selection = match select {
            Some((name, wanted)) => Some((column("select.column", name)?, wanted)),
            None => None,
        };
        let mut points = Vec::new();
        for (row, record) in reader.records().enumerate() {
            let line = row + 2;
            let record = record.map_err(|error| {
                UsageError::new(
                    format!("{key}.path"),
                    &shown,
                    "rows of numbers, as many as the header names",
                    format!("fix row {line} ({error})"),
                )
            })?;
            if let Some((column, wanted)) = selection
                && record.get(column) != Some(wanted)
            {
                continue;
            }
            let number = |column: usize, name: &str| {
                let text = record.get(column).unwrap_or("");
                text.parse::<f64>()
                    .ok()
                    .filter(|value| value.is_finite())
                    .ok_or_else(|| {
                        UsageError::new(
                            format!("{key}.path"),
                            format!("{shown}, row {line}, column `{name}`: `{text}`"),
                            "a finite number",
                            "fix the file",
                        )
                    })
            };
            points.push((
                number(coordinate_column, coordinate)? * coordinate_scale,
                number(value_column, value)? * value_scale,
            ));
        }
        if points.len() < 2 {
            return Err(UsageError::new(
                format!("{key}.path"),
                format!(
                    "{shown}: {} row(s){}",
                    points.len(),
                    select.map_or(String::new(), |(name, wanted)| format!(
                        " with {name} = {wanted}"
                    ))
                ),
                "at least two points",
                "add the reference's points",
            ));
        }
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        if let Some(pair) = points.windows(2).find(|pair| pair[0].0 == pair[1].0) {
            return Err(UsageError::new(
                format!("{key}.path"),
                format!("{shown}: coordinate {} twice", pair[0].0 / coordinate_scale),
                "one value per coordinate",
                "remove the repeated row",
            ));
        }
        Ok(Self {
            path: PathBuf::from(shown),
            coordinates: points.iter().map(|p| p.0).collect(),
            values: points.iter().map(|p| p.1).collect(),
        })
    }

    /// The table's value at `coordinate`, linear between its points; `None` outside them.
    pub fn value(&self, coordinate: f64) -> Option<f64> {
        interpolate(&self.coordinates, &self.values, coordinate)
    }

    /// The table's points inside `[lower, upper]` paired with `profile` (ascending
    /// coordinates and values, e.g. bin centres and means) interpolated there: `(profile,
    /// reference)` pairs, and how many points fell outside.
    pub fn compare(&self, at: &[f64], profile: &[f64]) -> (Vec<(f64, f64)>, usize) {
        let mut pairs = Vec::new();
        let mut outside = 0;
        for (&coordinate, &reference) in self.coordinates.iter().zip(&self.values) {
            match interpolate(at, profile, coordinate) {
                Some(value) => pairs.push((value, reference)),
                None => outside += 1,
            }
        }
        (pairs, outside)
    }
}

/// Linear interpolation in ascending `xs`; `None` outside `[xs[0], xs[last]]`.
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    let (first, last) = (*xs.first()?, *xs.last()?);
    if !(first..=last).contains(&x) {
        return None;
    }
    let upper = xs.partition_point(|&c| c < x).min(xs.len() - 1);
    if xs[upper] == x || upper == 0 {
        return Some(ys[upper]);
    }
    let (x0, x1) = (xs[upper - 1], xs[upper]);
    let weight = (x - x0) / (x1 - x0);
    Some(ys[upper - 1] + weight * (ys[upper] - ys[upper - 1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_between_points_and_absent_outside() {
        let xs = [0.0, 1.0, 3.0];
        let ys = [0.0, 2.0, 0.0];
        assert_eq!(interpolate(&xs, &ys, 0.5), Some(1.0));
        assert_eq!(interpolate(&xs, &ys, 2.0), Some(1.0));
        assert_eq!(interpolate(&xs, &ys, 3.0), Some(0.0));
        assert_eq!(interpolate(&xs, &ys, 0.0), Some(0.0));
        assert_eq!(interpolate(&xs, &ys, -0.1), None);
        assert_eq!(interpolate(&xs, &ys, 3.1), None);
    }

    #[test]
    fn a_table_is_read_scaled_and_sorted_and_a_missing_column_is_named() {
        let folder = tempfile::tempdir().expect("temporary folder");
        let file = folder.path().join("data.csv");
        std::fs::write(&file, "# a comment\ny, u\n1.0, 1.0\n0.5, -0.2\n0.0, 0.0\n")
            .expect("written");
        let source = TableSource::File(file);
        let table = ReferenceTable::read("reference", &source, ("y", 2.0), ("u", 3.0), None)
            .expect("a good table");
        assert_eq!(table.coordinates, vec![0.0, 1.0, 2.0]);
        assert_eq!(table.values, vec![0.0, -0.6000000000000001, 3.0]);
        let error = ReferenceTable::read("reference", &source, ("y", 1.0), ("v", 1.0), None)
            .expect_err("no column v");
        let message = error.to_string();
        assert!(
            message.contains("reference.value") && message.contains("y, u"),
            "{message}"
        );
    }

    #[test]
    fn a_selection_reads_only_its_rows_and_a_selection_with_no_rows_is_refused() {
        let folder = tempfile::tempdir().expect("temporary folder");
        let file = folder.path().join("data.csv");
        std::fs::write(
            &file,
            "set,t,z\na,0.0,1.0\nb,0.0,5.0\na,1.0,2.0\nb,2.0,6.0\n",
        )
        .expect("written");
        let source = TableSource::File(file);
        let table =
            ReferenceTable::read("data", &source, ("t", 1.0), ("z", 1.0), Some(("set", "b")))
                .expect("rows of b");
        assert_eq!(table.coordinates, vec![0.0, 2.0]);
        assert_eq!(table.values, vec![5.0, 6.0]);
        let error =
            ReferenceTable::read("data", &source, ("t", 1.0), ("z", 1.0), Some(("set", "c")))
                .expect_err("no rows of c");
        assert!(error.to_string().contains("with set = c"), "{error}");
    }

    #[test]
    fn a_comparison_leaves_out_the_points_outside_the_profile() {
        let table = ReferenceTable {
            path: PathBuf::new(),
            coordinates: vec![0.0, 0.5, 1.0],
            values: vec![0.0, 1.0, 0.0],
        };
        let (pairs, outside) = table.compare(&[0.25, 0.75], &[2.0, 4.0]);
        assert_eq!(pairs, vec![(3.0, 1.0)]);
        assert_eq!(outside, 2);
    }
}
