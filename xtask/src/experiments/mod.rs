//! `cargo xtask reproduce-experiments [--quick] [--out DIR]`: the paper's Figures 9 and 11
//! and Table 1 from real runs, under the paper's condition (the world's facts in the order
//! the world file lists them, and shuffled by seeds) and under ours (the shortest route
//! first), the sweep continued past the paper, and a report that checks each claim
//! against the numbers under each condition.

mod plot;
mod report;
mod split;
mod table1;

use hipawo_benches::experiments::{domain, points, run, serpentine, world};
use hipawo_refine::{Limits, PlannerKind, Status};
use indicatif::{ProgressBar, ProgressStyle};
use jah_domain::{FactOrder, Hierarchy, WorldModel};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// One run.
#[derive(Clone, Debug)]
pub struct Row {
    pub planner: &'static str,
    pub ordering: FactOrder,
    /// The point: nodes the shortest round trip navigates.
    pub nodes: usize,
    /// Nodes the plan found navigates (start, every node reached), if one was found.
    pub plan_nodes: Option<usize>,
    pub rep: usize,
    pub wall_ms: f64,
    pub expansions: u64,
    pub status: &'static str,
}

/// The three conditions an ordering belongs to.
pub const CONDITIONS: [&str; 3] = ["world", "shuffled", "route"];

/// The condition of `order`: `route`, `world` or `shuffled` (every seed).
pub fn condition(order: FactOrder) -> &'static str {
    match order {
        FactOrder::Route => "route",
        FactOrder::World => "world",
        FactOrder::Shuffled(_) => "shuffled",
    }
}

pub struct Settings {
    /// Repetitions of each point under `route` and `world`.
    pub reps: usize,
    /// Repetitions of each point under each seed of `shuffled`.
    pub seed_reps: usize,
    /// The seeds of `shuffled`.
    pub seeds: Vec<u64>,
    pub timeout: Duration,
    pub beyond_hops: Vec<usize>,
}

impl Settings {
    /// Every ordering run, the paper's first.
    pub fn orderings(&self) -> Vec<FactOrder> {
        let mut v = vec![FactOrder::World];
        v.extend(self.seeds.iter().map(|&s| FactOrder::Shuffled(s)));
        v.push(FactOrder::Route);
        v
    }

