//! Columns a scene's time series can add to diagnose a flow that drifts from its reference:
//! the force the fluid carries across a plane, split into the pressure and the viscous pair
//! terms (a lattice carries a channel's shear stress by viscosity alone; a disordered,
//! sheared arrangement carries part of it through the pressure pair forces, a spurious
//! viscosity of the arrangement), and how far the particles have left their initial rows.

use sph_cases::kernel_dispatch::AnyKernel;
use sph_core::equation_of_state::EquationOfState;
use sph_core::kernel::Kernel;
use sph_core::neighbor_grid::{Domain, NeighborGrid};
use sph_core::{ConfigError, ParticleKind, Particles};

use super::length::LengthScale;
use super::scene_build::equation_of_state;
use super::scene_file::SceneFile;

const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

/// The diagnostic columns a scene's time series asks for, in order: plane forces, then row
/// spread.
pub struct SeriesDiagnostics<const D: usize> {
    planes: Option<PlaneForces<D>>,
    rows: Option<RowSpread>,
}

impl<const D: usize> SeriesDiagnostics<D> {
    /// The columns of `scene`'s series, for the run's kernel at `smoothing_length` and the
    /// particles as built (`initial`, the rows they start in).
    pub fn new(
        scene: &SceneFile,
        scale: LengthScale,
        smoothing_length: f64,
        domain: Domain<D>,
        initial: &Particles<D>,
    ) -> Result<Self, ConfigError> {
        let Some(series) = &scene.output.series else {
            return Ok(Self {
                planes: None,
                rows: None,
            });
        };
        let planes = series
            .planes
            .as_ref()
            .map(|planes| {
                PlaneForces::new(
                    planes.normal,
                    planes.at.iter().map(|at| at.at(scale)).collect(),
                    AnyKernel::new(scene.scheme.kernel, smoothing_length),
                    domain,
                    PlanePhysics {
                        equation_of_state: equation_of_state(scene),
                        background_pressure: scene.scheme.background_pressure.unwrap_or(0.0),
                        viscosity: scene.physics.kinematic_viscosity.map(|nu| {
                            (
                                scene.physics.density * nu,
                                scene.scheme.viscosity_regularisation,
                            )
                        }),
                    },
                )
            })
            .transpose()?;
        let rows = series
            .row_spread
            .map(|axis| RowSpread::new(axis, scale.spacing, initial));
        Ok(Self { planes, rows })
    }

    /// The column names.
    pub fn names(&self) -> Vec<String> {
        let mut names = self.planes.as_ref().map_or(Vec::new(), PlaneForces::names);
        if let Some(rows) = &self.rows {
            names.extend(rows.names());
        }
        names
    }

    /// The columns' values now.
    pub fn measure(&mut self, particles: &Particles<D>) -> Vec<f64> {
        let mut values = self
            .planes
            .as_mut()
            .map_or(Vec::new(), |planes| planes.measure(particles));
        if let Some(rows) = &self.rows {
            values.extend(rows.measure(particles));
        }
        values
    }
}

/// The force across planes normal to one axis, by the pair terms of the fluid–fluid pairs
/// that straddle each plane: the pressure gradient (with the background pressure, as the
/// solver adds it) and the Morris viscosity (with its regularisation).
pub struct PlaneForces<const D: usize> {
    normal: usize,
    planes: Vec<f64>,
    kernel: AnyKernel<D>,
    grid: NeighborGrid<D>,
    equation_of_state: EquationOfState,
    background_pressure: f64,
    /// μ = ρ0 ν and η², or none for an inviscid scene.
    viscosity: Option<(f64, f64)>,
    pressure_over_density_squared: Vec<f64>,
}

/// What a [`PlaneForces`] needs of the scene's physics and scheme.
pub struct PlanePhysics {
    /// The scene's equation of state.
    pub equation_of_state: EquationOfState,
    /// p_b of the pressure gradient, Pa (0: none).
    pub background_pressure: f64,
    /// Dynamic viscosity μ, Pa s, and the regularisation η²/h² of the Morris term.
    pub viscosity: Option<(f64, f64)>,
}

