//! Errors over several resolutions along one refinement path.

use super::{
    Classification, ConvergenceAnalysis, ConvergenceRow, Refinement, grid_convergence_index,
    least_squares_order, observed_order, richardson_extrapolate,
};
use crate::VerifyError;
use crate::table::{Cell, Table, format_significant};

/// A convergence study: one error per resolution, all along one refinement path.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceStudy {
    /// How h/Δx changed between the rows.
    pub refinement: Refinement,
    /// One row per resolution, in any order.
    pub rows: Vec<ConvergenceRow>,
}

impl ConvergenceStudy {
    /// The rows ordered coarse → fine (largest spacing first).
    pub fn sorted_rows(&self) -> Vec<ConvergenceRow> {
        let mut rows = self.rows.clone();
        rows.sort_by(|a, b| b.spacing.total_cmp(&a.spacing));
        rows
    }

    /// Orders, Richardson extrapolation, GCI and classification; needs ≥ 2 rows with positive
    /// spacings and errors (≥ 3 for an observed GCI order).
    pub fn analyse(&self) -> Result<ConvergenceAnalysis, VerifyError> {
        let rows = self.sorted_rows();
        let spacings: Vec<f64> = rows.iter().map(|row| row.spacing).collect();
        let errors: Vec<f64> = rows.iter().map(|row| row.error).collect();
        let least_squares = least_squares_order(&spacings, &errors)?;
        let pairwise_orders: Vec<f64> = rows
            .windows(2)
            .map(|pair| {
                observed_order(
                    pair[0].spacing,
                    pair[0].error,
                    pair[1].spacing,
                    pair[1].error,
                )
            })
            .collect();
        let finest_ratio = spacings[spacings.len() - 2] / spacings[spacings.len() - 1];
        let richardson =
            richardson_extrapolate(&errors, finest_ratio, least_squares).unwrap_or(f64::NAN);
        let gci = grid_convergence_index(
            &spacings,
            &errors,
            pairwise_orders.last().copied().unwrap_or(f64::NAN),
        )?;
        let classification =
            Classification::of_sequence(&errors).unwrap_or(if errors[1].abs() < errors[0].abs() {
                Classification::Monotone
            } else {
                Classification::Divergent
            });
        Ok(ConvergenceAnalysis {
            refinement: self.refinement,
            pairwise_orders,
            least_squares_order: least_squares,
            richardson,
            gci,
            classification,
        })
    }

    /// Table of resolution, spacing, error and the observed order from the next coarser
    /// row; the title names the refinement path and, when the analysis succeeds, the
    /// least-squares order and classification.
    pub fn to_table(&self) -> Table {
        let title = match self.analyse() {
            Ok(analysis) => format!(
                "Convergence ({}): least-squares order {}, {}",
                self.refinement,
                format_significant(analysis.least_squares_order),
                analysis.classification
            ),
            Err(_) => format!("Convergence ({})", self.refinement),
        };
        let mut table = Table::new(title, &["resolution", "spacing", "error", "observed order"]);
        let rows = self.sorted_rows();
        for (index, row) in rows.iter().enumerate() {
            let order = index.checked_sub(1).map(|previous| {
                let coarse = rows[previous];
                observed_order(coarse.spacing, coarse.error, row.spacing, row.error)
            });
            table.push_row(vec![
                Cell::from(row.resolution),
                Cell::Float(row.spacing),
                Cell::Float(row.error),
                Cell::optional_float(order),
            ]);
        }
        table
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The N = 20, 40, 80 steady Couette errors measured with LAMMPS's SPH package (Lucy
    /// kernel, fixed wall particles; scored by a script independent of this crate): 0.028,
    /// 0.014, 0.007, "first order".
    fn lammps_couette() -> ConvergenceStudy {
        ConvergenceStudy {
            refinement: Refinement::FixedRatio,
            rows: [(40, 0.014), (20, 0.028), (80, 0.007)]
                .into_iter()
                .map(|(resolution, error)| ConvergenceRow {
                    resolution,
                    spacing: 1e-3 / resolution as f64,
                    error,
                })
                .collect(),
        }
    }

    #[test]
    fn halving_errors_are_first_order_and_monotone() {
        let analysis = lammps_couette().analyse().expect("three rows");
        assert!((analysis.least_squares_order - 1.0).abs() < 1e-12);
        for order in &analysis.pairwise_orders {
            assert!((order - 1.0).abs() < 1e-12);
        }
        assert_eq!(analysis.classification, Classification::Monotone);
        assert!(
            analysis.richardson.abs() < 1e-15,
            "extrapolated error {}",
            analysis.richardson
        );
        assert!((analysis.gci.asymptotic_ratio.expect("three grids") - 1.0).abs() < 1e-9);
        assert_eq!(analysis.refinement, Refinement::FixedRatio);
    }

    #[test]
    fn an_error_floor_shows_in_the_richardson_value() {
        // e = 0.01 + h/L: converges, but to 0.01 rather than 0.
        let study = ConvergenceStudy {
            refinement: Refinement::GrowingRatio,
            rows: [20, 40, 80, 160]
                .into_iter()
                .map(|n| ConvergenceRow {
                    resolution: n,
                    spacing: 1.0 / n as f64,
                    error: 0.01 + 1.0 / n as f64,
                })
                .collect(),
        };
        let analysis = study.analyse().expect("rows");
        assert!((analysis.gci.extrapolated - 0.01).abs() < 1e-12);
        assert!(analysis.least_squares_order < 1.0);
    }

    #[test]
    fn convergence_table_renders_stably() {
        insta::assert_snapshot!(lammps_couette().to_table().to_markdown());
    }

    #[test]
    fn convergence_summary_renders_stably() {
        // Steady Poiseuille errors at N = 20, 40, 80 measured with LAMMPS's SPH package.
        let study = ConvergenceStudy {
            refinement: Refinement::FixedRatio,
            rows: [(20, 0.161), (40, 0.077), (80, 0.036)]
                .into_iter()
                .map(|(resolution, error)| ConvergenceRow {
                    resolution,
                    spacing: 1e-3 / resolution as f64,
                    error,
                })
                .collect(),
        };
        insta::assert_snapshot!(study.analyse().expect("rows").summary_table().to_markdown());
    }

    #[test]
    fn a_summary_of_two_rows_gives_no_richardson_error_or_gci() {
        let mut study = lammps_couette();
        study.rows.truncate(2);
        let table = study.analyse().expect("two rows").summary_table();
        let markdown = table.to_markdown();
        for quantity in ["Richardson-extrapolated error", "GCI (finest, absolute)"] {
            let line = markdown
                .lines()
                .find(|line| line.contains(quantity))
                .unwrap_or_else(|| panic!("{quantity} row: {markdown}"));
            assert!(line.contains("needs 3 rows"), "{line}");
        }
        assert!(!markdown.contains("NaN"), "{markdown}");
    }

    #[test]
    fn a_single_row_cannot_be_analysed() {
        let mut study = lammps_couette();
        study.rows.truncate(1);
        assert!(study.analyse().is_err());
        assert!(study.to_table().title.contains("fixed h/Δx"));
    }
}
