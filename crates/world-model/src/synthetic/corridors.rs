//! Long corridors with many small rooms: parallel corridors, each a room two nodes wide
//! cut into spaces of eight columns, small rooms of 3 × 3 nodes on both sides with a door
//! each, and a spine corridor joining the corridors' ends.

use super::sketch::Sketch;

const SPACING: f64 = 1.2;
/// Columns of a corridor's space.
const SEGMENT: usize = 8;
/// Rows of the spine between two corridors (the corridors' pitch, 12 m).
const PITCH_ROWS: usize = 10;

/// Draws `count` corridors of `length` columns (a multiple of [`SEGMENT`]) and their
/// rooms, the first at height `y0`.
pub(crate) fn draw(s: &mut Sketch, count: usize, length: usize, y0: f64) {
    let spine_room = s.room();
    let spine = s.blocks(
        spine_room,
        (0.0, y0),
        (1, count),
        (2, PITCH_ROWS),
        SPACING,
        0.1 * SPACING,
    );
    let x0 = 2.0 * SPACING + 1.0;
    for k in 0..count {
        let y = y0 + (k * PITCH_ROWS) as f64 * SPACING;
        let corridor = s.room();
        let ids = s.blocks(
            corridor,
            (x0, y),
            (length / SEGMENT, 1),
            (SEGMENT, 2),
            SPACING,
            0.1 * SPACING,
        );
        s.edge(spine[k * PITCH_ROWS * 2 + 1], ids[0], false);
        for c in (0..length.saturating_sub(2)).step_by(4) {
            for above in [false, true] {
                let room = s.room();
                let space = s.space(room);
                let ry = if above {
                    y + SPACING + 1.0 + 0.6
                } else {
                    y - 1.0 - 0.6 - 2.0 * SPACING
                };
                let rx = x0 + c as f64 * SPACING;
                let cells = s.lattice(space, (rx, ry), (3, 3), SPACING, 0.1 * SPACING);
                let (door, hall) = if above {
                    (cells[1], ids[length + c + 1])
                } else {
                    (cells[7], ids[c + 1])
                };
                s.edge(door, hall, false);
            }
        }
    }
}