impl<const D: usize> PlaneForces<D> {
    /// Planes `planes` (coordinates along `normal`, m) in `domain`, with the run's kernel.
    pub fn new(
        normal: usize,
        planes: Vec<f64>,
        kernel: AnyKernel<D>,
        domain: Domain<D>,
        physics: PlanePhysics,
    ) -> Result<Self, ConfigError> {
        let h = kernel.smoothing_length();
        Ok(Self {
            normal,
            planes,
            grid: NeighborGrid::new(domain, kernel.support_radius())?,
            kernel,
            equation_of_state: physics.equation_of_state,
            background_pressure: physics.background_pressure,
            viscosity: physics
                .viscosity
                .map(|(mu, regularisation)| (mu, regularisation * h * h)),
            pressure_over_density_squared: Vec::new(),
        })
    }

    /// Column names: `plane_<k>_pressure_force_<axis>` and `plane_<k>_viscous_force_<axis>`
    /// for the k-th plane (from 1).
    pub fn names(&self) -> Vec<String> {
        let mut names = Vec::new();
        for k in 1..=self.planes.len() {
            for part in ["pressure", "viscous"] {
                for axis in &AXIS_NAMES[..D] {
                    names.push(format!("plane_{k}_{part}_force_{axis}"));
                }
            }
        }
        names
    }

    /// The force on the fluid on the upper side of each plane (coordinate ≥ the plane) from
    /// the fluid below it, N (per unit depth in 2D): the pressure part's D components, then
    /// the viscous part's, plane after plane. The sums run in particle order, on one thread.
    pub fn measure(&mut self, particles: &Particles<D>) -> Vec<f64> {
        self.grid.rebuild(&particles.position);
        self.pressure_over_density_squared.clear();
        self.pressure_over_density_squared
            .extend((0..particles.len()).map(|k| {
                let density = particles.density[k];
                (self
                    .equation_of_state
                    .pressure(density, particles.energy[k])
                    + self.background_pressure)
                    / (density * density)
            }));
        let mut out = Vec::with_capacity(self.planes.len() * 2 * D);
        for &plane in &self.planes {
            let (mut pressure, mut viscous) = ([0.0; D], [0.0; D]);
            for i in 0..particles.len() {
                if particles.kind[i] != ParticleKind::Fluid
                    || particles.position[i][self.normal] < plane
                {
                    continue;
                }
                let density_i = particles.density[i];
                let over_i = self.pressure_over_density_squared[i];
                self.grid
                    .for_each_neighbor(i, &particles.position, |j, offset, squared| {
                        // j's image next to i (offset = x_i − x_j by minimum image), so
                        // that a pair across a periodic boundary is not taken for one
                        // across the plane.
                        if particles.kind[j] != ParticleKind::Fluid
                            || particles.position[i][self.normal] - offset[self.normal] >= plane
                        {
                            return;
                        }
                        let masses = particles.mass[i] * particles.mass[j];
                        let factor = self.kernel.gradient_factor(squared.sqrt());
                        let over_j = self.pressure_over_density_squared[j];
                        // m_i a_i of the pressure gradient: −m_i m_j (p_i/ρ_i² + p_j/ρ_j²) ∇W.
                        let pressure_factor = -masses * (over_i + over_j) * factor;
                        let viscous_factor = self.viscosity.map_or(0.0, |(mu, eta_squared)| {
                            masses * 2.0 * mu * factor * squared
                                / (density_i * particles.density[j] * (squared + eta_squared))
                        });
                        let velocity_difference = particles.velocity[i] - particles.velocity[j];
                        for axis in 0..D {
                            pressure[axis] += pressure_factor * offset[axis];
                            viscous[axis] += viscous_factor * velocity_difference[axis];
                        }
                    });
            }
            out.extend_from_slice(&pressure);
            out.extend_from_slice(&viscous);
        }
        out
    }
}

