//! The scene files that ship in `scenes/`, embedded in the binary: `sph run <name>` (or
//! `scenes/<name>.toml`) runs one from any folder (a file on disk at that path comes first);
//! the data files their references name travel with them.

/// One embedded file: its path under `scenes/` and its text.
#[derive(Debug, Clone, Copy)]
pub struct ShippedFile {
    /// Path relative to `scenes/`.
    pub path: &'static str,
    /// The file's text.
    pub text: &'static str,
}

macro_rules! shipped {
    ($($path:literal),* $(,)?) => {
        &[$(ShippedFile { path: $path, text: include_str!(concat!("../scenes/", $path)) }),*]
    };
}

/// The scene files.
pub const SCENES: &[ShippedFile] = shipped![
    "couette.toml",
    "poiseuille.toml",
    "lammps-poiseuille-80.toml",
    "tank-drainage.toml",
    "lid-driven-cavity.toml",
    "still-water.toml",
    "taylor-green.toml",
    "dam-break.toml",
    "heat-conduction.toml",
    "couette-3d.toml",
    "poiseuille-3d.toml",
    "sod-shock-tube.toml",
    "long-poiseuille.toml",
    "long-poiseuille-transport-velocity.toml",
];

/// The data files the scenes' references read.
pub const DATA: &[ShippedFile] = shipped![
    "data/ghia-1982-re100-u-vertical-centreline.csv",
    "data/dam-break-surge-front.csv",
    "data/martin-moyce-1952-table2.csv",
    "data/martin-moyce-1952-table6.csv",
];

/// The name a shipped scene is run by: its file name without `.toml`.
pub fn name(file: &ShippedFile) -> &'static str {
    file.path.trim_end_matches(".toml")
}

/// The shipped scene `target` names: `scenes/<file>` (its path in the repository), or its
/// name. (A file on disk at the same path comes first: the caller's check.)
pub fn scene(target: &str) -> Option<&'static ShippedFile> {
    if let Some(path) = target.strip_prefix("scenes/") {
        return SCENES.iter().find(|file| file.path == path);
    }
    SCENES.iter().find(|file| name(file) == target)
}

/// A shipped data file by its path relative to `scenes/`.
pub fn data(path: &str) -> Option<&'static ShippedFile> {
    let path = path.trim_start_matches("./");
    DATA.iter().find(|file| file.path == path)
}

/// The one-line `description` of a shipped scene (empty when it has none).
pub fn description(file: &ShippedFile) -> String {
    toml::from_str::<toml::Table>(file.text)
        .ok()
        .and_then(|table| table.get("description")?.as_str().map(str::to_string))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn files_under(folder: &str, extension: &str) -> Vec<String> {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
        let mut names: Vec<String> = std::fs::read_dir(root.join(folder))
            .expect("scenes folder")
            .filter_map(|entry| {
                let name = entry.ok()?.file_name().into_string().ok()?;
                name.ends_with(extension).then(|| {
                    if folder.is_empty() {
                        name
                    } else {
                        format!("{folder}/{name}")
                    }
                })
            })
            .collect();
        names.sort();
        names
    }

    #[test]
    fn every_scene_file_and_data_file_in_scenes_is_embedded() {
        let mut scenes: Vec<String> = SCENES.iter().map(|f| f.path.to_string()).collect();
        scenes.sort();
        assert_eq!(scenes, files_under("", ".toml"));
        let mut data: Vec<String> = DATA.iter().map(|f| f.path.to_string()).collect();
        data.sort();
        assert_eq!(data, files_under("data", ".csv"));
    }

    #[test]
    fn a_shipped_scene_runs_by_its_name_or_its_path_in_the_repository() {
        assert!(scene("long-poiseuille").is_some());
        assert_eq!(scene("couette").map(|file| file.path), Some("couette.toml"));
        assert_eq!(
            scene("lid-driven-cavity").map(|file| file.path),
            Some("lid-driven-cavity.toml")
        );
        assert!(scene("no-such-scene").is_none());
        assert_eq!(
            scene("scenes/couette.toml").map(|file| file.path),
            Some("couette.toml")
        );
    }
}
