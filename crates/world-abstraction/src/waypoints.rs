//! Where the nodes along a path of the skeleton go ([`crate::topology`]'s waypoints): the
//! path without the stretches it walks twice, then cuts spaced evenly along it and at
//! every cell that holds a node already, so that paths sharing cells share their nodes.

use rustc_hash::FxHashMap;

/// `cells` (a path's, from end to end) without the stretches it walks twice: from a
/// cell's first visit on, everything up to its last visit goes (an excursion out and back
/// along the same cells, left where routes inside a dissolved cluster overlap). The two
/// ends stay, so a ring still starts and ends at its vertex.
pub(crate) fn without_backtracks(cells: &[(usize, usize)]) -> Vec<(usize, usize)> {
    let n = cells.len();
    if n < 3 {
        return cells.to_vec();
    }
    let mut last: FxHashMap<(usize, usize), usize> = FxHashMap::default();
    for (i, &c) in cells.iter().enumerate().take(n - 1).skip(1) {
        last.insert(c, i);
    }
    let mut out = vec![cells[0]];
    let mut i = 1;
    while i < n - 1 {
        let c = cells[i];
        out.push(c);
        i = last[&c] + 1;
    }
    out.push(cells[n - 1]);
    out
}

/// The cut points along `cells` (a path's, from end to end, `length` cells long), as
/// indices: both ends, a cut each `step` cells of length, and every cell for which
/// `holds_node` is true — the spacing going on from there. No cut falls within half a
/// step of the far end.
pub(crate) fn cuts(
    cells: &[(usize, usize)],
    length: f64,
    step: f64,
    holds_node: impl Fn((usize, usize)) -> bool,
) -> Vec<usize> {
    let n = cells.len();
    let mut cuts = vec![0usize];
    let mut along = 0.0;
    let mut next = step;
    for i in 1..n.saturating_sub(1) {
        along += cell_distance(cells[i - 1], cells[i]);
        if holds_node(cells[i]) {
            cuts.push(i);
            next = along + step;
        } else if along >= next && length - along >= step / 2.0 {
            cuts.push(i);
            next += step;
        }
    }
    if n > 1 {
        cuts.push(n - 1);
    }
    cuts
}

fn cell_distance(a: (usize, usize), b: (usize, usize)) -> f64 {
    let (dx, dy) = (a.0 as f64 - b.0 as f64, a.1 as f64 - b.1 as f64);
    (dx * dx + dy * dy).sqrt()
}

#[cfg(test)]
mod tests {
    use super::{cuts, without_backtracks};

    #[test]
    fn a_path_loses_the_stretches_it_walks_twice_and_keeps_its_ends() {
        let c = |x: usize| (x, 0);
        // In to the cluster's representative (4) and back out the same way: 2 3 4 3 2.
        let path = [c(0), c(1), c(2), c(3), c(4), c(3), c(2), c(5), c(6)];
        assert_eq!(without_backtracks(&path), [c(0), c(1), c(2), c(5), c(6)]);
        // A ring keeps its vertex at both ends; one that only went out and back is left
        // with three cells.
        let ring = [c(0), c(1), c(2), c(7), c(8), c(0)];
        assert_eq!(without_backtracks(&ring), ring);
        let spur = [c(0), c(1), c(2), c(1), c(0)];
        assert_eq!(without_backtracks(&spur), [c(0), c(1), c(0)]);
        // Two excursions, one inside the other's reach.
        let path = [c(0), c(1), c(2), c(1), c(3), c(4), c(3), c(9)];
        assert_eq!(without_backtracks(&path), [c(0), c(1), c(3), c(9)]);
        assert_eq!(without_backtracks(&[c(0), c(1)]), [c(0), c(1)]);
    }

    #[test]
    fn cuts_are_spaced_evenly_and_fall_on_every_cell_that_holds_a_node() {
        let path: Vec<(usize, usize)> = (0..21).map(|x| (x, 0)).collect();
        assert_eq!(cuts(&path, 20.0, 5.0, |_| false), [0, 5, 10, 15, 20]);
        // A node at 7: the spacing goes on from it.
        assert_eq!(cuts(&path, 20.0, 5.0, |c| c.0 == 7), [0, 5, 7, 12, 17, 20]);
        assert_eq!(
            cuts(&path, 20.0, 5.0, |c| c.0 == 18),
            [0, 5, 10, 15, 18, 20]
        );
        // Nothing within half a step of the far end.
        assert_eq!(cuts(&path, 20.0, 6.0, |_| false), [0, 6, 12, 20]);
        assert_eq!(cuts(&path[..2], 1.0, 5.0, |_| true), [0, 1]);
    }
}
