//! Local thickness of the free space, and the regions of alike width it divides the free
//! space into: where a room opens onto a corridor over a whole wall there is no doorway to
//! cut, but the room is much wider than the corridor.
//!
//! The *local thickness* of a free cell is the radius of the largest free disc that covers
//! it (the quantity MAORIS segments on: Mielle, Magnusson, Lilienthal, "A method to segment
//! maps from different modalities using free space layout", ICRA 2018). Its regions here:
//! 1. [`basins`]: the free cells flooded from the widest down; two flooded regions that
//!    meet join only when their widest discs are alike (within a few per cent) — the
//!    watershed of the thickness, one basin per plateau;
//! 2. [`join_alike`]: neighbouring basins are joined, the most open border first, unless
//!    the border is a narrow passage (the narrower basin's mean thickness at least
//!    `passage_ratio` times the widest clearance along the border) or the basins' widths
//!    differ (one's mean thickness at least `width_ratio` times the other's).
//!
//! Free-standing obstacles smaller than a limit (chair legs, bins, clutter) are ignored for
//! widths ([`without_islands`]): they would break a furnished room into strips.

use crate::distance::DistanceField;
use crate::gvd::{NEIGHBOURS8, find_set};
use crate::occupancy::{OccupancyGrid, neighbours4};
use rustc_hash::FxHashMap;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A disc contained in a neighbour's disc to within this many cells is not painted: the
/// thickness is exact to within it, and ten times fewer discs are painted than with an
/// exact containment test.
pub const CONTAINMENT_SLACK: f32 = 0.3;

/// Two flooded regions whose widest discs differ by less than this factor are one basin.
pub const BASIN_TOLERANCE: f32 = 1.05;

/// For each cell, the radius (cells) of the largest free disc that covers it, to within
/// [`CONTAINMENT_SLACK`]; 0 on obstacles. The discs painted are those of the distance
/// ridge: free cells whose disc no neighbour's disc contains.
pub fn local_thickness(grid: &OccupancyGrid, field: &DistanceField) -> Vec<f32> {
    let (w, h) = (grid.width(), grid.height());
    let sq = field.squared_cells();
    let r: Vec<f32> = sq.iter().map(|&s| (s as f32).sqrt()).collect();
    let mut thickness = vec![0f32; w * h];
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            if !grid.is_free(x, y) {
                continue;
            }
            let contained = NEIGHBOURS8.iter().any(|&(dx, dy)| {
                let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                if nx < 0 || ny < 0 || nx >= w as i64 || ny >= h as i64 {
                    return false;
                }
                let step = if dx != 0 && dy != 0 {
                    std::f32::consts::SQRT_2
                } else {
                    1.0
                };
                r[ny as usize * w + nx as usize] >= r[i] + step - CONTAINMENT_SLACK
            });
            if contained {
                continue;
            }
            // The cells strictly inside the disc (squared distance below the nearest
            // obstacle's) are free.
            let s = sq[i] as i64;
            let ri = r[i].ceil() as i64;
            for dy in -ri..=ri {
                let yy = y as i64 + dy;
                let rem = s - dy * dy;
                if yy < 0 || yy >= h as i64 || rem <= 0 {
                    continue;
                }
                let span = ((rem - 1) as f64).sqrt() as i64; // truncation: the floor
                let lo = (x as i64 - span).max(0) as usize;
                let hi = (x as i64 + span).min(w as i64 - 1) as usize;
                let row = yy as usize * w;
                for v in &mut thickness[row + lo..=row + hi] {
                    *v = v.max(r[i]);
                }
            }
        }
    }
    thickness
}

/// The grid with every obstacle component (8-connected, not touching the map's edge)
/// of fewer than `min_cells` cells made free.
pub fn without_islands(grid: &OccupancyGrid, min_cells: usize) -> OccupancyGrid {
    let (w, h) = (grid.width(), grid.height());
    let mut cleaned = grid.clone();
    // 0: not reached; 1: in a component known to be kept (large or on the edge); 2: in an
    // island. An island is bordered by free cells, so its floods start beside free cells,
    // and a flood stops as soon as it is known to be large (it touches a kept cell, the
    // edge, or grows to `min_cells`): the walls' interiors are hardly entered.
    let mut state = vec![0u8; w * h];
    let mut component = Vec::new();
    let obstacle = |x: usize, y: usize| !grid.is_free(x, y);
    for y in 0..h {
        for x in 0..w {
            let start = y * w + x;
            if state[start] != 0 || !obstacle(x, y) {
                continue;
            }
            let beside_free = neighbours4(x, y, w, h).any(|(nx, ny)| !obstacle(nx, ny));
            if !beside_free {
                continue;
            }
            component.clear();
            component.push(start);
            state[start] = 2;
            let mut next = 0;
            let mut kept = false;
            'flood: while next < component.len() {
                let i = component[next];
                next += 1;
                let (cx, cy) = (i % w, i / w);
                if cx == 0 || cy == 0 || cx == w - 1 || cy == h - 1 {
                    kept = true;
                    break;
                }
                for &(dx, dy) in &NEIGHBOURS8 {
                    let (nx, ny) = ((cx as i64 + dx) as usize, (cy as i64 + dy) as usize);
                    let j = ny * w + nx;
                    if !obstacle(nx, ny) || state[j] == 2 {
                        continue;
                    }
                    if state[j] == 1 || component.len() >= min_cells {
                        kept = true;
                        break 'flood;
                    }
                    state[j] = 2;
                    component.push(j);
                }
            }
            if kept {
                for &i in &component {
                    state[i] = 1;
                }
            } else {
                for &i in &component {
                    cleaned.set(i % w, i / w, 0);
                }
            }
        }
    }
    cleaned
}

