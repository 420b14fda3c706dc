//! The generalized Voronoi diagram (GVD) of the free space, as a one-cell-wide skeleton of
//! grid cells.
//!
//! A free cell is on the GVD when it has two distinct closest obstacles: some 4-neighbour's
//! nearest obstacle is far from its own (more than [`GvdParams::min_site_separation`]
//! cells apart, so that the two sides of one wall's noise do not count). Only cells whose
//! clearance exceeds the robot radius by one and a half cells are kept, so that the robot
//! fits there and on the straight lines between neighbouring cells. The band of such cells
//! is thinned to one cell with the Zhang–Suen algorithm, which keeps its connectivity.

use crate::distance::DistanceField;

/// Parameters of the GVD and of the node graph built on it.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct GvdParams {
    /// Robot radius, metres: the least clearance of every node and edge.
    pub robot_radius: f64,
    /// Distance between nodes placed along long GVD edges, metres.
    pub node_spacing: f64,
    /// A dead-end branch shorter than this factor times the clearance at its junction is a
    /// spur (a branch into a corner or wall noise) and is pruned.
    pub spur_factor: f64,
    /// Two closest obstacle cells at least this many cells apart make a GVD cell.
    pub min_site_separation: f64,
    /// Longest straight shortcut between two nodes of one room, or of two rooms through
    /// their door, metres (0: none; [`crate::shortcuts`]).
    pub shortcut_length: f64,
    /// Whether nodes are placed beside the obstacles' corners ([`crate::corners`]).
    pub corner_nodes: bool,
}

impl Default for GvdParams {
    fn default() -> Self {
        GvdParams {
            robot_radius: 0.2,
            node_spacing: 1.0,
            spur_factor: 1.5,
            min_site_separation: 3.0,
            shortcut_length: 8.0,
            corner_nodes: true,
        }
    }
}

/// A set of cells of a `width × height` grid.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CellSet {
    width: usize,
    height: usize,
    cells: Vec<bool>,
}

impl CellSet {
    /// An empty set.
    pub fn new(width: usize, height: usize) -> CellSet {
        CellSet {
            width,
            height,
            cells: vec![false; width * height],
        }
    }

    /// Width of the grid.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height of the grid.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Whether `(x, y)` is in the set; cells outside the grid are not.
    pub fn contains(&self, x: i64, y: i64) -> bool {
        x >= 0
            && y >= 0
            && (x as usize) < self.width
            && (y as usize) < self.height
            && self.cells[y as usize * self.width + x as usize]
    }

    /// Adds or removes `(x, y)`.
    pub fn set(&mut self, x: usize, y: usize, member: bool) {
        self.cells[y * self.width + x] = member;
    }

    /// Number of cells in the set.
    pub fn len(&self) -> usize {
        self.cells.iter().filter(|&&c| c).count()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        !self.cells.iter().any(|&c| c)
    }

    /// The cells in the set, row by row from the bottom.
    pub fn iter(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        let w = self.width;
        self.cells
            .iter()
            .enumerate()
            .filter(|(_, c)| **c)
            .map(move |(i, _)| (i % w, i / w))
    }

    /// The 8-neighbours of `(x, y)` in the set.
    pub fn neighbours8(&self, x: usize, y: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        NEIGHBOURS8.iter().filter_map(move |&(dx, dy)| {
            let (nx, ny) = (x as i64 + dx, y as i64 + dy);
            self.contains(nx, ny).then_some((nx as usize, ny as usize))
        })
    }
}

/// The 8 neighbour offsets, counter-clockwise from east.
pub const NEIGHBOURS8: [(i64, i64); 8] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];

/// The thinned GVD skeleton of a distance field.
pub fn skeleton(field: &DistanceField, resolution: f64, params: &GvdParams) -> CellSet {
    let (w, h) = (field.width(), field.height());
    // One and a half cells above the radius: the straight line between two neighbouring
    // skeleton cells then keeps the radius under the conservative check of
    // `topology::segment_clearance`.
    let min_clearance = params.robot_radius / resolution + 1.5;
    let min_sq = (min_clearance * min_clearance).ceil() as u64;
    let sep_sq = (params.min_site_separation * params.min_site_separation).ceil() as i64;
    let mut band = CellSet::new(w, h);
    let (sq, near) = (field.squared_cells(), field.nearest_cells());
    // Whether cell `j` is clear and its nearest obstacle is far from `o`.
    let apart = |j: usize, o: (i32, i32)| {
        u64::from(sq[j]) >= min_sq && {
            let (dx, dy) = (i64::from(near[j].0 - o.0), i64::from(near[j].1 - o.1));
            dx * dx + dy * dy >= sep_sq
        }
    };
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            if u64::from(sq[i]) < min_sq {
                continue;
            }
            let o = near[i];
            band.cells[i] = (x + 1 < w && apart(i + 1, o))
                || (y + 1 < h && apart(i + w, o))
                || (x > 0 && apart(i - 1, o))
                || (y > 0 && apart(i - w, o));
        }
    }
    thin(&mut band);
    if reconnect(&mut band, |x, y| field.squared(x, y) >= min_sq) {
        thin(&mut band);
    }
    band
}

