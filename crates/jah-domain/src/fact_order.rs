//! The order in which the world's facts offer a planner its choices: the neighbours of
//! `Next<K>Toward(A, B, T)` and the entries of `Entry<K>(P1, E, P2)` — the only static
//! facts a domain's search chooses among, every other one being asked about with its
//! arguments bound.
//!
//! - [`FactOrder::Route`] (the default): by the world's distances, the move that starts
//!   the shortest route first. A heuristic the planner never relies on for correctness
//!   (it still proves every step), but one that makes its first choice almost always
//!   the right one.
//! - [`FactOrder::World`]: as the world file lists them, as clauses written out from it
//!   would be: a node's neighbours in the order of the file's edges, the other levels'
//!   elements (and an entry's nodes) in the order of the file's lists. The condition of
//!   the paper's experiments, whose planner tried its `NextNode` clauses as written.
//! - [`FactOrder::Shuffled`]: in a random order drawn from a seed, the same for every
//!   sub-problem and every planner (each choice's rank depends on the seed and the
//!   choice alone), as though the world file's lists had been shuffled.
//!
//! The facts themselves are the same under every order: only the order of choosing
//! changes, and with it how much a search backtracks and which of several plans it
//! finds first.

use std::fmt;
use world_model::synthetic::SplitMix64;

/// How the world's facts order a planner's choices.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum FactOrder {
    /// The shortest route first.
    #[default]
    Route,
    /// As the world file lists them.
    World,
    /// In the random order of this seed.
    Shuffled(u64),
}

impl FactOrder {
    /// Reads `route`, `world` or `shuffled:SEED` (SEED a whole number).
    pub fn parse(text: &str) -> Result<FactOrder, String> {
        match text {
            "route" => Ok(FactOrder::Route),
            "world" => Ok(FactOrder::World),
            _ => match text.strip_prefix("shuffled:") {
                Some(seed) => seed.parse().map(FactOrder::Shuffled).map_err(|_| {
                    format!("`{text}`: the seed of `shuffled:SEED` is a whole number from 0 to 18446744073709551615")
                }),
                None => Err(format!(
                    "`{text}` is not an ordering: route, world or shuffled:SEED"
                )),
            },
        }
    }

    /// Whether choices are ordered by the world's distances.
    pub fn by_route(self) -> bool {
        self == FactOrder::Route
    }

    /// The rank of choice `(a, b)` (element `b` offered at `a`) under this order, given
    /// its rank in the world file (`listed`): under `World` that rank, under `Shuffled`
    /// a number drawn from the seed and `(a, b)` alone, under `Route` 0 (the distances
    /// order those).
    pub fn rank(self, a: u32, b: u32, listed: u64) -> u64 {
        match self {
            FactOrder::Route => 0,
            FactOrder::World => listed,
            FactOrder::Shuffled(seed) => {
                let pair = (u64::from(a) << 32) | u64::from(b);
                SplitMix64(seed ^ SplitMix64(pair).next_u64()).next_u64()
            }
        }
    }
}

impl fmt::Display for FactOrder {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FactOrder::Route => f.write_str("route"),
            FactOrder::World => f.write_str("world"),
            FactOrder::Shuffled(seed) => write!(f, "shuffled:{seed}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orders_read_back_as_written_and_refuse_anything_else() {
        for text in [
            "route",
            "world",
            "shuffled:0",
            "shuffled:18446744073709551615",
        ] {
            assert_eq!(FactOrder::parse(text).unwrap().to_string(), text);
        }
        for bad in [
            "",
            "Route",
            "shuffled",
            "shuffled:",
            "shuffled:-1",
            "random:3",
        ] {
            assert!(FactOrder::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_shuffled_rank_depends_on_the_seed_and_the_choice_alone() {
        let (a, b) = (FactOrder::Shuffled(1), FactOrder::Shuffled(2));
        assert_eq!(a.rank(3, 4, 0), a.rank(3, 4, 99));
        assert_ne!(a.rank(3, 4, 0), a.rank(4, 3, 0));
        assert_ne!(a.rank(3, 4, 0), b.rank(3, 4, 0));
        assert_eq!(FactOrder::World.rank(3, 4, 7), 7);
    }
}
