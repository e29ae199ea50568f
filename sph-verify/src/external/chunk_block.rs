//! One output block of a LAMMPS `fix ave/chunk` file.

/// One time step's block of `fix ave/chunk` output for 1D bins.
#[derive(Debug, Clone, PartialEq)]
pub struct ChunkBlock {
    /// The LAMMPS time step that heads the block (multiply by the run's dt for a time).
    pub timestep: u64,
    /// Bin centre of each chunk (`Coord1`).
    pub coordinates: Vec<f64>,
    /// Atom count of each chunk (`Ncount`; fractional when averaged over several samples).
    pub counts: Vec<f64>,
    /// The averaged quantities: `values[column][chunk]`, columns in file order after Ncount
    /// (for `... vx vy`: `values[0]` is vx, `values[1]` is vy).
    pub values: Vec<Vec<f64>>,
}

impl ChunkBlock {
    /// (coordinate, value) points of value column `column` over the chunks that held atoms
    /// (LAMMPS writes 0 for empty chunks, which is not a measurement); empty when the column
    /// does not exist.
    pub fn profile(&self, column: usize) -> Vec<(f64, f64)> {
        let Some(values) = self.values.get(column) else {
            return Vec::new();
        };
        self.coordinates
            .iter()
            .zip(&self.counts)
            .zip(values)
            .filter(|((_, count), _)| **count > 0.0)
            .map(|((&coordinate, _), &value)| (coordinate, value))
            .collect()
    }
}
