//! Room segmentation on synthetic scenes, and the score itself.

use world_abstraction::distance::DistanceField;
use world_abstraction::gvd::{self, GvdParams};
use world_abstraction::labels::Labels;
use world_abstraction::occupancy::OccupancyGrid;
use world_abstraction::scoring::score;
use world_abstraction::segmentation::{SegmentationParams, segment_rooms};
use world_abstraction::topology::pruned_skeleton;

/// Two 4 m × 4 m rooms side by side, a 0.2 m wall between them with a door `door` cells
/// wide (5 cm cells); and the ground truth: room 1 left of the wall, room 2 right.
fn two_rooms(door: usize) -> (OccupancyGrid, Labels) {
    let (w, h) = (180, 90);
    let mut g = OccupancyGrid::filled(w, h, 0.05, 100);
    let mut truth = vec![0u32; w * h];
    for y in 5..85 {
        for x in 5..169 {
            let wall = (85..89).contains(&x);
            let in_door = (45 - door / 2..45 - door / 2 + door).contains(&y);
            if !wall || in_door {
                g.set(x, y, 0);
            }
            if !wall {
                truth[y * w + x] = if x < 85 { 1 } else { 2 };
            }
        }
    }
    (g, Labels::from_raw(w, h, &truth))
}

fn segment(g: &OccupancyGrid) -> Labels {
    let field = DistanceField::of_free_space(g);
    let p = GvdParams::default();
    let skel = pruned_skeleton(&gvd::skeleton(&field, g.resolution, &p), &field, &p);
    segment_rooms(g, &field, &skel, &SegmentationParams::default()).0
}

#[test]
fn a_door_splits_two_rooms() {
    for door in [16, 20, 24] {
        // 0.8 m, 1.0 m, and exactly the widest door, 1.2 m.
        let (g, truth) = two_rooms(door);
        let labels = segment(&g);
        let s = score(&labels, &truth);
        assert_eq!(s.segments, 2, "door {door}: {s:?}");
        assert!(
            s.precision_pooled > 0.99 && s.recall_pooled > 0.97,
            "door {door}: {s:?}"
        );
    }
}

#[test]
fn an_opening_wider_than_a_door_is_closed_by_the_walls_continuation() {
    // A 2 m opening between 1 m stubs of wall: no doorway (too wide), the rooms as wide
    // as each other; the wall's ends face each other across it.
    let (g, truth) = two_rooms(40);
    let s = score(&segment(&g), &truth);
    assert_eq!(s.segments, 2, "{s:?}");
    // The opening's cells in the wall's line are in no room of the truth: 1.2 %.
    assert!(s.precision_pooled > 0.98 && s.recall_pooled > 0.97, "{s:?}");
    // Without openings (and without widths, which see nothing here either) the two
    // rooms are one.
    let field = DistanceField::of_free_space(&g);
    let p = GvdParams::default();
    let skel = pruned_skeleton(&gvd::skeleton(&field, g.resolution, &p), &field, &p);
    let params = SegmentationParams {
        max_opening: 0.0,
        ..SegmentationParams::default()
    };
    let s = score(&segment_rooms(&g, &field, &skel, &params).0, &truth);
    assert_eq!(s.segments, 1, "{s:?}");
    assert!((s.precision_pooled - 0.5).abs() < 0.02, "{s:?}");
}

/// `cells`, each repeated `n` times: a row of runs (ipa's evaluation scores only
/// segments of more than 100 pixels).
fn runs(cells: &[u32], n: usize) -> Labels {
    let row: Vec<u32> = cells
        .iter()
        .flat_map(|&c| std::iter::repeat_n(c, n))
        .collect();
    Labels::from_raw(row.len(), 1, &row)
}

#[test]
fn score_of_over_and_under_segmentation() {
    // Truth: two rooms of 4 runs. Over: room 1 split in two. Under: one segment.
    let n = 101;
    let truth = runs(&[1, 1, 1, 1, 2, 2, 2, 2], n);
    let over = runs(&[1, 1, 3, 3, 2, 2, 2, 2], n);
    let s = score(&over, &truth);
    assert_eq!((s.precision_pooled, s.recall_pooled), (1.0, 0.75));
    let under = runs(&[1; 8], n);
    let s = score(&under, &truth);
    assert_eq!((s.precision_pooled, s.recall_per_room), (0.5, 1.0));
    // Pixels no segment covers count against recall.
    let partial = runs(&[1, 1, 0, 0, 2, 2, 2, 2], n);
    assert_eq!(score(&partial, &truth).recall_pooled, 0.75);
}

