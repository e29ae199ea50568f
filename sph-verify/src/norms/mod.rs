//! Error norms of a computed field against a reference, taken at the particle (or bin)
//! positions themselves so that no interpolation error is added.

mod error_norms;

pub use error_norms::ErrorNorms;
