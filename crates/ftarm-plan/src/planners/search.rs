//! The A* search both lattice planners run (the joint lattice and the tool point's 3-D grid):
//! best first on f = g + h, over a graph that grows as it is expanded, with the graph's lazy
//! checks made when a node comes out of the open list.
//!
//! What differs between the planners is the graph ([`Graph`]): how a node's neighbours and
//! their edge costs are found, the heuristic, and what is checked at a pop (the lattice checks
//! the node and measures its true cost, the grid checks the edge from its parent). The search
//! keeps each node's g, parent and closed flag per search, so a graph can be searched again
//! (LazySP) with what it learnt kept.

use super::{PlanStatus, StopCondition};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// No parent: the start.
pub(crate) const NO_PARENT: usize = usize::MAX;

/// What a node's pop-time check found.
pub(crate) enum Popped {
    /// The node is fine as queued: expand it (or end at it if it is the goal).
    Accept,
    /// The node is invalid (in collision): close it for this search.
    Reject,
    /// The edge from its parent is invalid: forget this g, so that a parent expanded later
    /// may reach the node again.
    Retry,
    /// The edge from its parent, measured now, costs this (a lower bound was queued): the
    /// node is queued again at its true g if that is larger.
    Measured(f64),
}

/// A graph for [`astar`]: nodes are indices, created by the graph as it is expanded.
pub(crate) trait Graph {
    /// How many nodes exist now.
    fn len(&self) -> usize;
    /// The heuristic (already inflated) from `node` to the goal.
    fn heuristic(&self, node: usize) -> f64;
    /// A lower bound of the cost from `node` to the goal (the heuristic before inflation),
    /// for pruning against a known path's cost; 0 (no pruning) unless the graph has one.
    fn lower_bound(&self, _node: usize) -> f64 {
        0.0
    }
    /// Whether `node` ends the search.
    fn is_goal(&self, node: usize) -> bool;
    /// The lazy check of `node`, popped from `parent` ([`NO_PARENT`] for the start).
    fn on_pop(&mut self, node: usize, parent: usize) -> Popped;
    /// The neighbours of `node` and the costs of the edges to them, pushed into `out`.
    fn expand(&mut self, node: usize, out: &mut Vec<(usize, f64)>);
}

/// How a search ended.
pub(crate) enum Search {
    /// The nodes from the start to the goal, and the path's cost.
    Found(Vec<usize>, f64),
    /// No path: the stop condition's status (or `NoPath`) and the reason.
    Failed(PlanStatus, String),
}

/// One search's state of a node.
#[derive(Clone, Copy)]
struct Visit {
    g: f64,
    parent: usize,
    closed: bool,
}

const UNSEEN: Visit = Visit {
    g: f64::INFINITY,
    parent: NO_PARENT,
    closed: false,
};

/// A* from `start` until a goal node is popped and accepted, the stop condition is reached
/// (expansions counted in `expansions`, across searches), or the open list is empty (`NoPath`
/// with `exhausted` as the reason). A node is not queued when its g plus the graph's lower
/// bound reaches `bound`, the cost of a path known already (infinite when there is none):
/// the search then finds only paths that beat it.
pub(crate) fn astar<G: Graph>(
    graph: &mut G,
    start: usize,
    stop: &StopCondition,
    expansions: &mut usize,
    exhausted: &str,
    bound: f64,
) -> Search {
    let mut visit = vec![UNSEEN; graph.len()];
    visit[start].g = 0.0;
    let mut open = BinaryHeap::from([Open {
        f: graph.heuristic(start),
        g: 0.0,
        node: start,
    }]);
    let mut neighbours = Vec::new();
    while let Some(Open { g, node, .. }) = open.pop() {
        // Only the entry at the node's current g is live. Older entries are stale both ways:
        // above it (a better path was found since) and below it (a lower bound that the pop
        // check has since raised to the true cost; expanding one would relax the neighbours
        // from a cost the node does not have).
        if visit[node].closed || g != visit[node].g {
            continue;
        }
        let parent = visit[node].parent;
        match graph.on_pop(node, parent) {
            Popped::Accept => {}
            Popped::Reject => {
                visit[node].closed = true;
                continue;
            }
            Popped::Retry => {
                visit[node].g = f64::INFINITY;
                continue;
            }
            Popped::Measured(edge) => {
                let g_true = if parent == NO_PARENT {
                    edge
                } else {
                    visit[parent].g + edge
                };
                if g_true > g {
                    visit[node].g = g_true;
                    open.push(Open {
                        f: g_true + graph.heuristic(node),
                        g: g_true,
                        node,
                    });
                    continue;
                }
            }
        }
        if graph.is_goal(node) {
            let mut path = vec![node];
            let mut k = node;
            while k != start {
                k = visit[k].parent;
                path.push(k);
            }
            path.reverse();
            return Search::Found(path, g);
        }
        visit[node].closed = true;
        *expansions += 1;
        if let Some((status, reason)) = stop.reached(*expansions, "max_expansions") {
            return Search::Failed(status, reason);
        }
        neighbours.clear();
        graph.expand(node, &mut neighbours);
        if visit.len() < graph.len() {
            visit.resize(graph.len(), UNSEEN);
        }
        for &(id, cost) in &neighbours {
            if visit[id].closed {
                continue;
            }
            let g2 = g + cost;
            if g2 < visit[id].g && g2 + graph.lower_bound(id) < bound {
                visit[id] = Visit {
                    g: g2,
                    parent: node,
                    closed: false,
                };
                open.push(Open {
                    f: g2 + graph.heuristic(id),
                    g: g2,
                    node: id,
                });
            }
        }
    }
    Search::Failed(PlanStatus::NoPath, exhausted.to_string())
}

