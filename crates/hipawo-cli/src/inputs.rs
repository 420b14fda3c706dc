//! Reading what the user gives on the command line: domains, worlds (with their change
//! sets), where the robot starts, fluents that hold, plan files. Every error is a
//! [`Failure::Input`]: one message naming the file (and line:column where the format has
//! them), exit status 2.

use crate::shipped;
use ec_logic::Term;
use jah_domain::Hierarchy;
use jah_domain::hierarchy::{load_hierarchy, load_hierarchy_with};
use std::path::Path;
use world_model::world::CheckedWorld;

/// Why a command could not do its work.
#[derive(Debug)]
pub enum Failure {
    /// Bad input or usage: exit 2.
    Input(String),
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Input(m) => f.write_str(m),
        }
    }
}

impl From<file_error::FileError> for Failure {
    fn from(e: file_error::FileError) -> Failure {
        Failure::Input(e.to_string())
    }
}

/// The domain `name`: a folder (or its `hierarchy.ron`) if such a path exists, else a
/// shipped domain of that name; its `levels` lowest levels if given.
pub fn domain(name: &str, levels: Option<usize>) -> Result<Hierarchy, Failure> {
    let path = Path::new(name);
    let hierarchy = if path.exists() {
        load_hierarchy(path)?
    } else if let Some(manifest) = shipped::domain(name) {
        load_hierarchy_with(&manifest, &shipped::read)?
    } else {
        return Err(Failure::Input(format!(
            "{name}: no such domain folder (shipped domains: {})",
            shipped::DOMAINS.join(", ")
        )));
    };
    match levels {
        None => Ok(hierarchy),
        Some(n) => hierarchy.lowest(n).ok_or_else(|| {
            Failure::Input(format!(
                "--levels {n}: domain `{}` has {} levels",
                hierarchy.name,
                hierarchy.levels.len()
            ))
        }),
    }
}

/// The world file `path` (the shipped Figure 6 world without one), with the change set
/// `changes` applied if given.
pub fn world(path: Option<&Path>, changes: Option<&Path>) -> Result<CheckedWorld, Failure> {
    let world = match path {
        Some(p) => world_model::world::load_world(p)?,
        None => {
            let text = shipped::read(Path::new(shipped::DEFAULT_WORLD))?;
            world_model::world::parse_world(
                &text,
                world_model::world::Format::Ron,
                Path::new(shipped::DEFAULT_WORLD),
            )?
        }
    };
    match changes {
        None => Ok(world),
        Some(c) => {
            let (set, text) = world_model::changes::load_changes(c)?;
            Ok(set.apply_to(&world, &text, c)?)
        }
    }
}

/// Where the robot plans from: `--from NODE[:HEADING]`, or the world's start. The node's
/// index and the heading in degrees.
pub fn start(world: &CheckedWorld, from: Option<&str>) -> Result<(u32, f64), Failure> {
    let w = world.elements();
    let Some(from) = from else {
        return Ok((world.robot_node, w.robot.heading));
    };
    let (node, heading) = match from.rsplit_once(':') {
        Some((n, h)) => {
            let heading: f64 = h
                .trim()
                .parse()
                .ok()
                .filter(|h: &f64| h.is_finite())
                .ok_or_else(|| {
                    Failure::Input(format!(
                        "--from `{from}`: `{h}` is not a heading in degrees"
                    ))
                })?;
            (n.trim(), heading)
        }
        None => (from.trim(), w.robot.heading),
    };
    let index = world.node(node).ok_or_else(|| {
        Failure::Input(format!(
            "--from `{from}`: `{node}` is not a node of the world"
        ))
    })?;
    Ok((index as u32, heading))
}

/// The fluents `--holds` gives.
pub fn holds(texts: &[String]) -> Result<Vec<Term>, Failure> {
    texts
        .iter()
        .map(|t| {
            ec_logic::ground::parse_ground_atom(t).map_err(|e| {
                Failure::Input(format!(
                    "--holds `{t}`, column {}: {}",
                    e.offset + 1,
                    e.message
                ))
            })
        })
        .collect()
}
