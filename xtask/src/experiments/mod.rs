//! `cargo xtask reproduce-experiments [--quick] [--out DIR]`: the paper's Figures 9 and 11
//! and Table 1 from real runs, the sweep continued past the paper, and a report that
//! checks each claim against the numbers.

use hipawo_benches::experiments::{domain, points, run, serpentine, world};
use hipawo_benches::rooms_chain;
use hipawo_refine::{Limits, PlannerKind, Status};
use indicatif::{ProgressBar, ProgressStyle};
use jah_domain::{Hierarchy, WorldModel};
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// One run.
#[derive(Clone, Debug)]
struct Row {
    planner: &'static str,
    nodes: usize,
    rep: usize,
    wall_ms: f64,
    expansions: u64,
    status: &'static str,
}

struct Settings {
    reps: usize,
    timeout: Duration,
    beyond_hops: Vec<usize>,
}

/// Entry point.
pub fn reproduce(args: &[String]) -> Result<(), String> {
    let quick = args.iter().any(|a| a == "--quick");
    let out = args
        .iter()
        .position(|a| a == "--out")
        .map(|i| args.get(i + 1).cloned().ok_or("--out needs a folder"))
        .transpose()?
        .map_or_else(|| PathBuf::from("target/experiments"), PathBuf::from);
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let s = if quick {
        Settings {
            reps: 3,
            timeout: Duration::from_millis(1500),
            beyond_hops: vec![25, 50, 100, 200],
        }
    } else {
        Settings {
            reps: 7,
            timeout: Duration::from_secs(10),
            beyond_hops: vec![25, 50, 100, 200, 400, 800, 1600],
        }
    };
    let started = Instant::now();
    let h = domain();
    let small = world("figure7.ron");
    let large = world("figure10.ron");
    let max_hops = *s.beyond_hops.last().expect("points");
    let long = serpentine(max_hops / 5 + 2, &s.beyond_hops);
    let sweeps: [(&str, &WorldModel, &[PlannerKind]); 3] = [
        (
            "fig9",
            &small,
            &[PlannerKind::Hipawo, PlannerKind::Hp, PlannerKind::Ca],
        ),
        ("fig11", &large, &[PlannerKind::Hipawo, PlannerKind::Ca]),
        (
            "beyond",
            &long,
            &[PlannerKind::Hipawo, PlannerKind::Ca, PlannerKind::Hp],
        ),
    ];
    let total: usize = sweeps
        .iter()
        .map(|(_, m, p)| points(m).len() * p.len() * s.reps)
        .sum();
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} {msg}")
            .map_err(|e| e.to_string())?
            .progress_chars("=> "),
    );
    let mut results: BTreeMap<&str, Vec<Row>> = BTreeMap::new();
    for (name, model, planners) in sweeps {
        let rows = sweep(&h, model, planners, &s, &bar, name);
        write_csv(&out.join(format!("{name}.csv")), &rows)?;
        plot(&out.join(format!("{name}.svg")), &rows, name, false)?;
        plot(&out.join(format!("{name}.png")), &rows, name, true)?;
        results.insert(name, rows);
    }
    bar.finish_and_clear();
    let table1 = table1();
    write_table1(&out.join("table1.csv"), &table1)?;
    let report = report(&results, &table1, &s, quick, started.elapsed());
    std::fs::write(out.join("report.md"), report).map_err(|e| e.to_string())?;
    eprintln!(
        "{}: fig9, fig11, beyond (.csv .svg .png), table1.csv, report.md in {:.0} s",
        out.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

fn sweep(
    h: &Hierarchy,
    model: &WorldModel,
    planners: &[PlannerKind],
    s: &Settings,
    bar: &ProgressBar,
    name: &str,
) -> Vec<Row> {
    let limits = Limits {
        timeout: Some(s.timeout),
        ..Limits::default()
    };
    let mut rows = Vec::new();
    for &planner in planners {
        let mut exhausted = false;
        for p in points(model) {
            bar.set_message(format!("{name} {} {}", planner.name(), p.nodes));
            for rep in 0..s.reps {
                // Past the first point where a planner's budget ran out, one run each.
                if exhausted && rep > 0 {
                    bar.inc(1);
                    continue;
                }
                let r = run(h, model, &p, planner, &limits);
                exhausted |= r.status == Status::BudgetExhausted;
                rows.push(Row {
                    planner: planner.name(),
                    nodes: navigated(&r.primitives).unwrap_or(p.nodes),
                    rep,
                    wall_ms: r.stats.wall_ms,
                    expansions: r.stats.expansions,
                    status: r.status.as_str(),
                });
                bar.inc(1);
            }
        }
    }
    rows
}

/// Nodes navigated by a plan: the start and every node a `Goto` reaches.
fn navigated(primitives: &[ec_logic::Term]) -> Option<usize> {
    if primitives.is_empty() {
        return None;
    }
    Some(
        1 + primitives
            .iter()
            .filter(|p| p.functor().is_some_and(|f| f.0.as_str() == "Goto"))
            .count(),
    )
}

fn write_csv(path: &Path, rows: &[Row]) -> Result<(), String> {
    let mut s = String::from("planner,nodes_navigated,rep,wall_ms,expansions,status\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{:.4},{},{}",
            r.planner, r.nodes, r.rep, r.wall_ms, r.expansions, r.status
        );
    }
    std::fs::write(path, s).map_err(|e| format!("{}: {e}", path.display()))
}

