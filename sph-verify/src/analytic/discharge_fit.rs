//! The result of fitting Torricelli's discharge coefficient to a measured drainage curve.

/// Best-fit discharge coefficient of [`super::Torricelli`] and how well the curve fits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DischargeFit {
    /// The discharge coefficient Cd that minimises Σ (y_i − y_Torricelli(t_i; Cd))².
    pub discharge_coefficient: f64,
    /// √(mean of squared head residuals) over the fitted points, in m (divide by the initial
    /// head for a fraction of y0).
    pub rms_residual: f64,
    /// Largest |head residual| over the fitted points, in m.
    pub max_residual: f64,
    /// Number of points inside the fit window.
    pub points: usize,
}
