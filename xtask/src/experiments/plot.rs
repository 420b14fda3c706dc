//! The sweeps' plots: one row of panels per condition (time, expansions), a line per
//! planner; under `shuffled` the median over the seeds with bars from the least to the
//! most; crosses where the budget ran out.

use super::{CONDITIONS, Cell, Row, summarise};
use plotters::prelude::*;
use std::path::Path;

fn colour(planner: &str) -> RGBColor {
    match planner {
        "hipawo" => RGBColor(0, 90, 200),
        "hp" => RGBColor(210, 60, 40),
        "ca" => RGBColor(20, 150, 60),
        _ => RGBColor(90, 90, 90),
    }
}

fn caption(condition: &str) -> &'static str {
    match condition {
        "world" => {
            "ordering `world`: the facts as the world file lists them (the paper's condition)"
        }
        "shuffled" => "ordering `shuffled`: median over the seeds, bars from least to most",
        _ => "ordering `route`: the shortest route first (ours)",
    }
}

pub fn plot(path: &Path, rows: &[Row], name: &str, png: bool) -> Result<(), String> {
    let title = match name {
        "fig9" => "Figure 9: small environment (Figure 7), two levels",
        "fig11" => "Figure 11: large environment (Figure 10), two levels",
        _ => "Past the paper: the large environment's pattern, longer",
    };
    // plotters measures text for both backends: register a font (the machine may have none).
    plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "cannot register the font".to_string())?;
    let conditions: Vec<&str> = CONDITIONS
        .into_iter()
        .filter(|c| rows.iter().any(|r| super::condition(r.ordering) == *c))
        .collect();
    let size = (1200, 80 + 440 * conditions.len() as u32);
    let log_x = name == "beyond";
    let fail = |e: Box<dyn std::error::Error>| format!("{}: {e}", path.display());
    if png {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        draw(&root, rows, title, &conditions, log_x).map_err(fail)?;
        root.present()
            .map_err(|e| format!("{}: {e}", path.display()))
    } else {
        let root = SVGBackend::new(path, size).into_drawing_area();
        draw(&root, rows, title, &conditions, log_x).map_err(fail)?;
        root.present()
            .map_err(|e| format!("{}: {e}", path.display()))
    }
}

/// The value a panel shows of a cell: (median, least, most).
fn values(cell: &Cell, time: bool) -> (f64, f64, f64) {
    if time {
        let w: Vec<f64> = cell.runs.iter().map(|r| r.wall_ms.max(1e-3)).collect();
        let lo = w.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = w.iter().copied().fold(0.0, f64::max);
        (cell.ms_median().max(1e-3), lo, hi)
    } else {
        let e = cell.expansions();
        (
            (cell.expansions_median() as f64).max(1.0),
            (e[0] as f64).max(1.0),
            (e[e.len() - 1] as f64).max(1.0),
        )
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    rows: &[Row],
    title: &str,
    conditions: &[&str],
    log_x: bool,
) -> Result<(), Box<dyn std::error::Error + 'static>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let summary = summarise(rows);
    // Past the paper the x axis is logarithmic: plot log10(x) and label with x.
    let tx = |x: usize| if log_x { (x as f64).log10() } else { x as f64 };
    let (x0, x1) = rows
        .iter()
        .map(|r| tx(r.nodes))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let pad = if log_x { 0.1 } else { 1.0 };
    let bands = root.split_evenly((conditions.len(), 1));
    for (band, &c) in bands.iter().zip(conditions) {
        let band = band.titled(caption(c), ("sans-serif", 16))?;
        let panels = band.split_evenly((1, 2));
        for (panel, time) in panels.iter().zip([true, false]) {
            let which = if time {
                "wall time (ms, median)"
            } else {
                "expansions (resolution steps)"
            };
            // One scale for every condition, so that the rows compare.
            let (lo, hi) = summary
                .values()
                .flatten()
                .map(|cell| values(cell, time))
                .fold((f64::INFINITY, 0.0f64), |(a, b), v| {
                    (a.min(v.1), b.max(v.2))
                });
            let mut chart = ChartBuilder::on(panel)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(x0 - pad..x1 + pad, (lo / 2.0..hi * 2.0).log_scale())?;
            let fmt = move |v: &f64| {
                if log_x {
                    format!("{:.0}", 10f64.powf(*v))
                } else {
                    format!("{v:.0}")
                }
            };
            chart
                .configure_mesh()
                .x_desc("nodes navigated")
                .x_label_formatter(&fmt)
                .x_labels(8)
                .y_max_light_lines(1)
                .y_labels(8)
                .y_label_formatter(&|v: &f64| {
                    if *v >= 10.0 {
                        format!("{v:.0}")
                    } else {
                        format!("{v:.2}")
                    }
                })
                .y_desc(which)
                .label_style(("sans-serif", 14))
                .draw()?;
            for ((cc, planner), cells) in &summary {
                if cc != &c {
                    continue;
                }
                let colour = colour(planner);
                let found: Vec<(f64, (f64, f64, f64))> = cells
                    .iter()
                    .filter(|cell| cell.found())
                    .map(|cell| (tx(cell.nodes), values(cell, time)))
                    .collect();
                chart
                    .draw_series(LineSeries::new(
                        found.iter().map(|&(x, v)| (x, v.0)),
                        colour.stroke_width(2),
                    ))?
                    .label(*planner)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                chart.draw_series(
                    found
                        .iter()
                        .map(|&(x, v)| Circle::new((x, v.0), 3, colour.filled())),
                )?;
                if c == "shuffled" {
                    chart.draw_series(found.iter().map(|&(x, v)| {
                        ErrorBar::new_vertical(x, v.1, v.0, v.2, colour.stroke_width(1), 6)
                    }))?;
                }
                chart.draw_series(cells.iter().filter(|cell| !cell.found()).map(|cell| {
                    Cross::new(
                        (tx(cell.nodes), values(cell, time).0),
                        7,
                        colour.stroke_width(2),
                    )
                }))?;
            }
            chart
                .configure_series_labels()
                .border_style(BLACK)
                .background_style(WHITE.mix(0.8))
                .label_font(("sans-serif", 14))
                .position(SeriesLabelPosition::UpperLeft)
                .draw()?;
        }
    }
    Ok(())
}
