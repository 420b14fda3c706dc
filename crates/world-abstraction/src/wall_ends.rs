//! Openings in walls: where a straight wall ends (a *wall end*, a jamb) and, straight on
//! past a gap, another wall ends too, the gap is an opening — a room's wide entrance that
//! is no narrower than the space on either side, so neither the clearance (doorways) nor
//! the widths ([`crate::thickness`]) see it. The line that continues the wall across the
//! gap closes it, as a ground truth's door lines do.
//!
//! A wall end is an obstacle cell beside free space whose surroundings (a disc of
//! [`WINDOW`] metres) are mostly free, whose obstacle cells there lie on one side of it
//! (their mean offset at least [`MIN_OFFSET`] of the radius) and along a line (their
//! covariance's eigenvalues at least [`MIN_ANISOTROPY`] apart): the end of a thin
//! obstacle. Its direction points out of it, and it records how far the obstacle runs on
//! straight behind it. An opening is cut from an end with [`MIN_WALL`] metres of straight
//! wall behind it (a wall, not a corner or a piece of furniture) straight on to the first
//! obstacle, when that is another end (of any length: a short stub of wall across a room's
//! entrance is one); each end takes part in one opening only, the shortest, so two
//! doorways facing each other across a corridor close the doorways and not the corridor.
//! Obstacles are those of the grid given: free-standing furniture should be left out
//! first ([`crate::thickness::without_islands`]).

use crate::occupancy::OccupancyGrid;
use rustc_hash::FxHashMap;

/// Radius of the disc a wall end is judged in, metres.
pub const WINDOW: f64 = 0.6;
/// Least free share of that disc (a thin wall's end leaves most of it free).
pub const MIN_FREE_SHARE: f64 = 0.65;
/// Least length of the obstacle cells' mean offset, as a share of the radius: they lie to
/// one side.
pub const MIN_OFFSET: f64 = 0.3;
/// Least ratio of the obstacle cells' two principal variances: they lie along a line.
pub const MIN_ANISOTROPY: f64 = 3.0;
/// Least length of straight wall behind a wall end, metres.
pub const MIN_WALL: f64 = 1.0;
/// Narrowest opening, metres: narrower gaps are doorways, which critical lines cut.
pub const MIN_OPENING: f64 = 0.5;
/// How near to another wall end the continued wall must arrive, metres.
pub const END_TOLERANCE: f64 = 0.3;

/// The end of a thin obstacle: of a wall when [`WallEnd::wall`] reaches [`MIN_WALL`].
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct WallEnd {
    /// The obstacle cell.
    pub cell: (i64, i64),
    /// Unit vector along the wall, out of it.
    pub direction: (f64, f64),
    /// Length of straight wall behind the end, metres, up to [`MIN_WALL`].
    pub wall: f64,
}

/// The ends of thin obstacles in `walls`, at most one within [`WINDOW`] of another (the
/// most one-sided kept).
pub fn wall_ends(walls: &OccupancyGrid) -> Vec<WallEnd> {
    let (w, h) = (walls.width() as i64, walls.height() as i64);
    let r = (WINDOW / walls.resolution).round().max(2.0) as i64;
    let min_wall = MIN_WALL / walls.resolution;
    let mut disc = Disc::new(walls, r);
    let mut candidates: Vec<(f64, WallEnd)> = Vec::new();
    for y in 0..h {
        disc.reach_row(y);
        for x in 0..w {
            let border = obstacle(walls, x, y)
                && [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)]
                    .iter()
                    .any(|&(a, b)| !obstacle(walls, a, b));
            if !border {
                continue;
            }
            let Some((offset, (mx, my), n)) = disc.obstacles_aside(x, y) else {
                continue;
            };
            let Some((ux, uy)) = disc.wall_direction(x, y, (mx, my), n) else {
                continue;
            };
            let behind = wall_behind(walls, (x, y), (ux, uy), min_wall);
            candidates.push((
                offset,
                WallEnd {
                    cell: (x, y),
                    direction: (ux, uy),
                    wall: behind * walls.resolution,
                },
            ));
        }
    }
    thin_out(candidates, r)
}

/// The disc of radius `r` cells a wall end is judged in, and the running counts of free
/// cells of the rows it covers.
struct Disc<'a> {
    walls: &'a OccupancyGrid,
    r: i64,
    /// The disc's half-width on each row, and its cells.
    spans: Vec<i64>,
    cells: i64,
    /// free_before[y][x]: the free cells of row y left of x; free_x_before: their x sum.
    /// Only the disc's 2r + 1 rows around the row being scanned are kept (row y in slot
    /// y mod 2r + 1), each computed as the scan reaches r rows before it.
    slots: usize,
    stride: usize,
    free_before: Vec<u32>,
    free_x_before: Vec<u64>,
}

