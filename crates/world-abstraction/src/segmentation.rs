//! Room segmentation by Voronoi critical points (its scoring against a ground truth is
//! [`crate::scoring`]).
//!
//! A *critical point* is a GVD cell whose clearance is the least of all GVD cells within
//! [`SegmentationParams::window`] along the skeleton, no more than half a door
//! ([`SegmentationParams::max_door_width`]), and whose two nearest obstacles lie on
//! opposite sides. Its *critical line* joins those two obstacles through it: a doorway.
//! A *corridor mouth* is a critical point too: a GVD cell no wider than
//! [`SegmentationParams::max_mouth_width`] where, along the skeleton, the clearance stays
//! even on one side for [`SegmentationParams::mouth_plateau`] (a corridor) and rises past
//! [`SegmentationParams::mouth_rise`] times on the other (a hall opens). The free space
//! minus the critical lines falls into regions; these are intersected with the regions of
//! alike width ([`crate::thickness`]; [`SegmentationParams::width_ratio`]), which part a
//! room from a corridor it opens onto with no doorway. Wide openings in walls
//! ([`crate::wall_ends`]; [`SegmentationParams::max_opening`]) are closed by lines, as
//! critical lines close doorways. A side corridor leaving a straight one at a
//! T-junction is cut off where it leaves the junction's free disc
//! ([`SegmentationParams::side_corridors`]). Regions smaller than
//! [`SegmentationParams::min_room_area`] join the neighbour they share the longest border
//! with.

use crate::distance::DistanceField;
use crate::gvd::{CellSet, NEIGHBOURS8};
use crate::labels::Labels;
use crate::occupancy::{OccupancyGrid, neighbours4};
use crate::thickness;
use crate::wall_ends;
use rustc_hash::FxHashMap;

/// Parameters of the segmentation.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct SegmentationParams {
    /// Widest doorway, metres.
    pub max_door_width: f64,
    /// Distance along the skeleton over which a critical point is the narrowest, metres.
    pub window: f64,
    /// Smallest room, square metres.
    pub min_room_area: f64,
    /// Least angle between the directions to the two obstacles of a critical point, degrees.
    pub min_opening_angle: f64,
    /// Widest corridor mouth, metres (0: no mouths).
    pub max_mouth_width: f64,
    /// Length of the even stretch of corridor before a mouth, metres.
    pub mouth_plateau: f64,
    /// How much wider the space beyond a mouth is, as a factor on the mouth's clearance.
    pub mouth_rise: f64,
    /// Regions of the free space whose mean local thickness differs by this factor are
    /// different rooms even with no doorway between them (0: no split by width).
    pub width_ratio: f64,
    /// A border between regions of alike width whose widest clearance is under the
    /// narrower region's mean thickness divided by this is a doorway.
    pub passage_ratio: f64,
    /// Free-standing obstacles smaller than this, square metres, are left out of the
    /// widths and of the walls (chairs, bins, clutter).
    pub max_island_area: f64,
    /// Widest opening closed by continuing a wall to another wall's end, metres
    /// ([`crate::wall_ends`]; 0: none).
    pub max_opening: f64,
    /// Whether a corridor leaving a straight one at a T-junction is cut off it where it
    /// leaves the junction, as a doorway is (see `side_corridor_cuts` in the source).
    pub side_corridors: bool,
}

impl Default for SegmentationParams {
    fn default() -> Self {
        SegmentationParams {
            max_door_width: 1.2,
            window: 1.0,
            min_room_area: 2.0,
            min_opening_angle: 135.0,
            max_mouth_width: 2.4,
            mouth_plateau: 1.0,
            mouth_rise: 1.6,
            width_ratio: 2.0,
            passage_ratio: 2.0,
            max_island_area: 0.25,
            max_opening: 4.5,
            side_corridors: true,
        }
    }
}

/// A critical point and its line.
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalLine {
    /// The GVD cell.
    pub point: (usize, usize),
    /// The two obstacle cells it joins.
    pub ends: [(i32, i32); 2],
}

