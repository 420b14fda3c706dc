//! Checking a world as read: every name unique in its list, every reference resolved,
//! every room on one floor (when there are floors), finite coordinates and headings, and
//! the `initially` and `facts` statements shaped as atoms. Each error points at the
//! offending name's line and column in the file's text (none in the binary form).

use crate::world::{CheckedWorld, References, World, WorldError};
use file_error::FileError;
use file_error::location::locate_quoted;
use std::path::Path;

/// Checks a world made in memory (by a generator, say); `name` is used in messages.
pub fn check_world(world: World, name: &str) -> Result<CheckedWorld, WorldError> {
    check(world, "", Path::new(name), None)
}

/// Checks `world`, read from `text` at `path`, with the references given by index when
/// the file gives them so (a binary file, whose `text` is empty).
pub(crate) fn check(
    world: World,
    text: &str,
    path: &Path,
    references: Option<References>,
) -> Result<CheckedWorld, WorldError> {
    let checker = Checker {
        world: &world,
        text,
        path,
    };
    let names = checker.names()?;
    // A binary file's references are indices (in range), the text forms' names.
    let unnamed = references.is_some();
    let mut given = references;
    let space_room = match given.as_mut() {
        Some(g) => std::mem::take(&mut g.space_room),
        None => checker.space_rooms(&names.rooms)?,
    };
    let floor_rooms = match given.as_mut() {
        Some(g) => std::mem::take(&mut g.floor_rooms),
        None => checker.floor_rooms(&names.rooms)?,
    };
    checker.one_floor_each(&floor_rooms)?;
    let node_space = checker.node_spaces(
        &names.spaces,
        given.as_mut().map(|g| std::mem::take(&mut g.node_space)),
    )?;
    let edge_nodes = match given.as_mut() {
        Some(g) => std::mem::take(&mut g.edges),
        None => checker.edges(&names.nodes)?,
    };
    let adjacency = checker.adjacency(&edge_nodes)?;
    let object_node = match given.as_mut() {
        Some(g) => std::mem::take(&mut g.object_node),
        None => checker.object_nodes(&names.nodes)?,
    };
    let robot_node = match given.as_ref() {
        Some(g) => g.robot_node,
        None => checker.robot_node(&names.nodes)?,
    };
    checker.heading()?;
    let initially_at = checker.statements("initially", &world.initially)?;
    let facts_at = checker.statements("facts", &world.facts)?;
    Ok(CheckedWorld {
        read: world,
        unnamed,
        edge_nodes: if unnamed { edge_nodes } else { Vec::new() },
        named: Default::default(),
        node_index: names.nodes,
        space_index: names.spaces,
        adjacency,
        node_space,
        space_room,
        floor_rooms,
        object_node,
        robot_node,
        origin: path.to_owned(),
        initially_at,
        facts_at,
    })
}

/// The indexes of the lists whose names are referred to.
struct Names {
    rooms: NameIndex,
    spaces: NameIndex,
    nodes: NameIndex,
}

/// A world and the text it was read from, for errors located in it.
struct Checker<'a> {
    world: &'a World,
    text: &'a str,
    path: &'a Path,
}