impl<'a> Disc<'a> {
    fn new(walls: &'a OccupancyGrid, r: i64) -> Disc<'a> {
        let spans: Vec<i64> = (-r..=r)
            .map(|dy: i64| ((r * r - dy * dy) as f64).sqrt() as i64)
            .collect();
        let slots = (2 * r + 1) as usize;
        let stride = walls.width() + 1;
        let mut disc = Disc {
            walls,
            r,
            cells: spans.iter().map(|s| 2 * s + 1).sum(),
            spans,
            slots,
            stride,
            free_before: vec![0u32; slots * stride],
            free_x_before: vec![0u64; slots * stride],
        };
        for y in 0..(r as usize).min(walls.height()) {
            disc.prefix_row(y);
        }
        disc
    }

    fn prefix_row(&mut self, y: usize) {
        let at = (y % self.slots) * self.stride;
        for x in 0..self.walls.width() {
            let free = self.walls.is_free(x, y);
            self.free_before[at + x + 1] = self.free_before[at + x] + u32::from(free);
            self.free_x_before[at + x + 1] =
                self.free_x_before[at + x] + if free { x as u64 } else { 0 };
        }
    }

    /// Ready to scan row `y`: the row `r` ahead of it counted.
    fn reach_row(&mut self, y: i64) {
        if y + self.r < self.walls.height() as i64 {
            self.prefix_row((y + self.r) as usize);
        }
    }

    /// The disc's free share and its obstacles' mean offset, from the rows' running
    /// counts and x sums of free cells (cells outside the map are obstacles): the
    /// offset's length, the offset and the obstacles' count, when the disc is free
    /// enough and its obstacles lie enough to one side.
    fn obstacles_aside(&self, x: i64, y: i64) -> Option<(f64, (f64, f64), i64)> {
        let (w, h) = (self.walls.width() as i64, self.walls.height() as i64);
        let (mut free, mut n, mut sx, mut sy) = (0i64, 0i64, 0i64, 0i64);
        for (dy, &span) in (-self.r..=self.r).zip(&self.spans) {
            let yy = y + dy;
            let (lo, hi) = (x - span, x + span + 1);
            // Sum of dx over the row's cells, all of them obstacles until shown free.
            let mut row_free = 0i64;
            let mut row_free_dx = 0i64;
            if (0..h).contains(&yy) {
                let at = (yy as usize % self.slots) * self.stride;
                let (clo, chi) = (lo.max(0), hi.min(w));
                if clo < chi {
                    let (clo, chi) = (at + clo as usize, at + chi as usize);
                    row_free = i64::from(self.free_before[chi] - self.free_before[clo]);
                    row_free_dx =
                        (self.free_x_before[chi] - self.free_x_before[clo]) as i64 - x * row_free;
                }
            }
            let row_obstacles = 2 * span + 1 - row_free;
            free += row_free;
            n += row_obstacles;
            // The row's dx sum is 0 (symmetric span), so its obstacles' is minus its
            // free cells'.
            sx -= row_free_dx;
            sy += dy * row_obstacles;
        }
        if (free as f64 / self.cells as f64) < MIN_FREE_SHARE || n == 0 {
            return None;
        }
        let nf = n as f64;
        let (mx, my) = (sx as f64 / nf, sy as f64 / nf);
        let offset = mx.hypot(my);
        (offset >= MIN_OFFSET * self.r as f64).then_some((offset, (mx, my), n))
    }

    /// The direction of the wall out of its end, from the second moments of the disc's
    /// `n` obstacles about their mean `(mx, my)` (pointing away from the obstacles'
    /// side), when they are long enough against their width to be a wall.
    fn wall_direction(&self, x: i64, y: i64, (mx, my): (f64, f64), n: i64) -> Option<(f64, f64)> {
        let (mut sxx, mut sxy, mut syy) = (0i64, 0i64, 0i64);
        for (dy, &span) in (-self.r..=self.r).zip(&self.spans) {
            for dx in -span..=span {
                if obstacle(self.walls, x + dx, y + dy) {
                    sxx += dx * dx;
                    sxy += dx * dy;
                    syy += dy * dy;
                }
            }
        }
        let nf = n as f64;
        let (cxx, cxy, cyy) = (
            sxx as f64 / nf - mx * mx,
            sxy as f64 / nf - mx * my,
            syy as f64 / nf - my * my,
        );
        let half_trace = (cxx + cyy) / 2.0;
        let spread = (half_trace * half_trace - (cxx * cyy - cxy * cxy))
            .max(0.0)
            .sqrt();
        if half_trace + spread < MIN_ANISOTROPY * (half_trace - spread).max(1e-9) {
            return None;
        }
        let theta = 0.5 * (2.0 * cxy).atan2(cxx - cyy);
        let (ux, uy) = (theta.cos(), theta.sin());
        Some(if ux * mx + uy * my > 0.0 {
            (-ux, -uy)
        } else {
            (ux, uy)
        })
    }
}

/// How far, in cells up to `min_wall`, the wall runs on straight behind the end at
/// `(x, y)` pointing `(ux, uy)` (a cell off the line allowed).
fn wall_behind(
    walls: &OccupancyGrid,
    (x, y): (i64, i64),
    (ux, uy): (f64, f64),
    min_wall: f64,
) -> f64 {
    let mut behind = 0.0;
    while behind < min_wall {
        let (bx, by) = (
            x as f64 - ux * (behind + 1.0),
            y as f64 - uy * (behind + 1.0),
        );
        let on = [0.0, 1.0, -1.0].iter().any(|&o| {
            obstacle(
                walls,
                (bx - uy * o).round() as i64,
                (by + ux * o).round() as i64,
            )
        });
        if !on {
            break;
        }
        behind += 1.0;
    }
    behind
}

/// The candidates kept, most offset first, none within `r` cells of one kept before.
fn thin_out(mut candidates: Vec<(f64, WallEnd)>, r: i64) -> Vec<WallEnd> {
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cell.cmp(&b.1.cell)));
    let mut kept: Vec<WallEnd> = Vec::new();
    let mut near = Buckets::new(r);
    for (_, end) in candidates {
        let (x, y) = end.cell;
        if near
            .within(end.cell, r)
            .all(|k| (kept[k].cell.0 - x).pow(2) + (kept[k].cell.1 - y).pow(2) > r * r)
        {
            near.insert(end.cell, kept.len());
            kept.push(end);
        }
    }
    kept
}

