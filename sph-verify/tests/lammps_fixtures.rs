//! Scores real LAMMPS SPH output (kept in `tests/fixtures/lammps/` with the deck that wrote
//! it, so a clean clone can run it) against the Morris, Fox & Zhu 1997 series, and checks the
//! errors against facts measured independently of this crate: the fixture README and an
//! error table computed from the same files by a separate script.

use sph_verify::ProfileReference;
use sph_verify::analytic::{CouetteStartup, PoiseuilleStartup};
use sph_verify::convergence::{Classification, ConvergenceRow, ConvergenceStudy, Refinement};
use sph_verify::external::{ChunkBlock, read_lammps_chunk, score_profile};
use sph_verify::norms::ErrorNorms;
use sph_verify::table::{Cell, Table};

/// Time step of the N = 40 runs (fixture README): block n is at t = n · 9.375e-5 s.
const TIME_STEP: f64 = 9.375e-5;

/// The comparison times of that table as LAMMPS time steps: 0.0225, 0.045, 0.1125, 0.225,
/// 1.125 s.
const TIMESTEPS: [u64; 5] = [240, 480, 1200, 2400, 12000];

fn fixture(name: &str) -> Vec<ChunkBlock> {
    let path = format!(
        "{}/tests/fixtures/lammps/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|error| panic!("{path}: {error}"));
    read_lammps_chunk(&text).unwrap_or_else(|error| panic!("{path}: {error}"))
}

fn block(blocks: &[ChunkBlock], timestep: u64) -> &ChunkBlock {
    blocks
        .iter()
        .find(|block| block.timestep == timestep)
        .unwrap_or_else(|| panic!("no block at timestep {timestep}"))
}

/// (relative L2, max |error| / velocity scale) of the vx column at each comparison time.
fn scores(blocks: &[ChunkBlock], reference: &dyn ProfileReference, scale: f64) -> Vec<(f64, f64)> {
    TIMESTEPS
        .iter()
        .map(|&timestep| {
            let profile = block(blocks, timestep).profile(0);
            assert_eq!(profile.len(), 40, "40 fluid bins at timestep {timestep}");
            let norms: ErrorNorms = score_profile(&profile, reference, timestep as f64 * TIME_STEP)
                .expect("non-empty profile against a non-zero reference");
            (norms.relative_l2, norms.linf / scale)
        })
        .collect()
}

#[test]
fn fixtures_hold_the_stated_blocks() {
    for name in ["prof_pois_N40.dat", "prof_couette_N40.dat"] {
        let blocks = fixture(name);
        // Every 240 steps from 0 to 12000: 51 blocks of 40 bins of width dx = 2.5e-5 m.
        assert_eq!(blocks.len(), 51, "{name}");
        for (index, block) in blocks.iter().enumerate() {
            assert_eq!(block.timestep, 240 * index as u64);
            assert_eq!(block.coordinates.len(), 40);
            assert!((block.coordinates[0] - 1.25e-5).abs() < 1e-12);
            assert!((block.coordinates[39] - 9.875e-4).abs() < 1e-12);
            assert_eq!(block.counts.iter().sum::<f64>(), 800.0);
        }
        // The fluid starts at rest.
        assert!(blocks[0].values[0].iter().all(|&vx| vx == 0.0));
    }
}

/// The separate script's table, N = 40 rows: (rel. L2, max |err| / u_ref) at
/// t = 0.0225, 0.045, 0.1125, 0.225 and 1.125 s, computed there by a separate script.
const NOTES_POISEUILLE: [(f64, f64); 5] = [
    (0.048, 0.018),
    (0.046, 0.026),
    (0.051, 0.041),
    (0.062, 0.053),
    (0.077, 0.060),
];
const NOTES_COUETTE: [(f64, f64); 5] = [
    (0.073, 0.055),
    (0.051, 0.039),
    (0.031, 0.025),
    (0.020, 0.018),
    (0.014, 0.014),
];

/// The notes print three decimals; allow that rounding and a little more.
const NOTES_TOLERANCE: f64 = 0.001;

/// u_ref = F L²/(8ν) = V = 2.5e-5 m/s for both cases (that table).
const VELOCITY_SCALE: f64 = 2.5e-5;

fn poiseuille_scores() -> Vec<(f64, f64)> {
    scores(
        &fixture("prof_pois_N40.dat"),
        &PoiseuilleStartup::morris_1997(),
        VELOCITY_SCALE,
    )
}

fn couette_scores() -> Vec<(f64, f64)> {
    scores(
        &fixture("prof_couette_N40.dat"),
        &CouetteStartup::morris_1997(),
        VELOCITY_SCALE,
    )
}

fn assert_matches_notes(case: &str, measured: &[(f64, f64)], notes: &[(f64, f64)]) {
    for ((&timestep, &(l2, max)), &(notes_l2, notes_max)) in
        TIMESTEPS.iter().zip(measured).zip(notes)
    {
        let time = timestep as f64 * TIME_STEP;
        assert!(
            (l2 - notes_l2).abs() <= NOTES_TOLERANCE,
            "{case} t={time}: rel L2 {l2} vs notes {notes_l2}"
        );
        assert!(
            (max - notes_max).abs() <= NOTES_TOLERANCE,
            "{case} t={time}: max error {max} vs notes {notes_max}"
        );
    }
}

#[test]
fn poiseuille_errors_reproduce_the_notes_table() {
    assert_matches_notes("Poiseuille", &poiseuille_scores(), &NOTES_POISEUILLE);
}

#[test]
fn couette_errors_reproduce_the_notes_table() {
    assert_matches_notes("Couette", &couette_scores(), &NOTES_COUETTE);
}

#[test]
fn couette_error_falls_from_seven_to_one_and_a_half_percent() {
    // README: "the Couette error falls from 7 % at 0.0225 s to 1.4 % at steady state".
    let scores = couette_scores();
    let (early, steady) = (scores[0].0, scores[4].0);
    assert!(
        (0.06..=0.085).contains(&early),
        "rel L2 at 0.0225 s: {early}"
    );
    assert!(
        (0.012..=0.016).contains(&steady),
        "rel L2 at 1.125 s: {steady}"
    );
    for pair in scores.windows(2) {
        assert!(
            pair[1].0 < pair[0].0,
            "the Couette error falls with time: {scores:?}"
        );
    }
}

#[test]
fn steady_poiseuille_runs_five_percent_fast_at_the_centre() {
    // README: "the steady Poiseuille profile is about 5.5 % faster than the analytic
    // parabola at the centre"; notes: steady rel. L2 0.077.
    let blocks = fixture("prof_pois_N40.dat");
    let steady = block(&blocks, 12000);
    let flow = PoiseuilleStartup::morris_1997();
    // N = 40 has no bin at y = L/2: average the two bins either side of it.
    let centre = [19, 20];
    let measured: f64 = centre.iter().map(|&bin| steady.values[0][bin]).sum::<f64>() / 2.0;
    let analytic: f64 = centre
        .iter()
        .map(|&bin| flow.steady(steady.coordinates[bin]))
        .sum::<f64>()
        / 2.0;
    let ratio = measured / analytic;
    assert!((1.04..=1.07).contains(&ratio), "centre speed ratio {ratio}");
    let steady_l2 = poiseuille_scores()[4].0;
    assert!(
        (0.07..=0.085).contains(&steady_l2),
        "steady rel L2 {steady_l2}"
    );
    // Slip at the fixed wall particles: the fluid is fast at every bin, not just the centre.
    for (&y, &vx) in steady.coordinates.iter().zip(&steady.values[0]) {
        assert!(
            vx > flow.steady(y),
            "bin y={y}: {vx} not above {}",
            flow.steady(y)
        );
    }
}

/// A steady channel solution whose walls sit `offset` outside the nominal walls at 0 and L.
struct WidenedChannel<F: Fn(f64, f64) -> f64> {
    offset: f64,
    solution: F,
}

impl<F: Fn(f64, f64) -> f64> ProfileReference for WidenedChannel<F> {
    fn value(&self, coordinate: f64, _time: f64) -> f64 {
        (self.solution)(coordinate + self.offset, self.offset)
    }
}

#[test]
fn moving_the_walls_out_by_the_fitted_offset_removes_the_error() {
    // notes §3: best-fit wall offsets d = 0.56 dx (Poiseuille) and 0.59 dx (Couette) leave
    // rel. L2 of only 0.002 and 0.0001 at steady state.
    let (width, dx) = (1e-3, 2.5e-5);
    let poiseuille = WidenedChannel {
        offset: 0.56 * dx,
        solution: |y: f64, d: f64| {
            let flow = PoiseuilleStartup {
                width: width + 2.0 * d,
                ..PoiseuilleStartup::morris_1997()
            };
            flow.steady(y)
        },
    };
    let couette = WidenedChannel {
        offset: 0.59 * dx,
        solution: |y: f64, d: f64| {
            let flow = CouetteStartup {
                width: width + 2.0 * d,
                ..CouetteStartup::morris_1997()
            };
            flow.steady(y)
        },
    };
    let steady_time = 12000.0 * TIME_STEP;
    let pois_blocks = fixture("prof_pois_N40.dat");
    let pois = score_profile(
        &block(&pois_blocks, 12000).profile(0),
        &poiseuille,
        steady_time,
    )
    .expect("valid");
    let couette_blocks = fixture("prof_couette_N40.dat");
    let cou = score_profile(
        &block(&couette_blocks, 12000).profile(0),
        &couette,
        steady_time,
    )
    .expect("valid");
    assert!(
        pois.relative_l2 < 0.004,
        "Poiseuille with offset walls: {}",
        pois.relative_l2
    );
    assert!(
        cou.relative_l2 < 0.001,
        "Couette with offset walls: {}",
        cou.relative_l2
    );
}

#[test]
fn steady_poiseuille_error_is_first_order_with_the_notes_resolutions() {
    // Our N = 40 score between the notes' N = 20 (0.161) and N = 80 (0.036) steady errors:
    // the notes call the convergence first order.
    let measured = poiseuille_scores()[4].0;
    let study = ConvergenceStudy {
        refinement: Refinement::FixedRatio,
        rows: [(20, 0.161), (40, measured), (80, 0.036)]
            .into_iter()
            .map(|(resolution, error)| ConvergenceRow {
                resolution,
                spacing: 1e-3 / resolution as f64,
                error,
            })
            .collect(),
    };
    let analysis = study.analyse().expect("three rows");
    assert!(
        (0.9..=1.2).contains(&analysis.least_squares_order),
        "order {}",
        analysis.least_squares_order
    );
    assert_eq!(analysis.classification, Classification::Monotone);
}

#[test]
fn fixture_scores_render_as_a_table() {
    let mut table = Table::new(
        "LAMMPS SPH N = 40 against Morris, Fox & Zhu 1997 (rel. L2 / max |err| / u_ref)",
        &[
            "t [s]",
            "Poiseuille rel. L2",
            "Poiseuille max",
            "Couette rel. L2",
            "Couette max",
        ],
    );
    for ((&timestep, pois), cou) in TIMESTEPS
        .iter()
        .zip(poiseuille_scores())
        .zip(couette_scores())
    {
        table.push_row(vec![
            Cell::Float(timestep as f64 * TIME_STEP),
            Cell::Float(pois.0),
            Cell::Float(pois.1),
            Cell::Float(cou.0),
            Cell::Float(cou.1),
        ]);
    }
    insta::assert_snapshot!(table.to_markdown());
}