/// Whether GVD cell `(x, y)` is a saddle of the clearance along the skeleton: a doorway.
fn is_saddle(
    field: &DistanceField,
    skeleton: &CellSet,
    (x, y): (usize, usize),
    window: usize,
) -> bool {
    let w = field.width();
    let d = field.squared(x, y);
    // A doorway is a saddle of the clearance along the path through it: walk both
    // ways (stopping at junctions), and require no narrower cell on either side within
    // the window (ties: the first in order), and each side to go on for half of it.
    let here = (x, y);
    let nbrs: Vec<(usize, usize)> = skeleton.neighbours8(x, y).collect();
    if nbrs.len() != 2 {
        return false;
    }
    let mut saddle = true;
    for &first in &nbrs {
        let (mut prev, mut cur) = (here, first);
        let mut steps = 1;
        loop {
            let dc = field.squared(cur.0, cur.1);
            if dc < d || (dc == d && (cur.1 * w + cur.0) < (y * w + x)) {
                saddle = false;
                break;
            }
            if steps >= window {
                break;
            }
            let next: Vec<(usize, usize)> = skeleton
                .neighbours8(cur.0, cur.1)
                .filter(|&q| q != prev && q != here)
                .collect();
            match next.len() {
                1 => {
                    prev = cur;
                    cur = next[0];
                    steps += 1;
                }
                0 => {
                    // A dead end close by: no room behind this side.
                    if steps < window / 2 {
                        saddle = false;
                    }
                    break;
                }
                _ => break,
            }
        }
        if !saddle {
            break;
        }
    }
    saddle
}

/// Whether GVD cell `p` is a corridor's mouth: along the skeleton, on one side the
/// clearance stays within 5 % of `p`'s for `plateau` cells (a corridor), and on the other
/// the next cell is wider and the clearance passes `rise` times `p`'s within twice `p`'s
/// clearance (a hall opens); walks stop at junctions.
fn is_mouth(
    field: &DistanceField,
    skeleton: &CellSet,
    p: (usize, usize),
    plateau: usize,
    rise: f64,
) -> bool {
    let nbrs: Vec<(usize, usize)> = skeleton.neighbours8(p.0, p.1).collect();
    if nbrs.len() != 2 {
        return false;
    }
    let d = field.distance(p.0, p.1);
    // Walks the skeleton from `first`, away from `p`, for up to `steps` cells while
    // `go(clearance)` holds; returns the cells walked and whether `go` failed.
    let walk = |first: (usize, usize), steps: usize, go: &dyn Fn(f64) -> bool| -> (usize, bool) {
        let (mut prev, mut cur) = (p, first);
        for walked in 0..steps {
            if !go(field.distance(cur.0, cur.1)) {
                return (walked, true);
            }
            let mut next = None;
            let mut count = 0;
            for q in skeleton.neighbours8(cur.0, cur.1) {
                if q != prev && q != p {
                    next = Some(q);
                    count += 1;
                }
            }
            match (count, next) {
                (1, Some(q)) => {
                    prev = cur;
                    cur = q;
                }
                _ => return (walked + 1, false),
            }
        }
        (steps, false)
    };
    let reach = (2.0 * d).ceil() as usize + 2;
    [(nbrs[0], nbrs[1]), (nbrs[1], nbrs[0])]
        .iter()
        .any(|&(corridor, hall)| {
            field.distance(hall.0, hall.1) > d
                && walk(corridor, plateau, &|c| c <= d * 1.05 && c >= d / 1.05) == (plateau, false)
                && walk(hall, reach, &|c| c < d * rise).1
        })
}