    fn reps_of(&self, order: FactOrder) -> usize {
        match order {
            FactOrder::Shuffled(_) => self.seed_reps,
            _ => self.reps,
        }
    }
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
            seed_reps: 1,
            seeds: (1..=3).collect(),
            timeout: Duration::from_millis(1000),
            beyond_hops: vec![25, 50, 100, 200],
        }
    } else {
        Settings {
            reps: 7,
            seed_reps: 2,
            seeds: (1..=10).collect(),
            timeout: Duration::from_secs(10),
            beyond_hops: vec![25, 50, 100, 200, 400, 800, 1600, 3200, 6400],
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
        .map(|(_, m, p)| {
            let runs: usize = s.orderings().iter().map(|&o| s.reps_of(o)).sum();
            points(m).len() * p.len() * runs
        })
        .sum();
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} {msg}")
            .map_err(|e| e.to_string())?
            .progress_chars("=> "),
    );
    let mut results: BTreeMap<&str, Vec<Row>> = BTreeMap::new();
    let mut previous: BTreeMap<&str, Vec<Row>> = BTreeMap::new();
    for (name, model, planners) in sweeps {
        let csv = out.join(format!("{name}.csv"));
        if let Some(rows) = read_csv(&csv) {
            previous.insert(name, rows);
        }
        let rows = sweep(&h, model, planners, &s, &bar, name);
        write_csv(&csv, &rows)?;
        plot::plot(&out.join(format!("{name}.svg")), &rows, name, false)?;
        plot::plot(&out.join(format!("{name}.png")), &rows, name, true)?;
        results.insert(name, rows);
    }
    bar.set_message("where HiPAWO's expansions go");
    let first = points(&long).into_iter().next().expect("points");
    let split = split::hipawo_under(&h, &long, &first, &s.orderings());
    bar.set_message("table 1");
    let table1 = table1::measure(&h, &small, &large);
    table1::write_csv(&out.join("table1.csv"), &table1)?;
    bar.finish_and_clear();
    let report = report::report(
        &results,
        &previous,
        &table1,
        (first.nodes, &split),
        &s,
        quick,
        started.elapsed(),
    );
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
    for order in s.orderings() {
        let model = model.clone().with_order(order);
        let reps = s.reps_of(order);
        for &planner in planners {
            // Past the first point where a planner's budget ran out, nothing more is run
            // for it under this ordering: the larger points cost more.
            let mut exhausted = false;
            for p in points(&model) {
                bar.set_message(format!("{name} {order} {} {}", planner.name(), p.nodes));
                for rep in 0..reps {
                    if exhausted {
                        bar.inc(1);
                        continue;
                    }
                    let r = run(h, &model, &p, planner, &limits);
                    rows.push(Row {
                        planner: planner.name(),
                        ordering: order,
                        nodes: p.nodes,
                        plan_nodes: navigated(&r.primitives),
                        rep,
                        wall_ms: r.stats.wall_ms,
                        expansions: r.stats.expansions,
                        status: r.status.as_str(),
                    });
                    // One run past the budget is enough to know it ran out.
                    exhausted |= r.status == Status::BudgetExhausted;
                    bar.inc(1);
                }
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

const HEADER: &str =
    "planner,ordering,nodes_navigated,plan_nodes_navigated,rep,wall_ms,expansions,status";

fn write_csv(path: &Path, rows: &[Row]) -> Result<(), String> {
    let mut s = format!("{HEADER}\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{:.4},{},{}",
            r.planner,
            r.ordering,
            r.nodes,
            r.plan_nodes.map_or(String::new(), |n| n.to_string()),
            r.rep,
            r.wall_ms,
            r.expansions,
            r.status
        );
    }
    std::fs::write(path, s).map_err(|e| format!("{}: {e}", path.display()))
}

/// The rows of a CSV this command wrote before, if `path` holds one of this shape.
fn read_csv(path: &Path) -> Option<Vec<Row>> {
    let text = std::fs::read_to_string(path).ok()?;
    let mut lines = text.lines();
    if lines.next()? != HEADER {
        return None;
    }
    let intern = |name: &str, known: &[&'static str]| known.iter().copied().find(|k| *k == name);
    lines
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            if f.len() != 8 {
                return None;
            }
            Some(Row {
                planner: intern(f[0], &["hipawo", "hp", "ca", "flat"])?,
                ordering: FactOrder::parse(f[1]).ok()?,
                nodes: f[2].parse().ok()?,
                plan_nodes: f[3].parse().ok(),
                rep: f[4].parse().ok()?,
                wall_ms: f[5].parse().ok()?,
                expansions: f[6].parse().ok()?,
                status: intern(f[7], &["found", "no_plan", "budget_exhausted"])?,
            })
        })
        .collect()
}

/// One point of one planner under one condition: every run of it (every seed's, under
/// `shuffled`).
#[derive(Clone, Debug)]
pub struct Cell {
    pub nodes: usize,
    pub runs: Vec<Row>,
}

impl Cell {
    /// The expansions of each ordering (repetitions agree: see the determinism check),
    /// ascending.
    pub fn expansions(&self) -> Vec<u64> {
        let mut by: BTreeMap<String, u64> = BTreeMap::new();
        for r in &self.runs {
            by.entry(r.ordering.to_string()).or_insert(r.expansions);
        }
        let mut v: Vec<u64> = by.into_values().collect();
        v.sort_unstable();
        v
    }

    /// The median of [`Cell::expansions`] (the lower middle of an even count).
    pub fn expansions_median(&self) -> u64 {
        let v = self.expansions();
        v[(v.len() - 1) / 2]
    }

    /// Median wall time of every run, ms.
    pub fn ms_median(&self) -> f64 {
        let mut w: Vec<f64> = self.runs.iter().map(|r| r.wall_ms).collect();
        w.sort_by(f64::total_cmp);
        w[(w.len() - 1) / 2]
    }

    /// How many orderings (seeds, under `shuffled`) found a plan here.
    pub fn found_orderings(&self) -> usize {
        let found: std::collections::BTreeSet<String> = self
            .runs
            .iter()
            .filter(|r| r.status == "found")
            .map(|r| r.ordering.to_string())
            .collect();
        found.len()
    }

    /// Whether every run found a plan.
    pub fn found(&self) -> bool {
        self.runs.iter().all(|r| r.status == "found")
    }

    /// `found`, or the status of the first run that did not find one.
    pub fn status(&self) -> &'static str {
        self.runs
            .iter()
            .map(|r| r.status)
            .find(|&s| s != "found")
            .unwrap_or("found")
    }
}

/// Per condition and planner, the points in ascending order.
pub type Summary = BTreeMap<(&'static str, &'static str), Vec<Cell>>;

pub fn summarise(rows: &[Row]) -> Summary {
    let mut by: BTreeMap<(&'static str, &'static str, usize), Vec<Row>> = BTreeMap::new();
    for r in rows {
        by.entry((condition(r.ordering), r.planner, r.nodes))
            .or_default()
            .push(r.clone());
    }
    let mut out: Summary = BTreeMap::new();
    for ((c, planner, nodes), runs) in by {
        out.entry((c, planner))
            .or_default()
            .push(Cell { nodes, runs });
    }
    out
}

/// The cell of `planner` at `nodes` under condition `c`.
pub fn cell<'a>(s: &'a Summary, c: &str, planner: &str, nodes: usize) -> Option<&'a Cell> {
    s.iter()
        .find(|((cc, p), _)| *cc == c && *p == planner)?
        .1
        .iter()
        .find(|x| x.nodes == nodes)
}
