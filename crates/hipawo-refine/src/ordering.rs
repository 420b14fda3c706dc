//! The order in which to serve a goal's literals: by the world's distances, the route
//! from the robot through each literal's sites in turn (`Delivered(cup, n9)`: the cup's
//! node, then n9), shortest first. A heuristic: the planner tries the orders in this
//! order, and plans the literals together in whatever order its search finds when none
//! of them works. Under a world whose facts are not ordered by the route
//! ([`jah_domain::FactOrder`]), one order: the literals as written, or shuffled by the
//! seed.

use crate::goal::Goal;
use jah_domain::WorldModel;
use jah_domain::distances::distances_from;

/// Orders of the literals tried one after another before the planner plans them all at
/// once.
pub(crate) const ORDERS_TRIED: usize = 3;

/// Up to `most` orders of `goal`'s literals (each a permutation of their indices), the
/// shortest route from node `from` first. Literals that name no place come last, in the
/// order written. With more than seven literals that name places, one order: nearest
/// site first, improved by exchanges.
pub(crate) fn literal_orders(
    model: &WorldModel,
    goal: &Goal,
    from: u32,
    most: usize,
) -> Vec<Vec<usize>> {
    let placed: Vec<usize> = (0..goal.sites.len())
        .filter(|&i| !goal.sites[i].is_empty())
        .collect();
    let rest: Vec<usize> = (0..goal.sites.len())
        .filter(|&i| goal.sites[i].is_empty())
        .collect();
    let with_rest = |mut order: Vec<usize>| {
        order.extend(&rest);
        order
    };
    if placed.len() < 2 {
        return vec![with_rest(placed)];
    }
    if !model.order.by_route() {
        // The world's order of choices, not its distances: the literals as written, or
        // shuffled by the seed.
        let mut order = placed;
        order.sort_by_key(|&i| (model.order.rank(i as u32, 0, i as u64), i));
        return vec![with_rest(order)];
    }
    let routes = Routes::new(model, goal, from);
    let mut orders: Vec<(f64, Vec<usize>)> = if placed.len() <= 7 {
        let mut all = Vec::new();
        permutations(
            &placed,
            &mut Vec::new(),
            &mut vec![false; placed.len()],
            &mut |p| {
                all.push((routes.length(p), p.to_vec()));
            },
        );
        all
    } else {
        let order = routes.improved(routes.nearest_first(&placed));
        vec![(routes.length(&order), order)]
    };
    // Shortest first; ties in the order written.
    orders.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
    orders
        .into_iter()
        .take(most.max(1))
        .map(|(_, o)| with_rest(o))
        .collect()
}

fn permutations(
    items: &[usize],
    prefix: &mut Vec<usize>,
    used: &mut Vec<bool>,
    f: &mut dyn FnMut(&[usize]),
) {
    if prefix.len() == items.len() {
        return f(prefix);
    }
    for i in 0..items.len() {
        if !used[i] {
            used[i] = true;
            prefix.push(items[i]);
            permutations(items, prefix, used, f);
            prefix.pop();
            used[i] = false;
        }
    }
}

/// Distances between the robot's node and the goal's sites.
struct Routes<'a> {
    goal: &'a Goal,
    /// The robot's node and every site, each once.
    nodes: Vec<u32>,
    /// `dist[i][j]`: from `nodes[i]` to `nodes[j]` along the graph.
    dist: Vec<Vec<f64>>,
}

impl<'a> Routes<'a> {
    fn new(model: &WorldModel, goal: &'a Goal, from: u32) -> Routes<'a> {
        let mut nodes = vec![from];
        for &s in goal.sites.iter().flatten() {
            if !nodes.contains(&s) {
                nodes.push(s);
            }
        }
        let dist = nodes
            .iter()
            .map(|&a| {
                let tree = distances_from(model, &[a]);
                nodes.iter().map(|&b| tree[b as usize]).collect()
            })
            .collect();
        Routes { goal, nodes, dist }
    }

    fn d(&self, a: u32, b: u32) -> f64 {
        let i = self
            .nodes
            .iter()
            .position(|&n| n == a)
            .expect("a node of the route");
        let j = self
            .nodes
            .iter()
            .position(|&n| n == b)
            .expect("a node of the route");
        self.dist[i][j]
    }

    /// The route from the robot through the literals' sites in `order`.
    fn length(&self, order: &[usize]) -> f64 {
        let mut at = self.nodes[0];
        let mut total = 0.0;
        for &l in order {
            for &s in &self.goal.sites[l] {
                total += self.d(at, s);
                at = s;
            }
        }
        total
    }

    /// Each next literal the one whose first site is nearest.
    fn nearest_first(&self, placed: &[usize]) -> Vec<usize> {
        let mut left = placed.to_vec();
        let mut order = Vec::new();
        let mut at = self.nodes[0];
        while !left.is_empty() {
            let (k, _) = left
                .iter()
                .enumerate()
                .map(|(k, &l)| (k, self.d(at, self.goal.sites[l][0])))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("a literal left");
            let l = left.remove(k);
            at = *self.goal.sites[l].last().expect("a site");
            order.push(l);
        }
        order
    }

    /// `order` improved by reversing stretches of it while that shortens the route.
    fn improved(&self, mut order: Vec<usize>) -> Vec<usize> {
        let mut best = self.length(&order);
        let mut better = true;
        while better {
            better = false;
            for i in 0..order.len() {
                for j in i + 1..order.len() {
                    order[i..=j].reverse();
                    let l = self.length(&order);
                    if l + 1e-9 < best {
                        best = l;
                        better = true;
                    } else {
                        order[i..=j].reverse();
                    }
                }
            }
        }
        order
    }
}
