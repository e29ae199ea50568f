//! Roache's grid convergence index with the asymptotic-range check.

use super::Classification;
use crate::VerifyError;

/// Safety factor of the GCI when the order is observed on three or more grids (Roache 1998).
pub const SAFETY_FACTOR_THREE_GRIDS: f64 = 1.25;
/// Safety factor of the GCI with only two grids, where the order is assumed (Roache 1998).
pub const SAFETY_FACTOR_TWO_GRIDS: f64 = 3.0;

/// The grid convergence index of the finest grid, Roache 1994 (J. Fluids Eng. 116) in the
/// form of Celik et al. 2008 (J. Fluids Eng. 130, "Procedure for estimation and reporting
/// of uncertainty due to discretization"): GCI₁₂ = F_s |ε₂₁| / (r₂₁^p − 1), grid 1 finest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridConvergenceIndex {
    /// Number of grids used: 3 (the three finest) or 2.
    pub grids: usize,
    /// Order p: observed from three grids, or the given order with two.
    pub order: f64,
    /// F_s: 1.25 with three grids, 3 with two.
    pub safety_factor: f64,
    /// Relative GCI of the finest grid, F_s |(f₂ − f₁)/f₁| / (r₂₁^p − 1).
    pub fine_relative: f64,
    /// Absolute GCI of the finest grid, F_s |f₂ − f₁| / (r₂₁^p − 1), in the units of f
    /// (meaningful also when f → 0, as for an error).
    pub fine_absolute: f64,
    /// Absolute GCI of the middle grid, F_s |f₃ − f₂| / (r₃₂^p − 1) (three grids only).
    pub coarse_absolute: Option<f64>,
    /// Asymptotic-range check GCI₂₃ / (r₂₁^p GCI₁₂), ≈ 1 in the asymptotic range (Roache
    /// 1998 eq. 5.10.5.1; absolute GCIs, so it also works for errors). Three grids only.
    pub asymptotic_ratio: Option<f64>,
    /// Richardson estimate of the zero-spacing value, f₁ + (f₁ − f₂)/(r₂₁^p − 1).
    pub extrapolated: f64,
    /// Behaviour of the three finest values (`None` with two grids).
    pub classification: Option<Classification>,
}

/// GCI from `spacings` and `values` (any order; sorted coarse → fine internally) using the
/// three finest grids (order observed by the fixed-point iteration of Celik et al. 2008
/// eqs. 3–4, which allows non-constant refinement ratios; unlike there, the sign of p is
/// kept so divergence shows as a negative order), or with exactly two grids the given
/// `two_grid_order` and F_s = 3. Errors on length mismatch, fewer than 2 grids or equal
/// spacings.
pub fn grid_convergence_index(
    spacings: &[f64],
    values: &[f64],
    two_grid_order: f64,
) -> Result<GridConvergenceIndex, VerifyError> {
    if spacings.len() != values.len() {
        return Err(VerifyError::LengthMismatch {
            what: "spacings",
            left: spacings.len(),
            right_name: "values",
            right: values.len(),
        });
    }
    if spacings.len() < 2 {
        return Err(VerifyError::TooFewPoints {
            what: "grid convergence index",
            needed: 2,
            got: spacings.len(),
        });
    }
    let mut grids: Vec<(f64, f64)> = spacings
        .iter()
        .copied()
        .zip(values.iter().copied())
        .collect();
    grids.sort_by(|a, b| b.0.total_cmp(&a.0));
    let finest = &grids[grids.len().saturating_sub(3)..];
    let (fine_spacing, fine_value) = finest[finest.len() - 1];
    let (middle_spacing, middle_value) = finest[finest.len() - 2];
    let fine_ratio = middle_spacing / fine_spacing;
    if fine_ratio.is_nan() || fine_ratio <= 1.0 {
        return Err(VerifyError::InvalidParameter {
            parameter: "spacings",
            value: fine_spacing,
            expected: "distinct spacings (refinement ratio above 1)",
        });
    }
    let fine_change = middle_value - fine_value; // ε₂₁
    let (order, safety_factor, coarse) = if finest.len() == 3 {
        let (coarse_spacing, coarse_value) = finest[0];
        let coarse_ratio = coarse_spacing / middle_spacing;
        if coarse_ratio.is_nan() || coarse_ratio <= 1.0 {
            return Err(VerifyError::InvalidParameter {
                parameter: "spacings",
                value: middle_spacing,
                expected: "distinct spacings (refinement ratio above 1)",
            });
        }
        let coarse_change = coarse_value - middle_value; // ε₃₂
        let order = observed_three_grid_order(fine_change, coarse_change, fine_ratio, coarse_ratio);
        (
            order,
            SAFETY_FACTOR_THREE_GRIDS,
            Some((coarse_change, coarse_ratio)),
        )
    } else {
        (two_grid_order, SAFETY_FACTOR_TWO_GRIDS, None)
    };
    let fine_amplification = fine_ratio.powf(order);
    let fine_absolute = safety_factor * fine_change.abs() / (fine_amplification - 1.0);
    let coarse_absolute = coarse.map(|(coarse_change, coarse_ratio)| {
        safety_factor * coarse_change.abs() / (coarse_ratio.powf(order) - 1.0)
    });
    let values_coarse_to_fine: Vec<f64> = finest.iter().map(|&(_, value)| value).collect();
    Ok(GridConvergenceIndex {
        grids: finest.len(),
        order,
        safety_factor,
        fine_relative: fine_absolute / fine_value.abs(),
        fine_absolute,
        coarse_absolute,
        asymptotic_ratio: coarse_absolute
            .map(|coarse| coarse / (fine_amplification * fine_absolute)),
        extrapolated: fine_value - fine_change / (fine_amplification - 1.0),
        classification: Classification::of_sequence(&values_coarse_to_fine),
    })
}

