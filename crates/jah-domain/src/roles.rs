//! The roles the hierarchy layer gives to a domain's names: which fluents are the robot's
//! pose at each level, which primitives move it (and are checked by their geometry), and
//! which predicate places objects. Declared once, in the manifest's `roles` field (every
//! entry optional; these are the defaults), and read from here by the refinement, the
//! validation and the exports:
//!
//! ```ron
//! roles: (
//!     node: "AtNode",        // L0 fluent: the robot's node
//!     heading: "Heading",    // L0 fluent: its heading, whole degrees from the start heading
//!     at: "At",              // the navigation goal fluent: the robot at a node
//!     space: "AtSpace",      // the robot's element at L1, L2, L3
//!     room: "AtRoom",
//!     floor: "AtFloor",
//!     turn: "Turn",          // motion primitives: Turn(N, LR, R), Goto(N, D)
//!     goto: "Goto",
//!     object: "ObjectAt",    // where objects are: a static ObjectAt(O, E), or a fluent
//! )
//! ```
//!
//! Every other fluent is a *task fluent* (`Found(cup)`, `Holding(box)`, `Locked(study)`):
//! it holds at every level that declares it as it holds at L0, and is threaded from one
//! sub-plan to the next.

use crate::model::WorldLevel;
use serde::Deserialize;

/// The names with a role, by role.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Roles {
    /// The L0 fluent that holds of the robot's node.
    pub node: String,
    /// The L0 fluent that holds of the robot's heading.
    pub heading: String,
    /// The fluent that holds of the robot's node at the level of nodes: the navigation
    /// goal `At(N)`.
    pub at: String,
    /// The fluent that holds of the robot's space.
    pub space: String,
    /// The fluent that holds of the robot's room.
    pub room: String,
    /// The fluent that holds of the robot's floor.
    pub floor: String,
    /// The primitive that turns the robot toward a neighbour: `Turn(N, LR, R)`.
    pub turn: String,
    /// The primitive that drives the robot to an adjacent node: `Goto(N, D)`.
    pub goto: String,
    /// The predicate that says where an object is: a static `ObjectAt(O, E)` of the world
    /// model (E the element of each level the object's node is in) where objects stay
    /// put, or a fluent `ObjectAt(O, N)` where a domain moves them (N a node at every
    /// level; its initial value is the world's objects' nodes).
    pub object: String,
}

impl Default for Roles {
    fn default() -> Roles {
        Roles {
            node: "AtNode".into(),
            heading: "Heading".into(),
            at: "At".into(),
            space: "AtSpace".into(),
            room: "AtRoom".into(),
            floor: "AtFloor".into(),
            turn: "Turn".into(),
            goto: "Goto".into(),
            object: "ObjectAt".into(),
        }
    }
}

impl Roles {
    /// The fluent that holds of the robot's element at `level` (nodes: its node).
    pub fn element(&self, level: WorldLevel) -> &str {
        match level {
            WorldLevel::Nodes => &self.node,
            WorldLevel::Spaces => &self.space,
            WorldLevel::Rooms => &self.room,
            WorldLevel::Floors => &self.floor,
        }
    }

    /// Whether `fluent` is one of the robot's pose fluents (its element at any level, its
    /// heading, the navigation goal): abstracted from level to level rather than shared,
    /// and not a task fluent.
    pub fn is_pose(&self, fluent: &str) -> bool {
        [
            &self.node,
            &self.heading,
            &self.at,
            &self.space,
            &self.room,
            &self.floor,
        ]
        .iter()
        .any(|n| n.as_str() == fluent)
    }

    /// Whether `action` is a motion primitive (checked by its geometry).
    pub fn is_motion(&self, action: &str) -> bool {
        action == self.turn || action == self.goto
    }
}
