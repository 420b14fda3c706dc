//! Executing the L0 primitives on a world model, as `docs/contract.md` §4 defines them: what
//! `hipawo validate` checks.
//!
//! The robot starts at `robot.node` with `robot.heading`.
//! - `Turn(N, LR, R)`: `LR` is `left` or `right`, `R` whole degrees in 0..=180; left adds R
//!   to the heading, right subtracts it; afterwards the heading points from the current
//!   node to N within 1°. Headings add up from the start heading and the whole-degree
//!   turns, never from ideal bearings.
//! - `Goto(N, D)`: N adjacent to the current node, the heading pointing to N within 1°, `D`
//!   the distance in whole centimetres (±1). The robot is then at N.
//! - `RecgObject(O)`: the robot is at O's node; O is found.
//! - `Speak(O)`: O was found and the robot is back at its start node; `Reported(O)` holds.
//!
//! Added by this project (the deliver domain): `Grasp(O)`: the robot is at O's node and
//! holds nothing; it now holds O. `Release(O)`: the robot holds O; O is put down at the
//! robot's node, and `Delivered(O, N)` holds for that node N.

use crate::world::CheckedWorld;
use std::collections::BTreeSet;
use std::fmt;

/// One primitive of a plan, as in the plan JSON: an action name and its arguments.
#[derive(Clone, Debug, PartialEq)]
pub struct Primitive {
    /// `Turn`, `Goto`, `RecgObject` or `Speak`.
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

/// Why a plan does not execute.
#[derive(Clone, Debug, PartialEq)]
pub struct ExecutionError {
    /// Index of the offending primitive (the plan's length for the goal).
    pub step: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ExecutionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "primitive {}: {}", self.step, self.message)
    }
}

/// The robot's state after a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Executed {
    /// Node index where the robot ends.
    pub node: usize,
    /// Heading at the end, degrees.
    pub heading: f64,
    /// Objects found.
    pub found: BTreeSet<String>,
    /// Objects reported.
    pub reported: BTreeSet<String>,
    /// Distance driven, metres.
    pub distance: f64,
    /// Objects the robot holds.
    pub holding: BTreeSet<String>,
    /// Objects released, with the node where each was put down (last release).
    pub released: std::collections::BTreeMap<String, usize>,
}

/// `a − b` as an angle in (−180, 180], degrees.
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    if d > 180.0 { d - 360.0 } else { d }
}

