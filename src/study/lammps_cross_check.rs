//! The LAMMPS cross-check: real LAMMPS SPH profiles (N = 40, `fix ave/chunk`, shipped with
//! sph-verify's tests) scored against the Morris et al. (1997) series, beside our run of the
//! LAMMPS scheme (Lucy kernel, fixed wall particles, LAMMPS integrator) on the same bins.

use sph_verify::ProfileReference;
use sph_verify::external::{ChunkBlock, read_lammps_chunk, score_profile};
use sph_verify::table::{Cell, Table};

use crate::run_folder::RunResult;

/// LAMMPS Poiseuille profiles, N = 40.
pub const LAMMPS_POISEUILLE_N40: &str =
    include_str!("../../sph-verify/tests/fixtures/lammps/prof_pois_N40.dat");
/// LAMMPS Couette profiles, N = 40.
pub const LAMMPS_COUETTE_N40: &str =
    include_str!("../../sph-verify/tests/fixtures/lammps/prof_couette_N40.dat");
/// The sample times of Morris, Fox & Zhu (1997), at which the shipped channel scenes are
/// scored.
pub const MORRIS_SAMPLE_TIMES: [f64; 5] = [0.0225, 0.045, 0.1125, 0.225, 1.125];
/// Time step of the fixture runs: block n is at t = n · 9.375e-5 s.
pub const LAMMPS_FIXTURE_TIME_STEP: f64 = 9.375e-5;

/// The block whose time is nearest `time` (within half a step), if any.
pub fn block_at(blocks: &[ChunkBlock], time: f64, time_step: f64) -> Option<&ChunkBlock> {
    blocks
        .iter()
        .find(|block| (block.timestep as f64 * time_step - time).abs() <= 0.5 * time_step)
}

/// Relative L2 of our binned velocity profile at `time` against `reference`.
fn our_binned_error(run: &RunResult, reference: &dyn ProfileReference, time: f64) -> Option<f64> {
    let points: Vec<(f64, f64)> = run
        .profiles
        .iter()
        .filter(|row| row.observable == "velocity_x_binned" && (row.time - time).abs() < 1e-12)
        .filter_map(|row| Some((row.coordinate?, row.value)))
        .collect();
    score_profile(&points, reference, time)
        .ok()
        .map(|norms| norms.relative_l2)
}

/// The cases of the fixtures: (case name of the runs, fixture, the shipped scene).
const CASES: [(&str, &str, &str); 2] = [
    ("couette-2d", LAMMPS_COUETTE_N40, "couette"),
    ("poiseuille-2d", LAMMPS_POISEUILLE_N40, "poiseuille"),
];

/// Whether `run` is a run of the LAMMPS scheme on the channel `case`.
fn is_lammps_run_of(run: &RunResult, case: &str) -> bool {
    run.summary.case == case && run.summary.scheme.is_lammps()
}

/// Whether the cross-check has one of ours to stand beside: a LAMMPS-scheme run of a fixture's
/// channel among `runs`.
pub fn applies<'a>(mut runs: impl Iterator<Item = &'a RunResult>) -> bool {
    runs.any(|run| CASES.iter().any(|(case, _, _)| is_lammps_run_of(run, case)))
}

/// The cross-check table: per case and time, LAMMPS's relative L2 and ours (LAMMPS scheme,
/// the run at N = 40 if present, else the finest), both on Δx bins. `runs` may hold any
/// runs; those of the LAMMPS scheme on the 2D channels are used.
pub fn cross_check_table(runs: &[RunResult]) -> Table {
    let ours = |case: &str| -> Option<&RunResult> {
        let candidates: Vec<&RunResult> = runs
            .iter()
            .filter(|run| is_lammps_run_of(run, case))
            .collect();
        candidates
            .iter()
            .find(|run| run.summary.resolution == 40)
            .or_else(|| candidates.iter().max_by_key(|run| run.summary.resolution))
            .copied()
    };
    let mut table = Table::new(
        "LAMMPS cross-check: relative L2 of the binned velocity against the series",
        &[
            "case",
            "t [s]",
            "LAMMPS N = 40",
            "ours (LAMMPS scheme)",
            "our N",
            "ours / LAMMPS",
        ],
    );
    for (case, text, scene) in CASES {
        let (Ok(blocks), Some(reference)) = (read_lammps_chunk(text), scene_reference(scene))
        else {
            continue;
        };
        let run = ours(case);
        for time in MORRIS_SAMPLE_TIMES {
            let lammps = block_at(&blocks, time, LAMMPS_FIXTURE_TIME_STEP).and_then(|block| {
                score_profile(&block.profile(0), reference.as_ref(), time)
                    .ok()
                    .map(|norms| norms.relative_l2)
            });
            let mine = run.and_then(|run| our_binned_error(run, reference.as_ref(), time));
            table.push_row(vec![
                Cell::Text(case.to_string()),
                Cell::Float(time),
                Cell::optional_float(lammps),
                Cell::optional_float(mine),
                run.map_or(Cell::Missing, |run| Cell::from(run.summary.resolution)),
                match (mine, lammps) {
                    (Some(mine), Some(lammps)) if lammps > 0.0 => Cell::Float(mine / lammps),
                    _ => Cell::Missing,
                },
            ]);
        }
    }
    table
}

/// The profile reference of the shipped scene `name` (the deck's series: the same channel,
/// lid speed or body force, and viscosity).
fn scene_reference(name: &str) -> Option<Box<dyn ProfileReference + Send + Sync>> {
    let file = crate::shipped_scenes::scene(name)?;
    let mut scene: crate::scene::scene_file::SceneFile = toml::from_str(file.text).ok()?;
    scene.resolve_defaults();
    crate::scene::observation::reference(scene.output.profile?.reference.as_ref()?)
}
