//! A hierarchy manifest (`hierarchy.ron`) over the shipped theory files: loads, or fails
//! with an error (RON syntax, levels, missing files, the JAH check).
#![no_main]
use file_error::FileError;
use libfuzzer_sys::fuzz_target;
use std::path::{Path, PathBuf};

const FILES: &[(&str, &str)] = &[
    (
        "d/navigation/rooms.ron",
        include_str!("../../domains/navigation/rooms.ron"),
    ),
    (
        "d/navigation/spaces.ron",
        include_str!("../../domains/navigation/spaces.ron"),
    ),
    (
        "d/navigation/nodes.ron",
        include_str!("../../domains/navigation/nodes.ron"),
    ),
    (
        "d/fetch-report/rooms.ron",
        include_str!("../../domains/fetch-report/rooms.ron"),
    ),
    (
        "d/fetch-report/spaces.ron",
        include_str!("../../domains/fetch-report/spaces.ron"),
    ),
    (
        "d/fetch-report/nodes.ron",
        include_str!("../../domains/fetch-report/nodes.ron"),
    ),
];

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let manifest = PathBuf::from("d/fetch-report/hierarchy.ron");
    let read = |p: &Path| -> Result<String, FileError> {
        if p == manifest {
            return Ok(text.to_owned());
        }
        FILES
            .iter()
            .find(|(f, _)| Path::new(f) == p)
            .map(|(_, t)| (*t).to_owned())
            .ok_or_else(|| FileError::whole(p, "no such file"))
    };
    let _ = jah_domain::hierarchy::load_hierarchy_with(&manifest, &read);
});