#[test]
fn score_as_ipas_evaluation_counts_pixels() {
    // A segment's pixels outside every room count against its precision.
    let truth = runs(&[1, 1, 1, 0], 101);
    let s = score(&runs(&[1; 4], 101), &truth);
    assert_eq!((s.precision_pooled, s.recall_pooled), (0.75, 1.0));
    // Segments of 100 pixels or fewer are not scored: neither their precision nor the
    // recall they would give.
    let truth = runs(&[1, 1, 2], 100);
    let s = score(&runs(&[1, 1, 2], 100), &truth);
    assert_eq!((s.segments, s.recall_pooled), (1, 2.0 / 3.0));
    assert_eq!(s.precision_per_segment, 1.0);
}

/// A 6 m × 6 m hall with a corridor `width` cells wide and 5 m long leaving the middle
/// of its east side; truth: hall 1, corridor 2.
fn hall_and_corridor(width: usize) -> (OccupancyGrid, Labels) {
    let (w, h) = (240, 130);
    let mut g = OccupancyGrid::filled(w, h, 0.05, 100);
    let mut truth = vec![0u32; w * h];
    let (c0, c1) = (65 - width / 2, 65 - width / 2 + width);
    for y in 5..125 {
        for x in 5..225 {
            let hall = x < 125;
            let corridor = x >= 125 && (c0..c1).contains(&y);
            if hall || corridor {
                g.set(x, y, 0);
                truth[y * w + x] = if hall { 1 } else { 2 };
            }
        }
    }
    (g, Labels::from_raw(w, h, &truth))
}

#[test]
fn a_corridor_mouth_splits_the_corridor_from_the_hall() {
    for width in [24, 32, 40] {
        // 1.2 m, 1.6 m and 2 m wide corridors: wider than any door.
        let (g, truth) = hall_and_corridor(width);
        let s = score(&segment(&g), &truth);
        assert_eq!(s.segments, 2, "corridor of {width} cells: {s:?}");
        assert!(
            s.precision_pooled > 0.97 && s.recall_pooled > 0.97,
            "corridor of {width} cells: {s:?}"
        );
    }
}

#[test]
fn an_even_corridor_with_a_bend_stays_whole() {
    // An L of 1.6 m corridors, 8 m each way: no door, no mouth.
    let (w, h) = (190, 190);
    let mut g = OccupancyGrid::filled(w, h, 0.05, 100);
    for y in 5..185 {
        for x in 5..185 {
            if (5..37).contains(&y) || (5..37).contains(&x) {
                g.set(x, y, 0);
            }
        }
    }
    let labels = segment(&g);
    assert_eq!(labels.count(), 1, "{} segments", labels.count());
}

/// A T of corridors `width` cells wide: a straight one 12 m long west–east, and a side
/// corridor 6 m long leaving the middle of its north wall; truth: the straight corridor
/// with the junction 1, the side corridor from the straight one's wall line on 2.
fn corridor_t(width: usize) -> (OccupancyGrid, Labels) {
    let (w, h) = (250, 170);
    let mut g = OccupancyGrid::filled(w, h, 0.05, 100);
    let mut truth = vec![0u32; w * h];
    let (y0, y1) = (5, 5 + width);
    let (x0, x1) = (125 - width / 2, 125 - width / 2 + width);
    for y in 5..165 {
        for x in 5..245 {
            let straight = (y0..y1).contains(&y);
            let side = y >= y1 && (x0..x1).contains(&x);
            if straight || side {
                g.set(x, y, 0);
                truth[y * w + x] = if straight { 1 } else { 2 };
            }
        }
    }
    (g, Labels::from_raw(w, h, &truth))
}

#[test]
fn a_side_corridor_is_cut_where_it_leaves_a_straight_one() {
    for width in [28, 32, 40] {
        // 1.4 m, 1.6 m and 2 m wide: wider than any door, no wider than a mouth.
        let (g, truth) = corridor_t(width);
        let s = score(&segment(&g), &truth);
        assert_eq!(s.segments, 2, "corridors of {width} cells: {s:?}");
        // The cut is a quarter of the width into the side corridor: the junction's free
        // disc (radius 5/8 of the width, centred 5/8 of it from the far wall) reaches
        // that far; for 2 m corridors that is 0.03 of the pixels.
        assert!(
            s.precision_pooled > 0.96 && s.recall_pooled > 0.96,
            "corridors of {width} cells: {s:?}"
        );
        // Without the rule the T is one place: nothing else cuts it.
        let field = DistanceField::of_free_space(&g);
        let p = GvdParams::default();
        let skel = pruned_skeleton(&gvd::skeleton(&field, g.resolution, &p), &field, &p);
        let params = SegmentationParams {
            side_corridors: false,
            ..SegmentationParams::default()
        };
        let whole = segment_rooms(&g, &field, &skel, &params).0;
        assert_eq!(whole.count(), 1, "corridors of {width} cells, no side cuts");
    }
}
