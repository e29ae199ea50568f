//! Integrator order on a harmonic oscillator x'' = −ω²x, whose exact solution is known.

use super::*;
use crate::dimension::Vector;
use crate::particles::{ParticleKind, Particles};
use crate::terms::ParticleRate;

/// x'' = −ω² x in 2D, with a density that decays as dρ/dt = −λρ (exact: ρ0 e^{−λt}).
struct Oscillator {
    angular_frequency: f64,
    decay: f64,
}

impl RateModel<2> for Oscillator {
    fn rates(&mut self, state: StateView<'_, 2>, rates: &mut Vec<ParticleRate<2>>) {
        rates.clear();
        for k in 0..state.position.len() {
            rates.push(ParticleRate {
                acceleration: -state.position[k] * self.angular_frequency.powi(2),
                density_rate: -self.decay * state.density[k],
                ..ParticleRate::default()
            });
        }
    }
}

fn position_error<I: TimeIntegrator<2> + Default>(steps: usize) -> (f64, f64) {
    let omega = 2.0;
    let end = 3.0;
    let mut particles = Particles::<2>::new();
    particles.push(
        Vector::<2>::new(1.0, 0.0),
        Vector::<2>::new(0.0, omega),
        1.0,
        1.0,
        ParticleKind::Fluid,
    );
    let mut model = Oscillator {
        angular_frequency: omega,
        decay: 0.7,
    };
    let mut integrator = I::default();
    let dt = end / steps as f64;
    for _ in 0..steps {
        integrator.advance(&mut particles, &mut model, dt);
    }
    // Exact: x = (cos ωt, sin ωt) (a circular orbit), ρ = e^{−λt}.
    let exact = Vector::<2>::new((omega * end).cos(), (omega * end).sin());
    let density_error = (particles.density[0] - (-0.7 * end).exp()).abs();
    ((particles.position[0] - exact).norm(), density_error)
}

fn observed_order<I: TimeIntegrator<2> + Default>() -> (f64, f64) {
    let (coarse, coarse_density) = position_error::<I>(200);
    let (fine, fine_density) = position_error::<I>(400);
    (
        (coarse / fine).log2(),
        (coarse_density / fine_density).log2(),
    )
}

#[test]
fn kick_drift_kick_is_second_order_on_a_harmonic_oscillator() {
    let (order, _) = observed_order::<KickDriftKick<2>>();
    assert!(order >= 1.9, "observed order {order}");
}

#[test]
fn lammps_verlet_is_second_order_on_a_harmonic_oscillator() {
    let (order, _) = observed_order::<LammpsVerlet<2>>();
    assert!(order >= 1.9, "observed order {order}");
}

#[test]
fn predictor_corrector_is_second_order_on_a_harmonic_oscillator() {
    let (order, density_order) = observed_order::<PredictorCorrector<2>>();
    assert!(order >= 1.9, "observed order {order}");
    assert!(density_order >= 1.9, "density order {density_order}");
}

#[test]
fn every_integrator_reports_the_order_it_shows() {
    for choice in IntegratorChoice::ALL {
        let integrator: AnyIntegrator<2> = choice.build();
        assert_eq!(integrator.order(), 2, "{}", choice.name());
        assert_eq!(integrator.name(), choice.name());
    }
}

/// Density decaying as dρ/dt = −λρ for a fluid and a wall particle, with a floor on the fluid
/// density as [`crate::model::Model`] applies it; records the lowest fluid density the rates saw.
struct FlooredDecay {
    decay: f64,
    floor: f64,
    lowest_fluid_density_seen: f64,
}