/// p = (ln|ε₃₂/ε₂₁| + q(p)) / ln r₂₁ with q(p) = ln((r₂₁^p − s)/(r₃₂^p − s)), s = sign(ε₃₂/ε₂₁),
/// iterated from q = 0 (Celik et al. 2008 eqs. 3a–3c); q ≡ 0 for a constant ratio.
fn observed_three_grid_order(
    fine_change: f64,
    coarse_change: f64,
    fine_ratio: f64,
    coarse_ratio: f64,
) -> f64 {
    let change_ratio = coarse_change / fine_change;
    let sign = change_ratio.signum();
    let log_change = change_ratio.abs().ln();
    let mut order = log_change / fine_ratio.ln();
    for _ in 0..200 {
        let correction = ((fine_ratio.powf(order) - sign) / (coarse_ratio.powf(order) - sign)).ln();
        let next = (log_change + correction) / fine_ratio.ln();
        if !next.is_finite() {
            break;
        }
        let converged = (next - order).abs() < 1e-13 * order.abs().max(1.0);
        order = next;
        if converged {
            break;
        }
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gci_of_an_exact_power_law_is_in_the_asymptotic_range() {
        // f(h) = 2 + 0.3 h^1.5 on grids 0.4, 0.2, 0.1, 0.05: order, ratio and limit are known.
        let spacings = [0.4, 0.2, 0.1, 0.05];
        let values: Vec<f64> = spacings
            .iter()
            .map(|h: &f64| 2.0 + 0.3 * h.powf(1.5))
            .collect();
        let gci = grid_convergence_index(&spacings, &values, 1.0).expect("valid");
        assert_eq!(gci.grids, 3);
        assert_eq!(gci.safety_factor, 1.25);
        assert!((gci.order - 1.5).abs() < 1e-10);
        assert!((gci.extrapolated - 2.0).abs() < 1e-12);
        assert!((gci.asymptotic_ratio.expect("three grids") - 1.0).abs() < 1e-10);
        // GCI bounds the true error of the finest grid: F_s·|error| exactly for a power law.
        let true_error = 0.3 * 0.05_f64.powf(1.5);
        assert!((gci.fine_absolute - 1.25 * true_error).abs() < 1e-12);
        assert_eq!(gci.classification, Some(Classification::Monotone));
    }

    #[test]
    fn gci_handles_non_constant_refinement_ratio() {
        let spacings = [0.3, 0.2, 0.08];
        let values: Vec<f64> = spacings.iter().map(|h: &f64| 1.0 - 0.5 * h * h).collect();
        let gci = grid_convergence_index(&spacings, &values, 1.0).expect("valid");
        assert!((gci.order - 2.0).abs() < 1e-9, "{}", gci.order);
        assert!((gci.extrapolated - 1.0).abs() < 1e-12);
    }

    #[test]
    fn two_grid_gci_uses_the_given_order_and_safety_factor_three() {
        let gci = grid_convergence_index(&[0.1, 0.05], &[1.04, 1.02], 1.0).expect("valid");
        assert_eq!((gci.grids, gci.safety_factor, gci.order), (2, 3.0, 1.0));
        assert!((gci.fine_absolute - 3.0 * 0.02).abs() < 1e-14);
        assert!((gci.fine_relative - 3.0 * 0.02 / 1.02).abs() < 1e-14);
        assert!(gci.asymptotic_ratio.is_none() && gci.classification.is_none());
    }

    #[test]
    fn diverging_values_get_a_negative_order() {
        let gci = grid_convergence_index(&[0.4, 0.2, 0.1], &[0.1, 0.2, 0.4], 1.0).expect("valid");
        assert!(gci.order < 0.0);
        assert_eq!(gci.classification, Some(Classification::Divergent));
    }
}
