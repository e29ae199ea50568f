//! The two refinement paths of an SPH convergence study.

use std::fmt;

/// How the smoothing length follows the particle spacing Δx as a study refines. SPH only
/// converges if the neighbour count grows too (Quinlan, Basa & Lastiwka 2006), so each result
/// must say which path produced its orders.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Refinement {
    /// h/Δx held fixed: h and Δx shrink together, the neighbour count stays constant.
    FixedRatio,
    /// h/Δx grows with resolution: h shrinks more slowly than Δx, the neighbour count grows.
    GrowingRatio,
}

impl Refinement {
    /// A short human-readable name for tables and plot titles.
    pub fn name(self) -> &'static str {
        match self {
            Refinement::FixedRatio => "fixed h/Δx",
            Refinement::GrowingRatio => "h/Δx growing with resolution",
        }
    }
}

impl fmt::Display for Refinement {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        formatter.write_str(self.name())
    }
}