/// The critical points of a skeleton.
pub fn critical_lines(
    field: &DistanceField,
    skeleton: &CellSet,
    resolution: f64,
    params: &SegmentationParams,
) -> Vec<CriticalLine> {
    // Rounded, not floored: a 1.2 m door at 5 cm is 12 cells, 144 cells², and
    // (0.6 / 0.05)² is 143.999… in floating point.
    let max_sq = ((params.max_door_width / 2.0 / resolution).powi(2) + 1e-6).floor() as u64;
    let window = (params.window / resolution).ceil() as usize;
    let max_mouth_sq = ((params.max_mouth_width / 2.0 / resolution).powi(2) + 1e-6).floor() as u64;
    let plateau = (params.mouth_plateau / resolution).ceil() as usize;
    let mut lines = Vec::new();
    for (x, y) in skeleton.iter() {
        let d = field.squared(x, y);
        let door = d <= max_sq && is_saddle(field, skeleton, (x, y), window);
        let mouth = !door
            && d <= max_mouth_sq
            && is_mouth(field, skeleton, (x, y), plateau, params.mouth_rise);
        if !(door || mouth) {
            continue;
        }
        lines.extend(line_through(field, (x, y), params.min_opening_angle));
    }
    if params.side_corridors {
        lines.extend(side_corridor_cuts(field, skeleton, resolution, params));
    }
    lines
}

/// The critical line through GVD cell `(x, y)`: to its own nearest obstacle, and to the
/// one among its neighbours' nearest farthest from that; none if the two directions are
/// less than `min_angle` degrees apart (not opposite sides of a passage).
fn line_through(
    field: &DistanceField,
    (x, y): (usize, usize),
    min_angle: f64,
) -> Option<CriticalLine> {
    let w = field.width();
    // The two obstacles: its own nearest, and among its neighbours' nearest the one
    // farthest from that.
    let o1 = field.nearest(x, y);
    let mut o2 = o1;
    let mut best = 0i64;
    for &(dx, dy) in &NEIGHBOURS8 {
        let (nx, ny) = (x as i64 + dx, y as i64 + dy);
        if nx < 0 || ny < 0 || nx >= w as i64 || ny >= field.height() as i64 {
            continue;
        }
        let o = field.nearest(nx as usize, ny as usize);
        let sep = i64::from(o.0 - o1.0).pow(2) + i64::from(o.1 - o1.1).pow(2);
        if sep > best {
            best = sep;
            o2 = o;
        }
    }
    let (v1, v2) = (
        (f64::from(o1.0) - x as f64, f64::from(o1.1) - y as f64),
        (f64::from(o2.0) - x as f64, f64::from(o2.1) - y as f64),
    );
    let cos = (v1.0 * v2.0 + v1.1 * v2.1) / ((v1.0.hypot(v1.1)) * (v2.0.hypot(v2.1))).max(1e-9);
    if cos.acos().to_degrees() < min_angle {
        return None;
    }
    Some(CriticalLine {
        point: (x, y),
        ends: [o1, o2],
    })
}

