//! Reading ROS map_server maps: the real maps, each mode on synthetic images, and
//! corrupted inputs.

use std::path::{Path, PathBuf};
use world_abstraction::occupancy::{MAX_CELLS, load_map};

fn repo_map(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../maps")
        .join(name)
        .join("map.yaml")
}

/// Pixels of a binary PGM (P5, maxval 255), parsed here independently of the crate.
fn pgm_pixels(path: &Path) -> (usize, usize, Vec<u8>) {
    let bytes = std::fs::read(path).unwrap();
    let mut fields = Vec::new();
    let mut i = 0;
    while fields.len() < 4 {
        while bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        if bytes[i] == b'#' {
            while bytes[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        let start = i;
        while !bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        fields.push(String::from_utf8_lossy(&bytes[start..i]).into_owned());
    }
    assert_eq!(fields[0], "P5");
    let (w, h): (usize, usize) = (fields[1].parse().unwrap(), fields[2].parse().unwrap());
    (w, h, bytes[i + 1..i + 1 + w * h].to_vec())
}

#[test]
fn real_maps_follow_the_ipa_rule() {
    for name in ["ipa_lab_ipa", "ipa_lab_intel", "ipa_freiburg79"] {
        let yaml = repo_map(name);
        let grid = load_map(&yaml).unwrap_or_else(|e| panic!("{e}"));
        let (w, h, px) = pgm_pixels(&yaml.with_file_name("map.pgm"));
        assert_eq!((grid.width(), grid.height()), (w, h), "{name}");
        for row in 0..h {
            for col in 0..w {
                // Image row 0 is the top; grid row 0 the bottom.
                let expect_free = px[row * w + col] >= 250;
                assert_eq!(
                    grid.is_free(col, h - 1 - row),
                    expect_free,
                    "{name} pixel ({col}, {row})"
                );
                assert!(grid.get(col, h - 1 - row) == 0 || grid.get(col, h - 1 - row) == 100);
            }
        }
    }
}

#[test]
fn small_house_is_trinary_with_unknown_cells() {
    let grid = load_map(&repo_map("aws_small_house")).unwrap();
    assert_eq!((grid.width(), grid.height()), (500, 500));
    assert_eq!(grid.origin, [-12.5, -12.5, 0.0]);
    let unknown = grid.cells().iter().filter(|&&c| c == -1).count();
    let occupied = grid.cells().iter().filter(|&&c| c == 100).count();
    assert!(unknown > 0 && occupied > 0 && grid.free_count() > 0);
    // The lower-left cell's centre is half a cell from the origin.
    let (x, y) = grid.cell_to_world(0.0, 0.0);
    assert!((x + 12.475).abs() < 1e-9 && (y + 12.475).abs() < 1e-9);
}

struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("wa-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }
    fn write(&self, name: &str, bytes: &[u8]) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A 4 × 1 PGM with the given pixel values.
fn pgm(values: [u8; 4]) -> Vec<u8> {
    let mut v = b"P5\n4 1\n255\n".to_vec();
    v.extend(values);
    v
}

fn yaml(mode: &str, negate: u8) -> String {
    format!(
        "image: m.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\nnegate: {negate}\noccupied_thresh: 0.65\nfree_thresh: 0.196\n{mode}"
    )
}

#[test]
fn modes_and_negate() {
    let s = Scratch::new("modes");
    // 254 → occ 0.004 free; 0 → occ 1 occupied; 205 → occ 0.196 (not < 0.196) between; 100 → 0.61 between.
    s.write("m.pgm", &pgm([254, 0, 205, 100]));
    let y = s.write("t.yaml", yaml("", 0).as_bytes());
    let g = load_map(&y).unwrap();
    assert_eq!(g.cells(), &[0, 100, -1, -1]);
    assert_eq!(g.origin, [1.0, 2.0, 0.0]);
    let y = s.write("s.yaml", yaml("mode: scale\n", 0).as_bytes());
    let g = load_map(&y).unwrap();
    let ratio = |occ: f64| (1.0 + 98.0 * (occ - 0.196) / (0.65 - 0.196)).round() as i8;
    assert_eq!(
        g.cells(),
        &[0, 100, ratio(50.0 / 255.0), ratio(155.0 / 255.0)]
    );
    // Negated: 1, 255, 50, 155 → occ 0.996, 0, 0.804, 0.392.
    let y = s.write("n.yaml", yaml("", 1).as_bytes());
    let g = load_map(&y).unwrap();
    assert_eq!(g.cells(), &[100, 0, 100, -1]);
    s.write("m.pgm", &pgm([0, 100, 255, 42]));
    let y = s.write("r.yaml", yaml("mode: raw\n", 0).as_bytes());
    let g = load_map(&y).unwrap();
    assert_eq!(g.cells(), &[0, 100, -1, 42]);
}

#[test]
fn png_and_row_order() {
    let s = Scratch::new("png");
    // 1 × 2 image: top pixel black (occupied), bottom white (free).
    let img = image::GrayImage::from_raw(1, 2, vec![0, 255]).unwrap();
    img.save(s.0.join("m.png")).unwrap();
    let y = s.write("p.yaml", yaml("", 0).replace("m.pgm", "m.png").as_bytes());
    let g = load_map(&y).unwrap();
    assert_eq!(
        (g.get(0, 0), g.get(0, 1)),
        (0, 100),
        "grid row 0 is the image's bottom row"
    );
}

#[track_caller]
fn expect_error(
    yaml_text: &str,
    image: Option<&[u8]>,
    file_ends: &str,
    line: usize,
    message: &str,
) {
    let s = Scratch::new("err");
    if let Some(bytes) = image {
        s.write("m.pgm", bytes);
    }
    let y = s.write("bad.yaml", yaml_text.as_bytes());
    let e = load_map(&y).expect_err("should fail");
    assert!(e.file.to_string_lossy().ends_with(file_ends), "{e}");
    assert_eq!(e.line, line, "{e}");
    assert!(
        e.message.contains(message),
        "`{}` lacks `{message}`",
        e.message
    );
}

#[test]
fn corrupted_maps_give_one_clear_error() {
    let ok = pgm([254, 0, 0, 0]);
    let base = yaml("", 0);
    expect_error(&base, None, "m.pgm", 0, "cannot read the map image");
    expect_error(
        "image: m.pgm\nresolution: [0.1\n",
        Some(&ok),
        "bad.yaml",
        2,
        "",
    );
    expect_error(
        &base.replace("resolution: 0.1", "resolution: -1"),
        Some(&ok),
        "bad.yaml",
        2,
        "resolution must be a positive",
    );
    expect_error(
        &base.replace("resolution: 0.1\n", ""),
        Some(&ok),
        "bad.yaml",
        1,
        "resolution",
    );
    expect_error(
        &base.replace("[1.0, 2.0, 0.0]", "[1.0]"),
        Some(&ok),
        "bad.yaml",
        3,
        "origin must be",
    );
    expect_error(
        &base.replace("negate: 0", "negate: 7"),
        Some(&ok),
        "bad.yaml",
        4,
        "negate must be 0 or 1",
    );
    expect_error(
        &base.replace("free_thresh: 0.196", "free_thresh: 0.9"),
        Some(&ok),
        "bad.yaml",
        6,
        "above occupied_thresh",
    );
    expect_error(
        &base.replace("occupied_thresh: 0.65", "occupied_thresh: 1.5"),
        Some(&ok),
        "bad.yaml",
        5,
        "between 0 and 1",
    );
    expect_error(
        &yaml("mode: fancy\n", 0),
        Some(&ok),
        "bad.yaml",
        7,
        "mode must be trinary",
    );
    expect_error(&base, Some(&pgm([0, 0, 0, 0])), "m.pgm", 0, "no free cell");
    expect_error(
        &base,
        Some(b"P5\n4 1\n255\n\x01"),
        "m.pgm",
        0,
        "not a readable",
    );
    expect_error(
        &base,
        Some(b"this is not an image"),
        "m.pgm",
        0,
        "not a readable PGM or PNG image",
    );
    expect_error(
        &base,
        Some(b"P5\n100000 100000\n255\n"),
        "m.pgm",
        0,
        &format!("{MAX_CELLS} cells"),
    );
}

#[test]
fn missing_yaml_names_the_file() {
    let e = load_map(Path::new("/nonexistent/map.yaml")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "/nonexistent/map.yaml: cannot read: No such file or directory (os error 2)"
    );
}
