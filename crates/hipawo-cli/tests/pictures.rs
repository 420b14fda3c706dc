//! `hipawo render` at each level and `hipawo view`: the pictures parsed back as XML, the
//! page's data as JSON, checked against the world and the plan. (The page in a real
//! browser: `tests/browser/test_view.py`.)

mod common;

use common::{hipawo, repo, stdout as ok};
use serde_json::Value;

/// A file of this test binary's own in the temporary folder.
fn temp(name: &str) -> String {
    std::env::temp_dir()
        .join(format!("hipawo-pictures-{}-{name}", std::process::id()))
        .to_string_lossy()
        .into_owned()
}

/// The shipped Figure 6 world and its plan for `Reported(cup)`, as files.
fn figure6() -> (String, String) {
    let world = repo("domains/worlds/figure6.ron");
    let plan = temp("figure6-plan.json");
    let text = ok(&[
        "plan",
        "--world",
        &world,
        "--goal",
        "Reported(cup)",
        "--format",
        "json",
    ]);
    std::fs::write(&plan, text).unwrap();
    (world, plan)
}

#[test]
fn each_level_is_drawn_with_the_route_on_top_its_marks_and_a_legend() {
    let (world, plan) = figure6();
    for (level, named) in [("rooms", "lab"), ("spaces", "s2"), ("nodes", "n5")] {
        let out = temp(&format!("figure6-{level}.svg"));
        ok(&[
            "render", "--world", &world, "--plan", &plan, "--level", level, "--out", &out,
        ]);
        let text = std::fs::read_to_string(&out).unwrap();
        let doc = roxmltree::Document::parse(&text).expect("well-formed SVG");
        let order: Vec<roxmltree::Node> = doc.descendants().filter(|n| n.is_element()).collect();
        let position = |pred: &dyn Fn(&roxmltree::Node) -> bool| order.iter().position(pred);
        let route = position(&|n| n.attribute("class") == Some("plan")).expect("the route");
        // Everything of the level comes before the route: it is drawn on top.
        let last_node = order.iter().rposition(|n| {
            n.has_tag_name("circle") && n.parent().is_some_and(|p| p.has_tag_name("svg"))
        });
        assert!(
            last_node.is_none_or(|i| i < route),
            "{level}: a node drawn over the route"
        );
        let texts: String = doc
            .descendants()
            .filter(|n| n.is_text())
            .filter_map(|n| n.text())
            .collect();
        for shown in [
            named,
            "RecgObject(cup)",
            "Speak(cup)",
            "cup",
            "route",
            "door",
            "start",
        ] {
            assert!(
                texts.contains(shown),
                "{level}: `{shown}` not in the picture"
            );
        }
        assert!(position(&|n| n.attribute("class") == Some("legend")).is_some());
        assert!(position(&|n| n.attribute("class") == Some("end")).is_some());
    }
}

#[test]
fn names_are_written_only_where_they_fit_and_kept_as_tooltips() {
    // A building of 1,600 nodes about 1 m apart drawn 1000 pixels across: little room
    // for names.
    use world_model::synthetic::{Family, family_building};
    let world = temp("large.json");
    let generated = family_building(Family::Lattice, 1_600, 3);
    world_model::world::save_world(&generated, std::path::Path::new(&world)).unwrap();
    let nodes = generated.nodes.len();
    let svg = temp("large.svg");
    ok(&["render", "--world", &world, "--out", &svg]);
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let labels = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("labels"))
        .expect("the labels");
    let written = labels.children().filter(|n| n.has_tag_name("text")).count();
    let titles = doc
        .descendants()
        .filter(|n| n.has_tag_name("title"))
        .count();
    assert!(titles >= nodes, "{titles} tooltips for {nodes} nodes");
    assert!(
        written < nodes / 2,
        "{written} names written for {nodes} nodes"
    );
    // The names written do not overlap: each box as the picture estimates it.
    let boxes: Vec<[f64; 4]> = labels
        .children()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| {
            let (x, y): (f64, f64) = (
                n.attribute("x").unwrap().parse().unwrap(),
                n.attribute("y").unwrap().parse().unwrap(),
            );
            let size: f64 = n.attribute("font-size").unwrap().parse().unwrap();
            let len = n.text().unwrap_or("").chars().count() as f64;
            [x, y - size, x + 0.6 * size * len, y + 0.25 * size]
        })
        .collect();
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            let overlap =
                a[0] + 0.2 < b[2] && b[0] + 0.2 < a[2] && a[1] + 0.2 < b[3] && b[1] + 0.2 < a[3];
            assert!(!overlap, "labels overlap: {a:?} {b:?}");
        }
    }
}