/// The basins of the thickness: free cells (thickness > 0) flooded from the widest down,
/// 4-connected; a flooded region joins another it meets when their widest discs are within
/// [`BASIN_TOLERANCE`]. Returns the labels (0 on cells of no basin) and their count.
pub fn basins(width: usize, height: usize, thickness: &[f32]) -> (Vec<u32>, u32) {
    let n = width * height;
    // Counting sort on quarter cells of thickness, widest first.
    let key = |i: usize| (thickness[i] * 4.0) as usize;
    let top = (0..n).map(key).max().unwrap_or(0);
    let mut start = vec![0usize; top + 2];
    for (i, &t) in thickness.iter().enumerate() {
        if t > 0.0 {
            start[top - key(i) + 1] += 1;
        }
    }
    for k in 1..start.len() {
        start[k] += start[k - 1];
    }
    let mut order = vec![0u32; start[top + 1]];
    for (i, &t) in thickness.iter().enumerate() {
        if t > 0.0 {
            let k = top - key(i);
            order[start[k]] = i as u32;
            start[k] += 1;
        }
    }
    const UNSEEN: u32 = u32::MAX;
    let mut parent = vec![UNSEEN; n];
    // A region's root is its widest cell (its first, or the root of the widest region
    // it joined), so `thickness[root]` is its widest disc.
    let mut roots: Vec<u32> = Vec::with_capacity(4);
    for &p in &order {
        let (x, y) = (p as usize % width, p as usize / width);
        roots.clear();
        for (nx, ny) in neighbours4(x, y, width, height) {
            if parent[ny * width + nx] != UNSEEN {
                let r = find_set(&mut parent, (ny * width + nx) as u32);
                if !roots.contains(&r) {
                    roots.push(r);
                }
            }
        }
        let Some(&first) = roots.iter().max_by(|a, b| {
            thickness[**a as usize]
                .total_cmp(&thickness[**b as usize])
                .then(b.cmp(a))
        }) else {
            parent[p as usize] = p;
            continue;
        };
        // The cell joins the widest region it touches; that region joins the others
        // whose widest discs are alike.
        parent[p as usize] = first;
        for &b in &roots {
            let (a, b) = (find_set(&mut parent, first), find_set(&mut parent, b));
            if a != b && thickness[a as usize] < BASIN_TOLERANCE * thickness[b as usize] {
                parent[b as usize] = a;
            }
        }
    }
    let mut label = vec![0u32; n];
    let mut id = vec![0u32; n];
    let mut count = 0;
    for i in 0..n {
        if parent[i] != UNSEEN {
            let r = find_set(&mut parent, i as u32) as usize;
            if id[r] == 0 {
                count += 1;
                id[r] = count;
            }
            label[i] = id[r];
        }
    }
    (label, count)
}

