//! Open halls: a grid of large rooms, each a lattice of 24 × 24 nodes 1.2 m apart cut
//! into sixteen spaces of 6 × 6 with every lattice edge between them kept, two doors
//! between neighbouring halls.

use super::family::columns;
use super::sketch::Sketch;

const SPACING: f64 = 1.2;
/// Spaces of a hall along each side, and nodes of a space along each side.
const BLOCKS: usize = 4;
const BLOCK: usize = 6;
const SIDE: usize = BLOCKS * BLOCK;
const CELL: f64 = SIDE as f64 * SPACING + 1.5;

/// Draws `halls` halls on a grid as square as it goes, its first row at height `y0`.
pub(crate) fn draw(s: &mut Sketch, halls: usize, y0: f64) {
    let hx = columns(halls);
    let mut drawn = Vec::new();
    for h in 0..halls {
        let room = s.room();
        let origin = ((h % hx) as f64 * CELL, y0 + (h / hx) as f64 * CELL);
        drawn.push(s.blocks(
            room,
            origin,
            (BLOCKS, BLOCKS),
            (BLOCK, BLOCK),
            SPACING,
            0.2 * SPACING,
        ));
    }
    for h in 0..halls {
        for _ in 0..2 {
            let j = s.rng.below(SIDE);
            if h % hx + 1 < hx && h + 1 < halls {
                s.edge(drawn[h][j * SIDE + SIDE - 1], drawn[h + 1][j * SIDE], false);
            }
            if h + hx < halls {
                s.edge(drawn[h][(SIDE - 1) * SIDE + j], drawn[h + hx][j], false);
            }
        }
    }
}

/// Nodes of one hall.
pub(crate) const HALL_NODES: usize = SIDE * SIDE;
