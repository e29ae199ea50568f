//! The pressure along wall lines against an analytic field, averaged over a time window: a
//! released column's pressure at t = 0⁺ (Penney & Thornhill 1952) once the acoustic transient
//! of a weakly compressible start has been averaged out.

use sph_cases::ProfileRow;
use sph_cases::kernel_dispatch::AnyKernel;
use sph_core::equation_of_state::EquationOfState;
use sph_core::kernel::Kernel;
use sph_core::{ParticleKind, Particles};
use sph_verify::analytic::ReleasedColumn;
use sph_verify::norms::ErrorNorms;

use super::length::LengthScale;
use super::observation::{check_summary, signed_largest};
use super::scene_build::equation_of_state;
use super::scene_file::{PressureReference, SceneFile, WallPressureOutput};
use crate::named_scalars::NamedScalars;
use crate::run_summary::CheckSummary;

/// One line of points.
struct Probe {
    name: String,
    /// The points, m, and their distance from the line's start, m.
    points: Vec<([f64; 2], f64)>,
}

/// Samples the wall pressure inside its window and averages it at the end (from the rows it
/// wrote, so a resumed run averages the same samples).
pub struct WallPressureObserver {
    spec: WallPressureOutput,
    probes: Vec<Probe>,
    reference: ReleasedColumn,
    kernel: AnyKernel<2>,
    equation_of_state: EquationOfState,
    /// ρ0 g H, Pa.
    scale: f64,
    /// Sample times, s.
    pub times: Vec<f64>,
}

impl WallPressureObserver {
    /// The observer of `scene`'s wall pressure (`spec`), lengths at `scale`, the scene's kernel
    /// at `smoothing_length`.
    pub fn new(
        spec: &WallPressureOutput,
        scene: &SceneFile,
        scale: LengthScale,
        smoothing_length: f64,
    ) -> Self {
        let gravity = scene
            .physics
            .body_force
            .iter()
            .map(|g| g * g)
            .sum::<f64>()
            .sqrt();
        let PressureReference::ReleasedColumn { width, height } = spec.reference;
        let reference = ReleasedColumn {
            width,
            height,
            density: scene.physics.density,
            gravity,
        };
        let probes = spec
            .probes
            .iter()
            .map(|line| {
                let end = |lengths: &[super::length::Length]| {
                    [lengths[0].at(scale), lengths[1].at(scale)]
                };
                let (from, to) = (end(&line.from), end(&line.to));
                let length = (to[0] - from[0]).hypot(to[1] - from[1]);
                let points = (0..line.points)
                    .map(|k| {
                        let s = k as f64 / (line.points - 1) as f64;
                        (
                            [
                                from[0] + s * (to[0] - from[0]),
                                from[1] + s * (to[1] - from[1]),
                            ],
                            s * length,
                        )
                    })
                    .collect();
                Probe {
                    name: line.name.clone(),
                    points,
                }
            })
            .collect();
        Self {
            spec: spec.clone(),
            probes,
            reference,
            kernel: AnyKernel::new(scene.scheme.kernel, smoothing_length),
            equation_of_state: equation_of_state(scene),
            scale: scene.physics.density * gravity * height,
            times: Self::sample_times(spec),
        }
    }

    /// The sample times of `spec`: the multiples of its interval inside its window.
    pub fn sample_times(spec: &WallPressureOutput) -> Vec<f64> {
        let [from, to] = spec.window;
        let first = (from / spec.every * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        let last = (to / spec.every * (1.0 + 1e-12)).floor() as usize;
        (first..=last).map(|k| k as f64 * spec.every).collect()
    }

    /// Whether `time` is a sample time.
    pub fn samples_at(&self, time: f64) -> bool {
        self.times.contains(&time)
    }

    /// Every point's Shepard pressure and reference at `time` as rows.
    pub fn record(&self, particles: &Particles<2>, time: f64, rows: &mut Vec<ProfileRow>) {
        let support = self.kernel.support_radius();
        // Beyond this squared distance a particle is out of the support whatever the rounding
        // of its distance: it is skipped before the distance is taken (`hypot` is ≈ 10 × the
        // cost of the square, and most particles are far from a probe point).
        let surely_beyond = support * support * (1.0 + 1e-9);
        let fluid: Vec<usize> = (0..particles.len())
            .filter(|&k| particles.kind[k] == ParticleKind::Fluid)
            .collect();
        for probe in &self.probes {
            for &(point, distance) in &probe.points {
                let (mut weights, mut pressure, mut reference) = (0.0, 0.0, 0.0);
                for &j in &fluid {
                    let position = &particles.position[j];
                    let (dx, dy) = (position[0] - point[0], position[1] - point[1]);
                    if dx * dx + dy * dy > surely_beyond {
                        continue;
                    }
                    let r = dx.hypot(dy);
                    if r >= support {
                        continue;
                    }
                    let weight = self.kernel.value(r);
                    weights += weight;
                    pressure += weight
                        * self
                            .equation_of_state
                            .pressure(particles.density[j], particles.energy[j]);
                    reference += weight * self.reference.pressure(position[0], position[1]);
                }
                if weights > 0.0 {
                    rows.push(ProfileRow {
                        observable: format!("wall_pressure:{}", probe.name),
                        time,
                        coordinate: Some(distance),
                        value: pressure / weights,
                        reference: Some(reference / weights),
                    });
                }
            }
        }
    }

    /// At `time` (the run's end), per line: the window's mean at each point (rows
    /// `wall_pressure_mean:<probe>`), the check on p / (ρ0 g H) and the scalars.
    pub fn finish(
        &self,
        time: f64,
        rows: &mut Vec<ProfileRow>,
        checks: &mut Vec<CheckSummary>,
        scalars: &mut NamedScalars,
    ) {
        for probe in &self.probes {
            let observable = format!("wall_pressure:{}", probe.name);
            let mut means = Vec::new();
            for &(_, distance) in &probe.points {
                let (mut count, mut value, mut reference) = (0usize, 0.0, 0.0);
                for row in rows.iter().filter(|row| {
                    row.observable == observable
                        && row
                            .coordinate
                            .is_some_and(|c| (c - distance).abs() <= 1e-12)
                }) {
                    count += 1;
                    value += row.value;
                    reference += row.reference.unwrap_or(f64::NAN);
                }
                if count > 0 {
                    means.push((distance, value / count as f64, reference / count as f64));
                }
            }
            let worst = signed_largest(
                means
                    .iter()
                    .map(|&(_, value, reference)| (value - reference) / self.scale),
            );
            let prefix = format!("wall_pressure.{}", probe.name);
            scalars.push(format!("{prefix}.worst_over_rho_g_h"), worst);
            let samples = self.times.iter().filter(|&&t| t <= time).count();
            scalars.push(format!("{prefix}.samples"), samples);
            let (values, references): (Vec<f64>, Vec<f64>) = means
                .iter()
                .map(|&(_, value, reference)| (value / self.scale, reference / self.scale))
                .unzip();
            if let Ok(norms) = ErrorNorms::compute(&values, &references) {
                let name = format!("wall_pressure:{}", probe.name);
                checks.push(check_summary(&name, time, &norms, self.spec.bound.as_ref()));
            }
            for (distance, value, reference) in means {
                rows.push(ProfileRow {
                    observable: format!("wall_pressure_mean:{}", probe.name),
                    time,
                    coordinate: Some(distance),
                    value,
                    reference: Some(reference),
                });
            }
        }
    }
}