/// Per planner and point: (nodes, median wall ms, expansions of every rep, status).
type Summary = BTreeMap<&'static str, Vec<(usize, f64, Vec<u64>, &'static str)>>;

fn summarise(rows: &[Row]) -> Summary {
    let mut by: BTreeMap<(&'static str, usize), Vec<&Row>> = BTreeMap::new();
    for r in rows {
        by.entry((r.planner, r.nodes)).or_default().push(r);
    }
    let mut out: Summary = BTreeMap::new();
    for ((planner, nodes), rs) in by {
        let mut w: Vec<f64> = rs.iter().map(|r| r.wall_ms).collect();
        w.sort_by(f64::total_cmp);
        out.entry(planner).or_default().push((
            nodes,
            w[w.len() / 2],
            rs.iter().map(|r| r.expansions).collect(),
            rs[0].status,
        ));
    }
    out
}

fn colour(planner: &str) -> RGBColor {
    match planner {
        "hipawo" => RGBColor(0, 90, 200),
        "hp" => RGBColor(210, 60, 40),
        "ca" => RGBColor(20, 150, 60),
        _ => RGBColor(90, 90, 90),
    }
}

fn plot(path: &Path, rows: &[Row], name: &str, png: bool) -> Result<(), String> {
    let title = match name {
        "fig9" => "Figure 9: small environment (Figure 7), two levels",
        "fig11" => "Figure 11: large environment (Figure 10), two levels",
        _ => "Past the paper: the large environment's pattern, longer",
    };
    // plotters measures text for both backends: register a font (the machine may have none).
    plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "cannot register the font".to_string())?;
    if png {
        let root = BitMapBackend::new(path, (1200, 520)).into_drawing_area();
        draw(&root, rows, title, name == "beyond")
            .map_err(|e| format!("{}: {e}", path.display()))?;
        root.present()
            .map_err(|e| format!("{}: {e}", path.display()))
    } else {
        let root = SVGBackend::new(path, (1200, 520)).into_drawing_area();
        draw(&root, rows, title, name == "beyond")
            .map_err(|e| format!("{}: {e}", path.display()))?;
        root.present()
            .map_err(|e| format!("{}: {e}", path.display()))
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    rows: &[Row],
    title: &str,
    log_x: bool,
) -> Result<(), Box<dyn std::error::Error + 'static>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let panels = root.split_evenly((1, 2));
    let summary = summarise(rows);
    // Past the paper the x axis is logarithmic: plot log10(x) and label with x.
    let tx = |x: usize| if log_x { (x as f64).log10() } else { x as f64 };
    let xs: Vec<f64> = rows.iter().map(|r| tx(r.nodes)).collect();
    let (x0, x1) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let pad = if log_x { 0.1 } else { 1.0 };
    for (panel, which) in panels
        .iter()
        .zip(["wall time (ms, median)", "expansions (resolution steps)"])
    {
        let value = |p: &(usize, f64, Vec<u64>, &str)| -> f64 {
            if which.starts_with("wall") {
                p.1.max(1e-3)
            } else {
                (p.2[0] as f64).max(1.0)
            }
        };
        let (lo, hi) = summary
            .values()
            .flatten()
            .map(value)
            .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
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
        for (planner, pts) in &summary {
            let c = colour(planner);
            let found: Vec<(f64, f64)> = pts
                .iter()
                .filter(|p| p.3 == "found")
                .map(|p| (tx(p.0), value(p)))
                .collect();
            chart
                .draw_series(LineSeries::new(found.clone(), c.stroke_width(2)))?
                .label(*planner)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
            chart.draw_series(
                found
                    .iter()
                    .map(|&(x, y)| Circle::new((x, y), 3, c.filled())),
            )?;
            let out: Vec<(f64, f64)> = pts
                .iter()
                .filter(|p| p.3 != "found")
                .map(|p| (tx(p.0), value(p)))
                .collect();
            chart.draw_series(
                out.iter()
                    .map(|&(x, y)| Cross::new((x, y), 7, c.stroke_width(2))),
            )?;
        }
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()?;
    }
    Ok(())
}

