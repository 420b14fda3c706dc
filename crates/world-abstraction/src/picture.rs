//! Pictures of a world model as SVG: the occupancy map (embedded as a PNG), the GVD
//! skeleton, and the navigation graph; a world file at one of its levels, with a plan's
//! route on top ([`WorldPicture`], in `world_file`).

use crate::gvd::CellSet;
use crate::occupancy::OccupancyGrid;
use crate::topology::{NodeGraph, NodeKind};
use base64::Engine as _;
use std::fmt::Write as _;

mod world_file;

pub use world_file::{Level, Mark, WorldPicture, map_image};

/// The map as a PNG: free cells white, occupied black, unknown grey; image row 0 at the top.
pub fn map_png(grid: &OccupancyGrid) -> Vec<u8> {
    let (w, h) = (grid.width(), grid.height());
    let mut img = image::GrayImage::new(w as u32, h as u32);
    for y in 0..h {
        for x in 0..w {
            let v = match grid.get(x, y) {
                0 => 255,
                -1 => 205,
                _ => 0,
            };
            img.put_pixel(x as u32, (h - 1 - y) as u32, image::Luma([v]));
        }
    }
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .expect("encoding a PNG in memory does not fail");
    out.into_inner()
}

/// A room segmentation as a colour PNG: each region its own colour (the same label gives
/// the same colour on every run), occupied cells black, unknown grey, free cells outside
/// every region white; image row 0 at the top.
pub fn labels_png(grid: &OccupancyGrid, labels: &crate::labels::Labels) -> Vec<u8> {
    let (w, h) = (grid.width(), grid.height());
    let mut img = image::RgbImage::new(w as u32, h as u32);
    for y in 0..h {
        for x in 0..w {
            let l = if x < labels.width() && y < labels.height() {
                labels.get(x, y)
            } else {
                0
            };
            let rgb = match (l, grid.get(x, y)) {
                (0, 0) => [255, 255, 255],
                (0, -1) => [205, 205, 205],
                (0, _) => [0, 0, 0],
                (l, _) => {
                    // Golden-angle hues, fully saturated, light enough to see walls on.
                    let hue = (f64::from(l) * 137.507_764) % 360.0;
                    hsv_to_rgb(hue, 0.55, 0.95)
                }
            };
            img.put_pixel(x as u32, (h - 1 - y) as u32, image::Rgb(rgb));
        }
    }
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .expect("encoding a PNG in memory does not fail");
    out.into_inner()
}

fn hsv_to_rgb(h: f64, s: f64, v: f64) -> [u8; 3] {
    let c = v * s;
    let x = c * (1.0 - ((h / 60.0) % 2.0 - 1.0).abs());
    let (r, g, b) = match (h / 60.0) as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    [r, g, b].map(|t| ((t + m) * 255.0).round() as u8)
}

/// The start of an SVG document one unit per cell, with the map drawn in it.
fn svg_over_map(grid: &OccupancyGrid) -> String {
    let (w, h) = (grid.width(), grid.height());
    let png = base64::engine::general_purpose::STANDARD.encode(map_png(grid));
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
    );
    let _ = writeln!(
        s,
        r#"<image width="{w}" height="{h}" image-rendering="pixelated" href="data:image/png;base64,{png}"/>"#
    );
    s
}

/// Colours of spaces, by index.
pub(crate) const PALETTE: [&str; 10] = [
    "#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4", "#46f0f0", "#f032e6", "#bcf60c",
    "#008080", "#9a6324",
];

