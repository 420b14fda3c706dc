//! A binary world file (`.hwb`): decodes and checks, or fails with an error. A world that
//! loads becomes a world model without panicking.
#![no_main]
use libfuzzer_sys::fuzz_target;
use world_model::world::decode_world;

fuzz_target!(|data: &[u8]| {
    if let Ok(w) = decode_world(data, std::path::Path::new("fuzz.hwb")) {
        let _ = jah_domain::WorldModel::new(w);
    }
});
