//! The stability of the square lattice under pressure, per kernel and h/Δx: a linear analysis
//! (like Dehnen & Aly 2012, MNRAS 425, 1068, here for the 2D square lattice) of the symmetric
//! pressure force −Σⱼ mⱼ (pᵢ/ρᵢ² + pⱼ/ρⱼ²) ∇ᵢWᵢⱼ on a lattice at pressure p perturbed by
//! u e^{ik·x}. The acoustic part of its stiffness is rank one: a displacement perpendicular to
//! g = Σⱼ ∇W(rⱼ) sin k·rⱼ — rows sliding past each other — changes no density at first order,
//! so neither c0 nor density diffusion sees it, and its only stiffness is the pressure times a
//! lattice sum of the kernel's Hessian that vanishes in the continuum. Where that sum is
//! negative the mode grows at √(−λ p/ρ)/Δx: a column at rest gains energy at its bottom. The
//! quintic spline is stable for h/Δx in 1.20–1.31, Wendland C2 at 2.0 (of 1.2–2.5 by 0.1).

use sph_core::Vector;
use sph_core::kernel::Kernel;

/// Transverse stiffness λ of the square lattice of `spacing` Δx under a uniform pressure p,
/// for the displacement wave u e^{ik·x} of wavevector `wavevector` (a linear analysis like
/// Dehnen & Aly's 2012, here in 2D): λ = Δx⁴ tᵀ G t with G = Σⱼ 2 H(rⱼ)(1 − cos k·rⱼ), H the
/// kernel's Hessian, the sum over the lattice within the support, and t the unit vector
/// perpendicular to the acoustic direction g = Σⱼ ∇W(rⱼ) sin k·rⱼ (the only direction whose
/// density change c² restores; for g = 0, the lesser eigenvalue of G). The symmetric pressure
/// force gives that mode ü = −λ (p/ρ) u/Δx²: λ < 0 grows at √(−λ p/ρ)/Δx. The lattice sum
/// vanishes in the continuum, so its sign is set by the kernel and h/Δx alone.
pub fn square_lattice_transverse_stiffness<K: Kernel<2>>(
    kernel: &K,
    spacing: f64,
    wavevector: Vector<2>,
) -> f64 {
    let support = kernel.support_radius();
    let reach = (support / spacing).ceil() as i64;
    let step = 1e-6 * spacing;
    let mut stiffness = nalgebra::Matrix2::<f64>::zeros();
    let mut acoustic = Vector::<2>::zeros();
    for a in -reach..=reach {
        for b in -reach..=reach {
            let offset = Vector::<2>::new(a as f64, b as f64) * spacing;
            let distance = offset.norm();
            if (a, b) == (0, 0) || distance >= support {
                continue;
            }
            // ∂²W/∂xₐ∂x_b = F δₐ_b + xₐ x_b F'(r)/r with F = W'(r)/r.
            let factor = kernel.gradient_factor(distance);
            let factor_slope = (kernel.gradient_factor(distance + step)
                - kernel.gradient_factor(distance - step))
                / (2.0 * step);
            let hessian = nalgebra::Matrix2::<f64>::identity() * factor
                + offset * offset.transpose() * (factor_slope / distance);
            let phase = wavevector.dot(&offset);
            stiffness += hessian * (2.0 * (1.0 - phase.cos()));
            acoustic += offset * (factor * phase.sin());
        }
    }
    let scale = spacing.powi(4);
    if acoustic.norm() <= 1e-12 * (acoustic.norm() + stiffness.norm() * spacing) {
        return scale * stiffness.symmetric_eigenvalues().min();
    }
    let transverse = Vector::<2>::new(-acoustic[1], acoustic[0]).normalize();
    scale * transverse.dot(&(stiffness * transverse))
}

/// The least [`square_lattice_transverse_stiffness`] over the quarter Brillouin zone
/// k ∈ (0, π/Δx]², sampled `samples` × `samples`, and the k where it is least.
pub fn least_square_lattice_transverse_stiffness<K: Kernel<2>>(
    kernel: &K,
    spacing: f64,
    samples: usize,
) -> (f64, Vector<2>) {
    let mut least = (f64::INFINITY, Vector::<2>::zeros());
    for a in 0..=samples {
        for b in 0..=samples {
            if (a, b) == (0, 0) {
                continue;
            }
            let wavevector = Vector::<2>::new(a as f64, b as f64)
                * (std::f64::consts::PI / (samples as f64 * spacing));
            let stiffness = square_lattice_transverse_stiffness(kernel, spacing, wavevector);
            if stiffness < least.0 {
                least = (stiffness, wavevector);
            }
        }
    }
    least
}
