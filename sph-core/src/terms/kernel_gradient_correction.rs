//! The kernel gradient correction of the pressure gradient.

use super::{Pair, PairTerm, ParticleRate};
use crate::dimension::{Matrix, Vector};

/// Bonet & Lok (1999): Bᵢ = (−Σⱼ Vⱼ rᵢⱼ ⊗ ∇ᵢWᵢⱼ)⁻¹ over i's neighbours, which `neighbours`
/// hands to its argument as `(rᵢⱼ, (1/r) dW/dr, Vⱼ)`, rᵢⱼ = xᵢ − xⱼ: then
/// Σⱼ Vⱼ (xⱼ − xᵢ) ⊗ Bᵢ∇ᵢWᵢⱼ = I, and a gradient taken with Bᵢ∇ᵢWᵢⱼ is exact for a linear field
/// on any arrangement. The identity where the sum is not positive definite (fewer neighbours
/// than dimensions).
pub fn correction_matrix<const D: usize>(
    neighbours: impl FnOnce(&mut dyn FnMut(Vector<D>, f64, f64)),
) -> Matrix<D> {
    let mut moment = Matrix::<D>::zeros();
    neighbours(&mut |offset, gradient_factor, volume| {
        moment -= offset * offset.transpose() * (gradient_factor * volume);
    });
    match moment.cholesky() {
        Some(factor) => factor.inverse(),
        None => Matrix::<D>::identity(),
    }
}

/// The pressure gradient with the kernel gradient corrected (SPHinXsys's channel flows, after
/// Bonet & Lok 1999), written as what it adds to [`super::PressureGradient`]:
/// dvᵢ/dt = −Σⱼ mⱼ (pᵢ/ρᵢ² Bᵢ + pⱼ/ρⱼ² Bⱼ) ∇ᵢWᵢⱼ in all, so this term adds
/// −Σⱼ mⱼ (pᵢ/ρᵢ² (Bᵢ − I) + pⱼ/ρⱼ² (Bⱼ − I)) ∇ᵢWᵢⱼ. Antisymmetric in (i, j), so it conserves
/// linear momentum. A wall neighbour takes the fluid particle's Bᵢ (its own sum is one-sided).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct KernelGradientCorrection;

impl KernelGradientCorrection {
    /// (pᵢ/ρᵢ² (Bᵢ − I) + pⱼ/ρⱼ² (Bⱼ − I)) ∇ᵢWᵢⱼ, the same for both halves.
    #[inline(always)]
    fn common<const D: usize>(pair: &Pair<D>) -> Vector<D> {
        let fields = pair.fields;
        let identity = Matrix::<D>::identity();
        let own = |k: usize, other: usize, k_is_fluid: bool| {
            let matrix = if k_is_fluid {
                fields.correction[k]
            } else {
                fields.correction[other]
            };
            (matrix - identity) * fields.pressure_over_density_squared[k]
        };
        let matrices = own(pair.i, pair.j, pair.i_is_fluid) + own(pair.j, pair.i, pair.j_is_fluid);
        matrices * pair.kernel_gradient()
    }
}

impl<const D: usize> PairTerm<D> for KernelGradientCorrection {
    const CHANGES_ENERGY: bool = false;
    #[inline(always)]
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        rate.acceleration -= Self::common(pair) * pair.mass_j;
    }
    /// aⱼ gets the opposite of aᵢ with mᵢ in place of mⱼ.
    #[inline(always)]
    fn accumulate_pair(
        &self,
        pair: &Pair<D>,
        rate_i: &mut ParticleRate<D>,
        rate_j: &mut ParticleRate<D>,
    ) {
        let common = Self::common(pair);
        rate_i.acceleration -= common * pair.mass_j;
        rate_j.acceleration += common * pair.mass_i;
    }
    #[inline(always)]
    fn accumulate_pair_forces(
        &self,
        pair: &Pair<D>,
        rate_i: &mut ParticleRate<D>,
        rate_j: &mut ParticleRate<D>,
    ) {
        self.accumulate_pair(pair, rate_i, rate_j);
    }
    fn needs_correction(&self) -> bool {
        true
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("kernel-gradient-correction");
    }
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::kernel::{Kernel, QuinticSpline};

    /// A square lattice of spacing `dx` around the origin, each site moved by up to
    /// `amplitude` Δx per axis; the particle nearest the origin first.
    fn perturbed_lattice(dx: f64, amplitude: f64, seed: u64) -> Vec<Vector<2>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut points = vec![Vector::<2>::zeros()];
        for a in -5i32..=5 {
            for b in -5i32..=5 {
                if (a, b) != (0, 0) {
                    let jitter = Vector::<2>::new(
                        rng.random_range(-amplitude..amplitude),
                        rng.random_range(-amplitude..amplitude),
                    );
                    points.push((Vector::<2>::new(a as f64, b as f64) + jitter) * dx);
                }
            }
        }
        points
    }

    #[test]
    fn the_corrected_kernel_gradient_takes_the_gradient_of_a_linear_field_exactly_off_the_lattice()
    {
        let dx = 1e-3;
        let kernel = QuinticSpline::<2>::new(dx);
        let volume = dx * dx;
        let gradient = Vector::<2>::new(3.0, -7.0);
        let field = |x: &Vector<2>| 2.0 + gradient.dot(x);
        for seed in 0..5 {
            let points = perturbed_lattice(dx, 0.3, seed);
            let centre = points[0];
            let neighbours = || {
                points[1..].iter().filter_map(move |x| {
                    let offset = centre - x;
                    let distance = offset.norm();
                    (distance < kernel.support_radius())
                        .then(|| (*x, offset, kernel.gradient_factor(distance)))
                })
            };
            let correction = correction_matrix::<2>(|add| {
                for (_, offset, factor) in neighbours() {
                    add(offset, factor, volume);
                }
            });
            let estimate = |matrix: Matrix<2>| {
                neighbours().fold(Vector::<2>::zeros(), |sum, (x, offset, factor)| {
                    sum + matrix * (offset * factor) * ((field(&x) - field(&centre)) * volume)
                })
            };
            let corrected = estimate(correction);
            let plain = estimate(Matrix::<2>::identity());
            assert!(
                (corrected - gradient).norm() <= 1e-10 * gradient.norm(),
                "seed {seed}: {corrected:?}"
            );
            // Uncorrected, the perturbed arrangement is off by a visible fraction.
            assert!(
                (plain - gradient).norm() > 1e-3 * gradient.norm(),
                "seed {seed}"
            );
        }
    }

    #[test]
    fn with_fewer_neighbours_than_dimensions_the_correction_is_the_identity() {
        let kernel = QuinticSpline::<2>::new(1e-3);
        let offset = Vector::<2>::new(1e-3, 0.0);
        let correction =
            correction_matrix::<2>(|add| add(offset, kernel.gradient_factor(offset.norm()), 1e-6));
        assert_eq!(correction, Matrix::<2>::identity());
        assert_eq!(
            correction_matrix::<2>(|_| {}),
            Matrix::<2>::identity(),
            "no neighbour"
        );
    }
}
