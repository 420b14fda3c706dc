//! Semantics files: named regions (polygons, metres) that become spaces, labelled objects
//! placed at their nearest node, and the robot's start — the paper's split of one room into
//! a kitchen and a living room by what is in it.
//!
//! ```ron
//! (
//!     regions: [
//!         (name: "kitchen", polygon: [(0.0, 0.0), (3.0, 0.0), (3.0, 2.5), (0.0, 2.5)]),
//!     ],
//!     objects: [(name: "cup", x: 1.2, y: 0.8), (name: "sofa", x: 4.0, y: 1.0, space: Some("living"))],
//!     robot: Some((x: 5.0, y: 1.0, heading: 90.0)),
//!     initially: ["Locked(r2)"],       // task fluents at the start, for the world file
//!     facts: ["KeyOf(key1, r2)"],      // static facts, for the world file
//! )
//! ```

use file_error::FileError;
use file_error::location::locate_quoted;
use file_error::location::parse_ron;
use serde::Deserialize;
use std::path::Path;

/// A named region.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// The space's name.
    pub name: String,
    /// Its outline, metres, in order (closed implicitly).
    pub polygon: Vec<(f64, f64)>,
}

/// A labelled object.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlacedObject {
    /// Its name.
    pub name: String,
    /// Position, metres.
    pub x: f64,
    /// Position, metres.
    pub y: f64,
    /// The space the object marks, such as `kitchen` for a fridge: a room holding marked
    /// objects is split into one space per mark, each node to the nearest marked object
    /// along the graph (the paper's split of a room by what is in it). Optional.
    #[serde(default)]
    pub space: Option<String>,
}

/// The robot's start.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Start {
    /// Position, metres.
    pub x: f64,
    /// Position, metres.
    pub y: f64,
    /// Heading, degrees (REP 103).
    #[serde(default)]
    pub heading: f64,
}

/// A semantics file.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Semantics {
    /// Regions that become spaces, in order of precedence where they overlap.
    #[serde(default)]
    pub regions: Vec<Region>,
    /// Objects.
    #[serde(default)]
    pub objects: Vec<PlacedObject>,
    /// The robot's start.
    #[serde(default)]
    pub robot: Option<Start>,
    /// Task fluents that hold at the start (`Locked(study)`), copied to the world file's
    /// `initially`.
    #[serde(default)]
    pub initially: Vec<String>,
    /// Static facts about the world's elements (`KeyOf(key1, study)`), copied to the
    /// world file's `facts`.
    #[serde(default)]
    pub facts: Vec<String>,
}

impl Region {
    /// Whether point `(x, y)` is inside the polygon (even–odd rule).
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let p = &self.polygon;
        let mut inside = false;
        let mut j = p.len() - 1;
        for i in 0..p.len() {
            let ((xi, yi), (xj, yj)) = (p[i], p[j]);
            if (yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi {
                inside = !inside;
            }
            j = i;
        }
        inside
    }
}

/// Reads and checks a semantics file.
pub fn load_semantics(path: &Path) -> Result<Semantics, FileError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| FileError::whole(path, format!("cannot read: {e}")))?;
    parse_semantics(&text, path)
}

/// Parses and checks a semantics file's text; `path` is used in messages.
pub fn parse_semantics(text: &str, path: &Path) -> Result<Semantics, FileError> {
    let s: Semantics = parse_ron(text, path)?;
    let at = |name: &str, message: String| {
        let (line, column) = locate_quoted(text, None, name, 0);
        FileError {
            file: path.to_owned(),
            line,
            column,
            message,
        }
    };
    let mut names = std::collections::HashSet::new();
    for r in &s.regions {
        if !names.insert(r.name.as_str()) {
            return Err(at(&r.name, format!("region `{}` is defined twice", r.name)));
        }
        if r.polygon.len() < 3 {
            return Err(at(
                &r.name,
                format!("region `{}` needs at least 3 corners", r.name),
            ));
        }
        if r.polygon
            .iter()
            .any(|(x, y)| !(x.is_finite() && y.is_finite()))
        {
            return Err(at(
                &r.name,
                format!(
                    "region `{}` has a corner that is not a finite number",
                    r.name
                ),
            ));
        }
    }
    let mut objects = std::collections::HashSet::new();
    for o in &s.objects {
        if !objects.insert(o.name.as_str()) {
            return Err(at(&o.name, format!("object `{}` is defined twice", o.name)));
        }
        if o.space.as_deref().is_some_and(|m| m.trim().is_empty()) {
            return Err(at(
                &o.name,
                format!("object `{}` marks a space with an empty name", o.name),
            ));
        }
        if !(o.x.is_finite() && o.y.is_finite()) {
            return Err(at(
                &o.name,
                format!(
                    "object `{}` has a position that is not a finite number",
                    o.name
                ),
            ));
        }
    }
    for (section, list) in [("initially", &s.initially), ("facts", &s.facts)] {
        for a in list {
            if let Err(why) = world_model::world::check_atom(a) {
                let (line, column) = locate_quoted(text, Some(section), a, 0);
                return Err(FileError {
                    file: path.to_owned(),
                    line,
                    column,
                    message: format!("`{a}` in `{section}`: {why}"),
                });
            }
        }
    }
    Ok(s)
}
