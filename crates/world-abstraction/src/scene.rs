//! Obstacle scenes: a building drawn as parry2d shapes (walls, boxes, discs, polygons) in
//! RON, rasterised into an [`OccupancyGrid`] at the scene's resolution — for worlds that
//! have no SLAM map yet, and for tests whose geometry must be exact.
//!
//! ```ron
//! (
//!     resolution: 0.05,          // metres per cell
//!     origin: (0.0, 0.0),        // lower-left corner of the map, metres (default (0, 0))
//!     size: (8.0, 4.0),          // width and height of the map, metres
//!     obstacles: [
//!         Wall(from: (4.0, 0.0), to: (4.0, 1.5), thickness: 0.1),
//!         Wall(from: (4.0, 2.5), to: (4.0, 4.0), thickness: 0.1),
//!         Box(centre: (1.5, 3.0), size: (1.2, 0.6), angle: 30.0),
//!         Disc(centre: (6.0, 2.0), radius: 0.3),
//!         Polygon([(6.5, 0.0), (8.0, 0.0), (8.0, 1.0)]),
//!     ],
//! )
//! ```
//!
//! A cell is occupied when an obstacle overlaps its square at all (parry2d's exact
//! intersection test against the cell), so walls thinner than a cell still block; every
//! other cell is free, and the outside of the map counts as an obstacle as it does for
//! maps. Angles are degrees, counter-clockwise; a wall is a rectangle from `from` to `to`
//! reaching half its thickness past each end, so walls that meet close their corner.

use crate::occupancy::{MAX_CELLS, OccupancyGrid};
use file_error::FileError;
use file_error::location::parse_ron;
use parry2d::math::{Pose, Vector};
use parry2d::shape::{Ball, Cuboid, Polyline, Shape};
use serde::Deserialize;
use std::path::Path;

/// Largest scene file read, bytes.
pub const MAX_SCENE_BYTES: u64 = 1 << 26;

/// A point, metres.
pub type Point = (f64, f64);

/// One obstacle.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Obstacle {
    /// A straight wall.
    Wall {
        /// One end, metres.
        from: Point,
        /// The other end, metres.
        to: Point,
        /// Thickness, metres.
        thickness: f64,
    },
    /// A rectangle.
    Box {
        /// Its centre, metres.
        centre: Point,
        /// Width and height before rotation, metres.
        size: (f64, f64),
        /// Rotation about the centre, degrees counter-clockwise.
        #[serde(default)]
        angle: f64,
    },
    /// A disc.
    Disc {
        /// Its centre, metres.
        centre: Point,
        /// Its radius, metres.
        radius: f64,
    },
    /// A simple polygon (convex or not), corners in order.
    Polygon(Vec<Point>),
}

/// A scene file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Metres per cell.
    pub resolution: f64,
    /// Lower-left corner of the map, metres.
    #[serde(default)]
    pub origin: Point,
    /// Width and height of the map, metres.
    pub size: (f64, f64),
    /// The obstacles.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
}

/// Reads, checks and rasterises a scene file.
pub fn load_scene(path: &Path) -> Result<OccupancyGrid, FileError> {
    let text = file_error::reading::read_capped(path, MAX_SCENE_BYTES, "a scene file")?;
    let scene = parse_scene(&text, path)?;
    Ok(rasterise(&scene))
}