/// Cuts where a side corridor leaves a straight one at a T-junction. At a junction of
/// exactly three skeleton paths, each path is followed out of the junction's largest free
/// disc to its *exit* (the first cell farther from the junction's cell than the
/// junction's clearance). The junction joins three corridors if every exit is wider than
/// a door ([`SegmentationParams::max_door_width`]: a doorway is the saddle rule's) and no
/// wider than a corridor mouth ([`SegmentationParams::max_mouth_width`]: a hall). If two
/// of the paths go on straight through (at least [`THROUGH_ANGLE`] degrees apart) and the
/// third leaves both at no more than [`SIDE_ANGLE`], and that third is an even corridor
/// (its clearance within [`BRANCH_EVEN`] of its exit's for
/// [`SegmentationParams::mouth_plateau`], or up to the next junction's disc if that comes
/// first), the third is cut at its exit: the corridor it starts is a place of its own,
/// the straight one goes on through the junction.
fn side_corridor_cuts(
    field: &DistanceField,
    skeleton: &CellSet,
    resolution: f64,
    params: &SegmentationParams,
) -> Vec<CriticalLine> {
    let plateau = (params.mouth_plateau / resolution).ceil() as usize;
    let widest = params.max_mouth_width / 2.0 / resolution;
    let door = params.max_door_width / 2.0 / resolution;
    let junctions = crate::topology::junctions(skeleton, field);
    let junction_cells: std::collections::HashSet<(usize, usize)> =
        junctions.iter().map(|j| j.cell).collect();
    let far = |a: (usize, usize), b: (usize, usize), r: f64| {
        (a.0 as f64 - b.0 as f64).hypot(a.1 as f64 - b.1 as f64) > r
    };
    // Whether `path` is an even corridor from its exit `e` on.
    let even = |path: &[(usize, usize)], e: usize| {
        let de = field.distance(path[e].0, path[e].1);
        let last = path[path.len() - 1];
        let next_disc = if junction_cells.contains(&last) {
            field.distance(last.0, last.1)
        } else {
            0.0
        };
        let stretch = path[e..]
            .iter()
            .take_while(|&&c| far(c, last, next_disc))
            .take(plateau + 1);
        let (mut n, mut alike) = (0, true);
        for &(x, y) in stretch {
            let c = field.distance(x, y);
            n += 1;
            alike &= c <= de * BRANCH_EVEN && c >= de / BRANCH_EVEN;
        }
        alike && (n > plateau || (next_disc > 0.0 && n > 0))
    };
    // Degrees between two directions given in radians.
    let apart =
        |a: f64, b: f64| world_model::execution::angle_diff(a.to_degrees(), b.to_degrees()).abs();
    let mut lines = Vec::new();
    for j in &junctions {
        if j.branches.len() != 3 {
            continue;
        }
        let dj = field.distance(j.cell.0, j.cell.1);
        // Each path's exit (index) and direction, if it is a corridor's there.
        let exits: Vec<(usize, f64)> = j
            .branches
            .iter()
            .filter_map(|path| {
                let e = path.iter().position(|&c| far(c, j.cell, dj))?;
                let (x, y) = path[e];
                let de = field.distance(x, y);
                (de > door && de <= widest).then(|| {
                    let angle = (y as f64 - j.cell.1 as f64).atan2(x as f64 - j.cell.0 as f64);
                    (e, angle)
                })
            })
            .collect();
        if exits.len() != 3 {
            continue;
        }
        for side in 0..3 {
            let (p, q) = ((side + 1) % 3, (side + 2) % 3);
            if apart(exits[p].1, exits[q].1) >= THROUGH_ANGLE
                && apart(exits[side].1, exits[p].1) <= SIDE_ANGLE
                && apart(exits[side].1, exits[q].1) <= SIDE_ANGLE
                && even(&j.branches[side], exits[side].0)
            {
                let cell = j.branches[side][exits[side].0];
                lines.extend(line_through(field, cell, params.min_opening_angle));
            }
        }
    }
    lines
}

/// How far a side corridor's clearance may vary along its even stretch, as a factor.
const BRANCH_EVEN: f64 = 1.1;
/// Least angle between the two paths of a corridor going on through a junction, degrees.
const THROUGH_ANGLE: f64 = 150.0;
/// Largest angle between a side corridor and either way of the one it leaves, degrees.
const SIDE_ANGLE: f64 = 120.0;

/// Cells of the straight line from `a` to `b` (Bresenham), clipped to the grid.
fn raster(a: (i32, i32), b: (i32, i32), w: usize, h: usize, out: &mut Vec<usize>) {
    let (a, b) = (
        (i64::from(a.0), i64::from(a.1)),
        (i64::from(b.0), i64::from(b.1)),
    );
    out.extend(
        crate::occupancy::line_cells(a, b)
            .filter(|&(x, y)| x >= 0 && y >= 0 && (x as usize) < w && (y as usize) < h)
            .map(|(x, y)| y as usize * w + x as usize),
    );
}

