//! Convergence studies: observed order (pairwise and least squares), Richardson
//! extrapolation, Roache's grid convergence index with the asymptotic-range check, and the
//! monotone / oscillatory / divergent classification, for either refinement path.

mod classification;
mod convergence_analysis;
mod convergence_row;
mod convergence_study;
mod grid_convergence_index;
mod observed_order;
mod refinement;
mod richardson;

pub use classification::Classification;
pub use convergence_analysis::ConvergenceAnalysis;
pub use convergence_row::ConvergenceRow;
pub use convergence_study::ConvergenceStudy;
pub use grid_convergence_index::{
    GridConvergenceIndex, SAFETY_FACTOR_THREE_GRIDS, SAFETY_FACTOR_TWO_GRIDS,
    grid_convergence_index,
};
pub use observed_order::{least_squares_order, least_squares_slope, observed_order};
pub use refinement::Refinement;
pub use richardson::richardson_extrapolate;
