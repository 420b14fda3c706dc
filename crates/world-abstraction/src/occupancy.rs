//! Occupancy grids, and reading them from ROS `map_server` maps (a YAML file naming a PGM or
//! PNG image).
//!
//! The reading follows `map_server`'s image loader: a pixel's value is the mean of its
//! colour channels, inverted when `negate` is set; `occ = (255 − value) / 255`; in
//! `trinary` mode (the default) a pixel is occupied when `occ > occupied_thresh`, free when
//! `occ < free_thresh`, unknown otherwise. In `scale` mode the pixels between the two
//! thresholds get an occupancy of 1–99, and in `raw` mode the value itself is the
//! occupancy (0 free, 255 unknown). The origin is the pose of the lower-left pixel, y up
//! (REP 103): grid row 0 is the image's bottom row.

use file_error::FileError;
use serde::Deserialize;
use std::path::Path;

/// Maps with more cells than this are refused before their image is decoded.
pub const MAX_CELLS: u64 = 1 << 28;
/// Map YAML files larger than this are refused.
pub const MAX_YAML_BYTES: u64 = 1 << 20;
/// Map images larger than this (bytes) are refused.
pub const MAX_IMAGE_BYTES: u64 = 1 << 30;

/// Occupancy of one cell, as in ROS `nav_msgs/OccupancyGrid`: −1 unknown, 0 free,
/// 1–100 occupied with increasing certainty.
pub type Occupancy = i8;

/// A 2-D occupancy grid.
#[derive(Clone, Debug, PartialEq)]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    /// Metres per cell.
    pub resolution: f64,
    /// Pose of the lower-left cell's corner: x, y (metres) and yaw (radians).
    pub origin: [f64; 3],
    /// Row-major, row 0 at the bottom.
    cells: Vec<Occupancy>,
}

impl OccupancyGrid {
    /// A grid of `width × height` cells, all `value`.
    pub fn filled(width: usize, height: usize, resolution: f64, value: Occupancy) -> OccupancyGrid {
        OccupancyGrid {
            width,
            height,
            resolution,
            origin: [0.0; 3],
            cells: vec![value; width * height],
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

    /// The occupancy of cell `(x, y)`, row `y` counted from the bottom.
    pub fn get(&self, x: usize, y: usize) -> Occupancy {
        self.cells[y * self.width + x]
    }

    /// Sets cell `(x, y)`.
    pub fn set(&mut self, x: usize, y: usize, value: Occupancy) {
        self.cells[y * self.width + x] = value;
    }

    /// Whether cell `(x, y)` is known to be free.
    pub fn is_free(&self, x: usize, y: usize) -> bool {
        self.get(x, y) == 0
    }

    /// All cells, row-major from the bottom row.
    pub fn cells(&self) -> &[Occupancy] {
        &self.cells
    }

    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.cells.iter().filter(|&&c| c == 0).count()
    }

    /// World coordinates (metres) of the centre of cell `(x, y)`.
    pub fn cell_to_world(&self, x: f64, y: f64) -> (f64, f64) {
        let (lx, ly) = ((x + 0.5) * self.resolution, (y + 0.5) * self.resolution);
        let (s, c) = self.origin[2].sin_cos();
        (
            self.origin[0] + c * lx - s * ly,
            self.origin[1] + s * lx + c * ly,
        )
    }

    /// The cell containing world point `(wx, wy)`, as fractional cell coordinates.
    pub fn world_to_cell(&self, wx: f64, wy: f64) -> (f64, f64) {
        let (dx, dy) = (wx - self.origin[0], wy - self.origin[1]);
        let (s, c) = self.origin[2].sin_cos();
        let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
        (lx / self.resolution - 0.5, ly / self.resolution - 0.5)
    }
}

/// How pixel values become occupancies (`mode` in the YAML).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Occupied, free or unknown by the two thresholds.
    Trinary,
    /// Between the thresholds, an occupancy of 1–99.
    Scale,
    /// The pixel value is the occupancy.
    Raw,
}

/// The fields of a `map_server` YAML file this crate reads; others are ignored.
#[derive(Debug, Deserialize)]
struct MapYaml {
    image: String,
    resolution: f64,
    origin: Vec<f64>,
    #[serde(default)]
    negate: Negate,
    occupied_thresh: f64,
    free_thresh: f64,
    #[serde(default)]
    mode: Option<String>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(untagged)]
