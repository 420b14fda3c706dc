//! The domains and the default world shipped inside the binary, so that `hipawo plan`
//! works with no files: `--domain fetch-report` (or no `--domain`) and no `--world`.

use file_error::FileError;
use std::path::{Path, PathBuf};

/// The folder name shipped files appear under in messages.
pub const ROOT: &str = "<shipped>";

macro_rules! shipped {
    ($($path:literal),* $(,)?) => {
        &[$((concat!("<shipped>/", $path), include_str!(concat!("../../../domains/", $path)))),*]
    };
}

/// Every shipped file, by its path under [`ROOT`].
pub const FILES: &[(&str, &str)] = shipped![
    "navigation/hierarchy.ron",
    "navigation/rooms.ron",
    "navigation/spaces.ron",
    "navigation/nodes.ron",
    "fetch-report/hierarchy.ron",
    "fetch-report/rooms.ron",
    "fetch-report/spaces.ron",
    "fetch-report/nodes.ron",
    "deliver/hierarchy.ron",
    "deliver/rooms.ron",
    "deliver/spaces.ron",
    "deliver/nodes.ron",
    "fetch-report-floors/hierarchy.ron",
    "fetch-report-floors/floors.ron",
    "fetch-report-floors/rooms.ron",
    "tidy/hierarchy.ron",
    "tidy/rooms.ron",
    "tidy/spaces.ron",
    "tidy/nodes.ron",
    "inspect/hierarchy.ron",
    "inspect/rooms.ron",
    "inspect/spaces.ron",
    "inspect/nodes.ron",
    "doors/hierarchy.ron",
    "doors/rooms.ron",
    "doors/spaces.ron",
    "doors/nodes.ron",
    "worlds/figure4.ron",
    "worlds/figure6.ron",
];

/// The shipped domains' names.
pub const DOMAINS: &[&str] = &[
    "fetch-report",
    "navigation",
    "deliver",
    "fetch-report-floors",
    "tidy",
    "inspect",
    "doors",
];

/// The default domain and world.
pub const DEFAULT_DOMAIN: &str = "fetch-report";
/// The default world: the paper's Figure 6.
pub const DEFAULT_WORLD: &str = "<shipped>/worlds/figure6.ron";

/// The text of a shipped file.
pub fn read(path: &Path) -> Result<String, FileError> {
    FILES
        .iter()
        .find(|(p, _)| Path::new(p) == path)
        .map(|(_, t)| (*t).to_owned())
        .ok_or_else(|| FileError::whole(path, "no such shipped file"))
}

/// The manifest of shipped domain `name`, if there is one.
pub fn domain(name: &str) -> Option<PathBuf> {
    let p = format!("{ROOT}/{name}/hierarchy.ron");
    FILES.iter().any(|(f, _)| *f == p).then(|| PathBuf::from(p))
}
