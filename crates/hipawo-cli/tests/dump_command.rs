//! `hipawo plan --dump-subproblems`: every call of the abductive planner written out as a
//! domain file, and `hipawo aec` on each giving the same plan with the same steps.

mod common;

use common::{hipawo, json};

use serde_json::Value;
use std::path::{Path, PathBuf};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hipawo-dump-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Plans with `args` dumping into a fresh folder; re-runs every sub-problem with `hipawo
/// aec` and checks its plan, status and steps against the dump's index. Returns the
/// number of sub-problems.
fn round_trip(name: &str, args: &[&str]) -> usize {
    let dir = temp_dir(name);
    let dir_s = dir.to_string_lossy().into_owned();
    let mut plan_args = vec!["plan", "--format", "json", "--dump-subproblems", &dir_s];
    plan_args.extend_from_slice(args);
    let plan = hipawo(&plan_args);
    assert!(
        plan.status.success(),
        "{}",
        String::from_utf8_lossy(&plan.stderr)
    );
    let plan = json(&plan);
    let index: Vec<Value> =
        serde_json::from_str(&std::fs::read_to_string(dir.join("subproblems.json")).unwrap())
            .unwrap();
    assert_eq!(
        index.len() as u64,
        plan["stats"]["subproblems"].as_u64().unwrap(),
        "one file per AEC call"
    );
    let mut steps = 0;
    for e in &index {
        let file = dir.join(e["file"].as_str().unwrap());
        let depth = e["max_depth"].to_string();
        let again = hipawo(&[
            "aec",
            file.to_str().unwrap(),
            "--abduce",
            e["abduce"].as_str().unwrap(),
            "--max-depth",
            &depth,
            "--timeout-ms",
            "0",
            "--no-reachability-bound",
            "--format",
            "json",
        ]);
        let code = again.status.code();
        assert!(
            code == Some(0) || code == Some(1),
            "{}",
            String::from_utf8_lossy(&again.stderr)
        );
        let again = json(&again);
        assert_eq!(e["refused"], 0, "{e}");
        assert_eq!(again["status"], e["status"], "{}", e["what"]);
        assert_eq!(again["primitives"], e["primitives"], "{}", e["what"]);
        assert_eq!(again["stats"]["expansions"], e["steps"], "{}", e["what"]);
        steps += e["steps"].as_u64().unwrap();
    }
    assert_eq!(steps, plan["stats"]["expansions"].as_u64().unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
    index.len()
}

#[test]
fn every_sub_problem_of_figure_6_plans_again_alone_with_the_same_steps() {
    let world = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../domains/worlds/figure6.ron");
    let world = world.to_str().unwrap();
    assert_eq!(
        round_trip("hipawo", &["--goal", "Reported(cup)", "--world", world]),
        7
    );
    assert_eq!(
        round_trip(
            "hp",
            &[
                "--goal",
                "Reported(cup)",
                "--world",
                world,
                "--planner",
                "hp"
            ]
        ),
        7
    );
    assert_eq!(
        round_trip(
            "ca",
            &[
                "--goal",
                "Reported(cup)",
                "--world",
                world,
                "--planner",
                "ca"
            ]
        ),
        1
    );
}

#[test]
fn a_sub_problem_file_reads_as_a_domain_file() {
    let dir = temp_dir("read");
    let dir_s = dir.to_string_lossy().into_owned();
    let plan = hipawo(&[
        "plan",
        "--goal",
        "Reported(cup)",
        "--dump-subproblems",
        &dir_s,
    ]);
    assert!(plan.status.success());
    let text = std::fs::read_to_string(dir.join("subproblem-002.ron")).unwrap();
    // The L0 refinement of the first GotoSpace: the task is the step, the facts those of
    // its two spaces.
    assert!(
        text.contains("tasks: [\n        \"GotoSpace(s2, s3)\",\n    ]"),
        "{text}"
    );
    assert!(text.contains("\"InSpace(n7, s3)\""), "{text}");
    assert!(
        !text.contains("\"InSpace(n1, s1)\""),
        "only the region's nodes: {text}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_dump_folder_that_cannot_be_made_is_an_input_error() {
    let dir = temp_dir("file");
    std::fs::write(&dir, "not a folder").unwrap();
    let out = hipawo(&[
        "plan",
        "--goal",
        "Reported(cup)",
        "--dump-subproblems",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--dump-subproblems") && err.contains("cannot make the folder"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&dir).unwrap(), "not a folder");
    std::fs::remove_file(&dir).unwrap();
}
