//! Profiles written by other solvers: CSV files and LAMMPS `fix ave/chunk` output, and
//! scoring them against any [`crate::ProfileReference`] with the crate's norms.

mod chunk_block;
mod csv_profile;
mod lammps_chunk;
mod score_profile;

pub use chunk_block::ChunkBlock;
pub use csv_profile::read_csv_profile;
pub use lammps_chunk::read_lammps_chunk;
pub use score_profile::score_profile;
