//! Pictures of a world model as SVG: the occupancy map (embedded as a PNG), the GVD
//! skeleton, and the navigation graph.

use crate::gvd::CellSet;
use crate::occupancy::OccupancyGrid;
use crate::topology::{NodeGraph, NodeKind};
use base64::Engine as _;
use quick_xml::escape::escape;
use std::fmt::Write as _;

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
const PALETTE: [&str; 10] = [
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

/// An SVG of a world file alone (no map): edges, nodes coloured by space with their names,
/// entry nodes ringed, objects, the robot's start and heading, and — if given — a path
/// through nodes (by index), drawn on top.
pub fn world_file_svg(world: &world_model::world::CheckedWorld, path: &[usize]) -> String {
    world_file_svg_over(world, path, None)
}

/// The same picture over an occupancy map (drawn in the world's frame: the map's origin
/// and resolution place it; a map's yaw is not drawn).
pub fn world_file_svg_over(
    world: &world_model::world::CheckedWorld,
    path: &[usize],
    map: Option<&OccupancyGrid>,
) -> String {
    let w = world.world();
    let frame = Frame::around(w, map);
    let (width, height) = (frame.width, frame.height);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.1} {height:.1}" font-family="sans-serif" font-size="10">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    if let Some(g) = map {
        frame.draw_map(&mut s, g);
    }
    let at = |i: usize| frame.point(w.nodes[i].x, w.nodes[i].y);
    let _ = write!(s, r##"<g stroke="#999" stroke-width="1.5">"##);
    for (a, b) in &w.edges {
        let (ia, ib) = (
            world.node(a).expect("checked"),
            world.node(b).expect("checked"),
        );
        let ((ax, ay), (bx, by)) = (at(ia), at(ib));
        let _ = write!(
            s,
            r#"<line x1="{ax:.1}" y1="{ay:.1}" x2="{bx:.1}" y2="{by:.1}"/>"#
        );
    }
    let _ = writeln!(s, "</g>");
    if path.len() > 1 {
        let points: Vec<String> = path
            .iter()
            .map(|&i| {
                let (x, y) = at(i);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = writeln!(
            s,
            r##"<polyline class="plan" fill="none" stroke="#d62728" stroke-width="4" stroke-opacity="0.7" stroke-linejoin="round" points="{}"/>"##,
            points.join(" ")
        );
    }
    draw_nodes(&mut s, world, &frame);
    for o in &w.objects {
        let (x, y) = at(world.node(&o.node).expect("checked"));
        let _ = write!(
            s,
            r##"<path d="M{:.1} {:.1}l6 6l-6 6l-6 -6z" fill="#ffbf00" stroke="black"/><text x="{:.1}" y="{:.1}" font-weight="bold">{}</text>"##,
            x,
            y - 18.0,
            x + 8.0,
            y - 10.0,
            escape(&o.name)
        );
    }
    let (rx, ry) = at(world.node(&w.robot.node).expect("checked"));
    let (hs, hc) = w.robot.heading.to_radians().sin_cos();
    let _ = writeln!(
        s,
        r#"<line x1="{rx:.1}" y1="{ry:.1}" x2="{:.1}" y2="{:.1}" stroke="black" stroke-width="3"/><circle cx="{rx:.1}" cy="{ry:.1}" r="8" fill="none" stroke="black" stroke-width="2"/>"#,
        rx + 20.0 * hc,
        ry - 20.0 * hs
    );
    let _ = writeln!(s, "</svg>");
    s
}

/// The picture's frame: the world's nodes and the map (when drawn under them), at most
/// 1000 pixels across and 100 pixels a metre, with a margin.
struct Frame {
    x0: f64,
    y0: f64,
    scale: f64,
    margin: f64,
    width: f64,
    height: f64,
}

impl Frame {
    fn around(w: &world_model::world::World, map: Option<&OccupancyGrid>) -> Frame {
        let (mut x0, mut y0, mut x1, mut y1) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        for n in &w.nodes {
            x0 = x0.min(n.x);
            y0 = y0.min(n.y);
            x1 = x1.max(n.x);
            y1 = y1.max(n.y);
        }
        if let Some((mx0, my0, mx1, my1)) = map.map(map_extent) {
            x0 = x0.min(mx0);
            y0 = y0.min(my0);
            x1 = x1.max(mx1);
            y1 = y1.max(my1);
        }
        let span = (x1 - x0).max(y1 - y0).max(1.0);
        let scale = (1000.0 / span).min(100.0);
        let margin = 40.0;
        Frame {
            x0,
            y0,
            scale,
            margin,
            width: (x1 - x0) * scale + 2.0 * margin,
            height: (y1 - y0) * scale + 2.0 * margin,
        }
    }

    /// The picture's coordinates of a point, metres.
    fn point(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.margin + (x - self.x0) * self.scale,
            self.height - self.margin - (y - self.y0) * self.scale,
        )
    }

    /// The map as an embedded PNG, faded.
    fn draw_map(&self, s: &mut String, g: &OccupancyGrid) {
        let (mx0, _, mx1, my1) = map_extent(g);
        let png = base64::engine::general_purpose::STANDARD.encode(map_png(g));
        let (ix, iy) = self.point(mx0, my1);
        let (iw, ih) = (
            (mx1 - mx0) * self.scale,
            g.height() as f64 * g.resolution * self.scale,
        );
        let _ = writeln!(
            s,
            r#"<image x="{ix:.1}" y="{iy:.1}" width="{iw:.1}" height="{ih:.1}" opacity="0.6" preserveAspectRatio="none" image-rendering="pixelated" href="data:image/png;base64,{png}"/>"#
        );
    }
}

/// The map's extent, metres: lower left and upper right corners.
fn map_extent(g: &OccupancyGrid) -> (f64, f64, f64, f64) {
    let (ox, oy) = (g.origin[0], g.origin[1]);
    (
        ox,
        oy,
        ox + g.width() as f64 * g.resolution,
        oy + g.height() as f64 * g.resolution,
    )
}

/// Every node, coloured by its space and ringed when it is an entry node, with its name.
fn draw_nodes(s: &mut String, world: &world_model::world::CheckedWorld, frame: &Frame) {
    for (i, n) in world.world().nodes.iter().enumerate() {
        let space = world.space(&n.space).unwrap_or(0);
        let (x, y) = frame.point(n.x, n.y);
        let stroke = if world.is_entry(i) {
            r#" stroke="black" stroke-width="2""#
        } else {
            ""
        };
        let _ = write!(
            s,
            r#"<circle cx="{x:.1}" cy="{y:.1}" r="5" fill="{}"{stroke}><title>{} ({})</title></circle><text x="{:.1}" y="{:.1}">{}</text>"#,
            PALETTE[space % PALETTE.len()],
            escape(&n.name),
            escape(&n.space),
            x + 6.0,
            y - 6.0,
            escape(&n.name)
        );
    }
}
