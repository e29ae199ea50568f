//! `sph score` on real LAMMPS output: the errors of the fixture profiles against the series
//! match a table computed from the same files by a separate script (N = 40).

use std::process::Command;

fn score(arguments: &[&str]) -> (i32, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_sph"))
        .arg("score")
        .args(arguments)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("sph runs");
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stdout).into_owned()
            + &String::from_utf8_lossy(&output.stderr),
    )
}

/// The relative L2 (third column) of the row at `time` in the printed table.
fn relative_l2(table: &str, time: &str) -> f64 {
    let row = table
        .lines()
        .find(|line| line.starts_with(&format!("| {time} |")))
        .unwrap_or_else(|| panic!("no row for t = {time} in\n{table}"));
    row.split('|')
        .nth(3)
        .expect("column")
        .trim()
        .parse()
        .expect("number")
}

#[test]
fn lammps_fixture_profiles_score_as_the_notes_measured() {
    let (code, table) = score(&[
        "poiseuille",
        "--profile",
        "sph-verify/tests/fixtures/lammps/prof_pois_N40.dat",
        "--format",
        "lammps-chunk",
    ]);
    assert_eq!(code, 0, "{table}");
    // Notes §3, N = 40 Poiseuille: 0.048 at 0.0225 s, 0.077 at 1.125 s.
    assert!(
        (relative_l2(&table, "0.0225") - 0.048).abs() <= 0.001,
        "{table}"
    );
    assert!(
        (relative_l2(&table, "1.12") - 0.077).abs() <= 0.001,
        "{table}"
    );
    let (code, table) = score(&[
        "couette",
        "--profile",
        "sph-verify/tests/fixtures/lammps/prof_couette_N40.dat",
        "--time",
        "1.125",
    ]);
    assert_eq!(code, 0, "{table}");
    assert_eq!(
        table.matches("| 1.12 |").count(),
        1,
        "only the requested block: {table}"
    );
    assert!(
        (relative_l2(&table, "1.12") - 0.014).abs() <= 0.001,
        "{table}"
    );
}

#[test]
fn a_csv_profile_is_scored_at_its_time() {
    let folder = tempfile::tempdir().expect("temp dir");
    let path = folder.path().join("steady.csv");
    // The steady Couette profile u = V y / L, exact: zero error at a late time.
    let mut text = String::from("y,u\n");
    for k in 0..10 {
        let y = (k as f64 + 0.5) * 1e-4;
        text.push_str(&format!("{y},{}\n", 2.5e-5 * y / 1e-3));
    }
    std::fs::write(&path, text).expect("write");
    let (code, table) = score(&[
        "couette",
        "--profile",
        path.to_str().expect("utf-8"),
        "--format",
        "csv",
        "--time",
        "100",
    ]);
    assert_eq!(code, 0, "{table}");
    assert!(relative_l2(&table, "100") < 1e-6, "{table}");
    let (code, message) = score(&[
        "couette",
        "--profile",
        path.to_str().expect("utf-8"),
        "--format",
        "csv",
    ]);
    assert_eq!(code, 2);
    assert!(message.contains("--time"), "{message}");
}