enum Negate {
    #[default]
    Unset,
    Int(i64),
    Bool(bool),
}

/// An error reading a map.
pub type MapError = FileError;

fn whole(file: &Path, message: impl Into<String>) -> MapError {
    FileError::whole(file, message)
}

/// The 1-based line and column of `key:` at the start of a line of `text`, for errors about
/// a field's value.
fn key_position(text: &str, key: &str) -> (usize, usize) {
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        if let Some(rest) = trimmed.strip_prefix(key)
            && rest.trim_start().starts_with(':')
        {
            return (i + 1, line.len() - trimmed.len() + 1);
        }
    }
    (0, 0)
}

/// Reads a ROS `map_server` map: the YAML file and the image it names (PGM or PNG,
/// relative to the YAML's folder).
pub fn load_map(yaml_path: &Path) -> Result<OccupancyGrid, MapError> {
    let text = file_error::reading::read_capped(yaml_path, MAX_YAML_BYTES, "a map YAML file")?;
    let spec = parse_map_yaml(&text, yaml_path)?;
    let image_path = yaml_path
        .parent()
        .unwrap_or(Path::new("."))
        .join(&spec.image);
    let mut grid = load_image(
        &image_path,
        spec.mode,
        spec.negate,
        spec.occupied_thresh,
        spec.free_thresh,
    )?;
    grid.resolution = spec.resolution;
    grid.origin = spec.origin;
    if grid.free_count() == 0 {
        return Err(whole(&image_path, "the map has no free cell"));
    }
    Ok(grid)
}

/// The settings of a `map_server` YAML file, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct MapSpec {
    /// The image, relative to the YAML file's folder.
    pub image: String,
    /// Metres per pixel.
    pub resolution: f64,
    /// The pose of the lower-left pixel: x, y (metres), yaw (radians).
    pub origin: [f64; 3],
    /// Whether white means occupied.
    pub negate: bool,
    /// Occupancy above which a pixel is occupied.
    pub occupied_thresh: f64,
    /// Occupancy below which a pixel is free.
    pub free_thresh: f64,
    /// How pixel values become occupancies.
    pub mode: Mode,
}

/// Parses and checks a map YAML's text; `yaml_path` is used in messages.
pub fn parse_map_yaml(text: &str, yaml_path: &Path) -> Result<MapSpec, MapError> {
    let yaml: MapYaml = serde_saphyr::from_str(text).map_err(|e| {
        let (line, column) = e
            .location()
            .map_or((0, 0), |l| (l.line() as usize, l.column() as usize));
        let message = e.without_snippet().to_string();
        let message = message.lines().next().unwrap_or("invalid YAML").to_owned();
        MapError {
            file: yaml_path.to_owned(),
            line,
            column,
            message,
        }
    })?;
    let at = |key: &str, message: String| {
        let (line, column) = key_position(text, key);
        MapError {
            file: yaml_path.to_owned(),
            line,
            column,
            message,
        }
    };
    if !(yaml.resolution.is_finite() && yaml.resolution > 0.0) {
        return Err(at(
            "resolution",
            format!(
                "resolution must be a positive number of metres per pixel, not {}",
                yaml.resolution
            ),
        ));
    }
    if !(yaml.origin.len() == 3 || yaml.origin.len() == 2)
        || yaml.origin.iter().any(|v| !v.is_finite())
    {
        return Err(at(
            "origin",
            "origin must be [x, y, yaw] with finite numbers".into(),
        ));
    }
    let negate = match yaml.negate {
        Negate::Unset | Negate::Int(0) | Negate::Bool(false) => false,
        Negate::Int(1) | Negate::Bool(true) => true,
        Negate::Int(n) => return Err(at("negate", format!("negate must be 0 or 1, not {n}"))),
    };
    for (key, v) in [
        ("occupied_thresh", yaml.occupied_thresh),
        ("free_thresh", yaml.free_thresh),
    ] {
        if !(0.0..=1.0).contains(&v) {
            return Err(at(key, format!("{key} must be between 0 and 1, not {v}")));
        }
    }
    if yaml.free_thresh > yaml.occupied_thresh {
        return Err(at(
            "free_thresh",
            format!(
                "free_thresh {} is above occupied_thresh {}",
                yaml.free_thresh, yaml.occupied_thresh
            ),
        ));
    }
    let mode = match yaml.mode.as_deref() {
        None | Some("trinary") => Mode::Trinary,
        Some("scale") => Mode::Scale,
        Some("raw") => Mode::Raw,
        Some(other) => {
            return Err(at(
                "mode",
                format!("mode must be trinary, scale or raw, not `{other}`"),
            ));
        }
    };
    Ok(MapSpec {
        image: yaml.image,
        resolution: yaml.resolution,
        origin: [
            yaml.origin[0],
            yaml.origin[1],
            yaml.origin.get(2).copied().unwrap_or(0.0),
        ],
        negate,
        occupied_thresh: yaml.occupied_thresh,
        free_thresh: yaml.free_thresh,
        mode,
    })
}

