//! The paper's Poiseuille findings, measured: the slip of the steady profile at the walls
//! (where the least-squares parabola through the particles reaches zero, in Δx), the
//! layering of the particles' number density next to the walls, and the flow rate against
//! the analytic one — for the Adami walls, and for fixed wall particles as LAMMPS has them,
//! against LAMMPS's own output on the same deck (`sph-verify/tests/fixtures/lammps/`).

mod common;

use common::{ChannelRun, channel_run, run_scene};
use sph_verify::external::read_lammps_chunk;
use sph_verify::wall_slip::{Parabola, slip_lengths};

const CASE: &str = "poiseuille";
const WIDTH: f64 = 1e-3;

/// LAMMPS's profile blocks on its Poiseuille deck at 40 bins.
fn lammps_blocks() -> Vec<sph_verify::external::ChunkBlock> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/sph-verify/tests/fixtures/lammps/prof_pois_N40.dat"
    );
    read_lammps_chunk(&std::fs::read_to_string(path).expect("fixture")).expect("fixture parses")
}

/// The wall analysis `name` at the run's last sample (t = 1.125 L²/ν, steady to 1e-5).
fn measure(run: &ChannelRun, name: &str) -> f64 {
    run.profiles
        .iter()
        .rev()
        .find(|row| row.observable == name)
        .unwrap_or_else(|| panic!("no {name} row"))
        .value
}

#[test]
fn adami_walls_slip_by_less_than_five_hundredths_of_a_spacing_at_forty() {
    // Measured 0.012 Δx at each wall (0.020 at 20 across).
    let run = channel_run(CASE, "adami", 40, 2);
    for wall in ["lower", "upper"] {
        let slip = measure(&run, &format!("slip_length_{wall}_over_spacing"));
        eprintln!("adami N = 40, {wall} wall: slip {slip:.4} Δx");
        assert!(slip.abs() <= 0.05, "{wall}: {slip:.4} Δx");
    }
}

#[test]
fn the_flow_rate_is_within_the_velocity_gates_bound() {
    // The velocity gates: 0.5 % at 40 across, 1 % at 20. Measured +0.14 % and +0.64 %.
    for (resolution, bound) in [(40, 0.005), (20, 0.01)] {
        let run = channel_run(CASE, "adami", resolution, 2);
        let ratio = measure(&run, "flow_rate_over_reference");
        eprintln!("adami N = {resolution}: flow rate {ratio:.5} of the analytic one");
        assert!((ratio - 1.0).abs() <= bound, "N = {resolution}: {ratio:.5}");
    }
}

#[test]
fn fixed_wall_particles_slip_as_lammps_itself_does_on_its_deck() {
    // LAMMPS's last profile block (t = 1.125 s) at 40 bins, fitted the same way.
    let blocks = lammps_blocks();
    let last = blocks.last().expect("blocks").profile(0);
    let (y, u): (Vec<f64>, Vec<f64>) = last.into_iter().unzip();
    let fit = Parabola::fit(&y, &u).expect("fit");
    let (theirs_lower, theirs_upper) =
        slip_lengths(&fit, 0.0, WIDTH, WIDTH / 40.0).expect("crossings");
    let run = channel_run(CASE, "lammps", 40, 2);
    let ours_lower = measure(&run, "slip_length_lower_over_spacing");
    let ours_upper = measure(&run, "slip_length_upper_over_spacing");
    eprintln!(
        "fixed walls, N = 40: slip {ours_lower:.5} / {ours_upper:.5} Δx; LAMMPS \
         {theirs_lower:.5} / {theirs_upper:.5} Δx"
    );
    // Both slip by 0.59 Δx (the profiles agree to 1 % of u_max at every block): the fixed
    // particles hold the fluid about half a spacing past the wall plane.
    for (ours, theirs) in [(ours_lower, theirs_lower), (ours_upper, theirs_upper)] {
        assert!(ours > 0.3, "ours {ours:.4} Δx");
        assert!(
            (ours - theirs).abs() <= 0.01,
            "ours {ours:.4}, LAMMPS {theirs:.4}"
        );
    }
    // The slip carries the flow rate off the analytic one: +8.5 % at 40 across.
    let ratio = measure(&run, "flow_rate_over_reference");
    assert!(ratio > 1.05, "flow rate {ratio:.4}");
}

#[test]
fn the_particles_do_not_layer_at_the_walls_here_nor_in_lammps_on_its_deck() {
    // The paper shows number-density layering near its walls; on this deck neither code
    // has any: LAMMPS's own bins hold 20 particles each at every output block, and ours
    // keep their rows (the flow is laminar at Re = 0.025, the lattice does not deform).
    let blocks = lammps_blocks();
    for block in &blocks {
        assert!(block.counts.iter().all(|&count| count == 20.0), "{block:?}");
    }
    for scheme in ["adami", "lammps"] {
        let run = channel_run(CASE, scheme, 40, 2);
        for wall in ["lower", "upper"] {
            let layering = measure(&run, &format!("layering_{wall}"));
            let density = measure(&run, &format!("density_layering_{wall}"));
            eprintln!("{scheme} {wall}: number {layering:.2e}, SPH density {density:.2e}");
            assert!(layering < 1e-12, "{scheme} {wall}: {layering:.3e}");
            assert!(density < 1e-3, "{scheme} {wall}: {density:.3e}");
        }
    }
}

#[test]
fn the_slip_does_not_change_with_a_twenty_times_stronger_driving_force() {
    // Stokes flow is linear in the force (Re = 0.5 at 4e-3 m/s²): the slip length, a
    // property of the wall treatment, stays put. 20 across, each wall treatment.
    for scheme in ["adami", "lammps"] {
        let base = channel_run(CASE, scheme, 20, 2);
        let folder = tempfile::tempdir().expect("temp dir");
        let out = folder.path().join("run");
        let output = run_scene(
            CASE,
            &out,
            &[
                "--scheme",
                scheme,
                "--resolution",
                "20",
                "--set",
                "physics.body_force=[4e-3, 0.0]",
            ],
        );
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        let summary = common::read_summary(&out);
        let strong = common::scalar(&summary, "slip_length_lower_over_spacing").expect("slip");
        let weak = measure(&base, "slip_length_lower_over_spacing");
        eprintln!("{scheme} N = 20: slip {weak:.4} Δx at 2e-4 m/s², {strong:.4} at 4e-3");
        assert!(
            (strong - weak).abs() <= 0.01,
            "{scheme}: {weak:.4} → {strong:.4}"
        );
    }
}