/// The root of `a`'s set in a union-find forest (`sets[r] == r` at a root), halving the
/// path on the way.
pub(crate) fn find_set(sets: &mut [u32], mut a: u32) -> u32 {
    while sets[a as usize] != a {
        sets[a as usize] = sets[sets[a as usize] as usize];
        a = sets[a as usize];
    }
    a
}

/// Joins the skeleton's components that lie in one connected region of `clear` cells,
/// each time by the shortest path through `clear` cells between two components (the
/// wavefronts of a breadth-first search from every component at once meet there).
///
/// The GVD of a connected region is connected, but on a grid the site-separation test can
/// miss a few cells (near doors, at jagged walls); this restores the connection without
/// leaving the cells the robot fits in. The skeleton's own cells count as clear. Returns
/// whether it added any cell.
pub fn reconnect(skel: &mut CellSet, clear: impl Fn(usize, usize) -> bool) -> bool {
    let (w, h) = (skel.width, skel.height);
    // Padded by one ring of closed cells, so neighbour lookups need no bounds checks. One
    // word per cell: CLOSED (not clear), NONE (clear, not reached yet) or the component
    // the cell belongs to or was reached from; one byte: the direction it was reached
    // from (SOURCE for the skeleton's own cells). Indices are u32 to halve the traffic.
    let pw = w + 2;
    let pn = pw * (h + 2);
    const NONE: u32 = u32::MAX;
    const CLOSED: u32 = u32::MAX - 1;
    const SOURCE: u8 = 8;
    let mut owner = vec![CLOSED; pn];
    let mut from = vec![0u8; pn];
    let mut queue: Vec<u32> = Vec::new();
    for y in 0..h {
        let row = (y + 1) * pw + 1;
        for x in 0..w {
            if skel.cells[y * w + x] {
                owner[row + x] = NONE;
                from[row + x] = SOURCE;
                queue.push((row + x) as u32);
            } else if clear(x, y) {
                owner[row + x] = NONE;
            }
        }
    }
    // NEIGHBOURS8's order.
    let offsets: [isize; 8] = {
        let pw = pw as isize;
        [1, pw + 1, pw, pw - 1, -1, -pw - 1, -pw, 1 - pw]
    };
    let step = |i: u32, o: isize| (i as isize + o) as usize;
    let on = |from: &[u8], i: usize| from[i] == SOURCE;
    // Component of each skeleton cell.
    let mut count = 0u32;
    let mut stack = Vec::new();
    for &start in &queue {
        if owner[start as usize] != NONE {
            continue;
        }
        owner[start as usize] = count;
        stack.push(start);
        while let Some(i) = stack.pop() {
            for &o in &offsets {
                let j = step(i, o);
                if on(&from, j) && owner[j] == NONE {
                    owner[j] = count;
                    stack.push(j as u32);
                }
            }
        }
        count += 1;
    }
    if count < 2 {
        return false;
    }
    // Breadth-first wavefronts from all components, in the skeleton cells' order.
    let mut sets: Vec<u32> = (0..count).collect();
    let mut bridges = Vec::new();
    let mut head = 0;
    while head < queue.len() {
        let i = queue[head];
        head += 1;
        let oi = owner[i as usize];
        for (d, &o) in offsets.iter().enumerate() {
            let j = step(i, o);
            let oj = owner[j];
            if oj == CLOSED {
                continue;
            }
            if oj == NONE {
                owner[j] = oi;
                from[j] = d as u8;
                queue.push(j as u32);
            } else if oj != oi {
                let (a, b) = (find_set(&mut sets, oi), find_set(&mut sets, oj));
                if a != b {
                    sets[a as usize] = b;
                    bridges.push((i, j as u32));
                }
            }
        }
    }
    let added = !bridges.is_empty();
    for (i, j) in bridges {
        for start in [i, j] {
            let mut k = start as usize;
            while !on(&from, k) {
                let back = offsets[from[k] as usize];
                from[k] = SOURCE;
                let (x, y) = (k % pw - 1, k / pw - 1);
                skel.cells[y * w + x] = true;
                k = (k as isize - back) as usize;
            }
        }
    }
    added
}

