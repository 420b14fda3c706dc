//! `hipawo plan --dump-subproblems DIR`: every call of the abductive planner written as a
//! domain file `subproblem-NNN.ron` (its level's axioms, the static facts of its region,
//! its initial state, and its goal or the compound action it decomposes), and
//! `subproblems.json`, which says how each was searched and what it found: `hipawo aec
//! DIR/subproblem-NNN.ron --abduce A --max-depth D --no-reachability-bound` plans it
//! again alone, with the same steps (for a call that refused no plan).

use crate::inputs::Failure;
use aec_planner::Abduce;
use ec_logic::domain_text::write_domain_file;
use hipawo_refine::SubProblem;
use hipawo_refine::plan_file::Action;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The name of the index file.
pub const INDEX: &str = "subproblems.json";

/// One line of the index.
#[derive(Serialize)]
pub struct Entry {
    /// Which AEC call of the request (the plan tree's `subproblem`).
    pub subproblem: u64,
    /// The domain file, in the folder.
    pub file: String,
    /// The level it planned at (0: L0).
    pub level: usize,
    /// What the call was for.
    pub what: String,
    /// `any`, `primitives` or `compounds` (`hipawo aec --abduce`).
    pub abduce: &'static str,
    /// `hipawo aec --max-depth`.
    pub max_depth: usize,
    /// Plans refused because the request had tried them already (then `hipawo aec`
    /// finds the first of them instead).
    pub refused: usize,
    /// `found`, `no_plan` or `budget_exhausted`.
    pub status: &'static str,
    /// Resolution steps.
    pub steps: u64,
    /// The plan's primitives, when found.
    pub primitives: Vec<Action>,
}

/// The name `--abduce` gives `a`.
pub fn abduce_name(a: Abduce) -> &'static str {
    match a {
        Abduce::Any => "any",
        Abduce::Primitives => "primitives",
        Abduce::Compounds => "compounds",
    }
}

/// Writes the sub-problems of a request into a folder.
pub struct Dump {
    dir: PathBuf,
    entries: Vec<Entry>,
    error: Option<Failure>,
}

impl Dump {
    /// A dump into `dir`, made if missing.
    pub fn new(dir: &Path) -> Result<Dump, Failure> {
        std::fs::create_dir_all(dir).map_err(|e| {
            Failure::Input(format!(
                "--dump-subproblems {}: cannot make the folder: {e}",
                dir.display()
            ))
        })?;
        Ok(Dump {
            dir: dir.to_owned(),
            entries: Vec::new(),
            error: None,
        })
    }

    /// Writes `s` (nothing more after a failure to write).
    pub fn write(&mut self, s: &SubProblem<'_>) {
        if self.error.is_some() {
            return;
        }
        let file = format!("subproblem-{:03}.ron", s.number);
        let text = write_domain_file(
            &format!("subproblem-{}", s.number),
            s.what,
            s.theory,
            s.problem,
        );
        if let Err(e) =
            file_error::writing::write_atomically(&self.dir.join(&file), text.as_bytes())
        {
            self.error = Some(e.into());
            return;
        }
        self.entries.push(Entry {
            subproblem: s.number,
            file,
            level: s.level,
            what: s.what.to_owned(),
            abduce: abduce_name(s.abduce),
            max_depth: s.max_depth,
            refused: s.refused,
            status: s.outcome.status(),
            steps: s.steps,
            primitives: s.outcome.plan().map_or_else(Vec::new, |p| {
                p.primitives().iter().map(Action::of).collect()
            }),
        });
    }

    /// Writes the index; the first failure to write, if any.
    pub fn finish(self) -> Result<(), Failure> {
        if let Some(e) = self.error {
            return Err(e);
        }
        let json = serde_json::to_string_pretty(&self.entries).expect("the index serializes");
        file_error::writing::write_atomically(&self.dir.join(INDEX), (json + "\n").as_bytes())?;
        Ok(())
    }
}