/// The data of a `hipawo view` page.
fn page_data(page: &str) -> Value {
    let start = page
        .find(r#"<script type="application/json" id="data">"#)
        .unwrap();
    let rest = &page[start..];
    let body = &rest[rest.find('>').unwrap() + 1..rest.find("</script>").unwrap()];
    serde_json::from_str(body).expect("the page's data is JSON")
}

#[test]
fn the_view_is_one_page_with_the_world_and_each_steps_primitives() {
    let (world, plan) = figure6();
    let out = temp("figure6.html");
    ok(&["view", "--world", &world, "--plan", &plan, "--out", &out]);
    let page = std::fs::read_to_string(&out).unwrap();
    // Nothing from elsewhere: no external script, style, image or link.
    for outside in ["src=\"http", "href=\"http", "<link", "url(http", "import "] {
        assert!(!page.contains(outside), "the page refers to `{outside}`");
    }
    let data = page_data(&page);
    assert_eq!(data["nodes"]["name"].as_array().unwrap().len(), 9);
    assert_eq!(data["edges"].as_array().unwrap().len(), 2 * 11);
    let p = &data["plan"];
    let primitives = p["primitives"].as_array().unwrap();
    assert_eq!(primitives.len(), p["at"].as_array().unwrap().len());
    // The tree's root covers every primitive; GotoSpace(s2, s3) the first two moves.
    let tree = &p["tree"];
    assert_eq!(
        (tree["first"].as_u64(), tree["end"].as_u64()),
        (Some(0), Some(primitives.len() as u64))
    );
    fn find<'a>(t: &'a Value, action: &str) -> Option<&'a Value> {
        if t["action"] == action {
            return Some(t);
        }
        t["children"]
            .as_array()?
            .iter()
            .find_map(|c| find(c, action))
    }
    let step = find(tree, "GotoSpace(s2, s3)").expect("the step");
    let (first, end) = (
        step["first"].as_u64().unwrap() as usize,
        step["end"].as_u64().unwrap() as usize,
    );
    let moves: Vec<&str> = primitives[first..end]
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(moves, ["Goto(n5, 150)", "Goto(n7, 150)"]);
    // Steps decomposed into nothing are kept, with no primitives.
    let empty = find(tree, "TravelRooms(lab)").expect("an empty step");
    assert_eq!(empty["first"], empty["end"]);
}

#[test]
fn the_view_of_awkward_names_and_a_plan_the_world_lacks() {
    let world = temp("awkward.ron");
    std::fs::write(
        &world,
        r#"(rooms: ["r&1"], spaces: [(name: "s</script>", room: "r&1")],
  nodes: [(name: "n\"1", space: "s</script>", x: 0.0, y: 0.0), (name: "n2", space: "s</script>", x: 1.0, y: 0.0)],
  edges: [("n\"1", "n2")], objects: [(name: "b<k&", node: "n2")], robot: (node: "n\"1", heading: 0.0))"#,
    )
    .unwrap();
    let out = temp("awkward.html");
    ok(&["view", "--world", &world, "--out", &out]);
    let page = std::fs::read_to_string(&out).unwrap();
    let data = page_data(&page);
    assert_eq!(data["spaces"][0], "s</script>");
    assert_eq!(data["objects"][0]["name"], "b<k&");
    // A plan that goes where the world has no node: an error naming the plan file.
    let plan = temp("awkward-plan.json");
    std::fs::write(
        &plan,
        r#"{"primitives": [{"action": "Goto", "args": ["n9", 100]}]}"#,
    )
    .unwrap();
    let out2 = temp("awkward-2.html");
    let run = hipawo(&["view", "--world", &world, "--plan", &plan, "--out", &out2]);
    assert_eq!(run.status.code(), Some(2));
    let message = String::from_utf8_lossy(&run.stderr);
    assert!(
        message.contains(&plan) && message.contains("n9"),
        "{message}"
    );
    assert!(!std::path::Path::new(&out2).exists(), "nothing written");
}
