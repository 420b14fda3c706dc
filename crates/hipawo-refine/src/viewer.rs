//! The viewer: one self-contained HTML file that shows a world's levels (rooms, spaces,
//! nodes) over its map, and a plan's tree beside it — selecting a step highlights the
//! stretch of the route it refines into and the region it was planned in. Pan with the
//! mouse, zoom with the wheel; drawn on a canvas, so a world of 100,000 nodes stays
//! responsive. No network and no server: the page, its script and its data are one file
//! that opens from disk.
//!
//! The page keeps what it draws in `window.hipawoView` (layers shown, elements drawn, the
//! selected step and what it highlights), for tests and for scripts that drive it.

use crate::plan_file::{PlanFile, TreeFile};
use serde_json::{Value, json};
use world_model::world::CheckedWorld;

/// The page, with `/*DATA*/` where the data goes.
const PAGE: &str = include_str!("viewer/page.html");

/// A map drawn under the world: a PNG and where it lies, metres (lower left corner and
/// size), in the world's frame.
#[derive(Clone, Debug)]
pub struct MapImage {
    /// The PNG file's bytes.
    pub png: Vec<u8>,
    /// Lower left corner, metres.
    pub origin: (f64, f64),
    /// Width and height, metres.
    pub size: (f64, f64),
}

/// The viewer's page for `world`, with `plan` (its route from the plan's start, its tree
/// beside the picture) and `map` under it, if given. `goto` names the motion primitive
/// whose first argument is the node it goes to (`Goto` in the shipped domains). A plan
/// whose moves name nodes the world lacks is an error naming the primitive.
pub fn view_html(
    world: &CheckedWorld,
    plan: Option<&PlanFile>,
    map: Option<&MapImage>,
    goto: &str,
) -> Result<String, String> {
    let data = view_data(world, plan, map, goto)?;
    // The data sits in a script element, where `</script>` or `<!--` in a name would
    // end or change it: every `<` (only ever inside a JSON string) as its escape.
    let text = data.to_string().replace('<', "\\u003c");
    Ok(PAGE.replace("/*DATA*/", &text))
}

/// The data the page draws, as JSON.
fn view_data(
    world: &CheckedWorld,
    plan: Option<&PlanFile>,
    map: Option<&MapImage>,
    goto: &str,
) -> Result<Value, String> {
    let w = world.world();
    let edges: Vec<u32> = world
        .node_pairs()
        .flat_map(|(a, b)| [a as u32, b as u32])
        .collect();
    let entry = world.entry_nodes();
    let round = |v: f64| (v * 1000.0).round() / 1000.0;
    let map = map.map(|m| {
        use base64::Engine as _;
        json!({
            "png": base64::engine::general_purpose::STANDARD.encode(&m.png),
            "x0": m.origin.0, "y0": m.origin.1, "w": m.size.0, "h": m.size.1,
        })
    });
    let plan = plan.map(|p| plan_data(world, p, goto)).transpose()?;
    Ok(json!({
        "rooms": w.rooms,
        "spaces": w.spaces.iter().map(|s| &s.name).collect::<Vec<_>>(),
        "spaceRoom": world.space_room,
        "nodes": {
            "name": w.nodes.iter().map(|n| &n.name).collect::<Vec<_>>(),
            "x": w.nodes.iter().map(|n| round(n.x)).collect::<Vec<_>>(),
            "y": w.nodes.iter().map(|n| round(n.y)).collect::<Vec<_>>(),
            "space": world.node_space,
        },
        "edges": edges,
        "entry": entry,
        "objects": w.objects.iter().zip(&world.object_node)
            .map(|(o, &n)| json!({"name": o.name, "node": n})).collect::<Vec<_>>(),
        "robot": {"node": world.robot_node, "heading": w.robot.heading},
        "map": map,
        "plan": plan,
    }))
}

/// The plan as the page shows it: its primitives, the node the robot is at after each
/// (`at`, from the start `start`), and its tree with each step's range of primitives.
fn plan_data(world: &CheckedWorld, plan: &PlanFile, goto: &str) -> Result<Value, String> {
    let route = plan.route(world, goto)?;
    let (start, at) = (route[0], plan.positions(&route, goto));
    let texts: Vec<String> = plan
        .primitives
        .iter()
        .map(crate::executors::action_text)
        .collect();
    let mut next = 0;
    let tree = plan
        .tree
        .as_ref()
        .map(|t| step(t, &texts, &mut next))
        .unwrap_or(Value::Null);
    Ok(json!({
        "status": plan.status,
        "goal": plan.goal,
        "start": start,
        "primitives": texts,
        "at": at,
        "tree": tree,
    }))
}

/// A step of the tree with the primitives it refines into: `[first, end)`, its leaves
/// matched in order against the plan's primitives (`next`: the first not yet matched), as
/// [`crate::executors::plan_tree`] does, but keeping the steps decomposed into nothing.
fn step(t: &TreeFile, primitives: &[String], next: &mut usize) -> Value {
    let first = *next;
    let children: Vec<Value> = t
        .children
        .iter()
        .map(|c| step(c, primitives, next))
        .collect();
    if t.children.is_empty() && primitives.get(*next) == Some(&t.action) {
        *next += 1;
    }
    json!({
        "action": t.action,
        "level": t.level,
        "first": first,
        "end": *next,
        "children": children,
    })
}
