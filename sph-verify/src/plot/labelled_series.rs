//! A named series of (x, y) points, the input of every plot.

/// A legend label and the (x, y) points of one series.
pub type LabelledSeries = (String, Vec<(f64, f64)>);