/// How far the fluid particles have left the rows they started in across one axis: the
/// largest standard deviation of the coordinate among the particles of one initial row, and
/// the largest displacement along the axis, both over Δx (a lattice: 0 and 0).
pub struct RowSpread {
    axis: usize,
    spacing: f64,
    /// Each particle's starting coordinate along the axis, by id (NaN: not fluid).
    start: Vec<f64>,
    /// Each particle's initial row, by id.
    row: Vec<usize>,
    rows: usize,
}

impl RowSpread {
    /// The rows across `axis` of the particles as built (`initial`, before any step).
    pub fn new<const D: usize>(axis: usize, spacing: f64, initial: &Particles<D>) -> Self {
        let ids = initial
            .id
            .iter()
            .map(|&id| id as usize + 1)
            .max()
            .unwrap_or(0);
        let mut start = vec![f64::NAN; ids];
        let lowest = (0..initial.len())
            .filter(|&k| initial.kind[k] == ParticleKind::Fluid)
            .map(|k| initial.position[k][axis])
            .fold(f64::INFINITY, f64::min);
        let mut row = vec![0; ids];
        let mut rows = 0;
        for k in (0..initial.len()).filter(|&k| initial.kind[k] == ParticleKind::Fluid) {
            let id = initial.id[k] as usize;
            start[id] = initial.position[k][axis];
            row[id] = ((start[id] - lowest) / spacing).round() as usize;
            rows = rows.max(row[id] + 1);
        }
        Self {
            axis,
            spacing,
            start,
            row,
            rows,
        }
    }

    /// Column names: `row_spread_<axis>`, `max_displacement_<axis>`.
    pub fn names(&self) -> Vec<String> {
        let axis = AXIS_NAMES[self.axis];
        vec![
            format!("row_spread_{axis}"),
            format!("max_displacement_{axis}"),
        ]
    }

