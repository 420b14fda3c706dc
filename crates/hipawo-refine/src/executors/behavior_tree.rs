//! A plan as a BehaviorTree.CPP v4 XML file (`hipawo plan --format bt-xml`).
//!
//! The plan tree becomes nested `Sequence`s named for their steps. A move is nav2's
//! `NavigateToPose` with its goal as the string nav2's tree nodes read for a
//! `PoseStamped` (`stamp;frame;x;y;z;qx;qy;qz;qw`: the node's position in the map frame,
//! facing the way the robot arrives); a turn is nav2's `Spin` by its angle in radians
//! (counter-clockwise positive); every other primitive is an action of its own name, its
//! arguments as ports `arg1`, `arg2`, …. `TreeNodesModel` declares every action and its
//! ports, so that an editor such as Groot2 loads the file. Before each node, a comment
//! gives its estimated duration (`<!-- estimated 4.2 s -->`, from `--speed` and
//! `--turn-rate`; a sequence's is the sum of its parts'): BehaviorTree.CPP refuses a port
//! its node does not declare, and nav2's nodes declare none for it.

use super::{Motion, PlanNode, Step};
use quick_xml::Writer;
use quick_xml::events::{BytesEnd, BytesStart, BytesText, Event};
use std::collections::BTreeMap;

/// The frame the poses are in.
pub const FRAME: &str = "map";

/// The behaviour tree's ID.
pub const TREE_ID: &str = "Plan";

/// The XML of `tree` (over `steps`).
pub fn behavior_tree_xml(tree: &PlanNode<'_>, steps: &[Step<'_>]) -> String {
    let mut w = Xml(Writer::new_with_indent(Vec::new(), b' ', 2));
    w.start(
        "root",
        &[("BTCPP_format", "4"), ("main_tree_to_execute", TREE_ID)],
    );
    w.start("BehaviorTree", &[("ID", TREE_ID)]);
    write_node(&mut w, tree, steps);
    w.end("BehaviorTree");
    // Each action once, with its ports.
    let mut model: BTreeMap<String, Vec<(String, &str)>> = BTreeMap::new();
    for s in steps {
        let (id, ports) = leaf(s);
        model.entry(id).or_insert_with(|| {
            ports
                .iter()
                .map(|(name, _, ty)| (name.clone(), *ty))
                .collect()
        });
    }
    w.start("TreeNodesModel", &[]);
    for (id, ports) in &model {
        w.start("Action", &[("ID", id)]);
        for (name, ty) in ports {
            w.empty("input_port", &[("name", name), ("type", ty)]);
        }
        w.end("Action");
    }
    w.end("TreeNodesModel");
    w.end("root");
    let mut text = String::from_utf8(w.0.into_inner()).expect("the writer writes UTF-8");
    text.push('\n');
    text
}

/// The estimated seconds of `node`: its primitives' in all.
fn seconds(node: &PlanNode<'_>, steps: &[Step<'_>]) -> f64 {
    match node {
        PlanNode::Step { children, .. } => children.iter().map(|c| seconds(c, steps)).sum(),
        PlanNode::Primitive(i) => steps[*i].seconds,
    }
}

fn write_node(w: &mut Xml, node: &PlanNode<'_>, steps: &[Step<'_>]) {
    w.event(Event::Comment(BytesText::new(&format!(
        " estimated {:.1} s ",
        seconds(node, steps)
    ))));
    match node {
        PlanNode::Step {
            action, children, ..
        } => {
            w.start("Sequence", &[("name", action)]);
            for c in children {
                write_node(w, c, steps);
            }
            w.end("Sequence");
        }
        PlanNode::Primitive(i) => {
            let s = &steps[*i];
            let (id, ports) = leaf(s);
            let mut attrs: Vec<(&str, &str)> = vec![("name", &s.text)];
            attrs.extend(ports.iter().map(|(n, v, _)| (n.as_str(), v.as_str())));
            w.empty(&id, &attrs);
        }
    }
}

/// A primitive's tree node: its ID, and its ports (name, value, type).
fn leaf(s: &Step<'_>) -> (String, Vec<(String, String, &'static str)>) {
    match &s.motion {
        Motion::Goto { x, y, yaw, .. } => {
            let (qz, qw) = super::yaw_quaternion(*yaw);
            let goal = format!("0;{FRAME};{x:.3};{y:.3};0.0;0.0;0.0;{qz:.6};{qw:.6}");
            (
                "NavigateToPose".into(),
                vec![("goal".into(), goal, "geometry_msgs::msg::PoseStamped")],
            )
        }
        Motion::Turn { radians } => (
            "Spin".into(),
            vec![("spin_dist".into(), format!("{radians:.6}"), "double")],
        ),
        Motion::Other => (
            s.action.action.clone(),
            s.action
                .args
                .iter()
                .enumerate()
                .map(|(i, a)| (format!("arg{}", i + 1), super::arg_text(a), "std::string"))
                .collect(),
        ),
    }
}

/// An XML writer into memory (whose writes cannot fail).
struct Xml(Writer<Vec<u8>>);

impl Xml {
    fn start(&mut self, name: &str, attrs: &[(&str, &str)]) {
        self.event(Event::Start(element(name, attrs)));
    }

    fn empty(&mut self, name: &str, attrs: &[(&str, &str)]) {
        self.event(Event::Empty(element(name, attrs)));
    }

    fn end(&mut self, name: &str) {
        self.event(Event::End(BytesEnd::new(name)));
    }

    fn event(&mut self, e: Event<'_>) {
        self.0
            .write_event(e)
            .expect("writing XML into memory does not fail");
    }
}

fn element<'a>(name: &'a str, attrs: &[(&str, &str)]) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    for a in attrs {
        e.push_attribute(*a);
    }
    e
}
