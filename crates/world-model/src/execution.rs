//! What the motion primitives mean on a world (docs/file-formats.md): what `hipawo validate`
//! checks of `Turn` and `Goto` by their geometry. The other primitives of a plan are the
//! domain's, checked by its own theory.
//!
//! The robot starts at `robot.node` with `robot.heading` (or where a plan says it starts).
//! - `Turn(N, LR, R)`: `LR` is `left` or `right`, `R` whole degrees in 0..=180; left adds R
//!   to the heading, right subtracts it; afterwards the heading points from the current
//!   node to N within 1°. Headings add up from the start heading and the whole-degree
//!   turns, never from ideal bearings.
//! - `Goto(N, D)`: N adjacent to the current node, the heading pointing to N within 1°, `D`
//!   the distance in whole centimetres (±1). The robot is then at N.

use crate::world::CheckedWorld;
use std::fmt;

/// One primitive of a plan, as in the plan JSON: an action name and its arguments.
#[derive(Clone, Debug, PartialEq)]
pub struct Primitive {
    /// The action's name, such as `Turn` or `Goto`.
    pub action: String,
    /// The arguments: names as strings, numbers as numbers.
    pub args: Vec<Arg>,
}

/// An argument of a primitive.
#[derive(Clone, Debug, PartialEq)]
pub enum Arg {
    /// A name.
    Name(String),
    /// A number.
    Number(f64),
}

impl fmt::Display for Primitive {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}(", self.action)?;
        for (i, a) in self.args.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            match a {
                Arg::Name(n) => f.write_str(n)?,
                Arg::Number(x) => write!(f, "{x}")?,
            }
        }
        f.write_str(")")
    }
}

/// Where the robot is and which way it faces.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Pose {
    /// Node index.
    pub node: usize,
    /// Heading, degrees (REP 103), as the turns so far make it.
    pub heading: f64,
}

impl Pose {
    /// The robot's start in `world`.
    pub fn start(world: &CheckedWorld) -> Pose {
        Pose {
            node: world.robot_node as usize,
            heading: world.elements().robot.heading,
        }
    }
}

/// The names of the two motion primitives (a domain may call them otherwise).
#[derive(Copy, Clone, Debug)]
pub struct MotionNames<'a> {
    /// `Turn(N, LR, R)`.
    pub turn: &'a str,
    /// `Goto(N, D)`.
    pub goto: &'a str,
}

impl Default for MotionNames<'_> {
    fn default() -> Self {
        MotionNames {
            turn: "Turn",
            goto: "Goto",
        }
    }
}

/// `a − b` as an angle in (−180, 180], degrees.
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    if d > 180.0 { d - 360.0 } else { d }
}

/// The pose after motion primitive `p` from `pose`, and the metres driven; `Ok(None)` if
/// `p` is not a motion primitive; `Err` (what is wrong) if it cannot be executed.
pub fn step(
    world: &CheckedWorld,
    pose: Pose,
    p: &Primitive,
    names: MotionNames<'_>,
) -> Result<Option<(Pose, f64)>, String> {
    let w = world.elements();
    let name = |i: usize| match p.args.get(i) {
        Some(Arg::Name(n)) => Ok(n.as_str()),
        _ => Err(format!("`{p}`: argument {} must be a name", i + 1)),
    };
    let number = |i: usize| match p.args.get(i) {
        Some(Arg::Number(x)) => Ok(*x),
        _ => Err(format!("`{p}`: argument {} must be a number", i + 1)),
    };
    let node_named = |n: &str| {
        world
            .node(n)
            .ok_or_else(|| format!("`{p}`: `{n}` is not a node of the world"))
    };
    let bearing_to = |to: usize| {
        let (a, b) = (&w.nodes[pose.node], &w.nodes[to]);
        (b.y - a.y).atan2(b.x - a.x).to_degrees()
    };
    let arity = |n: usize| {
        if p.args.len() == n {
            Ok(())
        } else {
            Err(format!("`{p}` takes {n} argument(s)"))
        }
    };
    if p.action == names.turn {
        arity(3)?;
        let target = node_named(name(0)?)?;
        let r = number(2)?;
        if r.fract() != 0.0 || !(0.0..=180.0).contains(&r) {
            return Err(format!("`{p}`: the turn must be whole degrees in 0..=180"));
        }
        let heading = match name(1)? {
            "left" => pose.heading + r,
            "right" => pose.heading - r,
            other => return Err(format!("`{p}`: `{other}` is not left or right")),
        };
        if target == pose.node {
            return Err(format!(
                "`{p}`: the robot is at {} already",
                w.nodes[target].name
            ));
        }
        let off = angle_diff(heading, bearing_to(target));
        if off.abs() > 1.0 {
            return Err(format!(
                "`{p}`: afterwards the heading is {:.1}°, {:.1}° off the bearing to {}",
                heading.rem_euclid(360.0),
                off.abs(),
                w.nodes[target].name
            ));
        }
        Ok(Some((
            Pose {
                node: pose.node,
                heading,
            },
            0.0,
        )))
    } else if p.action == names.goto {
        arity(2)?;
        let target = node_named(name(0)?)?;
        let d = number(1)?;
        if !world.adjacency[pose.node].contains(&target) {
            return Err(format!(
                "`{p}`: {} is not adjacent to {}",
                w.nodes[target].name, w.nodes[pose.node].name
            ));
        }
        let off = angle_diff(pose.heading, bearing_to(target));
        if off.abs() > 1.0 {
            return Err(format!(
                "`{p}`: the heading is {:.1}° off the bearing to {}: turn first",
                off.abs(),
                w.nodes[target].name
            ));
        }
        let (a, b) = (&w.nodes[pose.node], &w.nodes[target]);
        let metres = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
        let cm = metres * 100.0;
        if d.fract() != 0.0 || (d - cm).abs() > 1.0 + 1e-9 {
            return Err(format!(
                "`{p}`: the distance is {cm:.1} cm, not {d} (whole centimetres, ±1)"
            ));
        }
        Ok(Some((
            Pose {
                node: target,
                heading: pose.heading,
            },
            metres,
        )))
    } else {
        Ok(None)
    }
}
