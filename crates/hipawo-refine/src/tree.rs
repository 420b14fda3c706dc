//! The hierarchical plan: each step with what it became one level down, down to the L0
//! primitives, which are its leaves in execution order.

use aec_planner::Plan;
use rustc_hash::FxHashMap;
use std::fmt::Write as _;

use ec_logic::Term;

/// A node of the hierarchical plan.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeNode {
    /// The action.
    pub action: Term,
    /// The level of the theory it belongs to (a step refined from level k is shown at k).
    pub level: usize,
    /// Its sub-actions, in execution order; empty for an L0 primitive.
    pub children: Vec<TreeNode>,
    /// For a step refined one level down, the number of the sub-problem (the AEC call,
    /// counted from 0 in the order they were posed) that refined it.
    pub subproblem: Option<u32>,
    /// Whether it is an L0 primitive: a leaf, one of the plan's primitives.
    pub primitive: bool,
}

impl TreeNode {
    /// A node with no refinement of its own.
    pub fn new(action: Term, level: usize, children: Vec<TreeNode>) -> TreeNode {
        TreeNode {
            action,
            level,
            children,
            subproblem: None,
            primitive: false,
        }
    }

    /// An L0 primitive.
    pub fn primitive(action: Term) -> TreeNode {
        TreeNode {
            primitive: true,
            ..TreeNode::new(action, 0, Vec::new())
        }
    }

    /// The tree, indented two spaces per level, one action per line, with its level, in
    /// execution order.
    pub fn text(&self) -> String {
        let mut out = String::new();
        self.write(0, &mut out);
        out
    }

    fn write(&self, depth: usize, out: &mut String) {
        let _ = writeln!(
            out,
            "{:w$}{}  [L{}]",
            "",
            self.action,
            self.level,
            w = depth * 2
        );
        for c in &self.children {
            c.write(depth + 1, out);
        }
    }

    /// The primitives under this node (itself, if it is one), in execution order.
    pub fn leaves(&self) -> Vec<&Term> {
        let mut out = Vec::new();
        self.collect_leaves(&mut out);
        out
    }

    fn collect_leaves<'t>(&'t self, out: &mut Vec<&'t Term>) {
        if self.primitive {
            out.push(&self.action);
        }
        for c in &self.children {
            c.collect_leaves(out);
        }
    }

    /// The node reached from this one by child indices `path`.
    pub fn at(&self, path: &[usize]) -> &TreeNode {
        path.iter().fold(self, |n, &i| &n.children[i])
    }

    /// [`TreeNode::at`], to change it.
    pub fn at_mut(&mut self, path: &[usize]) -> &mut TreeNode {
        path.iter().fold(self, |n, &i| &mut n.children[i])
    }

    /// The highest sub-problem number in the tree.
    pub fn last_subproblem(&self) -> Option<u32> {
        self.children
            .iter()
            .filter_map(TreeNode::last_subproblem)
            .chain(self.subproblem)
            .max()
    }

    /// The number of primitives under this node (itself, if it is one).
    pub fn primitive_count(&self) -> usize {
        if self.primitive {
            return 1;
        }
        self.children.iter().map(TreeNode::primitive_count).sum()
    }
}

/// The tree of a plan at `level`, its primitive events' nodes given in `refined` (by
/// event): compound events above them as the decomposition made them, children in
/// execution order.
///
/// When no two compound events' sub-actions interleave, every compound event holds its
/// own sub-actions (a recursive decomposition shown flat: when a compound action's last
/// sub-action is the same action again, that sub-action's children take its place).
/// When they do interleave — a detour abduced in the middle of a compound action's
/// interval — a compound event is shown once per unbroken run of its sub-actions, so that
/// the leaves stay in execution order.
pub(crate) fn tree_of_plan(
    plan: &Plan,
    level: usize,
    mut refined: FxHashMap<usize, TreeNode>,
) -> Vec<TreeNode> {
    let kids = children_index(plan);
    let roots = plan.roots();
    let mut grouped = Vec::new();
    let mut leaves = Vec::new();
    for &r in &roots {
        collect_primitives(plan, &kids, r, &mut leaves);
    }
    if leaves == plan.order {
        for r in roots {
            grouped.push(grouped_tree(plan, &kids, r, level, &mut refined));
        }
        return grouped;
    }
    runs(plan, level, refined)
}

