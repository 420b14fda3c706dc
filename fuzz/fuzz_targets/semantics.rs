//! A semantics file (regions, objects, the robot's start): parses or fails with an error.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = world_abstraction::semantics::parse_semantics(text, std::path::Path::new("fuzz.ron"));
});
