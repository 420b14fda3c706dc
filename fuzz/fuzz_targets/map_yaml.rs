//! A ROS map_server YAML file: parses and checks, or fails with an error.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = world_abstraction::occupancy::parse_map_yaml(text, std::path::Path::new("fuzz.yaml"));
});
