//! Plans for the executors robots run: a BehaviorTree.CPP v4 tree whose moves are nav2's
//! `NavigateToPose` and `Spin` ([`behavior_tree`]), the runs of moves as nav2 pose lists
//! ([`nav2_poses`]), and the plan tree for Graphviz ([`dot`]).
//!
//! Each reads a plan file and the world it was made for: a move's goal is its node's
//! position in the world's (map) frame, facing the way the robot arrives; a turn is the
//! angle it turns. Durations are estimated from a speed and a turn rate
//! ([`Pace`]).

pub mod behavior_tree;
pub mod dot;
pub mod nav2_poses;

use crate::plan_file::{Action, ArgFile, PlanFile, TreeFile};
use jah_domain::Roles;
use world_model::world::CheckedWorld;

/// How fast the robot drives and turns, for the estimated durations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pace {
    /// Metres per second.
    pub speed: f64,
    /// Degrees per second.
    pub turn_rate: f64,
}

impl Default for Pace {
    fn default() -> Self {
        Pace {
            speed: 0.5,
            turn_rate: 90.0,
        }
    }
}

/// What one primitive does to the robot's pose.
#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    /// A move to a node: its name, position (metres, map frame) and the heading the
    /// robot arrives with (radians, REP 103), and the metres driven.
    Goto {
        /// The node.
        node: String,
        /// x, metres.
        x: f64,
        /// y, metres.
        y: f64,
        /// The heading on arrival, radians.
        yaw: f64,
        /// The length driven.
        metres: f64,
    },
    /// A turn on the spot by `radians` (counter-clockwise positive).
    Turn {
        /// The angle.
        radians: f64,
    },
    /// Another primitive of the domain: it does not move the robot.
    Other,
}

/// A primitive with its motion and estimated duration.
#[derive(Clone, Debug, PartialEq)]
pub struct Step<'p> {
    /// The primitive as the plan has it.
    pub action: &'p Action,
    /// Its text, `Goto(n5, 150)`.
    pub text: String,
    /// What it does to the pose.
    pub motion: Motion,
    /// Estimated seconds (0 for a primitive that does not move).
    pub seconds: f64,
}

/// The plan's primitives with their motions, from where it starts in `world`. A move to
/// a node the world lacks is an error naming it.
pub fn steps<'p>(
    plan: &'p PlanFile,
    world: &CheckedWorld,
    roles: &Roles,
    pace: Pace,
) -> Result<Vec<Step<'p>>, String> {
    let w = world.world();
    let start = plan
        .from
        .as_ref()
        .map_or(w.robot.node.as_str(), |f| f.node.as_str());
    let mut at = world
        .node(start)
        .ok_or_else(|| format!("the plan starts at `{start}`, not a node of the world"))?;
    let mut out = Vec::with_capacity(plan.primitives.len());
    for a in &plan.primitives {
        let text = action_text(a);
        let target = || match a.args.first() {
            Some(ArgFile::Name(n)) => world
                .node(n)
                .ok_or_else(|| format!("`{text}`: `{n}` is not a node of the world")),
            _ => Err(format!("`{text}`: its first argument is not a node")),
        };
        let (motion, seconds) = if a.action == roles.goto {
            let to = target()?;
            let (p, q) = (&w.nodes[at], &w.nodes[to]);
            let metres = (q.x - p.x).hypot(q.y - p.y);
            at = to;
            let motion = Motion::Goto {
                node: q.name.clone(),
                x: q.x,
                y: q.y,
                yaw: (q.y - p.y).atan2(q.x - p.x),
                metres,
            };
            (motion, metres / pace.speed)
        } else if a.action == roles.turn {
            target()?;
            let degrees = match (a.args.get(1), a.args.get(2)) {
                (Some(ArgFile::Name(lr)), Some(ArgFile::Int(r))) => {
                    if lr == "right" {
                        -(*r as f64)
                    } else {
                        *r as f64
                    }
                }
                _ => {
                    return Err(format!(
                        "`{text}`: not a turn `Turn(node, left|right, degrees)`"
                    ));
                }
            };
            let motion = Motion::Turn {
                radians: degrees.to_radians(),
            };
            (motion, degrees.abs() / pace.turn_rate)
        } else {
            (Motion::Other, 0.0)
        };
        out.push(Step {
            action: a,
            text,
            motion,
            seconds,
        });
    }
    Ok(out)
}

/// The quaternion of a rotation by `yaw` radians about the vertical: its `z` and `w`
/// (`x` and `y` are 0).
pub fn yaw_quaternion(yaw: f64) -> (f64, f64) {
    ((yaw / 2.0).sin(), (yaw / 2.0).cos())
}

/// A primitive as the plan tree writes it, a term: `Goto(n5, 150)`, `Goto('n&2', 100)`.
pub fn action_text(a: &Action) -> String {
    if let Some(t) = a.term() {
        return t.to_string();
    }
    let args: Vec<String> = a.args.iter().map(arg_text).collect();
    format!("{}({})", a.action, args.join(", "))
}

fn arg_text(a: &ArgFile) -> String {
    match a {
        ArgFile::Int(i) => i.to_string(),
        ArgFile::Number(x) => x.to_string(),
        ArgFile::Name(n) => n.clone(),
    }
}

/// The plan tree with each primitive leaf given its number in the plan: a node of the tree
/// with the primitives under it, in order. Sub-trees without primitives (a decomposition
/// into nothing) are left out.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanNode<'t> {
    /// A step and what it became.
    Step {
        /// The step as the tree has it.
        action: &'t str,
        /// Its level.
        level: usize,
        /// Its parts, in execution order.
        children: Vec<PlanNode<'t>>,
    },
    /// Primitive number `.0` of the plan.
    Primitive(usize),
}

/// The plan tree of `plan` over its primitives (`steps`, in order); without a tree, the
/// primitives in one sequence under the goal.
pub fn plan_tree<'t>(plan: &'t PlanFile, steps: &[Step<'_>]) -> PlanNode<'t> {
    match &plan.tree {
        Some(t) => {
            let mut next = 0;
            node_of(t, steps, &mut next).unwrap_or(PlanNode::Step {
                action: &t.action,
                level: t.level,
                children: Vec::new(),
            })
        }
        None => PlanNode::Step {
            action: &plan.goal,
            level: 0,
            children: (0..steps.len()).map(PlanNode::Primitive).collect(),
        },
    }
}

fn node_of<'t>(t: &'t TreeFile, steps: &[Step<'_>], next: &mut usize) -> Option<PlanNode<'t>> {
    if t.children.is_empty() {
        // A leaf is the next primitive, or a step decomposed into nothing.
        if steps.get(*next).is_some_and(|s| s.text == t.action) {
            *next += 1;
            return Some(PlanNode::Primitive(*next - 1));
        }
        return None;
    }
    let children: Vec<PlanNode<'t>> = t
        .children
        .iter()
        .filter_map(|c| node_of(c, steps, next))
        .collect();
    (!children.is_empty()).then_some(PlanNode::Step {
        action: &t.action,
        level: t.level,
        children,
    })
}