/// Segments the grid's free space into rooms; `skeleton` is the pruned GVD
/// ([`crate::topology::pruned_skeleton`]): on the raw one, branches into corners are
/// narrower than any door.
pub fn segment_rooms(
    grid: &OccupancyGrid,
    field: &DistanceField,
    skeleton: &CellSet,
    params: &SegmentationParams,
) -> (Labels, Vec<CriticalLine>) {
    let (w, h) = (grid.width(), grid.height());
    let lines = critical_lines(field, skeleton, grid.resolution, params);
    let mut barrier = vec![false; w * h];
    let mut cells = Vec::new();
    for l in &lines {
        let p = (l.point.0 as i32, l.point.1 as i32);
        cells.clear();
        raster(p, l.ends[0], w, h, &mut cells);
        raster(p, l.ends[1], w, h, &mut cells);
        for &i in &cells {
            barrier[i] = true;
        }
    }
    if params.max_opening > 0.0 {
        // Openings: walls continued across wide gaps to another wall's end, furniture
        // standing free left out.
        let island_cells = (params.max_island_area / grid.resolution.powi(2)).ceil() as usize;
        let walls = thickness::without_islands(grid, island_cells);
        let ends = wall_ends::wall_ends(&walls);
        for (a, b) in wall_ends::openings(&walls, &ends, params.max_opening) {
            cells.clear();
            raster(a, b, w, h, &mut cells);
            for &i in &cells {
                barrier[i] = true;
            }
        }
    }
    // Regions: 4-connected free cells off the barriers. Cells that are not such (walls,
    // barriers) hold CLOSED until the end, so one look-up tells a cell to flood.
    const CLOSED: u32 = u32::MAX;
    let mut label: Vec<u32> = grid
        .cells()
        .iter()
        .zip(&barrier)
        .map(|(&c, &b)| if c == 0 && !b { 0 } else { CLOSED })
        .collect();
    let mut count = 0u32;
    let mut stack: Vec<(u32, u32)> = Vec::new();
    for start in 0..w * h {
        if label[start] != 0 {
            continue;
        }
        count += 1;
        label[start] = count;
        stack.push(((start % w) as u32, (start / w) as u32));
        while let Some((x, y)) = stack.pop() {
            let (x, y) = (x as usize, y as usize);
            let i = y * w + x;
            // The neighbours in the order left, right, down, up.
            if x > 0 && label[i - 1] == 0 {
                label[i - 1] = count;
                stack.push(((x - 1) as u32, y as u32));
            }
            if x + 1 < w && label[i + 1] == 0 {
                label[i + 1] = count;
                stack.push(((x + 1) as u32, y as u32));
            }
            if y > 0 && label[i - w] == 0 {
                label[i - w] = count;
                stack.push((x as u32, (y - 1) as u32));
            }
            if y + 1 < h && label[i + w] == 0 {
                label[i + w] = count;
                stack.push((x as u32, (y + 1) as u32));
            }
        }
    }
    // Barrier cells that are free join a neighbouring region (in cell order, so a barrier
    // cell may join through one that joined before it).
    for i in 0..w * h {
        if label[i] != CLOSED {
            continue;
        }
        if !barrier[i] || !grid.is_free(i % w, i / w) {
            label[i] = 0;
            continue;
        }
        let (x, y) = (i % w, i / w);
        let joined = neighbours4(x, y, w, h)
            .map(|(nx, ny)| label[ny * w + nx])
            .find(|&l| l != 0 && l != CLOSED);
        label[i] = joined.unwrap_or(0);
    }
    if params.width_ratio > 0.0 {
        let widths = width_regions(grid, params);
        intersect(&mut label, &mut count, &widths);
    }
    merge_regions(
        &mut label,
        count,
        field,
        (params.min_room_area / grid.resolution.powi(2)) as usize,
    );
    (Labels::from_vec(w, h, label), lines)
}