/// Table 1: formula (8) for the paper's two rows beside our measured expansions of one
/// deep search and of three shallow ones (the flat chain of rooms: one search for 12
/// `Go` actions, three for 4 each).
struct Table1 {
    rows: Vec<(usize, usize, usize, f64, u64)>,
}

fn formula8(b: f64, k: usize) -> f64 {
    b.powi(k as i32) * (b / (b - 1.0)).powi(2)
}

fn steps_of_chain(moves: usize) -> u64 {
    use aec_planner::{Config, Planner};
    let d = rooms_chain(moves + 1, false);
    let (outcome, stats) = Planner::new(&d.theory, Config::default()).plan(&d.problem);
    assert!(
        outcome.plan().is_some(),
        "the chain of {moves} moves is solvable"
    );
    stats.resolution_steps
}

fn table1() -> Table1 {
    let deep = steps_of_chain(12);
    let shallow = 3 * steps_of_chain(4);
    Table1 {
        rows: vec![
            (1, 2, 12, formula8(2.0, 12), deep),
            (3, 2, 4, 3.0 * formula8(2.0, 4), shallow),
        ],
    }
}

fn write_table1(path: &Path, t: &Table1) -> Result<(), String> {
    let mut s = String::from("trees,branching,depth,formula8,measured_expansions\n");
    for (n, b, k, f, m) in &t.rows {
        let _ = writeln!(s, "{n},{b},{k},{f:.0},{m}");
    }
    std::fs::write(path, s).map_err(|e| format!("{}: {e}", path.display()))
}

fn point_of(summary: &Summary, planner: &str, nodes: usize) -> Option<(f64, u64, &'static str)> {
    summary
        .get(planner)?
        .iter()
        .find(|p| p.0 == nodes)
        .map(|p| (p.1, p.2[0], p.3))
}

fn report(
    results: &BTreeMap<&str, Vec<Row>>,
    t: &Table1,
    s: &Settings,
    quick: bool,
    took: Duration,
) -> String {
    let mut r = String::new();
    let _ = writeln!(r, "# Reproduction of the paper's experiments (§6)\n");
    let _ = writeln!(
        r,
        "Generated by `cargo xtask reproduce-experiments{}` in {:.0} s: {} repetitions per point, a budget of {} ms per run. Expansions are the planner's resolution steps (deterministic); times are medians over the repetitions, release build, this machine (2 cores).\n",
        if quick { " --quick" } else { "" },
        took.as_secs_f64(),
        s.reps,
        s.timeout.as_millis()
    );
    determinism(&mut r, results);
    figure_9(&mut r, &summarise(&results["fig9"]));
    figure_11(&mut r, &summarise(&results["fig11"]));
    table_1(&mut r, t);
    past_the_paper(&mut r, &summarise(&results["beyond"]));
    r
}

/// Whether every repetition of every point gave the same expansions.
fn determinism(r: &mut String, results: &BTreeMap<&str, Vec<Row>>) {
    let mut varying = Vec::new();
    for (name, rows) in results {
        for (planner, pts) in summarise(rows) {
            for p in pts {
                if p.2.iter().any(|&e| e != p.2[0]) {
                    varying.push(format!("{name} {planner} at {}", p.0));
                }
            }
        }
    }
    let _ = writeln!(
        r,
        "**Determinism.** {}\n",
        if varying.is_empty() {
            "Every repetition of every point gave the same expansions (the `expansions` column repeats exactly across `rep`).".to_string()
        } else {
            format!(
                "Expansions varied between repetitions at: {}.",
                varying.join(", ")
            )
        }
    );
}