impl RateModel<2> for FlooredDecay {
    fn rates(&mut self, state: StateView<'_, 2>, rates: &mut Vec<ParticleRate<2>>) {
        rates.clear();
        for k in 0..state.position.len() {
            if state.kind[k] == ParticleKind::Fluid {
                self.lowest_fluid_density_seen =
                    self.lowest_fluid_density_seen.min(state.density[k]);
            }
            rates.push(ParticleRate {
                acceleration: Vector::<2>::zeros(),
                density_rate: -self.decay * state.density[k],
                ..ParticleRate::default()
            });
        }
    }
    fn constrain_density(&self, density: &mut [f64], kind: &[ParticleKind]) {
        for (density, kind) in density.iter_mut().zip(kind) {
            if *kind == ParticleKind::Fluid {
                *density = density.max(self.floor);
            }
        }
    }
}

/// After 100 steps of e^{−λt} decay to well below the floor: (fluid density, wall density,
/// lowest fluid density any rate evaluation saw).
fn floored_decay<I: TimeIntegrator<2> + Default>() -> (f64, f64, f64) {
    let mut particles = Particles::<2>::new();
    for kind in [ParticleKind::Fluid, ParticleKind::Wall] {
        particles.push(Vector::<2>::zeros(), Vector::<2>::zeros(), 1.0, 1.0, kind);
    }
    let mut model = FlooredDecay {
        decay: 1.0,
        floor: 0.6,
        lowest_fluid_density_seen: f64::INFINITY,
    };
    let mut integrator = I::default();
    for _ in 0..100 {
        integrator.advance(&mut particles, &mut model, 0.02);
    }
    (
        particles.density[0],
        particles.density[1],
        model.lowest_fluid_density_seen,
    )
}

#[test]
fn every_integrator_applies_the_density_floor_before_the_rates_see_the_density() {
    let runs = [
        ("kick-drift-kick", floored_decay::<KickDriftKick<2>>()),
        ("lammps-verlet", floored_decay::<LammpsVerlet<2>>()),
        (
            "predictor-corrector",
            floored_decay::<PredictorCorrector<2>>(),
        ),
    ];
    for (name, (fluid, wall, lowest_seen)) in runs {
        // Unfloored ≈ e^{−2} = 0.135: the fluid sits at the floor, the wall decays past it.
        assert_eq!(fluid, 0.6, "{name}: fluid density");
        assert!(wall > 0.1 && wall < 0.2, "{name}: wall {wall}");
        assert!(lowest_seen >= 0.6, "{name}: rates saw {lowest_seen}");
    }
}

/// Positions seen by every rate evaluation, and zero accelerations (walls are never
/// accelerated; the fluid particle here drifts freely).
#[derive(Default)]
struct PositionsSeen {
    positions: Vec<Vec<Vector<2>>>,
}

impl RateModel<2> for PositionsSeen {
    fn rates(&mut self, state: StateView<'_, 2>, rates: &mut Vec<ParticleRate<2>>) {
        self.positions.push(state.position.to_vec());
        rates.clear();
        rates.resize(state.position.len(), ParticleRate::default());
    }
}

/// After 10 steps: the final positions and every position a rate evaluation saw, of a
/// moving wall, an anchored wall and a fluid particle, all at velocity (1, 0.5).
fn anchored_and_moving<I: TimeIntegrator<2> + Default>() -> (Particles<2>, PositionsSeen) {
    let mut particles = Particles::<2>::new();
    let velocity = Vector::<2>::new(1.0, 0.5);
    for kind in [
        ParticleKind::Wall,
        ParticleKind::AnchoredWall,
        ParticleKind::Fluid,
    ] {
        particles.push(Vector::<2>::zeros(), velocity, 1.0, 1.0, kind);
    }
    let mut model = PositionsSeen::default();
    let mut integrator = I::default();
    for _ in 0..10 {
        integrator.advance(&mut particles, &mut model, 0.1);
    }
    (particles, model)
}

