//! Cross-code check: our LAMMPS-walls scheme (Lucy kernel with support 2.6 Δx, continuity
//! density, fixed wall particles, the `fix sph` integrator) on the deck of
//! `sph-verify/tests/fixtures/lammps/` matches the profiles LAMMPS wrote, block by block.

mod common;

use common::{channel_run, lammps_block_times};
use sph_verify::external::read_lammps_chunk;

const STEADY_CENTRE_SPEED: f64 = 2.5e-5;
const TIME_STEP: f64 = 9.375e-5;

fn largest_gap(case: &str, file: &str) -> (f64, f64) {
    let path = format!(
        "{}/sph-verify/tests/fixtures/lammps/{file}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("fixture present");
    let blocks = read_lammps_chunk(&text).expect("fixture parses");
    let run = channel_run(case, "lammps", 40, 2);
    let times = lammps_block_times();
    let mut worst = (0.0f64, 0.0);
    let mut compared = 0;
    for block in blocks.iter().filter(|block| block.timestep > 0) {
        let time = block.timestep as f64 * TIME_STEP;
        assert!(
            times.iter().any(|t| (t - time).abs() < 1e-9),
            "block at {time} s not sampled"
        );
        let ours: Vec<(f64, f64)> = run
            .profiles
            .iter()
            .filter(|row| row.observable == "velocity_x_binned" && (row.time - time).abs() < 1e-9)
            .map(|row| (row.coordinate.unwrap(), row.value))
            .collect();
        let theirs = block.profile(0);
        assert_eq!(ours.len(), theirs.len(), "bins at {time} s");
        for ((y_ours, u_ours), (y_theirs, u_theirs)) in ours.iter().zip(&theirs) {
            assert!((y_ours - y_theirs).abs() < 1e-9);
            let gap = (u_ours - u_theirs).abs() / STEADY_CENTRE_SPEED;
            if gap > worst.0 {
                worst = (gap, time);
            }
        }
        compared += 1;
    }
    assert_eq!(compared, 50, "every output block compared");
    worst
}

#[test]
fn lammps_walls_poiseuille_matches_lammps_within_one_percent_at_every_block() {
    let (gap, time) = largest_gap("poiseuille", "prof_pois_N40.dat");
    eprintln!(
        "poiseuille: largest gap to LAMMPS {:.4} % of u_max at t = {time} s",
        100.0 * gap
    );
    assert!(
        gap <= 0.01,
        "largest gap {:.3} % of u_max at t = {time} s",
        100.0 * gap
    );
}

#[test]
fn lammps_walls_couette_matches_lammps_within_one_percent_at_every_block() {
    let (gap, time) = largest_gap("couette", "prof_couette_N40.dat");
    eprintln!(
        "couette: largest gap to LAMMPS {:.4} % of the lid speed at t = {time} s",
        100.0 * gap
    );
    assert!(
        gap <= 0.01,
        "largest gap {:.3} % of the lid speed at t = {time} s",
        100.0 * gap
    );
}
