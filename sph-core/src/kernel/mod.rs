//! Smoothing kernels W(r, h), normalised in 2D and 3D.
//!
//! Every kernel is built from its `smoothing_length` h; its `support_radius` (where W falls
//! to zero) is a fixed multiple of h: 2h for Lucy, cubic spline and the Wendlands, 3h for the
//! quintic spline. LAMMPS calls the support radius `h`: use [`Lucy::from_support_radius`].

mod cubic_spline;
mod lucy;
mod quintic_spline;
mod wendland_c2;
mod wendland_c4;

pub use cubic_spline::CubicSpline;
pub use lucy::Lucy;
pub use quintic_spline::QuinticSpline;
pub use wendland_c2::WendlandC2;
pub use wendland_c4::WendlandC4;

/// A radially symmetric smoothing kernel in `D` dimensions.
pub trait Kernel<const D: usize>: Copy + Send + Sync + std::fmt::Debug {
    /// Smoothing length h, m.
    fn smoothing_length(&self) -> f64;
    /// Support radius: W(r) = 0 for r ≥ this, m.
    fn support_radius(&self) -> f64;
    /// Kernel value W(r).
    fn value(&self, distance: f64) -> f64;
    /// (1/r)·dW/dr, so that ∇ᵢWᵢⱼ = gradient_factor · (xᵢ − xⱼ); finite at r = 0, zero beyond
    /// the support.
    fn gradient_factor(&self, distance: f64) -> f64;
    /// Short name, as scene files spell it.
    fn name(&self) -> &'static str;
    /// `out[k]` = [`Kernel::gradient_factor`] at distance √`squared[k]`, for every k (the
    /// pair passes' kernel evaluations, one loop per row: vectorised for a kernel type, and a
    /// kernel chosen at run time matches once per row instead of once per pair).
    #[inline(always)]
    fn gradient_factors_of_squared(&self, squared: &[f64], out: &mut [f64]) {
        for (out, squared) in out.iter_mut().zip(squared) {
            *out = self.gradient_factor(squared.sqrt());
        }
    }
    /// `out[k]` = [`Kernel::value`] at distance √`squared[k]`, for every k (as
    /// [`Kernel::gradient_factors_of_squared`]).
    #[inline(always)]
    fn values_of_squared(&self, squared: &[f64], out: &mut [f64]) {
        for (out, squared) in out.iter_mut().zip(squared) {
            *out = self.value(squared.sqrt());
        }
    }
}

/// Which kernel, as a value (scene files, tables); the case crate's kernel dispatch is the
/// bridge to the static types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KernelChoice {
    /// Lucy quartic (LAMMPS SPH), support 2h.
    Lucy,
    /// Cubic B-spline (Monaghan & Lattanzio 1985), support 2h.
    CubicSpline,
    /// Wendland C2 (Wendland 1995), support 2h.
    WendlandC2,
    /// Wendland C4, support 2h.
    WendlandC4,
    /// Quintic spline (Morris 1996), support 3h.
    QuinticSpline,
}

impl KernelChoice {
    /// All kernels, in a fixed order.
    pub const ALL: [KernelChoice; 5] = [
        KernelChoice::Lucy,
        KernelChoice::CubicSpline,
        KernelChoice::WendlandC2,
        KernelChoice::WendlandC4,
        KernelChoice::QuinticSpline,
    ];

    /// Support radius divided by smoothing length.
    pub fn support_factor(self) -> f64 {
        match self {
            KernelChoice::QuinticSpline => 3.0,
            _ => 2.0,
        }
    }

    /// The name scene files use.
    pub fn name(self) -> &'static str {
        match self {
            KernelChoice::Lucy => "lucy",
            KernelChoice::CubicSpline => "cubic-spline",
            KernelChoice::WendlandC2 => "wendland-c2",
            KernelChoice::WendlandC4 => "wendland-c4",
            KernelChoice::QuinticSpline => "quintic-spline",
        }
    }
}

/// Normalisation constant σ_D / h^D from the 2D and 3D coefficients (σ₂/h², σ₃/h³).
pub(crate) fn normalisation<const D: usize>(
    smoothing_length: f64,
    two_d: f64,
    three_d: f64,
) -> f64 {
    #[allow(clippy::let_unit_value)]
    let () = crate::dimension::Dimension::<D>::CHECK;
    match D {
        2 => two_d / smoothing_length.powi(2),
        _ => three_d / smoothing_length.powi(3),
    }
}

#[cfg(test)]
mod tests;