/// Reads an occupancy image with `map_server`'s rules (see the module doc).
pub fn load_image(
    path: &Path,
    mode: Mode,
    negate: bool,
    occupied_thresh: f64,
    free_thresh: f64,
) -> Result<OccupancyGrid, MapError> {
    let meta = std::fs::metadata(path)
        .map_err(|e| whole(path, format!("cannot read the map image: {e}")))?;
    if meta.len() > MAX_IMAGE_BYTES {
        return Err(whole(
            path,
            format!(
                "{} bytes is more than a map image may have ({MAX_IMAGE_BYTES})",
                meta.len()
            ),
        ));
    }
    let bytes =
        std::fs::read(path).map_err(|e| whole(path, format!("cannot read the map image: {e}")))?;
    decode_image(&bytes, path, mode, negate, occupied_thresh, free_thresh)
}

/// Decodes an occupancy image's bytes with `map_server`'s rules; `path` is used in
/// messages. Images of more than [`MAX_CELLS`] pixels are refused before decoding.
pub fn decode_image(
    bytes: &[u8],
    path: &Path,
    mode: Mode,
    negate: bool,
    occupied_thresh: f64,
    free_thresh: f64,
) -> Result<OccupancyGrid, MapError> {
    // The format from the bytes, else from the file's extension.
    let reader = || {
        let mut r = image::ImageReader::new(std::io::Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| whole(path, format!("cannot read the map image: {e}")))?;
        if r.format().is_none()
            && let Ok(f) = image::ImageFormat::from_path(path)
        {
            r.set_format(f);
        }
        Ok::<_, MapError>(r)
    };
    let probe = reader()?;
    if probe.format().is_none() {
        return Err(whole(path, "not a PGM or PNG image"));
    }
    let (w, h) = probe
        .into_dimensions()
        .map_err(|e| whole(path, format!("not a readable PGM or PNG image: {e}")))?;
    if u64::from(w) * u64::from(h) > MAX_CELLS {
        return Err(whole(
            path,
            format!("{w} × {h} pixels is more than the {MAX_CELLS} cells a map may have"),
        ));
    }
    if w == 0 || h == 0 {
        return Err(whole(path, "the map image is empty"));
    }
    // Decoding keeps the image crate's memory limits (512 MiB per allocation).
    let img = reader()?
        .decode()
        .map_err(|e| whole(path, format!("not a readable PGM or PNG image: {e}")))?;
    if (img.width(), img.height()) != (w, h) {
        return Err(whole(path, "the map image's size changed while decoding"));
    }
    let has_alpha = img.color().has_alpha();
    let channels = usize::from(img.color().channel_count());
    let colour = channels - usize::from(has_alpha);
    let rgba = img.to_rgba8();
    let (width, height) = (w as usize, h as usize);
    let mut grid = OccupancyGrid::filled(width, height, 1.0, -1);
    for (px, py, p) in rgba.enumerate_pixels() {
        let sum: u32 = p.0[..colour.min(3)].iter().map(|&c| u32::from(c)).sum();
        let mut value = f64::from(sum) / colour.min(3) as f64;
        if negate {
            value = 255.0 - value;
        }
        let alpha = if has_alpha { p.0[3] } else { 255 };
        let occ = (255.0 - value) / 255.0;
        let cell: Occupancy = match mode {
            Mode::Raw => {
                let v = value.round() as i64;
                if v >= 255 {
                    -1
                } else {
                    v.min(100) as Occupancy
                }
            }
            _ if occ > occupied_thresh => 100,
            _ if occ < free_thresh => 0,
            Mode::Trinary => -1,
            Mode::Scale if alpha < 255 => -1,
            Mode::Scale => {
                let ratio = (occ - free_thresh) / (occupied_thresh - free_thresh);
                (1.0 + 98.0 * ratio).round() as Occupancy
            }
        };
        grid.set(px as usize, height - 1 - py as usize, cell);
    }
    Ok(grid)
}

