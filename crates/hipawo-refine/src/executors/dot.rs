//! The plan tree for Graphviz (`hipawo plan --format dot`): one box per step, labelled
//! with its action, level and (for the primitives) estimated seconds, edges from each
//! step to its parts in execution order.

use super::{PlanNode, Step};
use std::fmt::Write as _;

/// The DOT text of `tree` (over `steps`).
pub fn plan_dot(tree: &PlanNode<'_>, steps: &[Step<'_>]) -> String {
    let mut out = String::from(
        "digraph plan {\n  rankdir=TB;\n  node [shape=box, fontname=\"Helvetica\"];\n",
    );
    let mut next = 0;
    write(tree, steps, &mut next, &mut out);
    out += "}\n";
    out
}

/// Writes `node` as `n<k>` and its parts; returns k.
fn write(node: &PlanNode<'_>, steps: &[Step<'_>], next: &mut usize, out: &mut String) -> usize {
    let id = *next;
    *next += 1;
    match node {
        PlanNode::Step {
            action,
            level,
            children,
        } => {
            let _ = writeln!(
                out,
                "  n{id} [label={}];",
                quoted(&format!("{action}  [L{level}]"))
            );
            for c in children {
                let child = write(c, steps, next, out);
                let _ = writeln!(out, "  n{id} -> n{child};");
            }
        }
        PlanNode::Primitive(i) => {
            let s = &steps[*i];
            let label = format!("{}. {}  ({:.1} s)", i + 1, s.text, s.seconds);
            let _ = writeln!(out, "  n{id} [label={}, style=rounded];", quoted(&label));
        }
    }
    id
}

/// A DOT string: double quotes and backslashes escaped.
fn quoted(s: &str) -> String {
    let mut q = String::with_capacity(s.len() + 2);
    q.push('"');
    for c in s.chars() {
        match c {
            '"' => q.push_str("\\\""),
            '\\' => q.push_str("\\\\"),
            '\n' => q.push_str("\\n"),
            c => q.push(c),
        }
    }
    q.push('"');
    q
}
