//! `Particles<D>`: the struct of arrays the integrator advances, plus per-particle constants.

use crate::dimension::Vector;

/// Whether a particle is fluid (integrated) or wall (prescribed velocity, never accelerated).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum ParticleKind {
    /// A fluid particle: velocity and position follow the momentum equation.
    Fluid,
    /// A wall particle: velocity is prescribed (zero or a lid speed); never accelerated; it
    /// moves with its velocity.
    Wall,
    /// A wall particle whose velocity is the wall surface's (a cavity lid, a conveyor belt):
    /// the fluid's equations see it exactly as a [`ParticleKind::Wall`] with that velocity,
    /// but it stays where it is.
    AnchoredWall,
}

impl ParticleKind {
    /// Any kind of wall particle.
    #[inline(always)]
    pub fn is_wall(self) -> bool {
        self != ParticleKind::Fluid
    }

    /// The velocity a drift moves the particle with: its own, or zero for an anchored wall.
    #[inline(always)]
    pub fn drift_velocity<const D: usize>(self, velocity: Vector<D>) -> Vector<D> {
        if self == ParticleKind::AnchoredWall {
            Vector::<D>::zeros()
        } else {
            velocity
        }
    }
}

/// Particle state as a struct of arrays. Pressure is not stored: it is derived from density.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles<const D: usize> {
    /// Position, m.
    pub position: Vec<Vector<D>>,
    /// Velocity, m/s (prescribed for walls).
    pub velocity: Vec<Vector<D>>,
    /// Density, kg/m^D.
    pub density: Vec<f64>,
    /// Specific internal energy, J/kg (zero unless the scene has an energy equation).
    pub energy: Vec<f64>,
    /// Mass, kg (per unit depth in 2D).
    pub mass: Vec<f64>,
    /// Fluid or wall.
    pub kind: Vec<ParticleKind>,
    /// Stable id: the index at construction, kept through reordering and removal.
    pub id: Vec<u32>,
}

impl<const D: usize> Particles<D> {
    /// No particles.
    pub fn new() -> Self {
        Self {
            position: Vec::new(),
            velocity: Vec::new(),
            density: Vec::new(),
            energy: Vec::new(),
            mass: Vec::new(),
            kind: Vec::new(),
            id: Vec::new(),
        }
    }

    /// Appends one particle; its id is its index.
    pub fn push(
        &mut self,
        position: Vector<D>,
        velocity: Vector<D>,
        density: f64,
        mass: f64,
        kind: ParticleKind,
    ) {
        self.id.push(self.position.len() as u32);
        self.position.push(position);
        self.velocity.push(velocity);
        self.density.push(density);
        self.energy.push(0.0);
        self.mass.push(mass);
        self.kind.push(kind);
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Number of fluid particles.
    pub fn fluid_count(&self) -> usize {
        self.kind
            .iter()
            .filter(|k| **k == ParticleKind::Fluid)
            .count()
    }

    /// Number of wall particles.
    pub fn wall_count(&self) -> usize {
        self.len() - self.fluid_count()
    }

    /// Keeps the particles at `indices`, in that order (reordering and removal in one move).
    pub fn gather(&mut self, indices: &[u32], scratch: &mut GatherScratch<D>) {
        gather_into(&mut self.position, indices, &mut scratch.vectors);
        gather_into(&mut self.velocity, indices, &mut scratch.vectors);
        gather_into(&mut self.density, indices, &mut scratch.scalars);
        gather_into(&mut self.energy, indices, &mut scratch.scalars);
        gather_into(&mut self.mass, indices, &mut scratch.scalars);
        gather_into(&mut self.kind, indices, &mut scratch.kinds);
        gather_into(&mut self.id, indices, &mut scratch.ids);
    }
}

/// Reusable buffers for [`Particles::gather`], so reordering allocates nothing after warm-up.
#[derive(Debug, Clone, Default)]
pub struct GatherScratch<const D: usize> {
    pub(crate) vectors: Vec<Vector<D>>,
    pub(crate) scalars: Vec<f64>,
    kinds: Vec<ParticleKind>,
    ids: Vec<u32>,
}

/// `values ← values[indices]`, through `scratch` (which keeps its capacity).
pub fn gather_into<T: Copy>(values: &mut Vec<T>, indices: &[u32], scratch: &mut Vec<T>) {
    scratch.clear();
    scratch.extend(indices.iter().map(|&i| values[i as usize]));
    std::mem::swap(values, scratch);
}
