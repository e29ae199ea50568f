//! The sph tool.
fn main() {}