/// Each event's sub-events in execution order.
fn children_index(plan: &Plan) -> Vec<Vec<usize>> {
    let mut kids: Vec<Vec<usize>> = vec![Vec::new(); plan.events.len()];
    for (i, ev) in plan.events.iter().enumerate() {
        if let Some(p) = ev.parent {
            kids[p as usize].push(i);
        }
    }
    for k in &mut kids {
        k.sort_by_key(|&i| (plan.time_rank[plan.events[i].start.0 as usize], i));
    }
    kids
}

/// The primitive events under `e`, in the tree's order.
fn collect_primitives(plan: &Plan, kids: &[Vec<usize>], e: usize, out: &mut Vec<usize>) {
    if plan.events[e].kind == ec_logic::ActionKind::Primitive {
        out.push(e);
    }
    for &c in &kids[e] {
        collect_primitives(plan, kids, c, out);
    }
}

fn grouped_tree(
    plan: &Plan,
    kids: &[Vec<usize>],
    e: usize,
    level: usize,
    refined: &mut FxHashMap<usize, TreeNode>,
) -> TreeNode {
    if let Some(t) = refined.remove(&e) {
        return t;
    }
    let action = &plan.events[e].action;
    let mut children = Vec::new();
    // A last sub-action that is the same action again is walked into rather than
    // recursed into, its children appended in its place: a recursive decomposition of
    // many steps costs one pass, not one copy of the children per step.
    let mut at = e;
    while let Some((&last, rest)) = kids[at].split_last() {
        for &c in rest {
            children.push(grouped_tree(plan, kids, c, level, refined));
        }
        match refined.remove(&last) {
            Some(t) if t.action == *action && t.level == level && t.subproblem.is_none() => {
                children.extend(t.children);
            }
            Some(t) => children.push(t),
            None if plan.events[last].action == *action => {
                at = last;
                continue;
            }
            None => children.push(grouped_tree(plan, kids, last, level, refined)),
        }
        break;
    }
    TreeNode::new(action.clone(), level, children)
}

/// The tree built along the primitives in execution order: each primitive under the
/// chain of its compound ancestors, a chain reopened when it breaks.
fn runs(plan: &Plan, level: usize, mut refined: FxHashMap<usize, TreeNode>) -> Vec<TreeNode> {
    // The open chain: compound events from the root down, each with its children so far.
    let mut open: Vec<(usize, Vec<TreeNode>)> = Vec::new();
    let mut out = Vec::new();
    let close = |open: &mut Vec<(usize, Vec<TreeNode>)>, out: &mut Vec<TreeNode>| {
        let (e, children) = open.pop().expect("an open event");
        let node = TreeNode::new(plan.events[e].action.clone(), level, children);
        match open.last_mut() {
            Some(parent) => parent.1.push(node),
            None => out.push(node),
        }
    };
    for &p in &plan.order {
        let mut chain = Vec::new();
        let mut up = plan.events[p].parent;
        while let Some(a) = up {
            chain.push(a as usize);
            up = plan.events[a as usize].parent;
        }
        chain.reverse();
        let common = open
            .iter()
            .zip(&chain)
            .take_while(|(o, c)| o.0 == **c)
            .count();
        while open.len() > common {
            close(&mut open, &mut out);
        }
        for &a in &chain[common..] {
            open.push((a, Vec::new()));
        }
        let leaf = refined.remove(&p).unwrap_or_else(|| {
            let a = plan.events[p].action.clone();
            if level == 0 {
                TreeNode::primitive(a)
            } else {
                TreeNode::new(a, level, Vec::new())
            }
        });
        match open.last_mut() {
            Some(parent) => parent.1.push(leaf),
            None => out.push(leaf),
        }
    }
    while !open.is_empty() {
        close(&mut open, &mut out);
    }
    out
}