    /// The spread and the largest displacement, over Δx.
    pub fn measure<const D: usize>(&self, particles: &Particles<D>) -> Vec<f64> {
        let mut sums = vec![(0.0, 0.0, 0.0); self.rows];
        let mut displacement: f64 = 0.0;
        for k in (0..particles.len()).filter(|&k| particles.kind[k] == ParticleKind::Fluid) {
            let id = particles.id[k] as usize;
            let Some(&start) = self.start.get(id).filter(|start| start.is_finite()) else {
                continue;
            };
            // Moves from the start, so that the variance does not cancel digits of the
            // coordinate itself (the particles of a row start at one coordinate).
            let moved = particles.position[k][self.axis] - start;
            let sum = &mut sums[self.row[id]];
            *sum = (sum.0 + 1.0, sum.1 + moved, sum.2 + moved * moved);
            displacement = displacement.max(moved.abs() / self.spacing);
        }
        let spread = sums
            .iter()
            .filter(|(count, _, _)| *count > 1.0)
            .map(|&(count, sum, squares)| {
                let mean = sum / count;
                (squares / count - mean * mean).max(0.0).sqrt() / self.spacing
            })
            .fold(0.0, f64::max);
        vec![spread, displacement]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_core::Vector;
    use sph_core::equation_of_state::Tait;
    use sph_core::kernel::KernelChoice;
    use sph_core::lattice::cubic_lattice;

    /// A periodic 2D square lattice of fluid, 1 m × 1 m at Δx = 1/40, ρ = 1000, with
    /// velocity `velocity(y)` and density `density`.
    fn lattice(velocity: impl Fn(f64) -> f64, density: f64) -> (Particles<2>, Domain<2>) {
        let domain = Domain {
            lower: Vector::<2>::zeros(),
            upper: Vector::<2>::new(1.0, 1.0),
            periodic: [true, true],
        };
        let spacing = 1.0 / 40.0;
        let mut particles = Particles::<2>::new();
        for position in cubic_lattice(domain.lower, domain.upper, spacing) {
            let u = velocity(position[1]);
            particles.push(
                position,
                Vector::<2>::new(u, 0.0),
                density,
                1000.0 * spacing * spacing,
                ParticleKind::Fluid,
            );
        }
        (particles, domain)
    }

    fn forces(particles: &Particles<2>, domain: Domain<2>, mu: f64) -> Vec<f64> {
        let kernel = AnyKernel::<2>::new(KernelChoice::QuinticSpline, 1.0 / 40.0);
        let tait = Tait {
            reference_density: 1000.0,
            sound_speed: 10.0,
        };
        let physics = PlanePhysics {
            equation_of_state: EquationOfState::Tait(tait),
            background_pressure: 0.0,
            viscosity: Some((mu, 0.0)),
        };
        PlaneForces::new(1, vec![0.5], kernel, domain, physics)
            .expect("valid grid")
            .measure(particles)
    }

    #[test]
    fn a_linear_shear_on_a_lattice_carries_its_viscous_stress_across_a_plane() {
        // u = γ y (the plane at 0.5 sees only the pairs within a support of it): the stress
        // μ γ acts on the fluid above the plane as −μ γ per unit length, along x.
        let (mu, gamma) = (2.0, 0.1);
        let (particles, domain) = lattice(|y| gamma * y, 1000.0);
        let out = forces(&particles, domain, mu);
        let viscous_x = out[2];
        let exact = -mu * gamma * 1.0;
        assert!(
            (viscous_x / exact - 1.0).abs() < 1e-3,
            "viscous {viscous_x:.6e} vs {exact:.6e}"
        );
        // At uniform density (p = 0) and on the lattice nothing else is carried.
        assert!(out[0].abs() < 1e-12 && out[1].abs() < 1e-12, "{out:?}");
        assert!(out[3].abs() < 1e-12 * exact.abs(), "{out:?}");
    }

    #[test]
    fn a_uniform_pressure_on_a_lattice_pushes_across_a_plane_with_the_pressure() {
        // ρ = 1001: p = c0² ρ0/7 ((ρ/ρ0)^7 − 1); the fluid below pushes the fluid above by p per
        // unit length along +y, and nothing along x.
        let density = 1001.0;
        let (particles, domain) = lattice(|_| 0.0, density);
        let out = forces(&particles, domain, 0.0);
        let pressure = 100.0 * 1000.0 / 7.0 * ((density / 1000.0_f64).powi(7) - 1.0);
        // Within the lattice-sum error of the quintic spline at h = Δx (measured −1.2e-3).
        assert!(
            (out[1] / pressure - 1.0).abs() < 2e-3,
            "normal {:.6e} vs p = {pressure:.6e}",
            out[1]
        );
        assert!(out[0].abs() < 1e-9 * pressure, "{out:?}");
    }

    #[test]
    fn rows_spread_once_particles_leave_them_and_not_before() {
        let (mut particles, _) = lattice(|_| 0.0, 1000.0);
        let rows = RowSpread::new(1, 1.0 / 40.0, &particles);
        assert_eq!(rows.measure(&particles), vec![0.0, 0.0]);
        // Two particles of the first row move up by Δx/2 and Δx: the row's spread is its
        // standard deviation, the largest move 1 Δx.
        let first_row: Vec<usize> = (0..particles.len())
            .filter(|&k| particles.position[k][1] < 1.0 / 40.0)
            .collect();
        assert_eq!(first_row.len(), 40);
        particles.position[first_row[0]][1] += 0.5 / 40.0;
        particles.position[first_row[1]][1] += 1.0 / 40.0;
        let [spread, moved] = rows.measure(&particles)[..] else {
            panic!("two values")
        };
        let offsets: Vec<f64> = (0..40)
            .map(|k| match k {
                0 => 0.5,
                1 => 1.0,
                _ => 0.0,
            })
            .collect();
        let mean = offsets.iter().sum::<f64>() / 40.0;
        let variance = offsets.iter().map(|o| (o - mean).powi(2)).sum::<f64>() / 40.0;
        assert!((spread - variance.sqrt()).abs() < 1e-9, "{spread}");
        assert!((moved - 1.0).abs() < 1e-9, "{moved}");
    }
}