/// Parses and checks a scene file's text; `path` is used in messages. Errors give the
/// line and column: of the syntax error, or of the obstacle that is wrong.
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, FileError> {
    let scene: Scene = parse_ron(text, path)?;
    let whole = |m: String| FileError::whole(path, m);
    let finite = |p: Point| p.0.is_finite() && p.1.is_finite();
    if !(scene.resolution.is_finite() && scene.resolution > 0.0) {
        return Err(whole(format!(
            "`resolution` must be a positive number of metres, not {}",
            scene.resolution
        )));
    }
    if !finite(scene.origin) {
        return Err(whole("`origin` must be finite".into()));
    }
    let (sw, sh) = scene.size;
    if !(sw.is_finite() && sh.is_finite() && sw > 0.0 && sh > 0.0) {
        return Err(whole(format!(
            "`size` must be two positive numbers of metres, not ({sw}, {sh})"
        )));
    }
    let (w, h) = cells_of(&scene);
    if (w as u128) * (h as u128) > u128::from(MAX_CELLS) || w == 0 || h == 0 {
        return Err(whole(format!(
            "a scene of {sw} m × {sh} m at {} m per cell is {w} × {h} cells; a map may have 1 to {MAX_CELLS}",
            scene.resolution
        )));
    }
    for (k, o) in scene.obstacles.iter().enumerate() {
        let problem = match o {
            Obstacle::Wall {
                from,
                to,
                thickness,
            } => {
                if !(finite(*from) && finite(*to)) {
                    Some("its ends must be finite".to_string())
                } else if !(thickness.is_finite() && *thickness > 0.0) {
                    Some(format!("its thickness must be positive, not {thickness}"))
                } else {
                    None
                }
            }
            Obstacle::Box {
                centre,
                size: (bw, bh),
                angle,
            } => {
                if !(finite(*centre) && angle.is_finite()) {
                    Some("its centre and angle must be finite".into())
                } else if !(bw.is_finite() && bh.is_finite() && *bw > 0.0 && *bh > 0.0) {
                    Some(format!("its size must be positive, not ({bw}, {bh})"))
                } else {
                    None
                }
            }
            Obstacle::Disc { centre, radius } => {
                if !finite(*centre) {
                    Some("its centre must be finite".into())
                } else if !(radius.is_finite() && *radius > 0.0) {
                    Some(format!("its radius must be positive, not {radius}"))
                } else {
                    None
                }
            }
            Obstacle::Polygon(points) => {
                if points.len() < 3 {
                    Some(format!(
                        "a polygon needs at least 3 corners, not {}",
                        points.len()
                    ))
                } else if !points.iter().all(|&p| finite(p)) {
                    Some("its corners must be finite".into())
                } else {
                    None
                }
            }
        };
        if let Some(problem) = problem {
            let (line, column) = locate_obstacle(text, k);
            return Err(FileError {
                file: path.to_owned(),
                line,
                column,
                message: format!("obstacle {} ({}): {problem}", k + 1, o.kind()),
            });
        }
    }
    Ok(scene)
}

impl Obstacle {
    /// The obstacle's kind, as the file spells it.
    pub fn kind(&self) -> &'static str {
        match self {
            Obstacle::Wall { .. } => "Wall",
            Obstacle::Box { .. } => "Box",
            Obstacle::Disc { .. } => "Disc",
            Obstacle::Polygon(_) => "Polygon",
        }
    }
}

/// Line and column of the `k`-th obstacle (0-based) in the `obstacles` list: the `k`-th
/// shape name that follows `obstacles:` at the list's top level. `(0, 0)` if not found.
fn locate_obstacle(text: &str, k: usize) -> (usize, usize) {
    let Some(start) = text.find("obstacles") else {
        return (0, 0);
    };
    let bytes = text.as_bytes();
    let mut depth = 0i32;
    let mut seen = 0;
    let mut i = start;
    let mut in_comment = false;
    while i < bytes.len() {
        let c = bytes[i];
        if in_comment {
            in_comment = c != b'\n';
        } else if c == b'/' && bytes.get(i + 1) == Some(&b'/') {
            in_comment = true;
        } else if matches!(c, b'[' | b'(') {
            depth += 1;
        } else if matches!(c, b']' | b')') {
            depth -= 1;
            if depth <= 0 {
                break;
            }
        } else if depth == 1 && c.is_ascii_alphabetic() {
            if seen == k {
                let before = &text[..i];
                let line = before.matches('\n').count() + 1;
                let column = before[before.rfind('\n').map_or(0, |j| j + 1)..]
                    .chars()
                    .count()
                    + 1;
                return (line, column);
            }
            seen += 1;
            while i < bytes.len() && bytes[i].is_ascii_alphanumeric() {
                i += 1;
            }
            continue;
        }
        i += 1;
    }
    (0, 0)
}

fn cells_of(scene: &Scene) -> (usize, usize) {
    let n = |m: f64| {
        let c = (m / scene.resolution).round();
        if (0.0..1e12).contains(&c) {
            c as usize
        } else {
            usize::MAX / 2
        }
    };
    (n(scene.size.0), n(scene.size.1))
}

