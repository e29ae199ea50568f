//! Walls and open boundaries.
//!
//! Walls are particles of kind [`crate::ParticleKind::Wall`] that move with their prescribed
//! velocity (zero, or a lid speed), or [`crate::ParticleKind::AnchoredWall`] that present
//! their velocity without moving (a cavity lid); neither is ever accelerated. What differs is how they enter
//! the fluid's equations:
//! - [`WallTreatment::FixedParticles`], as LAMMPS `fix sph/stationary`: a wall particle is an
//!   ordinary SPH particle with its own (continuity or summation) density and Tait pressure,
//!   and viscosity sees its velocity as it is. This lets the fluid slip: the no-slip plane sits
//!   ≈ 0.55 Δx inside the wall, so channel errors are first order.
//! - [`WallTreatment::Adami`]: Adami, Hu & Adams (2012) dummy particles, with pressure
//!   extrapolated from the fluid (including body force and wall acceleration) and the mirrored
//!   no-slip velocity 2v_wall − ṽ for viscosity.
//!
//! A [`sink::Sink`] removes fluid that leaves through an outlet and counts what it removed.

pub mod adami;
pub mod sink;

pub use sink::Sink;

/// How wall particles enter the fluid's equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WallTreatment {
    /// LAMMPS-style fixed wall particles (own density and pressure, velocity as it is).
    FixedParticles,
    /// Adami, Hu & Adams (2012) dummy particles.
    Adami,
}

impl WallTreatment {
    /// Name as scene files spell it.
    pub fn name(self) -> &'static str {
        match self {
            WallTreatment::FixedParticles => "fixed-particles",
            WallTreatment::Adami => "adami",
        }
    }
}