/// Runs `plan` on `world`.
pub fn execute(world: &CheckedWorld, plan: &[Primitive]) -> Result<Executed, ExecutionError> {
    let w = world.world();
    let start = world.node(&w.robot.node).expect("checked world");
    let mut st = Executed {
        node: start,
        heading: w.robot.heading,
        found: BTreeSet::new(),
        reported: BTreeSet::new(),
        distance: 0.0,
        holding: BTreeSet::new(),
        released: Default::default(),
    };
    for (step, p) in plan.iter().enumerate() {
        let fail = |message: String| ExecutionError { step, message };
        let name = |i: usize| match p.args.get(i) {
            Some(Arg::Name(n)) => Ok(n.clone()),
            _ => Err(fail(format!("`{p}`: argument {} must be a name", i + 1))),
        };
        let number = |i: usize| match p.args.get(i) {
            Some(Arg::Number(x)) => Ok(*x),
            _ => Err(fail(format!("`{p}`: argument {} must be a number", i + 1))),
        };
        let node_named = |n: &str| {
            world
                .node(n)
                .ok_or_else(|| fail(format!("`{p}`: `{n}` is not a node of the world")))
        };
        let bearing_to = |to: usize| {
            let (a, b) = (&w.nodes[st.node], &w.nodes[to]);
            (b.y - a.y).atan2(b.x - a.x).to_degrees()
        };
        let arity = |n: usize| {
            if p.args.len() == n {
                Ok(())
            } else {
                Err(fail(format!("`{p}` takes {n} argument(s)")))
            }
        };
        match p.action.as_str() {
            "Turn" => {
                arity(3)?;
                let target = node_named(&name(0)?)?;
                let lr = name(1)?;
                let r = number(2)?;
                if r.fract() != 0.0 || !(0.0..=180.0).contains(&r) {
                    return Err(fail(format!(
                        "`{p}`: the turn must be whole degrees in 0..=180"
                    )));
                }
                st.heading = match lr.as_str() {
                    "left" => st.heading + r,
                    "right" => st.heading - r,
                    other => return Err(fail(format!("`{p}`: `{other}` is not left or right"))),
                };
                if target == st.node {
                    return Err(fail(format!(
                        "`{p}`: the robot is at {} already",
                        w.nodes[target].name
                    )));
                }
                let off = angle_diff(st.heading, bearing_to(target));
                if off.abs() > 1.0 {
                    return Err(fail(format!(
                        "`{p}`: afterwards the heading is {:.1}°, {:.1}° off the bearing to {}",
                        st.heading.rem_euclid(360.0),
                        off.abs(),
                        w.nodes[target].name
                    )));
                }
            }
            "Goto" => {
                arity(2)?;
                let target = node_named(&name(0)?)?;
                let d = number(1)?;
                if !world.adjacency[st.node].contains(&target) {
                    return Err(fail(format!(
                        "`{p}`: {} is not adjacent to {}",
                        w.nodes[target].name, w.nodes[st.node].name
                    )));
                }
                let off = angle_diff(st.heading, bearing_to(target));
                if off.abs() > 1.0 {
                    return Err(fail(format!(
                        "`{p}`: the heading is {:.1}° off the bearing to {}: turn first",
                        off.abs(),
                        w.nodes[target].name
                    )));
                }
                let (a, b) = (&w.nodes[st.node], &w.nodes[target]);
                let metres = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
                let cm = metres * 100.0;
                if d.fract() != 0.0 || (d - cm).abs() > 1.0 + 1e-9 {
                    return Err(fail(format!(
                        "`{p}`: the distance is {cm:.1} cm, not {d} (whole centimetres, ±1)"
                    )));
                }
                st.distance += metres;
                st.node = target;
            }
            "RecgObject" | "Grasp" => {
                arity(1)?;
                let o = name(0)?;
                let obj =
                    w.objects.iter().find(|x| x.name == o).ok_or_else(|| {
                        fail(format!("`{p}`: `{o}` is not an object of the world"))
                    })?;
                let at = st
                    .released
                    .get(&o)
                    .copied()
                    .or_else(|| world.node(&obj.node));
                if st.holding.contains(&o) {
                    return Err(fail(format!("`{p}`: the robot holds {o}")));
                }
                if at != Some(st.node) {
                    return Err(fail(format!(
                        "`{p}`: {o} is at {}, the robot at {}",
                        at.map_or("?", |n| w.nodes[n].name.as_str()),
                        w.nodes[st.node].name
                    )));
                }
                if p.action == "Grasp" {
                    if let Some(other) = st.holding.iter().next() {
                        return Err(fail(format!("`{p}`: the robot holds {other} already")));
                    }
                    st.holding.insert(o);
                } else {
                    st.found.insert(o);
                }
            }
            "Release" => {
                arity(1)?;
                let o = name(0)?;
                if !st.holding.remove(&o) {
                    return Err(fail(format!("`{p}`: the robot does not hold {o}")));
                }
                st.released.insert(o, st.node);
            }
            "Speak" => {
                arity(1)?;
                let o = name(0)?;
                if !st.found.contains(&o) {
                    return Err(fail(format!("`{p}`: {o} has not been found")));
                }
                if st.node != start {
                    return Err(fail(format!(
                        "`{p}`: the robot is at {}, not back at its start {}",
                        w.nodes[st.node].name, w.robot.node
                    )));
                }
                st.reported.insert(o);
            }
            other => {
                return Err(fail(format!(
                    "`{other}` is not an L0 primitive (Turn, Goto, RecgObject, Speak, Grasp, Release)"
                )));
            }
        }
    }
    Ok(st)
}

