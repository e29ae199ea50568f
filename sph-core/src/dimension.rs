//! Spatial dimension as a const generic: `D = 2` or `D = 3`, checked at compile time.

use nalgebra::SVector;

/// A point or vector in `D` dimensions, f64.
pub type Vector<const D: usize> = SVector<f64, D>;

/// A D × D matrix, f64.
pub type Matrix<const D: usize> = nalgebra::SMatrix<f64, D, D>;

/// Compile-time guard: evaluating `Dimension::<D>::CHECK` fails to build unless `D` is 2 or 3.
pub struct Dimension<const D: usize>;

impl<const D: usize> Dimension<D> {
    /// Referencing this constant rejects any dimension other than 2 and 3 at compile time.
    pub const CHECK: () = assert!(D == 2 || D == 3, "sph-core supports D = 2 and D = 3 only");
}

/// π, as the kernels' normalising factors write it.
pub const PI: f64 = std::f64::consts::PI;

/// Serde for [`Vector`] as a plain array of D numbers.
pub mod serde_vector {
    use super::Vector;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Writes the vector as a sequence.
    pub fn serialize<const D: usize, S: Serializer>(
        vector: &Vector<D>,
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        vector.as_slice().serialize(serializer)
    }

    /// Reads a sequence of exactly D numbers.
    pub fn deserialize<'de, const D: usize, De: Deserializer<'de>>(
        deserializer: De,
    ) -> Result<Vector<D>, De::Error> {
        let values = Vec::<f64>::deserialize(deserializer)?;
        if values.len() != D {
            return Err(serde::de::Error::custom(format!(
                "expected {D} components, found {}",
                values.len()
            )));
        }
        Ok(Vector::<D>::from_column_slice(&values))
    }
}
