//! A world file, as RON and as JSON: parses and checks, or fails with an error. A world
//! that loads becomes a world model (pieces, levels) without panicking.
#![no_main]
use libfuzzer_sys::fuzz_target;
use world_model::world::{Format, parse_world};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for format in [Format::Ron, Format::Json] {
        if let Ok(w) = parse_world(text, format, std::path::Path::new("fuzz")) {
            let _ = jah_domain::WorldModel::new(w);
        }
    }
});
