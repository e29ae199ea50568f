//! The `sph` command line tool; everything is in the library (`src/lib.rs`).

fn main() -> std::process::ExitCode {
    sph_harness::main()
}