impl Checker<'_> {
    /// An error at `name`'s first occurrence in `section`.
    fn error_at(&self, section: &str, name: &str, message: String) -> WorldError {
        let (line, column) = locate_quoted(self.text, Some(section), name, 0);
        WorldError {
            file: self.path.to_owned(),
            line,
            column,
            message,
        }
    }

    /// Every list's names are unique (the error points at a name's second occurrence);
    /// the rooms', spaces' and nodes' indexes are kept.
    fn names(&self) -> Result<Names, WorldError> {
        let w = self.world;
        let rooms = self.unique(w.rooms.len(), &|i| &w.rooms[i], "room", "rooms")?;
        let spaces = self.unique(w.spaces.len(), &|i| &w.spaces[i].name, "space", "spaces")?;
        let nodes = self.unique(w.nodes.len(), &|i| &w.nodes[i].name, "node", "nodes")?;
        self.unique(
            w.objects.len(),
            &|i| &w.objects[i].name,
            "object",
            "objects",
        )?;
        self.unique(w.floors.len(), &|i| &w.floors[i].name, "floor", "floors")?;
        Ok(Names {
            rooms,
            spaces,
            nodes,
        })
    }

    fn unique<'w>(
        &self,
        count: usize,
        name: &dyn Fn(usize) -> &'w str,
        what: &str,
        section: &str,
    ) -> Result<NameIndex, WorldError> {
        NameIndex::new(count, name).map_err(|i| {
            let n = name(i);
            let (line, column) = locate_quoted(self.text, Some(section), n, 1);
            WorldError {
                file: self.path.to_owned(),
                line,
                column,
                message: format!("{what} `{n}` is defined twice"),
            }
        })
    }

    fn room(&self, rooms: &NameIndex, n: &str) -> Option<u32> {
        rooms.get(n, |i| &self.world.rooms[i]).map(|i| i as u32)
    }

    fn node(&self, nodes: &NameIndex, n: &str) -> Option<u32> {
        nodes
            .get(n, |i| &self.world.nodes[i].name)
            .map(|i| i as u32)
    }

    /// Each space's room, by the names.
    fn space_rooms(&self, rooms: &NameIndex) -> Result<Vec<u32>, WorldError> {
        self.world
            .spaces
            .iter()
            .map(|s| {
                self.room(rooms, &s.room).ok_or_else(|| {
                    let message = format!(
                        "space `{}` is in room `{}`, which is not in `rooms`",
                        s.name, s.room
                    );
                    self.error_at("spaces", &s.room, message)
                })
            })
            .collect()
    }

    /// Each floor's rooms, by the names.
    fn floor_rooms(&self, rooms: &NameIndex) -> Result<Vec<Vec<u32>>, WorldError> {
        let mut out = Vec::with_capacity(self.world.floors.len());
        for f in &self.world.floors {
            let mut list = Vec::with_capacity(f.rooms.len());
            for r in &f.rooms {
                list.push(self.room(rooms, r).ok_or_else(|| {
                    let message =
                        format!("floor `{}` has room `{r}`, which is not in `rooms`", f.name);
                    self.error_at("floors", r, message)
                })?);
            }
            out.push(list);
        }
        Ok(out)
    }

    /// With floors, every room is on exactly one.
    fn one_floor_each(&self, floor_rooms: &[Vec<u32>]) -> Result<(), WorldError> {
        let w = self.world;
        let mut floor_of = vec![u32::MAX; w.rooms.len()];
        for (fi, list) in floor_rooms.iter().enumerate() {
            for &ri in list {
                let other = std::mem::replace(&mut floor_of[ri as usize], fi as u32);
                if other != u32::MAX {
                    let message = format!(
                        "room `{}` is on floor `{}` and on floor `{}`",
                        w.rooms[ri as usize], w.floors[other as usize].name, w.floors[fi].name
                    );
                    return Err(self.error_at("floors", &w.floors[fi].name, message));
                }
            }
        }
        if !w.floors.is_empty()
            && let Some(r) = floor_of.iter().position(|&f| f == u32::MAX)
        {
            let r = &w.rooms[r];
            let message =
                format!("room `{r}` is on no floor (with `floors`, every room is on one)");
            return Err(self.error_at("rooms", r, message));
        }
        Ok(())
    }

    /// Each node's space (by the names unless `given`), every coordinate finite; the
    /// nodes one after another, as the file has them.
    fn node_spaces(
        &self,
        spaces: &NameIndex,
        given: Option<Vec<u32>>,
    ) -> Result<Vec<u32>, WorldError> {
        let w = self.world;
        let mut node_space = Vec::with_capacity(if given.is_some() { 0 } else { w.nodes.len() });
        for n in &w.nodes {
            if given.is_none() {
                let s = spaces.get(&n.space, |i| &w.spaces[i].name);
                node_space.push(s.ok_or_else(|| {
                    let message = format!(
                        "node `{}` is in space `{}`, which is not in `spaces`",
                        n.name, n.space
                    );
                    self.error_at("nodes", &n.space, message)
                })? as u32);
            }
            if !(n.x.is_finite() && n.y.is_finite()) {
                let message = format!(
                    "node `{}` has a coordinate that is not a finite number",
                    n.name
                );
                return Err(self.error_at("nodes", &n.name, message));
            }
        }
        Ok(given.unwrap_or(node_space))
    }

    fn self_loop(&self, i: u32) -> WorldError {
        let a = &self.world.nodes[i as usize].name;
        self.error_at(
            "edges",
            a,
            format!("edge ({a}, {a}) joins a node to itself"),
        )
    }

    /// The edges by index, by the names.
    fn edges(&self, nodes: &NameIndex) -> Result<Vec<(u32, u32)>, WorldError> {
        let mut out = Vec::with_capacity(self.world.edges.len());
        for (a, b) in &self.world.edges {
            let missing = |n: &String| {
                let message = format!("edge ({a}, {b}) names node `{n}`, which is not in `nodes`");
                self.error_at("edges", n, message)
            };
            let ia = self.node(nodes, a).ok_or_else(|| missing(a))?;
            let ib = self.node(nodes, b).ok_or_else(|| missing(b))?;
            if ia == ib {
                return Err(self.self_loop(ia));
            }
            out.push((ia, ib));
        }
        Ok(out)
    }

    /// Each node's neighbours, in edge order (an edge given twice is one); no edge joins
    /// a node to itself.
    fn adjacency(&self, edges: &[(u32, u32)]) -> Result<Vec<Vec<usize>>, WorldError> {
        let mut adjacency = vec![Vec::new(); self.world.nodes.len()];
        for &(ia, ib) in edges {
            if ia == ib {
                return Err(self.self_loop(ia));
            }
            let (ia, ib) = (ia as usize, ib as usize);
            if !adjacency[ia].contains(&ib) {
                adjacency[ia].push(ib);
                adjacency[ib].push(ia);
            }
        }
        Ok(adjacency)
    }

    /// Each object's node, by the names.
    fn object_nodes(&self, nodes: &NameIndex) -> Result<Vec<u32>, WorldError> {
        self.world
            .objects
            .iter()
            .map(|o| {
                self.node(nodes, &o.node).ok_or_else(|| {
                    let message = format!(
                        "object `{}` is at node `{}`, which is not in `nodes`",
                        o.name, o.node
                    );
                    self.error_at("objects", &o.node, message)
                })
            })
            .collect()
    }

    /// The robot's start node, by its name.
    fn robot_node(&self, nodes: &NameIndex) -> Result<u32, WorldError> {
        let start = &self.world.robot.node;
        self.node(nodes, start).ok_or_else(|| {
            let message = format!("the robot starts at node `{start}`, which is not in `nodes`");
            self.error_at("robot", start, message)
        })
    }

    fn heading(&self) -> Result<(), WorldError> {
        if self.world.robot.heading.is_finite() {
            return Ok(());
        }
        let message = "the robot's heading is not a finite number".into();
        Err(self.error_at("robot", "heading", message))
    }

    /// Each statement of `section` shaped as an atom; their lines and columns.
    fn statements(
        &self,
        section: &str,
        list: &[String],
    ) -> Result<Vec<(usize, usize)>, WorldError> {
        let mut at = Vec::with_capacity(list.len());
        for (i, a) in list.iter().enumerate() {
            let nth = list[..i].iter().filter(|b| *b == a).count();
            let (line, column) = locate_quoted(self.text, Some(section), a, nth);
            if let Err(why) = check_atom(a) {
                return Err(FileError {
                    file: self.path.to_owned(),
                    line,
                    column,
                    message: format!("`{a}` in `{section}`: {why}"),
                });
            }
            at.push((line, column));
        }
        Ok(at)
    }
}