fn v(p: Point) -> Vector {
    Vector::new(p.0 as f32, p.1 as f32)
}

impl Obstacle {
    /// The obstacle as a parry2d shape and its pose, in map coordinates (metres). A
    /// polygon's shape is its outline (a closed polyline); whether a point is inside it is
    /// [`Obstacle::contains`].
    pub fn shape(&self) -> (Box<dyn Shape>, Pose) {
        match self {
            Obstacle::Wall {
                from: a,
                to: b,
                thickness,
            } => {
                let len = (b.0 - a.0).hypot(b.1 - a.1);
                let angle = (b.1 - a.1).atan2(b.0 - a.0);
                (
                    Box::new(Cuboid::new(Vector::new(
                        ((len + thickness) / 2.0) as f32,
                        (thickness / 2.0) as f32,
                    ))),
                    Pose::new(v(((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0)), angle as f32),
                )
            }
            Obstacle::Box {
                centre,
                size: (bw, bh),
                angle,
            } => (
                Box::new(Cuboid::new(Vector::new(
                    (bw / 2.0) as f32,
                    (bh / 2.0) as f32,
                ))),
                Pose::new(v(*centre), angle.to_radians() as f32),
            ),
            Obstacle::Disc { centre, radius } => (
                Box::new(Ball::new(*radius as f32)),
                Pose::from_translation(v(*centre)),
            ),
            Obstacle::Polygon(points) => {
                let corners: Vec<Vector> = points.iter().map(|&p| v(p)).collect();
                let n = corners.len() as u32;
                let ring: Vec<[u32; 2]> = (0..n).map(|i| [i, (i + 1) % n]).collect();
                (Box::new(Polyline::new(corners, Some(ring))), Pose::IDENTITY)
            }
        }
    }

    /// Whether the point `(x, y)` (metres) lies inside the obstacle.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        match self {
            Obstacle::Polygon(points) => {
                let corners: Vec<Vector> = points.iter().map(|&p| v(p)).collect();
                parry2d::utils::point_in_poly2d(v((x, y)), &corners)
            }
            _ => {
                let (shape, pose) = self.shape();
                shape.contains_point(&pose, v((x, y)))
            }
        }
    }
}

/// Rasterises a checked scene: occupied (100) where an obstacle overlaps a cell, free (0)
/// elsewhere.
pub fn rasterise(scene: &Scene) -> OccupancyGrid {
    let (w, h) = cells_of(scene);
    let res = scene.resolution;
    let (ox, oy) = scene.origin;
    let mut grid = OccupancyGrid::filled(w, h, res, 0);
    grid.origin = [ox, oy, 0.0];
    // Cell (i, j) is the square [ox + i·res, ox + (i+1)·res] × [oy + j·res, …].
    let half = (res / 2.0) as f32;
    let cell = Cuboid::new(Vector::new(half, half));
    let centre = |i: usize, j: usize| (ox + (i as f64 + 0.5) * res, oy + (j as f64 + 0.5) * res);
    for o in &scene.obstacles {
        let (shape, pose) = o.shape();
        let aabb = shape.compute_aabb(&pose);
        let range = |lo: f32, hi: f32, origin: f64, n: usize| {
            let a = (((f64::from(lo) - origin) / res).floor().max(0.0) as usize).min(n);
            let b = (((f64::from(hi) - origin) / res).ceil().max(0.0) as usize).min(n);
            a..b
        };
        for j in range(aabb.mins.y, aabb.maxs.y, oy, h) {
            for i in range(aabb.mins.x, aabb.maxs.x, ox, w) {
                if grid.get(i, j) != 0 {
                    continue;
                }
                let (cx, cy) = centre(i, j);
                let at = Pose::from_translation(v((cx, cy)));
                let hit = parry2d::query::intersection_test(&pose, shape.as_ref(), &at, &cell)
                    .is_ok_and(|r| r.intersecting)
                    || (matches!(o, Obstacle::Polygon(_)) && o.contains(cx, cy));
                if hit {
                    grid.set(i, j, 100);
                }
            }
        }
    }
    grid
}