/// An SVG of the map, the skeleton (grey) and the graph: edges red, junctions blue, dead
/// ends green, waypoints orange. One SVG unit is one cell.
pub fn graph_svg(grid: &OccupancyGrid, skeleton: Option<&CellSet>, graph: &NodeGraph) -> String {
    let h = grid.height();
    let mut s = svg_over_map(grid);
    // Cell (x, y) with y up is at SVG (x + 0.5, h - y - 0.5).
    let px = |x: usize, y: usize| (x as f64 + 0.5, h as f64 - y as f64 - 0.5);
    if let Some(skel) = skeleton {
        let _ = write!(s, r##"<path fill="#9a9a9a" d=""##);
        for (x, y) in skel.iter() {
            let _ = write!(s, "M{} {}h1v1h-1z", x, h - 1 - y);
        }
        let _ = writeln!(s, r#""/>"#);
    }
    let _ = write!(
        s,
        r##"<g stroke="#d62728" stroke-width="1.6" stroke-linecap="round">"##
    );
    for e in graph.edge_indices() {
        let (a, b) = graph.edge_endpoints(e).expect("edge");
        let ((x1, y1), (x2, y2)) = (
            px(graph[a].cell.0, graph[a].cell.1),
            px(graph[b].cell.0, graph[b].cell.1),
        );
        let _ = write!(s, r#"<line x1="{x1}" y1="{y1}" x2="{x2}" y2="{y2}"/>"#);
    }
    let _ = writeln!(s, "</g>");
    for n in graph.node_weights() {
        let (cx, cy) = px(n.cell.0, n.cell.1);
        let (colour, r) = match n.kind {
            NodeKind::Junction => ("#1f77b4", 3.2),
            NodeKind::DeadEnd => ("#2ca02c", 3.2),
            NodeKind::Waypoint => ("#ff7f0e", 2.4),
        };
        let _ = write!(
            s,
            r#"<circle cx="{cx}" cy="{cy}" r="{r}" fill="{colour}"/>"#
        );
    }
    let _ = writeln!(s, "\n</svg>");
    s
}

/// An SVG of a built world: the map, room outlines (dark blue), edges (grey), nodes
/// coloured by space, entry nodes ringed in black.
pub fn world_svg(grid: &OccupancyGrid, built: &crate::build::BuiltWorld) -> String {
    let (w, h) = (grid.width(), grid.height());
    let mut s = svg_over_map(grid);
    // Room outlines: cells whose right or upper neighbour is in another room.
    let _ = write!(s, r##"<path fill="#1f3a93" d=""##);
    for y in 0..h {
        for x in 0..w {
            let here = built.space_of_cell[y * w + x];
            if here == 0 {
                continue;
            }
            let differs = |nx: usize, ny: usize| {
                let other = built.space_of_cell[ny * w + nx];
                other != 0 && other != here
            };
            if (x + 1 < w && differs(x + 1, y)) || (y + 1 < h && differs(x, y + 1)) {
                let _ = write!(s, "M{} {}h1v1h-1z", x, h - 1 - y);
            }
        }
    }
    let _ = writeln!(s, r#""/>"#);
    let px = |x: usize, y: usize| (x as f64 + 0.5, h as f64 - y as f64 - 0.5);
    let g = &built.graph;
    let _ = write!(s, r##"<g stroke="#777" stroke-width="1.2">"##);
    for e in g.edge_indices() {
        let (a, b) = g.edge_endpoints(e).expect("edge");
        let ((x1, y1), (x2, y2)) = (px(g[a].cell.0, g[a].cell.1), px(g[b].cell.0, g[b].cell.1));
        let _ = write!(s, r#"<line x1="{x1}" y1="{y1}" x2="{x2}" y2="{y2}"/>"#);
    }
    let _ = writeln!(s, "</g>");
    for n in g.node_indices() {
        let node = &built.world.nodes[n.index()];
        let space = built
            .world
            .spaces
            .iter()
            .position(|s| s.name == node.space)
            .unwrap_or(0);
        let entry = g
            .neighbors(n)
            .any(|m| built.world.nodes[m.index()].space != node.space);
        let (cx, cy) = px(g[n].cell.0, g[n].cell.1);
        let stroke = if entry {
            r#" stroke="black" stroke-width="1.5""#
        } else {
            ""
        };
        let r = if entry { 4.0 } else { 2.8 };
        let _ = write!(
            s,
            r#"<circle cx="{cx}" cy="{cy}" r="{r}" fill="{}"{stroke}/>"#,
            PALETTE[space % PALETTE.len()]
        );
    }
    let _ = writeln!(s, "\n</svg>");
    s
}

/// The map's extent, metres: lower left and upper right corners.
pub(crate) fn map_extent(g: &OccupancyGrid) -> (f64, f64, f64, f64) {
    let (ox, oy) = (g.origin[0], g.origin[1]);
    (
        ox,
        oy,
        ox + g.width() as f64 * g.resolution,
        oy + g.height() as f64 * g.resolution,
    )
}