/// The cells of the straight line from cell `a` to cell `b`, both included, in order
/// (Bresenham).
pub fn line_cells(a: (i64, i64), b: (i64, i64)) -> impl Iterator<Item = (i64, i64)> {
    let (dx, dy) = ((b.0 - a.0).abs(), -(b.1 - a.1).abs());
    let (sx, sy) = ((b.0 - a.0).signum(), (b.1 - a.1).signum());
    let (mut x, mut y, mut err) = (a.0, a.1, dx + dy);
    let mut done = false;
    std::iter::from_fn(move || {
        if done {
            return None;
        }
        let cell = (x, y);
        if cell == b {
            done = true;
        } else {
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
        Some(cell)
    })
}

/// The 8 moves from cell `c` (row-major in a `width × height` grid) to cells where `ok`
/// holds, with their lengths in cells; a diagonal only when both cells beside it are ok
/// (no corner cut). In the order left, right, down, up, then the diagonals.
pub fn moves8(
    c: usize,
    width: usize,
    height: usize,
    ok: impl Fn(usize) -> bool,
) -> impl Iterator<Item = (usize, f64)> {
    let (x, y) = ((c % width) as i64, (c / width) as i64);
    let at = move |dx: i64, dy: i64| {
        let (nx, ny) = (x + dx, y + dy);
        (nx >= 0 && ny >= 0 && (nx as usize) < width && (ny as usize) < height)
            .then(|| ny as usize * width + nx as usize)
            .filter(|&n| ok(n))
    };
    const SQRT_2: f64 = std::f64::consts::SQRT_2;
    [
        (-1, 0, 1.0),
        (1, 0, 1.0),
        (0, -1, 1.0),
        (0, 1, 1.0),
        (-1, -1, SQRT_2),
        (-1, 1, SQRT_2),
        (1, -1, SQRT_2),
        (1, 1, SQRT_2),
    ]
    .into_iter()
    .filter_map(move |(dx, dy, step)| {
        let n = at(dx, dy)?;
        (dx == 0 || dy == 0 || (at(dx, 0).is_some() && at(0, dy).is_some())).then_some((n, step))
    })
}

/// The 4-neighbours of cell `(x, y)` inside a `width × height` grid, in the order left,
/// right, down, up.
pub fn neighbours4(
    x: usize,
    y: usize,
    width: usize,
    height: usize,
) -> impl Iterator<Item = (usize, usize)> {
    [
        (x.wrapping_sub(1), y),
        (x + 1, y),
        (x, y.wrapping_sub(1)),
        (x, y + 1),
    ]
    .into_iter()
    .filter(move |&(nx, ny)| nx < width && ny < height)
}

#[cfg(test)]
impl OccupancyGrid {
    /// A grid of `width × height` 5 cm cells, free but where `blocked` says.
    pub(crate) fn from_fn(
        width: usize,
        height: usize,
        blocked: impl Fn(usize, usize) -> bool,
    ) -> OccupancyGrid {
        let mut g = OccupancyGrid::filled(width, height, 0.05, 0);
        for y in 0..height {
            for x in 0..width {
                if blocked(x, y) {
                    g.set(x, y, 100);
                }
            }
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_world_round_trip() {
        let mut g = OccupancyGrid::filled(10, 5, 0.05, 0);
        g.origin = [-1.0, 2.0, 0.0];
        let (wx, wy) = g.cell_to_world(3.0, 4.0);
        assert!((wx - (-1.0 + 0.175)).abs() < 1e-12 && (wy - (2.0 + 0.225)).abs() < 1e-12);
        let (cx, cy) = g.world_to_cell(wx, wy);
        assert!((cx - 3.0).abs() < 1e-9 && (cy - 4.0).abs() < 1e-9);
        g.origin[2] = 0.7;
        let (wx, wy) = g.cell_to_world(3.0, 4.0);
        let (cx, cy) = g.world_to_cell(wx, wy);
        assert!((cx - 3.0).abs() < 1e-9 && (cy - 4.0).abs() < 1e-9);
    }
}
