//! A change set, and an events file (a list of change sets, each after some primitives),
//! as RON and as JSON: parses, and applies to the Figure 6 world (or fails with an error
//! naming the change), without panicking; a changed world becomes a world model.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::Path;
use std::sync::OnceLock;
use world_model::changes::parse_changes;
use world_model::world::{CheckedWorld, Format, parse_world};

fn world() -> &'static CheckedWorld {
    static W: OnceLock<CheckedWorld> = OnceLock::new();
    W.get_or_init(|| {
        parse_world(
            include_str!("../../domains/worlds/figure6.ron"),
            Format::Ron,
            Path::new("figure6.ron"),
        )
        .expect("shipped world")
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for format in [Format::Ron, Format::Json] {
        if let Ok(c) = parse_changes(text, format, Path::new("fuzz")) {
            if let Ok(w) = c.apply_to(world(), text, Path::new("fuzz")) {
                let _ = jah_domain::WorldModel::new(w);
            }
        }
        if let Ok(events) = hipawo_refine::plan_file::parse_events(text, format, Path::new("fuzz"))
        {
            let mut w = world().clone();
            for e in events {
                match e.changes.apply_to(&w, text, Path::new("fuzz")) {
                    Ok(changed) => w = changed,
                    Err(_) => break,
                }
            }
        }
    }
});
