//! A scene's time series (`timeseries.csv`): asking for it changes no result (no step is
//! shortened for a row), its rows fall at the first step on or after each multiple of the
//! interval plus the start and the end, and it follows the physics of the run (a Couette
//! start-up gains kinetic energy from rest at every row and keeps its fluid).

use std::path::Path;
use std::process::Command;

fn run(out: &Path, extra: &[&str]) {
    let output = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "run",
            "scenes/couette.toml",
            "--resolution",
            "10",
            "--quiet",
        ])
        .args(extra)
        .arg("--out")
        .arg(out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("sph runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn a_time_series_samples_the_run_without_changing_it() {
    let folder = tempfile::tempdir().expect("temp dir");
    let (plain, sampled) = (folder.path().join("plain"), folder.path().join("sampled"));
    run(&plain, &[]);
    run(&sampled, &["--set", "output.series={ every = 0.1 }"]);
    let read = |folder: &Path, name: &str| std::fs::read_to_string(folder.join(name)).expect(name);
    assert!(read(&plain, "profiles.csv") == read(&sampled, "profiles.csv"));
    assert!(!plain.join("timeseries.csv").exists());
    let text = read(&sampled, "timeseries.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(
        header,
        [
            "time",
            "step",
            "dt",
            "dt_limit",
            "kinetic_energy",
            "max_speed",
            "momentum_x",
            "momentum_y",
            "max_density_deviation",
            "fluid_particles",
            "removed_particles"
        ]
    );
    let rows: Vec<Vec<String>> = lines
        .map(|line| line.split(',').map(str::to_string).collect())
        .collect();
    let number = |row: &Vec<String>, k: usize| row[k].parse::<f64>().expect("number");
    // t = 0, one row per multiple of 0.1 s up to 1.1 s, and the end at 1.125 s.
    assert_eq!(rows.len(), 13);
    assert_eq!(number(&rows[0], 0), 0.0);
    assert_eq!(number(rows.last().expect("rows"), 0), 1.125);
    for (k, row) in rows.iter().enumerate().skip(1).take(11) {
        let (time, dt) = (number(row, 0), number(row, 2));
        let multiple = 0.1 * k as f64;
        assert!(
            time >= multiple * (1.0 - 1e-12) && time < multiple + dt,
            "row {k}: t = {time}, dt = {dt}"
        );
    }
    for pair in rows.windows(2) {
        assert!(
            number(&pair[1], 4) > number(&pair[0], 4),
            "kinetic energy fell"
        );
        assert!(
            number(&pair[1], 1) > number(&pair[0], 1),
            "steps not increasing"
        );
    }
    assert!(
        rows.iter()
            .all(|row| row[9] == rows[0][9] && row[10] == "0")
    );
    // The Couette lid drives the fluid: its largest speed grows towards the lid's, never past.
    for pair in rows.windows(2).skip(1) {
        assert!(
            number(&pair[1], 5) >= number(&pair[0], 5),
            "largest speed fell"
        );
    }
    let fastest = number(rows.last().expect("rows"), 5);
    assert!(
        fastest > 0.0 && fastest <= 2.5e-5 * (1.0 + 1e-6),
        "{fastest}"
    );
}
