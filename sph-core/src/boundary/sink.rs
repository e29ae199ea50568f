//! Outlet sinks: regions that remove the fluid entering them and count what they removed.

use crate::dimension::Vector;

/// An axis-aligned box; fluid particles inside it are removed after each step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Sink<const D: usize> {
    /// Lower corner, m.
    #[serde(with = "crate::dimension::serde_vector")]
    pub lower: Vector<D>,
    /// Upper corner, m.
    #[serde(with = "crate::dimension::serde_vector")]
    pub upper: Vector<D>,
}

impl<const D: usize> Sink<D> {
    /// Whether `position` lies inside the box (lower inclusive, upper exclusive).
    #[inline]
    pub fn contains(&self, position: &Vector<D>) -> bool {
        (0..D).all(|axis| position[axis] >= self.lower[axis] && position[axis] < self.upper[axis])
    }
}
