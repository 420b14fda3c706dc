//! The exact Euclidean distance transform of the free space, with each cell's nearest
//! obstacle (the feature transform), in linear time (Felzenszwalb & Huttenlocher,
//! "Distance transforms of sampled functions", 2012).
//!
//! Obstacles are the cells that are not known to be free, and everything outside the map:
//! a robot cannot leave the map or drive through unknown space. The distances are
//! between cell centres; [`DistanceField::fits`] and [`DistanceField::square_clearance`]
//! measure against the obstacle cells' squares where that differs.

use crate::occupancy::OccupancyGrid;

/// Squared distance, in cells², of a cell with no obstacle anywhere (never happens for a
/// map, whose outside is an obstacle).
pub const FAR: u64 = u64::MAX / 4;

/// Distances from every cell to the nearest obstacle cell.
#[derive(Clone, Debug)]
pub struct DistanceField {
    width: usize,
    height: usize,
    /// Squared distance in cells², row-major from the bottom row, in four bytes a cell
    /// (their pages cost more than the transform's arithmetic). Exact: the outside of the
    /// grid is an obstacle, so no cell is farther than half the grid's smaller side (plus
    /// one) from one, and a grid whose smaller side reaches 131,070 cells has about 2³⁴
    /// cells; the conversion saturates all the same.
    squared: Vec<u32>,
    /// Nearest obstacle cell; coordinates may be −1 or `width` / `height` (the outside).
    nearest: Vec<(i32, i32)>,
}

impl DistanceField {
    /// The distance field of a grid's free space.
    pub fn of_free_space(grid: &OccupancyGrid) -> DistanceField {
        let (w, h) = (grid.width(), grid.height());
        DistanceField::compute(w, h, |x, y| !grid.is_free(x, y))
    }

    /// The distance field of `width × height` cells where `obstacle(x, y)` says which are
    /// obstacles; cells outside count as obstacles.
    pub fn compute(
        width: usize,
        height: usize,
        obstacle: impl Fn(usize, usize) -> bool,
    ) -> DistanceField {
        // Pad by one ring of obstacle cells: the outside of the map.
        let (pw, ph) = (width + 2, height + 2);
        let is_site = |px: usize, py: usize| {
            px == 0 || py == 0 || px == pw - 1 || py == ph - 1 || obstacle(px - 1, py - 1)
        };
        // Pass 1, along each column: the nearest site in the column, by one sweep down and
        // one up over whole rows (row-major: the sites are binary, so no envelope is
        // needed here). Every column has a site in the padding's first and last rows.
        let mut col_arg = vec![0u32; pw * ph];
        for y in 0..ph {
            for x in 0..pw {
                col_arg[y * pw + x] = if is_site(x, y) {
                    y as u32
                } else {
                    col_arg[(y - 1) * pw + x]
                };
            }
        }
        for y in (0..ph - 1).rev() {
            let (row, below) = col_arg[y * pw..(y + 2) * pw].split_at_mut(pw);
            for (here, &next) in row.iter_mut().zip(below.iter()) {
                // `next` is the nearest site at or after row y + 1 (or before it).
                if next as usize > y && (next as usize - y) < (y - *here as usize) {
                    *here = next;
                }
            }
        }
        let mut f = vec![FAR; ph.max(pw)];
        let mut d = vec![0u64; ph.max(pw)];
        let mut arg = vec![0usize; ph.max(pw)];
        let mut env = Envelope::new(ph.max(pw));
        // Pass 2, along each row, over the column distances.
        let mut squared = vec![0u32; width * height];
        let mut nearest = vec![(0, 0); width * height];
        for y in 1..ph - 1 {
            // The squared distance to the column's nearest site.
            for (fx, &sy) in f.iter_mut().zip(&col_arg[y * pw..(y + 1) * pw]) {
                let d = y.abs_diff(sy as usize) as u64;
                *fx = d * d;
            }
            env.transform(&f[..pw], &mut d[..pw], &mut arg[..pw]);
            for x in 1..pw - 1 {
                let i = (y - 1) * width + (x - 1);
                squared[i] = u32::try_from(d[x]).unwrap_or(u32::MAX);
                let sx = arg[x];
                let sy = col_arg[y * pw + sx] as usize;
                nearest[i] = (sx as i32 - 1, sy as i32 - 1);
            }
        }
        DistanceField {
            width,
            height,
            squared,
            nearest,
        }
    }

    /// Width in cells.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in cells.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Squared distance (cells²) from cell `(x, y)` to the nearest obstacle; 0 on one.
    pub fn squared(&self, x: usize, y: usize) -> u64 {
        u64::from(self.squared[y * self.width + x])
    }

