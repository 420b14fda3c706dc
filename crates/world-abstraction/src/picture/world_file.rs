//! A world file as a picture people can read at any size: one level of the abstraction
//! (rooms, spaces or nodes) over the map it came from, sizes scaled to the world, names
//! written only where they fit (every element keeps its name as a tooltip), a plan's
//! route on top with its start, goal sites and marked steps, and a legend.

use super::{PALETTE, map_extent, map_png};
use crate::occupancy::OccupancyGrid;
use base64::Engine as _;
use quick_xml::escape::escape;
use std::fmt::Write as _;
use world_model::world::CheckedWorld;

/// The level of the abstraction a picture draws.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Level {
    /// Rooms: each the extent of its nodes, named at its centre; doors between them.
    Rooms,
    /// Spaces: the same for spaces; the edges between spaces dashed, doors solid.
    Spaces,
    /// Navigation nodes coloured by space, entry nodes ringed, and their edges.
    #[default]
    Nodes,
}

/// A step of a plan marked on the picture (`RecgObject(cup)` at the node where it happens).
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    /// The node, by index.
    pub node: usize,
    /// What happens there.
    pub text: String,
}

/// A picture of a world file: what to draw; [`WorldPicture::svg`] draws it.
pub struct WorldPicture<'a> {
    /// The world.
    pub world: &'a CheckedWorld,
    /// The map under it (drawn in the world's frame: the map's origin and resolution place
    /// it; a map's yaw is not drawn).
    pub map: Option<&'a OccupancyGrid>,
    /// The level drawn.
    pub level: Level,
    /// A route through nodes (by index), drawn on top: a plan's, from its start.
    pub route: Vec<usize>,
    /// Steps marked at their nodes.
    pub marks: Vec<Mark>,
}

/// The map as the picture embeds it: a PNG, its lower left corner and its size, metres.
pub fn map_image(grid: &OccupancyGrid) -> (Vec<u8>, (f64, f64), (f64, f64)) {
    let (x0, y0, x1, y1) = map_extent(grid);
    (map_png(grid), (x0, y0), (x1 - x0, y1 - y0))
}

/// Height of a row of the legend under the picture, pixels.
const LEGEND_ROW: f64 = 22.0;

impl<'a> WorldPicture<'a> {
    /// The world at the node level, no map, no route.
    pub fn new(world: &'a CheckedWorld) -> WorldPicture<'a> {
        WorldPicture {
            world,
            map: None,
            level: Level::Nodes,
            route: Vec::new(),
            marks: Vec::new(),
        }
    }

    /// The SVG document.
    pub fn svg(&self) -> String {
        let frame = Frame::around(self.world, self.map);
        let sizes = Sizes::of(self.world, &frame);
        let mut body = String::new();
        if let Some(g) = self.map {
            frame.draw_map(&mut body, g);
        }
        let mut labels = Labels::new(frame.width, frame.height);
        // The route's names first: they matter most where names compete for room.
        self.label_route(&frame, &sizes, &mut labels);
        match self.level {
            Level::Rooms => self.draw_elements(&mut body, &frame, &sizes, &mut labels, true),
            Level::Spaces => self.draw_elements(&mut body, &frame, &sizes, &mut labels, false),
            Level::Nodes => self.draw_nodes(&mut body, &frame, &sizes, &mut labels),
        }
        self.draw_route(&mut body, &frame, &sizes);
        let _ = writeln!(body, "{}</g>", labels.text);
        let legend_height = self.draw_legend(&mut body, &frame);
        let (width, height) = (frame.width, frame.height + legend_height);
        let mut s = String::with_capacity(body.len() + 300);
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.1} {height:.1}" font-family="sans-serif" font-size="{:.1}">"#,
            sizes.font
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        s.push_str(&body);
        let _ = writeln!(s, "</svg>");
        s
    }

