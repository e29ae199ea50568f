//! Averaging scattered particle values into bins along one coordinate, for plotting profiles.

mod bin;
mod bin_profile;

pub use bin::Bin;
pub use bin_profile::bin_profile;