/// A region with two neighbours whose area is at most this many times the square of its
/// shorter border is a piece of a passage, not a room: no longer than about twice as
/// wide as where it is entered and left (the stretch of corridor between two cuts).
const PASSAGE_PIECE: usize = 2;

/// Merges regions that are not rooms into a neighbour, one at a time, until none is
/// left: first regions smaller than `min_cells` (smallest first) into the neighbour
/// with the longest shared border; then pieces of passage ([`PASSAGE_PIECE`], smallest
/// first) into the neighbour whose mean clearance is nearest theirs (a corridor's piece
/// into the corridor, not into the hall it opens onto). Areas, clearances and borders
/// are counted once; merging updates them.
fn merge_regions(label: &mut [u32], count: u32, field: &DistanceField, min_cells: usize) {
    let (w, h) = (field.width(), field.height());
    let n = count as usize + 1;
    let mut area = vec![0usize; n];
    let mut clearance = vec![0f64; n];
    let mut border: Vec<FxHashMap<u32, usize>> = vec![FxHashMap::default(); n];
    for y in 0..h {
        for x in 0..w {
            let a = label[y * w + x];
            if a == 0 {
                continue;
            }
            area[a as usize] += 1;
            clearance[a as usize] += field.distance(x, y);
            for (nx, ny) in [(x + 1, y), (x, y + 1)] {
                if nx < w && ny < h {
                    let b = label[ny * w + nx];
                    if b != 0 && b != a {
                        *border[a as usize].entry(b).or_default() += 1;
                        *border[b as usize].entry(a).or_default() += 1;
                    }
                }
            }
        }
    }
    let mut into: Vec<u32> = (0..n as u32).collect();
    let mut alive: Vec<bool> = (0..n).map(|r| r > 0 && area[r] > 0).collect();
    let mean = |clearance: &[f64], area: &[usize], r: usize| clearance[r] / area[r] as f64;
    loop {
        // The smallest region below the limit that has a neighbour (ties: lowest label).
        let small = (1..n)
            .filter(|&r| alive[r] && area[r] < min_cells && !border[r].is_empty())
            .min_by_key(|&r| (area[r], r));
        let (r, to) = if let Some(r) = small {
            let to = *border[r]
                .iter()
                .max_by_key(|&(&b, &len)| (len, std::cmp::Reverse(b)))
                .map(|(b, _)| b)
                .expect("a neighbour");
            (r, to)
        } else {
            let piece = (1..n)
                .filter(|&r| {
                    alive[r]
                        && border[r].len() == 2
                        && area[r] <= PASSAGE_PIECE * border[r].values().min().unwrap().pow(2)
                })
                .min_by_key(|&r| (area[r], r));
            let Some(r) = piece else { break };
            let c = mean(&clearance, &area, r);
            let alike = |b: u32| (mean(&clearance, &area, b as usize) / c).ln().abs();
            let to = *border[r]
                .keys()
                .min_by(|&&a, &&b| alike(a).total_cmp(&alike(b)).then(a.cmp(&b)))
                .expect("two neighbours");
            (r, to)
        };
        let edges = std::mem::take(&mut border[r]);
        for (b, len) in edges {
            border[b as usize].remove(&(r as u32));
            if b != to {
                *border[b as usize].entry(to).or_default() += len;
                *border[to as usize].entry(b).or_default() += len;
            }
        }
        area[to as usize] += area[r];
        clearance[to as usize] += clearance[r];
        alive[r] = false;
        into[r] = to;
    }
    let resolve = |mut r: u32| {
        while into[r as usize] != r {
            r = into[r as usize];
        }
        r
    };
    for l in label.iter_mut() {
        if *l != 0 {
            *l = resolve(*l);
        }
    }
}

/// Cells of the width computation are about this size, metres (the map's cells grouped
/// in blocks): widths of rooms and corridors need no finer grid, and it is four times
/// fewer cells at 5 cm.
const WIDTH_CELL: f64 = 0.1;