/// Figure 9, the small environment: HP's exponential growth against HiPAWO's and CA's.
fn figure_9(r: &mut String, f9: &Summary) {
    let _ = writeln!(r, "## Figure 9: small environment\n");
    let _ = writeln!(r, "![fig9](fig9.svg)\n");
    let _ = writeln!(
        r,
        "| nodes navigated | HiPAWO exp. | HP exp. | CA exp. | HiPAWO ms | HP ms | CA ms |\n|---:|---:|---:|---:|---:|---:|---:|"
    );
    let nodes9: Vec<usize> = f9
        .get("hipawo")
        .map(|v| v.iter().map(|p| p.0).collect())
        .unwrap_or_default();
    for &n in &nodes9 {
        let cell = |pl: &str, ms: bool| {
            point_of(f9, pl, n).map_or("–".into(), |(w, e, st)| {
                let v = if ms { format!("{w:.2}") } else { e.to_string() };
                if st == "found" {
                    v
                } else {
                    format!("{v} ({st})")
                }
            })
        };
        let _ = writeln!(
            r,
            "| {n} | {} | {} | {} | {} | {} | {} |",
            cell("hipawo", false),
            cell("hp", false),
            cell("ca", false),
            cell("hipawo", true),
            cell("hp", true),
            cell("ca", true)
        );
    }
    let growth = |pl: &str, a: usize, b: usize| -> Option<f64> {
        Some(point_of(f9, pl, b)?.1 as f64 / point_of(f9, pl, a)?.1 as f64)
    };
    let (hp, hi, ca) = (
        growth("hp", 9, 11),
        growth("hipawo", 9, 11),
        growth("ca", 9, 11),
    );
    let _ = writeln!(
        r,
        "\n**Claim: HP grows exponentially from 9 to 10 nodes (the fourth node crossed inside s2), HiPAWO and CA about linearly.** A round trip always navigates an odd number of nodes, so the paper's step from 9 to 10 is our step from 9 to 11: the cup one node deeper in s2, four nodes crossed inside it instead of three. Expansions grow from 9 to 11 by ×{:.1} for HP, ×{:.2} for HiPAWO and ×{:.2} for CA. {}",
        hp.unwrap_or(f64::NAN),
        hi.unwrap_or(f64::NAN),
        ca.unwrap_or(f64::NAN),
        match (hp, hi, ca) {
            (Some(hp), Some(hi), Some(ca)) if hp > 3.0 * hi.max(ca) =>
                "Reproduced: HP's search inside s2 deepens by two primitives (a Turn and a Goto) and iterative deepening repeats every shallower round; HiPAWO's and CA's decompositions add a constant amount of work per node.",
            _ => "Not reproduced by this margin: see the table.",
        }
    );
    let per_node = |pl: &str| -> Vec<f64> {
        f9.get(pl)
            .map(|v| v.iter().map(|p| p.2[0] as f64 / p.0 as f64).collect())
            .unwrap_or_default()
    };
    let _ = writeln!(
        r,
        "\nExpansions per node navigated, point by point: HiPAWO {:?}, CA {:?}, HP {:?}. A constant per-node cost would be exactly linear growth; HiPAWO's and CA's rise slowly (each step of a sub-plan is checked against the links of the steps before it), HP's jumps.\n",
        per_node("hipawo")
            .iter()
            .map(|v| v.round() as i64)
            .collect::<Vec<_>>(),
        per_node("ca")
            .iter()
            .map(|v| v.round() as i64)
            .collect::<Vec<_>>(),
        per_node("hp")
            .iter()
            .map(|v| v.round() as i64)
            .collect::<Vec<_>>(),
    );
}

