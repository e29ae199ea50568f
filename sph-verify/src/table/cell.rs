//! A typed table cell: the type decides how the value is rendered.

use super::significant_digits::format_significant;

/// One table cell. Markdown renders floats at 3 significant digits; CSV at full precision.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Free text, printed as is (pipes escaped in markdown).
    Text(String),
    /// An exact integer count or index.
    Integer(i64),
    /// A real number.
    Float(f64),
    /// A yes/no flag.
    Flag(bool),
    /// No value (for example the error of a run that failed): `—` in markdown, empty in CSV.
    Missing,
}

impl Cell {
    /// A cell for an optional float: [`Cell::Missing`] for `None`.
    pub fn optional_float(value: Option<f64>) -> Self {
        value.map_or(Cell::Missing, Cell::Float)
    }

    /// A cell for an unsigned count; counts beyond `i64::MAX` become text.
    pub fn count(value: u64) -> Self {
        i64::try_from(value).map_or_else(|_| Cell::Text(value.to_string()), Cell::Integer)
    }

    /// The markdown rendering of the cell.
    pub fn to_markdown(&self) -> String {
        match self {
            Cell::Text(text) => text.replace('|', "\\|"),
            Cell::Integer(value) => value.to_string(),
            Cell::Float(value) => format_significant(*value),
            Cell::Flag(value) => if *value { "yes" } else { "no" }.to_string(),
            Cell::Missing => "—".to_string(),
        }
    }

    /// The CSV rendering: floats in Rust's shortest round-trip form (full precision).
    pub fn to_csv_field(&self) -> String {
        match self {
            Cell::Text(text) => text.clone(),
            Cell::Integer(value) => value.to_string(),
            Cell::Float(value) => value.to_string(),
            Cell::Flag(value) => value.to_string(),
            Cell::Missing => String::new(),
        }
    }
}

impl From<&str> for Cell {
    fn from(text: &str) -> Self {
        Cell::Text(text.to_string())
    }
}

impl From<String> for Cell {
    fn from(text: String) -> Self {
        Cell::Text(text)
    }
}

impl From<f64> for Cell {
    fn from(value: f64) -> Self {
        Cell::Float(value)
    }
}

impl From<i64> for Cell {
    fn from(value: i64) -> Self {
        Cell::Integer(value)
    }
}

impl From<usize> for Cell {
    fn from(value: usize) -> Self {
        Cell::count(value as u64)
    }
}

impl From<bool> for Cell {
    fn from(value: bool) -> Self {
        Cell::Flag(value)
    }
}