/// At most about this many blocks: larger maps get larger blocks. Painting the discs of
/// the local thickness costs the sum of their areas, which in one wide open hall grows
/// faster than its area (about 0.4 G cell updates for a hall of a million blocks).
const MAX_WIDTH_BLOCKS: f64 = (1u64 << 20) as f64;

/// The regions of alike width ([`crate::thickness`]) of the free space, small islands
/// ignored, on a grid of [`WIDTH_CELL`] blocks, larger when there would be more than
/// [`MAX_WIDTH_BLOCKS`] (a block is free when all its cells are);
/// every free cell of the map gets the region of its block, or (cells whose block holds
/// an obstacle) that of a free cell beside it, breadth-first; 0 on obstacles.
fn width_regions(grid: &OccupancyGrid, params: &SegmentationParams) -> Vec<u32> {
    let (w, h) = (grid.width(), grid.height());
    let k = ((WIDTH_CELL / grid.resolution).round() as usize)
        .max(((w * h) as f64 / MAX_WIDTH_BLOCKS).sqrt().ceil() as usize)
        .max(1);
    let (cw, ch) = (w.div_ceil(k), h.div_ceil(k));
    let coarse = blocks(grid, k);
    let cells = grid.cells();
    let island_cells = (params.max_island_area / coarse.resolution.powi(2)).ceil() as usize;
    let cleaned = thickness::without_islands(&coarse, island_cells);
    let field = DistanceField::of_free_space(&cleaned);
    let mut t = thickness::local_thickness(&cleaned, &field);
    // Widths are measured without the islands; the regions cover the free blocks.
    for (v, &c) in t.iter_mut().zip(coarse.cells()) {
        if c != 0 {
            *v = 0.0;
        }
    }
    let (mut blocks, count) = thickness::basins(cw, ch, &t);
    thickness::join_alike(
        (cw, ch),
        &field,
        &t,
        &mut blocks,
        count,
        params.passage_ratio as f32,
        params.width_ratio as f32,
    );
    let mut label = vec![0u32; w * h];
    for y in 0..h {
        let row = &blocks[(y / k) * cw..(y / k + 1) * cw];
        // k cells of the map's row per block (no division per cell).
        for ((ls, cs), &b) in label[y * w..(y + 1) * w]
            .chunks_mut(k)
            .zip(cells[y * w..(y + 1) * w].chunks(k))
            .zip(row)
        {
            for (l, &c) in ls.iter_mut().zip(cs) {
                if c == 0 {
                    *l = b;
                }
            }
        }
    }
    // Breadth-first from the labelled cells beside free cells left without one.
    let mut queue = Vec::new();
    for i in 0..w * h {
        if cells[i] != 0 || label[i] != 0 {
            continue;
        }
        let (x, y) = (i % w, i / w);
        let beside = neighbours4(x, y, w, h).find(|&(nx, ny)| label[ny * w + nx] != 0);
        if let Some((nx, ny)) = beside {
            label[i] = label[ny * w + nx];
            queue.push(i as u32);
        }
    }
    let mut next = 0;
    while next < queue.len() {
        let i = queue[next] as usize;
        next += 1;
        let (x, y) = (i % w, i / w);
        for (nx, ny) in neighbours4(x, y, w, h) {
            if label[ny * w + nx] == 0 && grid.is_free(nx, ny) {
                label[ny * w + nx] = label[i];
                queue.push((ny * w + nx) as u32);
            }
        }
    }
    label
}

/// Replaces `label` (1..=count) by its intersection with `other`: a cell's region is the
/// pair of its two labels, renumbered 1..; cells 0 in both stay 0.
fn intersect(label: &mut [u32], count: &mut u32, other: &[u32]) {
    let mut pairs: FxHashMap<(u32, u32), u32> = FxHashMap::default();
    let mut last = ((u32::MAX, u32::MAX), 0);
    for (l, &o) in label.iter_mut().zip(other) {
        if *l == 0 && o == 0 {
            continue;
        }
        let key = (*l, o);
        if key != last.0 {
            let next = pairs.len() as u32 + 1;
            last = (key, *pairs.entry(key).or_insert(next));
        }
        *l = last.1;
    }
    *count = pairs.len() as u32;
}

