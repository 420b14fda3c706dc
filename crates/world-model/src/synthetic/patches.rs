//! Rooms of side-by-side patches: each room of a grid split into 4–5 patches, each patch
//! a jittered square lattice of 5 × 5 to 7 × 7 nodes 1.2 m apart (a space), 1–2 entry
//! edges between neighbouring patches, one door between neighbouring rooms.

use super::family::columns;
use super::sketch::Sketch;

const SPACING: f64 = 1.2;
/// A room's cell on the grid: five patches of seven columns and their gaps, a wall.
const CELL: (f64, f64) = (5.0 * 8.0 * SPACING + 1.5, 7.0 * SPACING + 1.5);

/// A drawn room: its patches' lattices (node indices row by row) and sides.
struct Room {
    patches: Vec<(Vec<usize>, usize)>,
}

impl Room {
    /// The nodes of its bottom (`top = false`) or top row, over every patch.
    fn row(&self, top: bool) -> Vec<usize> {
        self.patches
            .iter()
            .flat_map(|(ids, side)| {
                let j = if top { side - 1 } else { 0 };
                ids[j * side..(j + 1) * side].to_vec()
            })
            .collect()
    }
}

/// Draws `rooms` such rooms on a grid as square as it goes, its first row at height `y0`.
pub(crate) fn draw(s: &mut Sketch, rooms: usize, y0: f64) {
    let rx = columns(rooms);
    let mut drawn = Vec::new();
    for r in 0..rooms {
        let (cx, cy) = (r % rx, r / rx);
        let origin = (cx as f64 * CELL.0, y0 + cy as f64 * CELL.1);
        drawn.push(room(s, origin));
    }
    for r in 0..rooms {
        if r % rx + 1 < rx && r + 1 < rooms {
            let (a, b) = (&drawn[r], &drawn[r + 1]);
            let (ids, side) = a.patches.last().expect("patches");
            let (next, next_side) = &b.patches[0];
            let j = s.rng.below(*side.min(next_side));
            s.edge(ids[j * side + side - 1], next[j * next_side], false);
        }
        if r + rx < rooms {
            let top = drawn[r].row(true);
            let from = top[s.rng.below(top.len())];
            let to = s.nearest(from, &drawn[r + rx].row(false));
            s.edge(from, to, false);
        }
    }
}

/// One room at `origin`: its patches left to right, joined by 1–2 entry edges each.
fn room(s: &mut Sketch, origin: (f64, f64)) -> Room {
    let room = s.room();
    let k = 4 + s.rng.below(2);
    let mut x = origin.0;
    let mut patches: Vec<(Vec<usize>, usize)> = Vec::new();
    for _ in 0..k {
        let side = 5 + s.rng.below(3);
        let space = s.space(room);
        let ids = s.lattice(space, (x, origin.1), (side, side), SPACING, 0.2 * SPACING);
        if let Some((prev, prev_side)) = patches.last() {
            let rows = side.min(*prev_side);
            let first = s.rng.below(rows);
            let mut joined = vec![first];
            if s.rng.below(2) == 1 {
                joined.push((first + 1 + s.rng.below(rows - 1)) % rows);
            }
            for j in joined {
                s.edge(prev[j * prev_side + prev_side - 1], ids[j * side], false);
            }
        }
        patches.push((ids, side));
        x += (side + 1) as f64 * SPACING;
    }
    Room { patches }
}
