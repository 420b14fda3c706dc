//! Scoring a segmentation against ground-truth rooms, as ipa_room_segmentation's
//! evaluation does.

use crate::labels::Labels;
use std::collections::HashMap;

/// Precision and recall of a segmentation against ground-truth rooms.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Score {
    /// Mean over segments of |segment ∩ its room| / |segment|.
    pub precision_per_segment: f64,
    /// Mean over rooms of |room ∩ its segment| / |room|.
    pub recall_per_room: f64,
    /// The same ratios pooled over pixels.
    pub precision_pooled: f64,
    /// Recall pooled over pixels.
    pub recall_pooled: f64,
    /// Segments scored.
    pub segments: usize,
    /// Ground-truth rooms.
    pub rooms: usize,
}

/// Segments of at most this many pixels are not scored (ipa's evaluation drops them).
pub const MIN_SCORED_SEGMENT: usize = 100;

/// Scores `segments` against `truth` as ipa_room_segmentation's evaluation
/// (`EvaluationSegmentation::computePrecisionRecall`) does: segments of at most
/// [`MIN_SCORED_SEGMENT`] pixels are dropped; each segment is matched to the
/// ground-truth room it overlaps most (its precision: the share of all its pixels, in a
/// room or not, that lie in that room), each room to the segment that overlaps it most
/// (its recall: the share of all its pixels in that segment, so pixels no segment covers
/// count against it).
pub fn score(segments: &Labels, truth: &Labels) -> Score {
    let mut overlap: HashMap<(u32, u32), usize> = HashMap::new();
    let mut seg_area: HashMap<u32, usize> = HashMap::new();
    let mut room_area: HashMap<u32, usize> = HashMap::new();
    for (&s, &t) in segments.cells().iter().zip(truth.cells()) {
        if t != 0 {
            // Every pixel of a room counts for recall, covered by a segment or not.
            *room_area.entry(t).or_default() += 1;
        }
        if s == 0 {
            continue;
        }
        // Every pixel of a segment counts for its precision, in a room or not.
        *seg_area.entry(s).or_default() += 1;
        if t != 0 {
            *overlap.entry((s, t)).or_default() += 1;
        }
    }
    seg_area.retain(|_, &mut a| a > MIN_SCORED_SEGMENT);
    overlap.retain(|(s, _), _| seg_area.contains_key(s));
    let mut best_for_seg: HashMap<u32, usize> = HashMap::new();
    let mut best_for_room: HashMap<u32, usize> = HashMap::new();
    for (&(s, t), &n) in &overlap {
        let e = best_for_seg.entry(s).or_default();
        *e = (*e).max(n);
        let e = best_for_room.entry(t).or_default();
        *e = (*e).max(n);
    }
    let mean = |v: Vec<f64>| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let precision_per_segment = mean(
        seg_area
            .iter()
            .map(|(s, &a)| best_for_seg.get(s).copied().unwrap_or(0) as f64 / a as f64)
            .collect(),
    );
    let recall_per_room = mean(
        room_area
            .iter()
            .map(|(t, &a)| best_for_room.get(t).copied().unwrap_or(0) as f64 / a as f64)
            .collect(),
    );
    let total: usize = seg_area.values().sum();
    let room_total: usize = room_area.values().sum();
    Score {
        precision_per_segment,
        recall_per_room,
        precision_pooled: best_for_seg.values().sum::<usize>() as f64 / total.max(1) as f64,
        recall_pooled: best_for_room.values().sum::<usize>() as f64 / room_total.max(1) as f64,
        segments: seg_area.len(),
        rooms: room_area.len(),
    }
}