/// Whether `goal` holds after execution: `Reported(O)`, `Found(O)`, `At(N)` or
/// `Delivered(O, N)` (O put down at node N).
pub fn goal_holds(world: &CheckedWorld, state: &Executed, goal: &str) -> Result<bool, String> {
    let goal = goal.trim();
    let (name, arg) = goal
        .strip_suffix(')')
        .and_then(|g| g.split_once('('))
        .ok_or_else(|| format!("goal `{goal}` is not of the form Name(argument)"))?;
    let arg = arg.trim();
    if name.trim() == "Delivered" {
        let (o, n) = arg
            .split_once(',')
            .ok_or_else(|| format!("goal `{goal}`: Delivered takes an object and a node"))?;
        let n = world
            .node(n.trim())
            .ok_or_else(|| format!("goal `{goal}`: `{}` is not a node", n.trim()))?;
        return Ok(state.released.get(o.trim()) == Some(&n));
    }
    match name.trim() {
        "Reported" => Ok(state.reported.contains(arg)),
        "Found" => Ok(state.found.contains(arg)),
        "At" | "AtNode" => {
            let n = world
                .node(arg)
                .ok_or_else(|| format!("goal `{goal}`: `{arg}` is not a node"))?;
            Ok(state.node == n)
        }
        other => Err(format!(
            "goal `{goal}`: `{other}` is not a goal validate knows (Reported, Found, At, Delivered)"
        )),
    }
}

/// What `hipawo validate` reads from a plan JSON (contract §3): its goal and primitives.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanFile {
    /// The `goal` field, if there is one.
    pub goal: Option<String>,
    /// The `primitives`, in order.
    pub primitives: Vec<Primitive>,
}

/// Plan JSON files larger than this are refused.
pub const MAX_PLAN_BYTES: u64 = 256 * 1024 * 1024;

/// Parses a plan JSON's text; `path` is used in messages (with line:column for syntax).
pub fn parse_plan(text: &str, path: &std::path::Path) -> Result<PlanFile, crate::error::FileError> {
    use crate::error::FileError;
    use serde_json::Value;
    let v: Value = serde_json::from_str(text).map_err(|e| {
        let m = e.to_string();
        FileError {
            file: path.to_owned(),
            line: e.line(),
            column: e.column(),
            message: m
                .rsplit_once(" at line ")
                .map_or(m.clone(), |(head, _)| head.to_owned()),
        }
    })?;
    let bad = |m: String| FileError::whole(path, m);
    let list = v["primitives"]
        .as_array()
        .ok_or_else(|| bad("no `primitives` array".into()))?;
    let mut primitives = Vec::with_capacity(list.len());
    for (i, p) in list.iter().enumerate() {
        let action = p["action"]
            .as_str()
            .ok_or_else(|| bad(format!("primitive {i}: no `action` name")))?;
        let raw = p["args"]
            .as_array()
            .ok_or_else(|| bad(format!("primitive {i}: no `args` array")))?;
        let args = raw
            .iter()
            .map(|a| match a {
                Value::String(s) => Ok(Arg::Name(s.clone())),
                Value::Number(n) => Ok(Arg::Number(n.as_f64().unwrap_or(f64::NAN))),
                other => Err(bad(format!(
                    "primitive {i}: argument `{other}` is neither a name nor a number"
                ))),
            })
            .collect::<Result<Vec<_>, _>>()?;
        primitives.push(Primitive {
            action: action.to_owned(),
            args,
        });
    }
    Ok(PlanFile {
        goal: v["goal"].as_str().map(str::to_owned),
        primitives,
    })
}
