//! A plan JSON for `hipawo validate`: parses, and its primitives replay on the Figure 6
//! world (valid or not), without panicking.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;
use world_model::world::{CheckedWorld, Format, parse_world};

fn world() -> &'static CheckedWorld {
    static W: OnceLock<CheckedWorld> = OnceLock::new();
    W.get_or_init(|| {
        parse_world(include_str!("../../domains/worlds/figure6.ron"), Format::Ron, std::path::Path::new("figure6.ron"))
            .expect("shipped world")
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(plan) = world_model::execution::parse_plan(text, std::path::Path::new("fuzz.json")) {
        if let Ok(state) = world_model::execution::execute(world(), &plan.primitives) {
            if let Some(goal) = plan.goal {
                let _ = world_model::execution::goal_holds(world(), &state, &goal);
            }
        }
    }
});
