//! A titled table of typed cells with markdown and CSV rendering.

use super::Cell;

/// A table: a title, column headers and rows of typed cells. Rows shorter than the header
/// are padded with [`Cell::Missing`] when rendered.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Title, rendered as a markdown heading (not part of the CSV).
    pub title: String,
    /// Column headers.
    pub columns: Vec<String>,
    /// Rows of cells, one cell per column.
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    /// An empty table with `title` and `columns`.
    pub fn new(title: impl Into<String>, columns: &[&str]) -> Self {
        Self {
            title: title.into(),
            columns: columns.iter().map(|column| column.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends one row.
    pub fn push_row(&mut self, row: Vec<Cell>) {
        self.rows.push(row);
    }

    /// Markdown: `### title`, a blank line, then a pipe table; floats at 3 significant digits
    /// (see [`super::format_significant`]), so the text is stable for snapshots.
    pub fn to_markdown(&self) -> String {
        let mut text = format!("### {}\n\n", self.title);
        let header: Vec<String> = self.columns.iter().map(|c| c.replace('|', "\\|")).collect();
        text.push_str(&format!("| {} |\n", header.join(" | ")));
        text.push_str(&format!("|{}\n", "---|".repeat(self.columns.len())));
        for row in &self.rows {
            let cells: Vec<String> = (0..self.columns.len().max(row.len()))
                .map(|index| row.get(index).unwrap_or(&Cell::Missing).to_markdown())
                .collect();
            text.push_str(&format!("| {} |\n", cells.join(" | ")));
        }
        text
    }

    /// CSV with a header row and full-precision numbers (the `csv` crate does the quoting).
    pub fn to_csv(&self) -> String {
        let mut writer = csv::WriterBuilder::new()
            .flexible(true)
            .from_writer(Vec::new());
        // Writing to a Vec cannot fail for I/O reasons; an error here would be a csv bug, so
        // fall back to an empty table rather than panic.
        let mut write_all = || -> Result<(), csv::Error> {
            writer.write_record(&self.columns)?;
            for row in &self.rows {
                let fields: Vec<String> = (0..self.columns.len().max(row.len()))
                    .map(|index| row.get(index).unwrap_or(&Cell::Missing).to_csv_field())
                    .collect();
                writer.write_record(&fields)?;
            }
            Ok(())
        };
        if write_all().is_err() {
            return String::new();
        }
        writer
            .into_inner()
            .ok()
            .and_then(|bytes| String::from_utf8(bytes).ok())
            .unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        let mut table = Table::new("Sample | table", &["scheme", "particles", "error", "ok"]);
        table.push_row(vec![
            "lucy".into(),
            Cell::Integer(800),
            Cell::Float(0.000_123_456),
            true.into(),
        ]);
        table.push_row(vec![
            "a|b".into(),
            Cell::Integer(3200),
            Cell::Missing,
            false.into(),
        ]);
        table.push_row(vec!["short".into()]);
        table
    }

    #[test]
    fn markdown_table_renders_stably() {
        insta::assert_snapshot!(sample().to_markdown());
    }

    #[test]
    fn csv_keeps_full_precision_and_quotes_text() {
        let csv = sample().to_csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "scheme,particles,error,ok");
        assert_eq!(lines[1], "lucy,800,0.000123456,true");
        assert_eq!(lines[2], "a|b,3200,,false");
        assert_eq!(lines[3], "short,,,");
        let quoted = Table {
            title: String::new(),
            columns: vec!["name".to_string()],
            rows: vec![vec![Cell::Text("a, b".to_string())]],
        };
        assert_eq!(quoted.to_csv(), "name\n\"a, b\"\n");
    }
}
