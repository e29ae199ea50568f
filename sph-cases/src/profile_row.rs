//! `ProfileRow`: one line of a run's `profiles.csv`.

/// One line of `profiles.csv`: `observable,time,coordinate,value,reference`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ProfileRow {
    /// What is measured, e.g. `velocity_x`, `density`, `head`.
    pub observable: String,
    /// Time, s.
    pub time: f64,
    /// Position along the profile axis, m (none for scalar series).
    pub coordinate: Option<f64>,
    /// The SPH value.
    pub value: f64,
    /// The reference value, where there is one.
    pub reference: Option<f64>,
}