#[test]
fn an_anchored_wall_keeps_its_place_and_its_velocity_under_every_integrator() {
    let runs = [
        ("kick-drift-kick", anchored_and_moving::<KickDriftKick<2>>()),
        ("lammps-verlet", anchored_and_moving::<LammpsVerlet<2>>()),
        (
            "predictor-corrector",
            anchored_and_moving::<PredictorCorrector<2>>(),
        ),
    ];
    let velocity = Vector::<2>::new(1.0, 0.5);
    for (name, (particles, seen)) in runs {
        assert!(!seen.positions.is_empty(), "{name}: no rate evaluation");
        for positions in &seen.positions {
            assert_eq!(
                positions[1],
                Vector::<2>::zeros(),
                "{name}: anchored wall moved"
            );
        }
        assert_eq!(particles.position[1], Vector::<2>::zeros(), "{name}");
        assert_eq!(
            particles.velocity[1], velocity,
            "{name}: anchored wall's velocity"
        );
        // The moving wall and the fluid travel 10 × 0.1 s at (1, 0.5) m/s.
        for k in [0, 2] {
            assert!(
                (particles.position[k] - velocity).norm() < 1e-12,
                "{name}: particle {k} at {:?}",
                particles.position[k]
            );
        }
    }
}

/// Constant rates of the fluid: an acceleration and a transport acceleration (the rates'
/// extra vector); none for walls, as the SPH model gives them.
struct ConstantRates {
    acceleration: Vector<2>,
    transport: Vector<2>,
    /// Whether the extra vector is the transport acceleration.
    drifts: bool,
    /// The velocities the last density pass saw.
    seen_by_density: Vec<Vector<2>>,
}

impl RateModel<2> for ConstantRates {
    fn rates(&mut self, state: StateView<'_, 2>, rates: &mut Vec<ParticleRate<2>>) {
        rates.clear();
        rates.extend(state.kind.iter().map(|kind| match kind {
            ParticleKind::Fluid => ParticleRate {
                acceleration: self.acceleration,
                auxiliary: self.transport,
                ..ParticleRate::default()
            },
            _ => ParticleRate::default(),
        }));
    }
    fn density_rates(&mut self, state: StateView<'_, 2>, density_rates: &mut Vec<f64>) {
        self.seen_by_density = state.velocity.to_vec();
        density_rates.clear();
        density_rates.resize(state.position.len(), 0.0);
    }
    fn drifts_with_transport_velocity(&self) -> bool {
        self.drifts
    }
}

#[test]
fn kick_drift_kick_drifts_fluid_and_its_continuity_density_with_the_transport_velocity_and_kicks_with_the_acceleration_alone()
 {
    for drifts in [true, false] {
        let mut particles = Particles::<2>::new();
        let velocity = Vector::<2>::new(0.3, -0.1);
        for kind in [ParticleKind::Fluid, ParticleKind::Wall] {
            particles.push(Vector::<2>::new(1.0, 2.0), velocity, 1.0, 1.0, kind);
        }
        let mut model = ConstantRates {
            acceleration: Vector::<2>::new(2.0, 0.5),
            transport: Vector::<2>::new(-4.0, 8.0),
            drifts,
            seen_by_density: Vec::new(),
        };
        let dt = 0.01;
        let mut integrator = KickDriftKick::<2>::default();
        integrator.advance(&mut particles, &mut model, dt);
        // x' = x + dt (v + ½dt a + ½dt â), v' = v + dt a; without the transport velocity the
        // extra vector is some other term's and the drift ignores it.
        let half = 0.5 * dt;
        let transport = if drifts {
            model.transport
        } else {
            Vector::<2>::zeros()
        };
        let expected =
            Vector::<2>::new(1.0, 2.0) + (velocity + (model.acceleration + transport) * half) * dt;
        assert!(
            (particles.position[0] - expected).norm() < 1e-15,
            "{drifts}"
        );
        assert!((particles.velocity[0] - (velocity + model.acceleration * dt)).norm() < 1e-15);
        // A wall drifts with its own velocity.
        let wall = Vector::<2>::new(1.0, 2.0) + velocity * dt;
        assert!((particles.position[1] - wall).norm() < 1e-15);
    }
}