/// Cells put in square buckets, to find those near a cell without looking at all.
struct Buckets {
    size: i64,
    cells: FxHashMap<(i64, i64), Vec<usize>>,
}

impl Buckets {
    fn new(size: i64) -> Buckets {
        Buckets {
            size: size.max(1),
            cells: FxHashMap::default(),
        }
    }

    fn insert(&mut self, (x, y): (i64, i64), id: usize) {
        let key = (x.div_euclid(self.size), y.div_euclid(self.size));
        self.cells.entry(key).or_default().push(id);
    }

    /// The ids of every cell within `reach` of `(x, y)` on both axes, and maybe some
    /// farther; in no particular order.
    fn within(&self, (x, y): (i64, i64), reach: i64) -> impl Iterator<Item = usize> + '_ {
        let s = self.size;
        let (x0, x1) = ((x - reach).div_euclid(s), (x + reach).div_euclid(s));
        let (y0, y1) = ((y - reach).div_euclid(s), (y + reach).div_euclid(s));
        (y0..=y1)
            .flat_map(move |by| (x0..=x1).map(move |bx| (bx, by)))
            .filter_map(|key| self.cells.get(&key))
            .flatten()
            .copied()
    }
}

/// Whether `(x, y)` is an obstacle of `walls`; outside the map is.
fn obstacle(walls: &OccupancyGrid, x: i64, y: i64) -> bool {
    x < 0
        || y < 0
        || x >= walls.width() as i64
        || y >= walls.height() as i64
        || !walls.is_free(x as usize, y as usize)
}