/// The open list's entry: a min-heap on f in `BinaryHeap` (a max-heap).
#[derive(Clone, Copy)]
struct Open {
    f: f64,
    g: f64,
    node: usize,
}

impl PartialEq for Open {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Open {
    // The smallest f first; ties towards larger g (deeper nodes), then by node index, so the
    // order is fully determined.
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f)
            .then(self.g.total_cmp(&o.g))
            .then(o.node.cmp(&self.node))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 1-D chain 0..n with unit edges, node `goal` the goal, `wall` rejected at its pop.
    struct Chain {
        n: usize,
        goal: usize,
        wall: Option<usize>,
        popped: Vec<usize>,
    }

    impl Graph for Chain {
        fn len(&self) -> usize {
            self.n
        }
        fn heuristic(&self, node: usize) -> f64 {
            (self.goal as f64 - node as f64).abs()
        }
        fn lower_bound(&self, node: usize) -> f64 {
            self.heuristic(node)
        }
        fn is_goal(&self, node: usize) -> bool {
            node == self.goal
        }
        fn on_pop(&mut self, node: usize, _parent: usize) -> Popped {
            self.popped.push(node);
            if Some(node) == self.wall {
                Popped::Reject
            } else {
                Popped::Accept
            }
        }
        fn expand(&mut self, node: usize, out: &mut Vec<(usize, f64)>) {
            if node > 0 {
                out.push((node - 1, 1.0));
            }
            if node + 1 < self.n {
                out.push((node + 1, 1.0));
            }
        }
    }

    fn stop(max: usize) -> StopCondition {
        StopCondition::new(10.0, max).unwrap()
    }

    #[test]
    fn finds_the_chain_and_pops_only_its_nodes_with_an_exact_heuristic() {
        let mut g = Chain {
            n: 10,
            goal: 6,
            wall: None,
            popped: vec![],
        };
        let mut e = 0;
        match astar(&mut g, 2, &stop(100), &mut e, "none", f64::INFINITY) {
            Search::Found(path, cost) => {
                assert_eq!(path, vec![2, 3, 4, 5, 6]);
                assert_eq!(cost, 4.0);
            }
            Search::Failed(..) => panic!("no path"),
        }
        assert_eq!(g.popped, vec![2, 3, 4, 5, 6]);
        assert_eq!(e, 4);
    }

    #[test]
    fn a_rejected_node_cuts_the_chain_and_the_search_says_so() {
        let mut g = Chain {
            n: 10,
            goal: 6,
            wall: Some(4),
            popped: vec![],
        };
        let mut e = 0;
        match astar(&mut g, 2, &stop(100), &mut e, "exhausted", f64::INFINITY) {
            Search::Failed(status, reason) => {
                assert_eq!(status, PlanStatus::NoPath);
                assert_eq!(reason, "exhausted");
            }
            Search::Found(..) => panic!("went through the wall"),
        }
        // Everything on the start's side was expanded: 0, 1, 2, 3.
        assert_eq!(e, 4);
    }

    #[test]
    fn a_known_path_that_cannot_be_beaten_ends_the_search_at_once() {
        let mut g = Chain {
            n: 10,
            goal: 6,
            wall: None,
            popped: vec![],
        };
        let mut e = 0;
        // The chain's path costs 4: a known path of cost 4 leaves nothing to queue.
        match astar(&mut g, 2, &stop(100), &mut e, "nothing better", 4.0) {
            Search::Failed(status, reason) => {
                assert_eq!(status, PlanStatus::NoPath);
                assert_eq!(reason, "nothing better");
            }
            Search::Found(..) => panic!("found a path no better than the known one"),
        }
        assert_eq!(e, 1);
        // One of cost 4.5 is beaten.
        let mut e = 0;
        assert!(matches!(
            astar(&mut g, 2, &stop(100), &mut e, "", 4.5),
            Search::Found(_, c) if c == 4.0
        ));
    }

    #[test]
    fn the_expansion_limit_stops_it() {
        let mut g = Chain {
            n: 100,
            goal: 90,
            wall: None,
            popped: vec![],
        };
        let mut e = 0;
        match astar(&mut g, 0, &stop(5), &mut e, "", f64::INFINITY) {
            Search::Failed(status, _) => assert_eq!(status, PlanStatus::ExpansionLimit),
            Search::Found(..) => panic!("ran past the limit"),
        }
    }
}
