//! Every command the README shows works as written: each `sh` block's `sph` command (written
//! `sph …`, `target/release/sph …` or `cargo run --release -- …`) parses with the tool's own
//! parser, and the ones that can run small do — `list` as is, `run` stopped just after its
//! first steps (`--stop-after`), `study` as its `--plan` (every run checked, none made) —
//! with every output folder moved into a temporary one. The scene excerpt the README quotes
//! is the shipped scene's own.

use std::path::Path;
use std::process::Command;

/// The README's text.
fn readme() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("README.md")
}

/// The lines of every fenced block of `language` in `text`.
fn fenced_blocks(text: &str, language: &str) -> Vec<Vec<String>> {
    let mut blocks = Vec::new();
    let mut current: Option<Vec<String>> = None;
    for line in text.lines() {
        match current.as_mut() {
            None if line.trim_start() == format!("```{language}") => current = Some(Vec::new()),
            Some(_) if line.trim_start().starts_with("```") => {
                blocks.extend(current.take());
            }
            Some(lines) => lines.push(line.to_string()),
            None => {}
        }
    }
    blocks
}

/// A README command line: the `sph` arguments it runs, or `None` for a cargo command that
/// builds or tests (checked by name only).
fn sph_arguments(line: &str) -> Option<Vec<String>> {
    let command = line.split(" #").next().unwrap_or("").trim();
    let words: Vec<String> = command.split_whitespace().map(str::to_string).collect();
    let words: Vec<&str> = words.iter().map(String::as_str).collect();
    let arguments: &[&str] = match words.as_slice() {
        ["cargo", "run", "--release", "--", rest @ ..] => rest,
        ["target/release/sph", rest @ ..] | ["sph", rest @ ..] => rest,
        ["cargo", "build" | "test", "--release"] => return None,
        _ => panic!("the README shows a command this test does not know: `{line}`"),
    };
    Some(arguments.iter().map(|word| word.to_string()).collect())
}

/// Every `sph` command of the README's `sh` blocks, as argument lists.
fn readme_commands() -> Vec<Vec<String>> {
    fenced_blocks(&readme(), "sh")
        .into_iter()
        .flatten()
        .filter(|line| !line.trim().is_empty() && !line.trim_start().starts_with('#'))
        .filter_map(|line| sph_arguments(&line))
        .collect()
}

/// `arguments` with `--out` (added, or its value replaced) pointing into `folder`.
fn with_out(arguments: &[String], folder: &Path) -> Vec<String> {
    let mut moved: Vec<String> = Vec::new();
    let mut words = arguments.iter();
    while let Some(word) = words.next() {
        if word == "--out" {
            words.next();
        } else {
            moved.push(word.clone());
        }
    }
    moved.push("--out".to_string());
    moved.push(folder.join("out").display().to_string());
    moved
}

#[test]
fn the_readme_shows_commands_of_every_kind_it_documents() {
    let commands = readme_commands();
    for subcommand in ["list", "run", "study", "report"] {
        assert!(
            commands.iter().any(|words| words[0] == subcommand),
            "no `sph {subcommand}` in the README's command blocks"
        );
    }
}

#[test]
fn every_readme_command_parses_with_the_tools_own_parser() {
    for words in readme_commands() {
        let arguments: Vec<&str> = words.iter().map(String::as_str).collect();
        if let Err(error) = sph_harness::parse_arguments(&arguments) {
            panic!("`sph {}` does not parse:\n{error}", words.join(" "));
        }
    }
}

#[test]
fn every_readme_list_run_and_study_command_runs_on_small_settings() {
    for words in readme_commands() {
        let folder = tempfile::tempdir().expect("temp dir");
        let (arguments, expected) = match words[0].as_str() {
            "list" => (words.clone(), 0),
            "run" => {
                let mut arguments = with_out(&words, folder.path());
                arguments.extend(["--stop-after", "1e-6", "--quiet"].map(String::from));
                // A planned stop after the first steps: the scene read, built and stepping.
                (arguments, 130)
            }
            "study" => {
                let mut arguments = with_out(&words, folder.path());
                arguments.push("--plan".to_string());
                (arguments, 0)
            }
            _ => continue,
        };
        let output = Command::new(env!("CARGO_BIN_EXE_sph"))
            .args(&arguments)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("sph runs");
        assert_eq!(
            output.status.code(),
            Some(expected),
            "`sph {}` (as `sph {}`): {}",
            words.join(" "),
            arguments.join(" "),
            String::from_utf8_lossy(&output.stderr)
        );
    }
}

/// Whether every key `part` gives is in `whole` with the same value (tables compared key by
/// key: an excerpt may leave keys out, never change one).
fn is_excerpt_of(part: &toml::Value, whole: &toml::Value) -> bool {
    match (part, whole) {
        (toml::Value::Table(part), toml::Value::Table(whole)) => part.iter().all(|(key, value)| {
            whole
                .get(key)
                .is_some_and(|scene_value| is_excerpt_of(value, scene_value))
        }),
        _ => part == whole,
    }
}

#[test]
fn the_scene_excerpt_in_the_readme_is_taken_from_the_lid_driven_cavity_scene() {
    let blocks = fenced_blocks(&readme(), "toml");
    assert_eq!(blocks.len(), 1, "one scene excerpt");
    let excerpt: toml::Value = toml::from_str(&blocks[0].join("\n")).expect("the excerpt parses");
    let scene_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/lid-driven-cavity.toml");
    let scene: toml::Value =
        toml::from_str(&std::fs::read_to_string(scene_path).expect("scene")).expect("scene parses");
    assert!(
        excerpt["output"]["profile"]
            .as_table()
            .is_some_and(|table| table.len() >= 5),
        "the excerpt is the scene's [output.profile]"
    );
    assert!(
        is_excerpt_of(&excerpt, &scene),
        "the README's [output.profile] differs from scenes/lid-driven-cavity.toml's:\n{excerpt}"
    );
}