    /// The edges by kind: inside a space, between spaces of a room, between rooms (doors).
    fn edges(&self) -> [Vec<(usize, usize)>; 3] {
        let (world, mut kinds) = (self.world, [Vec::new(), Vec::new(), Vec::new()]);
        for (a, b) in world.node_pairs() {
            let (sa, sb) = (world.node_space[a], world.node_space[b]);
            let kind = if world.space_room[sa as usize] != world.space_room[sb as usize] {
                2
            } else {
                usize::from(sa != sb)
            };
            kinds[kind].push((a, b));
        }
        kinds
    }

    fn draw_edges(&self, s: &mut String, frame: &Frame, edges: &[(usize, usize)], style: &str) {
        let _ = write!(s, r#"<path fill="none" {style} d=""#);
        let w = self.world.world();
        for &(a, b) in edges {
            let ((ax, ay), (bx, by)) = (
                frame.point(w.nodes[a].x, w.nodes[a].y),
                frame.point(w.nodes[b].x, w.nodes[b].y),
            );
            let _ = write!(s, "M{ax:.1} {ay:.1}L{bx:.1} {by:.1}");
        }
        let _ = writeln!(s, r#""/>"#);
    }

    /// Rooms (`rooms`) or spaces: each element the discs of its nodes in its colour, its
    /// name at its centre where it fits; doors, and between spaces the edges joining them.
    fn draw_elements(
        &self,
        s: &mut String,
        frame: &Frame,
        z: &Sizes,
        labels: &mut Labels,
        rooms: bool,
    ) {
        let (world, w) = (self.world, self.world.world());
        let of = |i: usize| {
            let space = world.node_space[i] as usize;
            if rooms {
                world.space_room[space] as usize
            } else {
                space
            }
        };
        let names: Vec<&str> = if rooms {
            w.rooms.iter().map(String::as_str).collect()
        } else {
            w.spaces.iter().map(|x| x.name.as_str()).collect()
        };
        let mut members = vec![Vec::new(); names.len()];
        for i in 0..w.nodes.len() {
            members[of(i)].push(i);
        }
        let r = (z.spacing * 0.55).min(30.0);
        for (e, nodes) in members.iter().enumerate() {
            if nodes.is_empty() {
                continue;
            }
            let _ = write!(
                s,
                r#"<path fill="{}" fill-opacity="0.35" d=""#,
                PALETTE[e % PALETTE.len()]
            );
            for &i in nodes {
                let (x, y) = frame.point(w.nodes[i].x, w.nodes[i].y);
                let _ = write!(
                    s,
                    "M{:.1} {y:.1}a{r:.1} {r:.1} 0 1 0 {:.1} 0a{r:.1} {r:.1} 0 1 0 {:.1} 0",
                    x - r,
                    2.0 * r,
                    -2.0 * r
                );
            }
            let _ = writeln!(s, r#""><title>{}</title></path>"#, escape(names[e]));
        }
        let [_, between, doors] = self.edges();
        if !rooms {
            let style = format!(
                r##"stroke="#444" stroke-width="{:.2}" stroke-dasharray="{:.1} {:.1}""##,
                z.line,
                3.0 * z.line,
                2.0 * z.line
            );
            self.draw_edges(s, frame, &between, &style);
        }
        let style = format!(r##"stroke="black" stroke-width="{:.2}""##, 2.0 * z.line);
        self.draw_edges(s, frame, &doors, &style);
        for (e, nodes) in members.iter().enumerate() {
            if nodes.is_empty() {
                continue;
            }
            // At the member nearest the centre (a ring-shaped room's centre lies outside it).
            let n = nodes.len() as f64;
            let (cx, cy) = nodes.iter().fold((0.0, 0.0), |(x, y), &i| {
                (x + w.nodes[i].x / n, y + w.nodes[i].y / n)
            });
            let d = |i: usize| (w.nodes[i].x - cx).hypot(w.nodes[i].y - cy);
            let near = *nodes
                .iter()
                .min_by(|&&a, &&b| d(a).total_cmp(&d(b)))
                .expect("members");
            let (x, y) = frame.point(w.nodes[near].x, w.nodes[near].y);
            labels.place(x, y, names[e], z.font * 1.2, "bold");
        }
    }

    /// Nodes coloured by space (entry nodes ringed) with their names where they fit, and
    /// the edges: inside spaces grey, between spaces darker, doors black.
    fn draw_nodes(&self, s: &mut String, frame: &Frame, z: &Sizes, labels: &mut Labels) {
        let w = self.world.world();
        let [inside, between, doors] = self.edges();
        let grey = format!(r##"stroke="#999" stroke-width="{:.2}""##, z.line);
        self.draw_edges(s, frame, &inside, &grey);
        let dark = format!(r##"stroke="#555" stroke-width="{:.2}""##, z.line);
        self.draw_edges(s, frame, &between, &dark);
        let door = format!(r##"stroke="black" stroke-width="{:.2}""##, 2.0 * z.line);
        self.draw_edges(s, frame, &doors, &door);
        let r = z.node;
        for (i, n) in w.nodes.iter().enumerate() {
            let space = self.world.node_space[i] as usize;
            let (x, y) = frame.point(n.x, n.y);
            let stroke = if self.world.is_entry(i) {
                format!(
                    r#" stroke="black" stroke-width="{:.2}""#,
                    (r * 0.5).max(0.8)
                )
            } else {
                String::new()
            };
            let _ = write!(
                s,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="{r:.2}" fill="{}"{stroke}><title>{} ({})</title></circle>"#,
                PALETTE[space % PALETTE.len()],
                escape(&n.name),
                escape(&n.space),
            );
        }
        let _ = writeln!(s);
        if z.spacing >= 3.0 * z.font {
            for n in &w.nodes {
                let (x, y) = frame.point(n.x, n.y);
                labels.place(x + r + 1.0, y - r - 1.0, &n.name, z.font, "normal");
            }
        }
    }

    /// The names of the objects and of the marked steps.
    fn label_route(&self, frame: &Frame, z: &Sizes, labels: &mut Labels) {
        let w = self.world.world();
        let at = |i: usize| frame.point(w.nodes[i].x, w.nodes[i].y);
        for (o, &node) in w.objects.iter().zip(&self.world.object_node) {
            let p = at(node as usize);
            labels.place(p.0 + z.mark, p.1 - z.mark, &o.name, z.font, "bold");
        }
        for m in &self.marks {
            let p = at(m.node);
            labels.place(p.0 + z.mark, p.1 + 2.0 * z.mark, &m.text, z.font, "normal");
        }
    }

    /// The route on top, then the objects, the marked steps and the start.
    fn draw_route(&self, s: &mut String, frame: &Frame, z: &Sizes) {
        let w = self.world.world();
        let at = |i: usize| frame.point(w.nodes[i].x, w.nodes[i].y);
        if self.route.len() > 1 {
            let points: Vec<String> = self
                .route
                .iter()
                .map(|&i| {
                    let (x, y) = at(i);
                    format!("{x:.1},{y:.1}")
                })
                .collect();
            let _ = writeln!(
                s,
                r##"<polyline class="plan" fill="none" stroke="#d62728" stroke-width="{:.2}" stroke-opacity="0.85" stroke-linejoin="round" stroke-linecap="round" points="{}"/>"##,
                z.route,
                points.join(" ")
            );
        }
        let diamond = |s: &mut String, (x, y): (f64, f64), fill: &str, title: &str| {
            let d = z.mark;
            let _ = write!(
                s,
                r#"<path d="M{x:.1} {:.1}l{d:.1} {d:.1}l{:.1} {d:.1}l{:.1} {:.1}z" fill="{fill}" stroke="black" stroke-width="0.8"><title>{}</title></path>"#,
                y - 2.0 * d,
                -d,
                -d,
                -d,
                escape(title)
            );
        };
        if let Some(&end) = self.route.last().filter(|_| self.route.len() > 1) {
            let (x, y) = at(end);
            let d = z.mark;
            let _ = write!(
                s,
                r#"<rect class="end" x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="black"><title>end of the route</title></rect>"#,
                x - d / 2.0,
                y - d / 2.0,
                d,
                d
            );
        }
        for (o, &node) in w.objects.iter().zip(&self.world.object_node) {
            diamond(s, at(node as usize), "#ffbf00", &o.name);
        }
        for m in &self.marks {
            let p = at(m.node);
            diamond(s, (p.0, p.1 + 2.0 * z.mark), "#2ca02c", &m.text);
        }
        let start = self
            .route
            .first()
            .copied()
            .unwrap_or(self.world.robot_node as usize);
        let (rx, ry) = at(start);
        let heading = if self.route.len() > 1 {
            let (nx, ny) = at(self.route[1]);
            (ny - ry).atan2(nx - rx)
        } else {
            -w.robot.heading.to_radians()
        };
        let len = 3.0 * z.mark;
        let _ = writeln!(
            s,
            r#"<g class="start"><line x1="{rx:.1}" y1="{ry:.1}" x2="{:.1}" y2="{:.1}" stroke="black" stroke-width="{:.2}"/><circle cx="{rx:.1}" cy="{ry:.1}" r="{:.1}" fill="none" stroke="black" stroke-width="{:.2}"><title>start</title></circle></g>"#,
            rx + len * heading.cos(),
            ry + len * heading.sin(),
            z.line * 2.0,
            z.mark * 1.3,
            z.line * 1.5,
        );
    }

    /// What the colours and shapes mean, in rows under the picture; their height.
    fn draw_legend(&self, s: &mut String, frame: &Frame) -> f64 {
        let (mut x, mut y) = (10.0, frame.height + LEGEND_ROW / 2.0);
        let mut item = |s: &mut String, shape: String, text: &str| {
            let w = 26.0 + 6.2 * text.chars().count() as f64;
            if x > 10.0 && x + w > frame.width {
                (x, y) = (10.0, y + LEGEND_ROW);
            }
            let _ = write!(
                s,
                r#"<g transform="translate({x:.1} {y:.1})">{shape}<text x="14" y="4" font-size="11">{}</text></g>"#,
                escape(text)
            );
            x += w;
        };
        let _ = write!(s, r#"<g class="legend">"#);
        let element = match self.level {
            Level::Rooms => "room (colour), name at its centre",
            Level::Spaces => "space (colour), name at its centre",
            Level::Nodes => "node, coloured by its space",
        };
        item(
            s,
            r##"<circle r="5" fill="#4363d8" fill-opacity="0.6"/>"##.into(),
            element,
        );
        if self.level == Level::Nodes {
            item(
                s,
                r##"<circle r="4" fill="#3cb44b" stroke="black" stroke-width="1.5"/>"##.into(),
                "entry node",
            );
        }
        item(
            s,
            r#"<line x1="-6" x2="6" stroke="black" stroke-width="2.5"/>"#.into(),
            "door",
        );
        if self.level == Level::Spaces {
            item(
                s,
                r##"<line x1="-6" x2="6" stroke="#444" stroke-width="1.5" stroke-dasharray="3 2"/>"##.into(),
                "edge between spaces",
            );
        }
        if self.route.len() > 1 {
            item(
                s,
                r##"<line x1="-6" x2="6" stroke="#d62728" stroke-width="4"/>"##.into(),
                "route",
            );
        }
        item(
            s,
            r#"<circle r="5" fill="none" stroke="black" stroke-width="1.5"/>"#.into(),
            "start",
        );
        if self.route.len() > 1 {
            item(
                s,
                r#"<rect x="-4" y="-4" width="8" height="8" fill="black"/>"#.into(),
                "end of the route",
            );
        }
        item(
            s,
            r##"<path d="M0 -6l5 5l-5 5l-5 -5z" fill="#ffbf00" stroke="black"/>"##.into(),
            "object",
        );
        if !self.marks.is_empty() {
            item(
                s,
                r##"<path d="M0 -6l5 5l-5 5l-5 -5z" fill="#2ca02c" stroke="black"/>"##.into(),
                "step (RecgObject, Speak)",
            );
        }
        let _ = writeln!(s, "</g>");
        y - frame.height + LEGEND_ROW / 2.0
    }
}

/// Sizes scaled to the world: how far apart neighbouring nodes are drawn, and from that
/// the nodes, lines, marks and letters.
struct Sizes {
    /// Pixels between neighbouring nodes (the median edge's length).
    spacing: f64,
    node: f64,
    line: f64,
    route: f64,
    mark: f64,
    font: f64,
}

impl Sizes {
    fn of(world: &CheckedWorld, frame: &Frame) -> Sizes {
        let w = world.world();
        let mut lengths: Vec<f64> = world
            .node_pairs()
            .map(|(a, b)| (w.nodes[a].x - w.nodes[b].x).hypot(w.nodes[a].y - w.nodes[b].y))
            .collect();
        lengths.sort_by(f64::total_cmp);
        let metres = lengths.get(lengths.len() / 2).copied().unwrap_or(1.0);
        let spacing = (metres * frame.scale).max(0.5);
        let node = (spacing * 0.2).clamp(0.8, 5.0);
        Sizes {
            spacing,
            node,
            line: (node * 0.35).clamp(0.3, 1.5),
            route: (node * 1.2).clamp(2.0, 5.0),
            mark: (node * 1.4).clamp(4.0, 7.0),
            font: 10.0,
        }
    }
}

/// Names placed where they fit: a name is written only if its box stays inside the
/// picture and overlaps no name written before (boxes kept in a grid of buckets).
struct Labels {
    text: String,
    width: f64,
    height: f64,
    bucket: f64,
    columns: usize,
    boxes: Vec<Vec<[f64; 4]>>,
}

impl Labels {
    fn new(width: f64, height: f64) -> Labels {
        let bucket = 64.0;
        let columns = (width / bucket).ceil().max(1.0) as usize;
        let rows = (height / bucket).ceil().max(1.0) as usize;
        Labels {
            text: String::from(r#"<g class="labels">"#),
            width,
            height,
            bucket,
            columns,
            boxes: vec![Vec::new(); columns * rows],
        }
    }

    /// Writes `name` with its baseline's start at `(x, y)` if it fits.
    fn place(&mut self, x: f64, y: f64, name: &str, size: f64, weight: &str) {
        let w = 0.6 * size * name.chars().count() as f64;
        let b = [x, y - size, x + w, y + 0.25 * size];
        if b[0] < 0.0 || b[1] < 0.0 || b[2] > self.width || b[3] > self.height {
            return;
        }
        let cell = |v: f64| (v / self.bucket).floor().max(0.0) as usize;
        let (c0, c1, r0, r1) = (cell(b[0]), cell(b[2]), cell(b[1]), cell(b[3]));
        let rows = self.boxes.len() / self.columns;
        for r in r0..=r1.min(rows - 1) {
            for c in c0..=c1.min(self.columns - 1) {
                let overlaps = self.boxes[r * self.columns + c]
                    .iter()
                    .any(|q| b[0] < q[2] && q[0] < b[2] && b[1] < q[3] && q[1] < b[3]);
                if overlaps {
                    return;
                }
            }
        }
        for r in r0..=r1.min(rows - 1) {
            for c in c0..=c1.min(self.columns - 1) {
                self.boxes[r * self.columns + c].push(b);
            }
        }
        let _ = write!(
            self.text,
            r#"<text x="{x:.1}" y="{y:.1}" font-size="{size:.1}" font-weight="{weight}" paint-order="stroke" stroke="white" stroke-width="2.5">{}</text>"#,
            escape(name)
        );
    }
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
    fn around(world: &CheckedWorld, map: Option<&OccupancyGrid>) -> Frame {
        let (mut x0, mut y0, mut x1, mut y1) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        for n in &world.world().nodes {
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
        if !x0.is_finite() {
            (x0, y0, x1, y1) = (0.0, 0.0, 1.0, 1.0);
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