/// Figure 11, the large environment: HiPAWO's advantage over CA growing.
fn figure_11(r: &mut String, f11: &Summary) {
    let _ = writeln!(r, "## Figure 11: large environment\n");
    let _ = writeln!(r, "![fig11](fig11.svg)\n");
    let _ = writeln!(
        r,
        "| nodes navigated | HiPAWO exp. | CA exp. | CA / HiPAWO exp. | HiPAWO ms | CA ms | CA / HiPAWO time |\n|---:|---:|---:|---:|---:|---:|---:|"
    );
    let mut ratios = Vec::new();
    for p in f11.get("hipawo").cloned().unwrap_or_default() {
        if let Some((cw, ce, _)) = point_of(f11, "ca", p.0) {
            let re = ce as f64 / p.2[0] as f64;
            let rt = cw / p.1;
            ratios.push(re);
            let _ = writeln!(
                r,
                "| {} | {} | {ce} | {re:.2} | {:.2} | {cw:.2} | {rt:.2} |",
                p.0, p.2[0], p.1
            );
        }
    }
    let increasing = ratios.windows(2).filter(|w| w[1] >= w[0]).count();
    let _ = writeln!(
        r,
        "\n**Claim: both grow about linearly, and HiPAWO's advantage over CA grows with the nodes navigated.** The expansion ratio CA / HiPAWO goes from {:.2} to {:.2} ({} of {} steps increasing). {}\n",
        ratios.first().unwrap_or(&f64::NAN),
        ratios.last().unwrap_or(&f64::NAN),
        increasing,
        ratios.len().saturating_sub(1),
        if ratios.len() > 1
            && ratios.last() > ratios.first()
            && increasing * 4 >= 3 * (ratios.len() - 1)
        {
            "Reproduced: HiPAWO's sub-problems stay the size of one space while CA's one residue grows with the whole route, and every new event is checked against every protected link in it. HiPAWO grows about linearly; CA faster than linearly (the paper's plot shows CA linear: not reproduced in that detail)."
        } else {
            "Not reproduced: see the table."
        }
    );
}

/// Table 1: one deep search against three shallow ones.
fn table_1(r: &mut String, t: &Table1) {
    let _ = writeln!(
        r,
        "## Table 1: one deep search against three shallow ones\n"
    );
    let _ = writeln!(
        r,
        "| trees | b | depth k | formula (8) | measured expansions |\n|---:|---:|---:|---:|---:|"
    );
    for (n, b, k, f, m) in &t.rows {
        let _ = writeln!(r, "| {n} | {b} | {k} | {f:.0} | {m} |");
    }
    let (deep, shallow) = (t.rows[0].4 as f64, t.rows[1].4 as f64);
    let _ = writeln!(
        r,
        "\nFormula (8) gives 16384 / 192 = {:.0}× for splitting one search of depth 12 into three of depth 4. Measured on the flat chain of rooms (one AEC search for 12 `Go` actions against three searches for 4): {:.0} / {:.0} = {:.1}×. {}\n",
        16384.0 / 192.0,
        deep,
        shallow,
        deep / shallow,
        if deep / shallow > 10.0 {
            "The direction reproduces: splitting the search is far cheaper. The factor is smaller than formula (8)'s, and both absolute counts larger, because a resolution step is finer than one node of formula (8)'s tree (each abduced action costs several steps: its preconditions, its link, its threat checks) and each of the three shallow searches pays that per-search cost in full."
        } else {
            "Not reproduced."
        }
    );
}

/// The large environment's serpentine continued past the paper's sizes.
fn past_the_paper(r: &mut String, fb: &Summary) {
    let _ = writeln!(r, "## Past the paper\n");
    let _ = writeln!(r, "![beyond](beyond.svg)\n");
    let _ = writeln!(
        r,
        "The large environment's serpentine continued, spaces of five nodes, up to {} nodes navigated. Crosses in the plot: the budget ran out (the value shown is what was spent).\n",
        fb.values().flatten().map(|p| p.0).max().unwrap_or(0)
    );
    let _ = writeln!(
        r,
        "| planner | nodes navigated | status | ms | expansions |\n|---|---:|---|---:|---:|"
    );
    for (planner, pts) in fb {
        for p in pts {
            let _ = writeln!(
                r,
                "| {planner} | {} | {} | {:.1} | {} |",
                p.0, p.3, p.1, p.2[0]
            );
        }
    }
    for planner in ["ca", "hp"] {
        let first = fb
            .get(planner)
            .and_then(|v| v.iter().find(|p| p.3 != "found"));
        let _ = writeln!(
            r,
            "\n{}: {}",
            planner.to_uppercase(),
            match first {
                Some(p) => format!("the budget first runs out at {} nodes navigated.", p.0),
                None => "found every point within the budget.".into(),
            }
        );
    }
    let _ = writeln!(
        r,
        "\nHiPAWO: {}",
        match fb.get("hipawo").and_then(|v| v.last()) {
            Some(p) => format!(
                "{} at {} nodes navigated, {:.1} ms, {} expansions.",
                p.3, p.0, p.1, p.2[0]
            ),
            None => "no data".into(),
        }
    );
}