/// Joins neighbouring regions of `label` (1..=count) of alike width through open borders,
/// most open first (the border's widest clearance over the narrower region's mean
/// thickness); see the module doc for the two ratios. `field` gives the clearance.
pub fn join_alike(
    (width, height): (usize, usize),
    field: &DistanceField,
    thickness: &[f32],
    label: &mut [u32],
    count: u32,
    passage_ratio: f32,
    width_ratio: f32,
) {
    let n = count as usize + 1;
    let mut area = vec![0f32; n];
    let mut sum = vec![0f32; n];
    // The widest clearance along each border (pairs of 4-neighbours of two regions),
    // kept on both sides.
    let mut border: Vec<FxHashMap<u32, f32>> = vec![FxHashMap::default(); n];
    let clearance = |i: usize| (field.squared_cells()[i] as f32).sqrt();
    for y in 0..height {
        for x in 0..width {
            let i = y * width + x;
            let a = label[i];
            if a == 0 {
                continue;
            }
            area[a as usize] += 1.0;
            sum[a as usize] += thickness[i];
            let right = (x + 1 < width).then_some(i + 1);
            let up = (y + 1 < height).then_some(i + width);
            for j in [right, up].into_iter().flatten() {
                let b = label[j];
                if b != 0 && b != a {
                    let c = clearance(i).min(clearance(j));
                    for (p, q) in [(a, b), (b, a)] {
                        let e = border[p as usize].entry(q).or_default();
                        *e = e.max(c);
                    }
                }
            }
        }
    }
    // How open the border of a and b is, if they are to be joined: its widest clearance
    // over the narrower region's mean thickness.
    let openness = |a: u32, b: u32, p: f32, area: &[f32], sum: &[f32]| {
        let (wa, wb) = (
            sum[a as usize] / area[a as usize],
            sum[b as usize] / area[b as usize],
        );
        let (wide, narrow) = if wa >= wb { (wa, wb) } else { (wb, wa) };
        (narrow < passage_ratio * p && wide < width_ratio * narrow).then_some(p / narrow)
    };
    // The most open border first (ties: the lower pair of labels), from a heap of
    // candidates: an entry is checked against the regions as they are when it comes up,
    // and the borders of a region that grows are pushed again, so the heap always holds
    // every joinable border at its present value (positive floats order as their bits).
    let mut heap: BinaryHeap<(u32, Reverse<(u32, u32)>)> = BinaryHeap::new();
    for (a, near) in border.iter().enumerate() {
        for (&b, &p) in near {
            let a = a as u32;
            if a < b
                && let Some(o) = openness(a, b, p, &area, &sum)
            {
                heap.push((o.to_bits(), Reverse((a, b))));
            }
        }
    }
    let mut into: Vec<u32> = (0..n as u32).collect();
    while let Some((bits, Reverse((a, b)))) = heap.pop() {
        if into[a as usize] != a || into[b as usize] != b {
            continue;
        }
        let Some(&p) = border[a as usize].get(&b) else {
            continue;
        };
        match openness(a, b, p, &area, &sum) {
            Some(o) if o.to_bits() == bits => {}
            Some(o) => {
                heap.push((o.to_bits(), Reverse((a, b))));
                continue;
            }
            None => continue,
        }
        // b joins a.
        into[b as usize] = a;
        area[a as usize] += area[b as usize];
        sum[a as usize] += sum[b as usize];
        for (other, v) in std::mem::take(&mut border[b as usize]) {
            border[other as usize].remove(&b);
            if other != a {
                for (p, q) in [(a, other), (other, a)] {
                    let e = border[p as usize].entry(q).or_default();
                    *e = e.max(v);
                }
            }
        }
        for (&other, &v) in &border[a as usize] {
            let (x, y) = (a.min(other), a.max(other));
            if let Some(o) = openness(x, y, v, &area, &sum) {
                heap.push((o.to_bits(), Reverse((x, y))));
            }
        }
    }
    for l in label.iter_mut() {
        while into[*l as usize] != *l {
            *l = into[*l as usize];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thickness_of_a_corridor_is_its_half_width_everywhere() {
        // A corridor 11 cells high (rows 0..=10 free, walls outside the map): the widest
        // disc covering any cell is the one centred on row 5, radius 6 (to the outside).
        let g = OccupancyGrid::from_fn(60, 11, |_, _| false);
        let t = local_thickness(&g, &DistanceField::of_free_space(&g));
        for y in 0..11 {
            assert!(
                (t[y * 60 + 30] - 6.0).abs() < 0.31,
                "row {y}: {}",
                t[y * 60 + 30]
            );
        }
    }

    #[test]
    fn a_room_at_a_corridors_end_is_its_own_region_and_the_corridor_stays_whole() {
        // A corridor 10 cells high (rows 20..30) from x = 0 to 100, with a branch of the
        // same width going up at x = 40..50, opens over its whole end into a 60 × 60 room
        // (x = 100..160): no doorway, but the room is six times as wide.
        let g = OccupancyGrid::from_fn(160, 60, |x, y| {
            x < 100 && !(20..30).contains(&y) && !((40..50).contains(&x) && y >= 30)
        });
        let field = DistanceField::of_free_space(&g);
        let t = local_thickness(&g, &field);
        let (mut label, count) = basins(160, 60, &t);
        join_alike((160, 60), &field, &t, &mut label, count, 2.0, 2.0);
        let at = |x: usize, y: usize| label[y * 160 + x];
        assert_ne!(at(130, 30), 0);
        assert_ne!(
            at(130, 30),
            at(20, 25),
            "the room is apart from the corridor"
        );
        assert_eq!(at(20, 25), at(80, 25), "the corridor is one region");
        assert_eq!(at(20, 25), at(45, 55), "with its branch");
    }

    #[test]
    fn small_islands_are_removed_and_walls_kept() {
        let g = OccupancyGrid::from_fn(20, 20, |x, y| (x, y) == (5, 5) || x == 10);
        let c = without_islands(&g, 4);
        assert!(c.is_free(5, 5));
        assert!(!c.is_free(10, 3));
    }

    /// The joining as first written: a scan of every border for the most open one at each
    /// join. The heap in [`join_alike`] must give the same regions.
    fn join_by_scan(
        (width, height): (usize, usize),
        field: &DistanceField,
        thickness: &[f32],
        label: &mut [u32],
        count: u32,
        passage_ratio: f32,
        width_ratio: f32,
    ) {
        let n = count as usize + 1;
        let mut area = vec![0f32; n];
        let mut sum = vec![0f32; n];
        let mut passage: FxHashMap<(u32, u32), f32> = FxHashMap::default();
        let clearance = |i: usize| (field.squared_cells()[i] as f32).sqrt();
        for y in 0..height {
            for x in 0..width {
                let i = y * width + x;
                let a = label[i];
                if a == 0 {
                    continue;
                }
                area[a as usize] += 1.0;
                sum[a as usize] += thickness[i];
                let right = (x + 1 < width).then_some(i + 1);
                let up = (y + 1 < height).then_some(i + width);
                for j in [right, up].into_iter().flatten() {
                    let b = label[j];
                    if b != 0 && b != a {
                        let c = clearance(i).min(clearance(j));
                        let e = passage.entry((a.min(b), a.max(b))).or_default();
                        *e = e.max(c);
                    }
                }
            }
        }
        let mut into: Vec<u32> = (0..n as u32).collect();
        loop {
            let mut best: Option<((u32, u32), f32)> = None;
            for (&(a, b), &p) in &passage {
                let (wa, wb) = (
                    sum[a as usize] / area[a as usize],
                    sum[b as usize] / area[b as usize],
                );
                let (wide, narrow) = if wa >= wb { (wa, wb) } else { (wb, wa) };
                if narrow >= passage_ratio * p || wide >= width_ratio * narrow {
                    continue;
                }
                let openness = p / narrow;
                if best.is_none_or(|(k, o)| openness > o || (openness == o && (a, b) < k)) {
                    best = Some(((a, b), openness));
                }
            }
            let Some(((a, b), _)) = best else { break };
            into[b as usize] = a;
            area[a as usize] += area[b as usize];
            sum[a as usize] += sum[b as usize];
            let borders: Vec<((u32, u32), f32)> = passage
                .iter()
                .filter(|(k, _)| k.0 == b || k.1 == b)
                .map(|(&k, &v)| (k, v))
                .collect();
            for (k, v) in borders {
                passage.remove(&k);
                let other = if k.0 == b { k.1 } else { k.0 };
                if other != a {
                    let e = passage.entry((a.min(other), a.max(other))).or_default();
                    *e = e.max(v);
                }
            }
        }
        for l in label.iter_mut() {
            while into[*l as usize] != *l {
                *l = into[*l as usize];
            }
        }
    }

    #[test]
    fn joining_by_heap_gives_the_regions_of_joining_by_scan() {
        // Random rooms: a grid of walls with random gaps and random clutter, 60 seeds.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut joined = 0;
        for _ in 0..60 {
            let (w, h) = (40 + (next() % 40) as usize, 30 + (next() % 40) as usize);
            let cells: Vec<bool> = (0..w * h).map(|_| next() % 100 < 6).collect();
            let walls = (8 + next() % 12) as usize;
            let g = OccupancyGrid::from_fn(w, h, |x, y| {
                let wall = (x % walls == 0 || y % (walls + 3) == 0) && (x + 2 * y) % 11 > 3;
                wall || cells[y * w + x]
            });
            let field = DistanceField::of_free_space(&g);
            let t = local_thickness(&g, &field);
            let (label, count) = basins(w, h, &t);
            for (passage, width) in [(2.0, 2.0), (1.5, 1.6), (3.0, 1.2)] {
                let (mut heap, mut scan) = (label.clone(), label.clone());
                join_alike((w, h), &field, &t, &mut heap, count, passage, width);
                join_by_scan((w, h), &field, &t, &mut scan, count, passage, width);
                assert_eq!(
                    heap, scan,
                    "{w} × {h}, walls every {walls}, ratios {passage} {width}"
                );
                joined += usize::from(heap != label);
            }
        }
        // Most cases join basins (a test of nothing otherwise).
        assert!(joined > 120, "{joined} of 180 cases joined any basins");
    }
}
