//! Whether a sequence of results converges monotonically, oscillates, or diverges.

use std::fmt;

/// Convergence behaviour from the ratio R = ε₂₁/ε₃₂ of successive changes, ε₂₁ = f₂ − f₁,
/// ε₃₂ = f₃ − f₂ (1 finest): 0 ≤ R < 1 monotone, −1 < R < 0 oscillatory, |R| ≥ 1 divergent
/// (Stern et al. 2001, J. Fluids Eng. 123; Celik et al. 2008).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Classification {
    /// Changes shrink and keep their sign.
    Monotone,
    /// Changes shrink but alternate in sign.
    Oscillatory,
    /// Changes do not shrink.
    Divergent,
}

impl Classification {
    /// Classification from the change ratio R = ε₂₁/ε₃₂; a NaN ratio counts as divergent.
    pub fn from_change_ratio(ratio: f64) -> Self {
        if (0.0..1.0).contains(&ratio) {
            Classification::Monotone
        } else if ratio > -1.0 && ratio < 0.0 {
            Classification::Oscillatory
        } else {
            Classification::Divergent
        }
    }

    /// The worst behaviour over every consecutive triple of `values` ordered coarse → fine
    /// (divergent over oscillatory over monotone); `None` with fewer than 3 values. Two
    /// identical consecutive values followed by another identical one count as monotone.
    pub fn of_sequence(values: &[f64]) -> Option<Self> {
        values
            .windows(3)
            .map(|triple| {
                let (coarse, middle, fine) = (triple[0], triple[1], triple[2]);
                let fine_change = middle - fine; // ε₂₁
                let coarse_change = coarse - middle; // ε₃₂
                if fine_change == 0.0 && coarse_change == 0.0 {
                    Classification::Monotone
                } else {
                    Self::from_change_ratio(fine_change / coarse_change)
                }
            })
            .max()
    }

    /// A lower-case name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Classification::Monotone => "monotone",
            Classification::Oscillatory => "oscillatory",
            Classification::Divergent => "divergent",
        }
    }
}

impl fmt::Display for Classification {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        formatter.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sequences_are_classified_by_their_change_ratio() {
        assert_eq!(
            Classification::of_sequence(&[0.4, 0.2, 0.1]),
            Some(Classification::Monotone)
        );
        assert_eq!(
            Classification::of_sequence(&[1.2, 0.9, 1.05]),
            Some(Classification::Oscillatory)
        );
        assert_eq!(
            Classification::of_sequence(&[0.1, 0.2, 0.4]),
            Some(Classification::Divergent)
        );
        // One divergent triple makes the whole sequence divergent.
        assert_eq!(
            Classification::of_sequence(&[0.8, 0.4, 0.2, 0.5]),
            Some(Classification::Divergent)
        );
        assert_eq!(Classification::of_sequence(&[0.4, 0.2]), None);
    }
}
