//! The plan's moves as nav2 pose lists (`hipawo plan --format nav2-poses`): each run of
//! moves between two other primitives (a turn is part of a run: nav2's controller turns
//! as it goes) as a list of `PoseStamped`s in the map frame, for nav2's
//! `NavigateThroughPoses`; the other primitives between the runs, by name. YAML.

use super::{Motion, Step, action_text};
use std::fmt::Write as _;

/// The YAML of `steps`.
pub fn nav2_poses_yaml(steps: &[Step<'_>]) -> String {
    let mut out = String::from("frame_id: map\nsegments:\n");
    let mut i = 0;
    while i < steps.len() {
        if let Motion::Other = steps[i].motion {
            let _ = writeln!(
                out,
                "  - action: {}\n    primitive: {}",
                quoted(&action_text(steps[i].action)),
                i
            );
            i += 1;
            continue;
        }
        let first = i;
        let mut seconds = 0.0;
        let mut poses = String::new();
        while i < steps.len() && !matches!(steps[i].motion, Motion::Other) {
            seconds += steps[i].seconds;
            if let Motion::Goto {
                node, x, y, yaw, ..
            } = &steps[i].motion
            {
                let (qz, qw) = super::yaw_quaternion(*yaw);
                let _ = write!(
                    poses,
                    "      - header: {{frame_id: map}}\n        node: {}\n        pose:\n          position: {{x: {x:.3}, y: {y:.3}, z: 0.0}}\n          orientation: {{x: 0.0, y: 0.0, z: {qz:.6}, w: {qw:.6}}}\n",
                    quoted(node)
                );
            }
            i += 1;
        }
        let _ = write!(
            out,
            "  - primitives: [{first}, {i}]\n    estimated_seconds: {seconds:.2}\n    poses:\n{poses}"
        );
        if poses.is_empty() {
            // Turns alone: no pose to drive to.
            out.truncate(out.len() - "    poses:\n".len());
            out += "    poses: []\n";
        }
    }
    out
}

/// A YAML double-quoted scalar (JSON's string escapes are YAML's).
fn quoted(s: &str) -> String {
    serde_json::to_string(s).expect("a string serializes")
}