/// Zhang–Suen thinning: removes boundary cells of the set in two alternating sub-passes
/// until it is one cell wide, keeping its 8-connectivity.
pub fn thin(set: &mut CellSet) {
    let (w, h) = (set.width, set.height);
    // A copy with a one-cell empty border, so neighbour lookups need no bounds checks.
    // Bit 0 of a cell's byte: in the set; bit 1 + t: due for sub-pass t (below); at first
    // every cell is due for both.
    const LIVE: u8 = 1;
    let pw = w + 2;
    let mut grid = vec![0u8; pw * (h + 2)];
    let mut live = Vec::new();
    for (x, y) in set.iter() {
        let i = (y + 1) * pw + x + 1;
        grid[i] = LIVE | 2 | 4;
        live.push(i);
    }
    // P2..P9 clockwise from north, as in Zhang & Suen (y up here).
    let offsets: [isize; 8] = {
        let pw = pw as isize;
        [pw, pw + 1, 1, 1 - pw, -pw, -pw - 1, -1, pw - 1]
    };
    // Whether a cell with neighbourhood byte `m` (bit k = P(k+2)) may be removed in each
    // sub-pass: the Zhang–Suen conditions, tabulated once.
    let removable: [[bool; 256]; 2] = std::array::from_fn(|pass| {
        std::array::from_fn(|m| {
            let n: [u8; 8] = std::array::from_fn(|k| ((m >> k) & 1) as u8);
            let b: u8 = n.iter().sum();
            let a = (0..8).filter(|&k| n[k] == 0 && n[(k + 1) % 8] == 1).count();
            let (p2, p4, p6, p8) = (n[0], n[2], n[4], n[6]);
            (2..=6).contains(&b)
                && a == 1
                && if pass == 0 {
                    p2 * p4 * p6 == 0 && p4 * p6 * p8 == 0
                } else {
                    p2 * p4 * p8 == 0 && p2 * p6 * p8 == 0
                }
        })
    });
    // A sub-pass looks only at the cells whose neighbourhood changed since the last
    // sub-pass of its kind looked at them (at first, every cell): the others would be
    // kept again.
    let mut due: [Vec<usize>; 2] = [live.clone(), live.clone()];
    let mut to_clear = Vec::new();
    loop {
        let mut changed = false;
        for (t, table) in removable.iter().enumerate() {
            let bit = 2u8 << t;
            to_clear.clear();
            for i in std::mem::take(&mut due[t]) {
                if grid[i] & LIVE == 0 {
                    continue;
                }
                grid[i] &= !bit;
                let mut m = 0usize;
                for (k, &o) in offsets.iter().enumerate() {
                    m |= usize::from(grid[(i as isize + o) as usize] & LIVE) << k;
                }
                if table[m] {
                    to_clear.push(i);
                }
            }
            changed |= !to_clear.is_empty();
            for &i in &to_clear {
                grid[i] = 0;
            }
            for &i in &to_clear {
                for &o in &offsets {
                    let j = (i as isize + o) as usize;
                    if grid[j] & LIVE == 0 {
                        continue;
                    }
                    for (u, list) in due.iter_mut().enumerate() {
                        let b = 2u8 << u;
                        if grid[j] & b == 0 {
                            grid[j] |= b;
                            list.push(j);
                        }
                    }
                }
            }
        }
        if !changed {
            break;
        }
    }
    live.retain(|&i| grid[i] & LIVE != 0);
    set.cells.iter_mut().for_each(|c| *c = false);
    for i in live {
        let (x, y) = (i % pw - 1, i / pw - 1);
        set.cells[y * w + x] = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Zhang–Suen as written in the paper: every sub-pass looks at every cell.
    fn plain_zhang_suen(set: &CellSet) -> CellSet {
        let (w, h) = (set.width as i64, set.height as i64);
        let mut s = set.clone();
        loop {
            let mut changed = false;
            for pass in 0..2 {
                let at = |s: &CellSet, x: i64, y: i64| u8::from(s.contains(x, y));
                let mut clear = Vec::new();
                for y in 0..h {
                    for x in 0..w {
                        if !s.contains(x, y) {
                            continue;
                        }
                        // P2..P9 clockwise from north (y up).
                        let n = [
                            at(&s, x, y + 1),
                            at(&s, x + 1, y + 1),
                            at(&s, x + 1, y),
                            at(&s, x + 1, y - 1),
                            at(&s, x, y - 1),
                            at(&s, x - 1, y - 1),
                            at(&s, x - 1, y),
                            at(&s, x - 1, y + 1),
                        ];
                        let b: u8 = n.iter().sum();
                        let a = (0..8).filter(|&k| n[k] == 0 && n[(k + 1) % 8] == 1).count();
                        let (p2, p4, p6, p8) = (n[0], n[2], n[4], n[6]);
                        let ok = if pass == 0 {
                            p2 * p4 * p6 == 0 && p4 * p6 * p8 == 0
                        } else {
                            p2 * p4 * p8 == 0 && p2 * p6 * p8 == 0
                        };
                        if (2..=6).contains(&b) && a == 1 && ok {
                            clear.push((x as usize, y as usize));
                        }
                    }
                }
                changed |= !clear.is_empty();
                for (x, y) in clear {
                    s.set(x, y, false);
                }
            }
            if !changed {
                return s;
            }
        }
    }

    #[test]
    fn reconnect_bridges_gaps_within_a_region_only() {
        // Clear: two regions, x < 20 and x > 22 (a wall between). Skeleton: a row at y = 5
        // broken at x = 8..12 in the left region, and one piece in the right region.
        let clear = |x: usize, _: usize| !(20..=22).contains(&x);
        let mut s = CellSet::new(40, 11);
        for x in (2..8).chain(12..18).chain(25..35) {
            s.set(x, 5, true);
        }
        let before = s.clone();
        assert!(reconnect(&mut s, clear));
        // The gap is closed by a shortest path of clear cells (4 cells, 8-connected: the
        // left pieces become one), nothing else changes: the right-hand piece stays apart.
        assert_eq!(s.len(), before.len() + 4);
        for (x, y) in s.iter() {
            assert!(
                before.contains(x as i64, y as i64) || (8..12).contains(&x),
                "({x}, {y})"
            );
        }
        let mut seen = CellSet::new(40, 11);
        let mut stack = vec![(2usize, 5usize)];
        seen.set(2, 5, true);
        while let Some((x, y)) = stack.pop() {
            for q in s.neighbours8(x, y).collect::<Vec<_>>() {
                if !seen.contains(q.0 as i64, q.1 as i64) {
                    seen.set(q.0, q.1, true);
                    stack.push(q);
                }
            }
        }
        assert_eq!(
            seen.len(),
            16,
            "the left pieces and the bridge are one component"
        );
        assert!(!(19..=23).any(|x| (0..11).any(|y| s.contains(x, y))));
        // Nothing left to join.
        assert!(!reconnect(&mut s, clear));
    }

    #[test]
    fn thinning_looks_again_only_where_it_must() {
        // Random blobs of several densities and sizes, thick and thin: the thinning that
        // revisits only the cells beside removed ones gives the plain algorithm's result.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for case in 0..60 {
            let (w, h) = (5 + (next() % 40) as usize, 5 + (next() % 40) as usize);
            let density = 40 + next() % 55;
            let mut s = CellSet::new(w, h);
            for y in 0..h {
                for x in 0..w {
                    if next() % 100 < density {
                        s.set(x, y, true);
                    }
                }
            }
            let expect = plain_zhang_suen(&s);
            thin(&mut s);
            assert_eq!(s, expect, "case {case}: {w} × {h}, density {density} %");
        }
    }

    #[test]
    fn thinning_a_bar_leaves_a_line() {
        let mut s = CellSet::new(30, 9);
        for y in 2..7 {
            for x in 2..28 {
                s.set(x, y, true);
            }
        }
        thin(&mut s);
        // One cell wide: no 2×2 block remains, and it is still one connected line.
        for (x, y) in s.iter() {
            let block = s.contains(x as i64 + 1, y as i64)
                && s.contains(x as i64, y as i64 + 1)
                && s.contains(x as i64 + 1, y as i64 + 1);
            assert!(!block);
        }
        assert!(s.len() >= 20, "{}", s.len());
    }
}