    /// Distance (cells) from cell `(x, y)` to the nearest obstacle.
    pub fn distance(&self, x: usize, y: usize) -> f64 {
        (self.squared(x, y) as f64).sqrt()
    }

    /// Whether a disc of radius `radius` (cells) round cell `(x, y)`'s centre overlaps no
    /// obstacle cell's square: where a robot of that radius fits. The distance between
    /// cell centres decides but within half a cell's diagonal of the radius, where the
    /// squares nearby are measured.
    pub fn fits(&self, x: usize, y: usize, radius: f64) -> bool {
        let d = self.distance(x, y);
        if d >= radius + std::f64::consts::FRAC_1_SQRT_2 {
            return true;
        }
        // The nearest obstacle centre's square is at most half a cell nearer than its
        // centre.
        if d < radius + 0.5 {
            return false;
        }
        self.square_clearance((x as f64, y as f64), radius) >= radius
    }

    /// The distance (cells) from the point `(x, y)` (in cells, a cell's centre at whole
    /// numbers) to the nearest obstacle cell's square, the outside of the grid being
    /// obstacle; where no square is nearer than `least`, a lower bound at least `least`.
    pub fn square_clearance(&self, (x, y): (f64, f64), least: f64) -> f64 {
        // A square more than `least + 1` cells from the point's cell along an axis is
        // farther than `least`.
        let reach = (least + 1.0).ceil() as i64;
        let (cx, cy) = (x.round() as i64, y.round() as i64);
        let (w, h) = (self.width as i64, self.height as i64);
        let mut squared = f64::INFINITY;
        for oy in cy - reach..=cy + reach {
            for ox in cx - reach..=cx + reach {
                let inside = ox >= 0 && oy >= 0 && ox < w && oy < h;
                if inside && self.squared(ox as usize, oy as usize) > 0 {
                    continue;
                }
                let dx = ((ox as f64 - x).abs() - 0.5).max(0.0);
                let dy = ((oy as f64 - y).abs() - 0.5).max(0.0);
                squared = squared.min(dx * dx + dy * dy);
            }
        }
        squared.sqrt().min(reach as f64)
    }

    /// Squared distances of all cells, row-major from the bottom row.
    pub fn squared_cells(&self) -> &[u32] {
        &self.squared
    }

    /// Nearest obstacles of all cells, row-major from the bottom row.
    pub fn nearest_cells(&self) -> &[(i32, i32)] {
        &self.nearest
    }

    /// The nearest obstacle cell of `(x, y)`.
    pub fn nearest(&self, x: usize, y: usize) -> (i32, i32) {
        self.nearest[y * self.width + x]
    }
}

/// The lower envelope of parabolas, reused across rows and columns.
struct Envelope {
    v: Vec<usize>,
    z: Vec<f64>,
}

impl Envelope {
    fn new(n: usize) -> Envelope {
        Envelope {
            v: vec![0; n],
            z: vec![0.0; n + 1],
        }
    }