/// Whether `text` has the shape of a ground atom, as the world's `initially` and `facts`
/// hold them: `Name` or `Name(a, b, …)`, its arguments names, integers or such atoms (a
/// domain reads it fully when it plans).
pub fn check_atom(text: &str) -> Result<(), String> {
    let t = text.trim();
    let name_end = t
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(t.len());
    if name_end == 0 || !t.starts_with(|c: char| c.is_alphabetic()) {
        return Err("expected an atom such as `Locked(study)`".into());
    }
    let rest = t[name_end..].trim_start();
    if rest.is_empty() {
        return Ok(());
    }
    let Some(inner) = rest.strip_prefix('(').and_then(|r| r.strip_suffix(')')) else {
        return Err("expected `Name(argument, ...)` with its arguments in parentheses".into());
    };
    let mut depth = 0usize;
    for c in inner.chars() {
        match c {
            '(' => depth += 1,
            ')' if depth == 0 => return Err("a `)` without its `(`".into()),
            ')' => depth -= 1,
            _ => {}
        }
    }
    if depth != 0 {
        return Err("a `(` without its `)`".into());
    }
    Ok(())
}

/// Positions in a list of names by name, holding no copy of the names: the list is given
/// to each look-up.
#[derive(Clone, Debug, Default)]
pub(crate) struct NameIndex(hashbrown::HashTable<u32>);

fn name_hash(name: &str) -> u64 {
    use std::hash::BuildHasher;
    rustc_hash::FxBuildHasher.hash_one(name)
}

impl NameIndex {
    /// The index of the `count` names `name(0)`, `name(1)`, …; `Err(i)` if `name(i)` is
    /// the first that came before.
    pub(crate) fn new<'a>(
        count: usize,
        name: impl Fn(usize) -> &'a str,
    ) -> Result<NameIndex, usize> {
        let mut table = hashbrown::HashTable::with_capacity(count);
        for i in 0..count {
            let n = name(i);
            match table.entry(
                name_hash(n),
                |&j| name(j as usize) == n,
                |&j| name_hash(name(j as usize)),
            ) {
                hashbrown::hash_table::Entry::Occupied(_) => return Err(i),
                hashbrown::hash_table::Entry::Vacant(slot) => {
                    slot.insert(i as u32);
                }
            }
        }
        Ok(NameIndex(table))
    }

    /// The position of `n` in the list `name` gives.
    pub(crate) fn get<'a>(&self, n: &str, name: impl Fn(usize) -> &'a str) -> Option<usize> {
        self.0
            .find(name_hash(n), |&j| name(j as usize) == n)
            .map(|&j| j as usize)
    }
}
