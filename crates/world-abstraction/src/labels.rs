//! A labelling of a grid's cells into regions: rooms found by the segmentation, or the
//! ground truth read from a label image.

use std::collections::HashMap;

/// A labelling of the grid's cells: 0 outside every region, 1.. a region.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Labels {
    width: usize,
    height: usize,
    labels: Vec<u32>,
    count: u32,
}

impl Labels {
    /// Width of the grid.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height of the grid.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The label of cell `(x, y)` (row 0 at the bottom).
    pub fn get(&self, x: usize, y: usize) -> u32 {
        self.labels[y * self.width + x]
    }

    /// Every cell's label, row-major with row 0 at the bottom.
    pub fn cells(&self) -> &[u32] {
        &self.labels
    }

    /// Number of regions; labels run from 1 to this.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// From a raw row-major array (row 0 at the bottom); labels are renumbered 1.. in
    /// order of first appearance.
    ///
    /// # Panics
    ///
    /// If `raw` does not hold `width × height` labels.
    pub fn from_raw(width: usize, height: usize, raw: &[u32]) -> Labels {
        Labels::from_vec(width, height, raw.to_vec())
    }

    /// As [`Labels::from_raw`], renumbering the array in place.
    ///
    /// # Panics
    ///
    /// If `labels` does not hold `width × height` labels.
    pub fn from_vec(width: usize, height: usize, mut labels: Vec<u32>) -> Labels {
        assert_eq!(labels.len(), width * height, "a label for each cell");
        // A table from raw label to new one when the raw labels are small (they count
        // regions), a hash map otherwise.
        let top = labels.iter().copied().max().unwrap_or(0) as usize;
        let mut count = 0u32;
        if top <= 4 * labels.len() + 1024 {
            let mut table = vec![0u32; top + 1];
            for l in labels.iter_mut().filter(|l| **l != 0) {
                let t = &mut table[*l as usize];
                if *t == 0 {
                    count += 1;
                    *t = count;
                }
                *l = *t;
            }
        } else {
            let mut map = HashMap::new();
            for l in labels.iter_mut().filter(|l| **l != 0) {
                let next = map.len() as u32 + 1;
                *l = *map.entry(*l).or_insert(next);
            }
            count = map.len() as u32;
        }
        Labels {
            width,
            height,
            count,
            labels,
        }
    }
}

/// Reads a label image (8- or 16-bit grey, 0 = no room; row 0 at the top, as images are).
pub fn load_label_image(path: &std::path::Path) -> Result<Labels, String> {
    let img = image::open(path)
        .map_err(|e| format!("{}: {e}", path.display()))?
        .into_luma16();
    let (w, h) = (img.width() as usize, img.height() as usize);
    let mut raw = vec![0u32; w * h];
    for (x, y, p) in img.enumerate_pixels() {
        raw[(h - 1 - y as usize) * w + x as usize] = u32::from(p.0[0]);
    }
    Ok(Labels::from_vec(w, h, raw))
}
