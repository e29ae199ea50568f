//! What a convergence study found: orders, extrapolation, GCI and behaviour.

use super::{Classification, GridConvergenceIndex, Refinement};
use crate::table::{Cell, Table};

/// The analysis of the errors of a [`super::ConvergenceStudy`], rows taken coarse → fine.
///
/// The GCI machinery is applied to the error itself, whose exact value is 0: the Richardson
/// value then estimates the error left at zero spacing (≈ 0 for a consistent scheme; a
/// clearly non-zero value is an error floor, such as a wall offset that does not refine away).
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceAnalysis {
    /// The refinement path that produced these orders.
    pub refinement: Refinement,
    /// Observed order between each consecutive pair of rows, coarse → fine.
    pub pairwise_orders: Vec<f64>,
    /// Least-squares slope of ln(error) against ln(spacing) over all rows.
    pub least_squares_order: f64,
    /// Richardson-extrapolated error from the two finest rows with the least-squares order.
    pub richardson: f64,
    /// Grid convergence index of the finest row (three finest rows, or two).
    pub gci: GridConvergenceIndex,
    /// Behaviour of the error sequence over all rows; with two rows, monotone when the error
    /// shrinks and divergent otherwise.
    pub classification: Classification,
}

impl ConvergenceAnalysis {
    /// A two-column summary table (quantity, value) naming the refinement path.
    pub fn summary_table(&self) -> Table {
        let mut table = Table::new(
            format!("Convergence summary ({})", self.refinement),
            &["quantity", "value"],
        );
        let finest_pair = self.pairwise_orders.last().copied();
        // Richardson's estimate and the GCI rest on an observed order, which two rows give
        // only by assuming it: with fewer than three, the table says so instead of a number.
        let three_rows = self.pairwise_orders.len() >= 2;
        let needs_three = |value: Cell| {
            if three_rows {
                value
            } else {
                Cell::Text("needs 3 rows".to_string())
            }
        };
        let rows: Vec<(&str, Cell)> = vec![
            ("refinement", Cell::Text(self.refinement.name().to_string())),
            ("least-squares order", Cell::Float(self.least_squares_order)),
            ("finest pairwise order", Cell::optional_float(finest_pair)),
            (
                "Richardson-extrapolated error",
                needs_three(Cell::Float(self.richardson)),
            ),
            ("GCI order", needs_three(Cell::Float(self.gci.order))),
            (
                "GCI safety factor",
                needs_three(Cell::Float(self.gci.safety_factor)),
            ),
            (
                "GCI (finest, absolute)",
                needs_three(Cell::Float(self.gci.fine_absolute)),
            ),
            (
                "asymptotic ratio",
                needs_three(Cell::optional_float(self.gci.asymptotic_ratio)),
            ),
            (
                "classification",
                Cell::Text(self.classification.name().to_string()),
            ),
        ];
        for (quantity, value) in rows {
            table.push_row(vec![Cell::Text(quantity.to_string()), value]);
        }
        table
    }
}