    /// `d[q] = min_p (q − p)² + f[p]` and the minimizing `p`, for the `p` with finite `f`.
    fn transform(&mut self, f: &[u64], d: &mut [u64], arg: &mut [usize]) {
        let n = f.len();
        let mut k: isize = -1;
        let parabola = |p: usize| f[p] as f64 + (p * p) as f64;
        for (q, &fq) in f.iter().enumerate() {
            if fq >= FAR {
                continue;
            }
            loop {
                if k < 0 {
                    k = 0;
                    self.v[0] = q;
                    self.z[0] = f64::NEG_INFINITY;
                    self.z[1] = f64::INFINITY;
                    break;
                }
                let vk = self.v[k as usize];
                let s = (parabola(q) - parabola(vk)) / (2.0 * (q as f64 - vk as f64));
                if s <= self.z[k as usize] {
                    k -= 1;
                    continue;
                }
                k += 1;
                self.v[k as usize] = q;
                self.z[k as usize] = s;
                self.z[k as usize + 1] = f64::INFINITY;
                break;
            }
        }
        if k < 0 {
            d.iter_mut().for_each(|x| *x = FAR);
            return;
        }
        let mut j = 0usize;
        for q in 0..n {
            while self.z[j + 1] < q as f64 {
                j += 1;
            }
            let p = self.v[j];
            let dq = q.abs_diff(p) as u64;
            d[q] = dq * dq + f[p];
            arg[q] = p;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Every obstacle cell of a `w` × `h` grid, the ring of cells round the grid (the
    /// outside) included.
    fn obstacle_cells<'o>(
        w: usize,
        h: usize,
        obstacle: &'o dyn Fn(usize, usize) -> bool,
    ) -> impl Iterator<Item = (i64, i64)> + 'o {
        (-1..=h as i64)
            .flat_map(move |sy| (-1..=w as i64).map(move |sx| (sx, sy)))
            .filter(move |&(sx, sy)| {
                let outside = sx < 0 || sy < 0 || sx >= w as i64 || sy >= h as i64;
                outside || obstacle(sx as usize, sy as usize)
            })
    }

    fn brute(
        w: usize,
        h: usize,
        obstacle: &dyn Fn(usize, usize) -> bool,
        x: usize,
        y: usize,
    ) -> u64 {
        obstacle_cells(w, h, obstacle)
            .map(|(sx, sy)| {
                let (dx, dy) = (sx - x as i64, sy - y as i64);
                (dx * dx + dy * dy) as u64
            })
            .min()
            .unwrap_or(u64::MAX)
    }

    proptest! {
        #[test]
        fn matches_brute_force(w in 1usize..18, h in 1usize..18, seed in proptest::collection::vec(any::<bool>(), 324), density in 1u8..6) {
            let obstacle = |x: usize, y: usize| seed[(y * 18 + x) % 324] && (x * 7 + y * 13).is_multiple_of(density as usize + 1);
            let field = DistanceField::compute(w, h, obstacle);
            for y in 0..h {
                for x in 0..w {
                    let expect = brute(w, h, &obstacle, x, y);
                    prop_assert_eq!(field.squared(x, y), expect);
                    // The recorded nearest obstacle is at that distance and is an obstacle.
                    let (sx, sy) = field.nearest(x, y);
                    let (dx, dy) = (sx as i64 - x as i64, sy as i64 - y as i64);
                    prop_assert_eq!((dx * dx + dy * dy) as u64, expect);
                    let outside = sx < 0 || sy < 0 || sx >= w as i32 || sy >= h as i32;
                    prop_assert!(outside || obstacle(sx as usize, sy as usize));
                }
            }
        }
    }

    /// Distance from the point `(x, y)` to the nearest obstacle square, the outside's
    /// nearest squares (the ring round the grid) included.
    fn brute_square(
        w: usize,
        h: usize,
        obstacle: &dyn Fn(usize, usize) -> bool,
        (x, y): (f64, f64),
    ) -> f64 {
        obstacle_cells(w, h, obstacle)
            .map(|(sx, sy)| {
                let dx = ((sx as f64 - x).abs() - 0.5).max(0.0);
                let dy = ((sy as f64 - y).abs() - 0.5).max(0.0);
                dx.hypot(dy)
            })
            .fold(f64::INFINITY, f64::min)
    }

    proptest! {
        #[test]
        fn fit_and_square_clearance_match_brute_force(
            w in 1usize..18,
            h in 1usize..18,
            seed in proptest::collection::vec(any::<bool>(), 324),
            radius in 0.3f64..5.0,
            (ox, oy) in (-0.49f64..0.49, -0.49f64..0.49),
        ) {
            let obstacle = |x: usize, y: usize| seed[(y * 18 + x) % 324] && (x + 2 * y).is_multiple_of(3);
            let field = DistanceField::compute(w, h, obstacle);
            for y in 0..h {
                for x in 0..w {
                    let at_centre = brute_square(w, h, &obstacle, (x as f64, y as f64));
                    prop_assert_eq!(field.fits(x, y, radius), at_centre >= radius, "({}, {})", x, y);
                    let p = (x as f64 + ox, y as f64 + oy);
                    let (got, expect) = (field.square_clearance(p, radius), brute_square(w, h, &obstacle, p));
                    if expect < radius {
                        prop_assert!((got - expect).abs() < 1e-9, "{:?}: {} against {}", p, got, expect);
                    } else {
                        prop_assert!(got >= radius - 1e-9 && got <= expect + 1e-9, "{:?}: {} against {}", p, got, expect);
                    }
                }
            }
        }
    }

    #[test]
    fn a_cell_beside_an_obstacle_by_the_radius_between_centres_does_not_fit() {
        // One obstacle cell at (10, 10): 3 cells from its centre, 2.5 from its square.
        let field = DistanceField::compute(21, 21, |x, y| (x, y) == (10, 10));
        assert_eq!(field.distance(13, 10), 3.0);
        assert!(!field.fits(13, 10, 3.0));
        assert!(field.fits(13, 10, 2.5));
        // Diagonally, 2.5 cells along each axis from the square: √12.5 ≈ 3.54.
        assert!(field.fits(13, 13, 3.5) && !field.fits(13, 13, 3.6));
    }

    #[test]
    fn corridor_clearance() {
        // A 9-cell-high corridor with no inner obstacle: the middle row is 5 cells from the
        // outside on both sides.
        let field = DistanceField::compute(40, 9, |_, _| false);
        assert_eq!(field.squared(20, 4), 25);
        assert_eq!(field.squared(20, 0), 1);
    }
}