/// The grid in blocks of `k × k` cells: a block is free when all its cells are (blocks
/// past the grid's edge are obstacles).
fn blocks(grid: &OccupancyGrid, k: usize) -> OccupancyGrid {
    let (w, h) = (grid.width(), grid.height());
    let (cw, ch) = (w.div_ceil(k), h.div_ceil(k));
    let mut coarse = OccupancyGrid::filled(cw, ch, grid.resolution * k as f64, 0);
    let cells = grid.cells();
    for cy in 0..ch {
        for cx in 0..cw {
            let (x0, y0) = (cx * k, cy * k);
            let blocked = x0 + k > w
                || y0 + k > h
                || (y0..y0 + k).any(|y| cells[y * w + x0..y * w + x0 + k].iter().any(|&c| c != 0));
            if blocked {
                coarse.set(cx, cy, 100);
            }
        }
    }
    coarse
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 5 m hall (label 1), a stretch `len` cells long and `wide` cells wide leaving its
    /// east side (2), and a 2 m corridor running north–south past the stretch's end (3);
    /// the stretch's first and last columns are walls but for `door` cells in the middle;
    /// the labels are cut by hand at the stretch's ends.
    fn hall_stretch_corridor(len: usize, wide: usize, door: usize) -> (DistanceField, Vec<u32>) {
        let (x0, x1) = (101, 101 + len);
        let (y0, y1) = (51 - wide / 2, 51 - wide / 2 + wide);
        let (d0, d1) = (51 - door / 2, 51 - door / 2 + door);
        let w = x1 + 41;
        let grid = OccupancyGrid::from_fn(w, 102, |x, y| {
            let hall = (1..x0).contains(&x) && (1..101).contains(&y);
            let jamb = (x == x0 || x == x1 - 1) && !(d0..d1).contains(&y);
            let stretch = (x0..x1).contains(&x) && (y0..y1).contains(&y) && !jamb;
            let corridor = (x1..x1 + 40).contains(&x) && (1..101).contains(&y);
            !(hall || stretch || corridor)
        });
        let label = (0..w * 102)
            .map(|i| match (i % w, grid.is_free(i % w, i / w)) {
                (_, false) => 0,
                (x, _) if x < x0 => 1,
                (x, _) if x < x1 => 2,
                _ => 3,
            })
            .collect();
        (DistanceField::of_free_space(&grid), label)
    }

    fn regions(label: &[u32]) -> Vec<u32> {
        let mut r: Vec<u32> = label.iter().copied().filter(|&l| l != 0).collect();
        r.sort_unstable();
        r.dedup();
        r
    }

    #[test]
    fn a_stretch_of_passage_joins_the_corridor_not_the_hall() {
        // 2 m long, 1.5 m wide, open at both ends: a piece of passage, alike in width to
        // the corridor, not to the hall.
        let (field, mut label) = hall_stretch_corridor(40, 30, 30);
        merge_regions(&mut label, 3, &field, 800);
        assert_eq!(regions(&label), [1, 3]);
        let w = field.width();
        assert_eq!(label[51 * w + 120], 3, "the stretch is the corridor's");
    }

    #[test]
    fn a_room_with_two_doors_stays() {
        // 3 m × 3 m, entered and left through 1 m doors: a room, though it has two
        // neighbours (and, were its sides open, it would be a passage's piece).
        let (field, mut label) = hall_stretch_corridor(60, 60, 20);
        merge_regions(&mut label, 3, &field, 800);
        assert_eq!(regions(&label), [1, 2, 3]);
        let (field, mut label) = hall_stretch_corridor(60, 60, 60);
        merge_regions(&mut label, 3, &field, 800);
        assert_eq!(regions(&label), [1, 3]);
    }
}