/// The openings: from each wall end straight on through free cells to the first obstacle,
/// when that is between [`MIN_OPENING`] and `max_opening` metres away and within
/// [`END_TOLERANCE`] of another wall end; each end in one opening only, the shortest (so
/// doorways facing each other across a corridor do not close the corridor). Each as the
/// two cells it joins.
pub fn openings(
    walls: &OccupancyGrid,
    ends: &[WallEnd],
    max_opening: f64,
) -> Vec<((i32, i32), (i32, i32))> {
    let obstacle = |x: i64, y: i64| obstacle(walls, x, y);
    let (min, max) = (
        MIN_OPENING / walls.resolution,
        max_opening / walls.resolution,
    );
    let reach = (END_TOLERANCE / walls.resolution).ceil() as i64;
    let tolerance = (END_TOLERANCE / walls.resolution).powi(2);
    let mut near = Buckets::new(reach);
    for (j, o) in ends.iter().enumerate() {
        near.insert(o.cell, j);
    }
    // Every candidate: its length, the end it starts from, the end it arrives at.
    let mut candidates: Vec<(f64, usize, usize, (i32, i32))> = Vec::new();
    for (i, end) in ends.iter().enumerate().filter(|(_, e)| e.wall >= MIN_WALL) {
        let ((x, y), (dx, dy)) = (end.cell, end.direction);
        let mut t = 1.0;
        while t <= max {
            let (cx, cy) = (
                (x as f64 + dx * t).round() as i64,
                (y as f64 + dy * t).round() as i64,
            );
            if obstacle(cx, cy) {
                // The nearest other end within the tolerance (ties: the first).
                let d2 = |j: usize| (ends[j].cell.0 - cx).pow(2) + (ends[j].cell.1 - cy).pow(2);
                let arrives = near
                    .within((cx, cy), reach)
                    .filter(|&j| j != i && d2(j) as f64 <= tolerance)
                    .min_by_key(|&j| (d2(j), j));
                if let (true, Some(j)) = (t >= min, arrives) {
                    candidates.push((t, i, j, (cx as i32, cy as i32)));
                }
                break;
            }
            t += 1.0;
        }
    }
    // Each end closes one opening, the shortest it is part of: where two doorways face
    // each other across a corridor, their ends close the doorways, not the corridor.
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut used = vec![false; ends.len()];
    let mut out = Vec::new();
    for (_, i, j, hit) in candidates {
        if used[i] || used[j] {
            continue;
        }
        used[i] = true;
        used[j] = true;
        let (x, y) = ends[i].cell;
        out.push(((x as i32, y as i32), hit));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wall_with_a_wide_gap_has_two_ends_facing_each_other_and_one_opening() {
        // A horizontal wall 3 cells thick at y = 50..53 from x = 30 to 230, with a gap
        // from x = 80 to 140 (3 m).
        let g = OccupancyGrid::from_fn(260, 100, |x, y| {
            (50..53).contains(&y) && (30..230).contains(&x) && !(80..140).contains(&x)
        });
        let ends = wall_ends(&g);
        let facing = |lo: i64, hi: i64, sign: f64| {
            ends.iter().any(|e| {
                (lo..=hi).contains(&e.cell.0) && e.direction.0 * sign > 0.99 && e.wall >= MIN_WALL
            })
        };
        assert!(facing(78, 80, 1.0) && facing(139, 141, -1.0), "{ends:?}");
        let cuts = openings(&g, &ends, 4.5);
        assert!(!cuts.is_empty());
        for (a, b) in &cuts {
            // Across the gap, along the wall; the walls' outer ends (whose rays reach the
            // map's edge, no wall end there) give none.
            assert!(
                (a.1 - b.1).abs() <= 1 && (55..=62).contains(&(a.0 - b.0).abs()),
                "{a:?} {b:?}"
            );
        }
        // Too wide for 2.5 m.
        assert!(openings(&g, &ends, 2.5).is_empty());
    }

    #[test]
    fn a_corner_and_a_short_block_end_no_straight_wall() {
        // An L of two walls meeting at a corner, and a free-standing 10 × 3 block.
        let g = OccupancyGrid::from_fn(200, 200, |x, y| {
            ((20..23).contains(&y) && (20..150).contains(&x))
                || ((20..23).contains(&x) && (20..150).contains(&y))
                || ((100..110).contains(&x) && (100..103).contains(&y))
        });
        let ends = wall_ends(&g);
        let long: Vec<_> = ends.iter().filter(|e| e.wall >= MIN_WALL).collect();
        // The two free ends of the L's arms only.
        assert_eq!(long.len(), 2, "{ends:?}");
        assert!(long.iter().all(|e| e.cell.0 >= 140 || e.cell.1 >= 140));
    }

    #[test]
    fn doorways_facing_each_other_across_a_corridor_do_not_close_it() {
        // A corridor from x = 40 to 77 (1.85 m), its walls broken at y = 100..125 by a
        // doorway on each side, each doorway's far side a room's wall running away from
        // the corridor at y = 125..128. The rooms' walls' ends face each other across the
        // corridor; each is also a doorway's end.
        let g = OccupancyGrid::from_fn(200, 200, |x, y| {
            let east_wall = (77..80).contains(&x) && y < 100;
            let west_wall = (37..40).contains(&x) && y < 100;
            let rooms = (125..128).contains(&y) && !(40..77).contains(&x);
            east_wall || west_wall || rooms
        });
        let cuts = openings(&g, &wall_ends(&g), 4.5);
        let across = |(a, b): &((i32, i32), (i32, i32))| (a.0 - b.0).abs() > 30;
        assert!(!cuts.iter().any(across), "the corridor is cut: {cuts:?}");
        // The two doorways are closed, each along its corridor wall.
        let doorways = cuts.iter().filter(|(a, b)| (a.1 - b.1).abs() >= 20).count();
        assert_eq!(doorways, 2, "{cuts:?}");
    }
}
