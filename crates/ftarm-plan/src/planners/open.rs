//! The open list's entry of the A* planners: a min-heap on f in `BinaryHeap` (a max-heap).

use std::cmp::Ordering;

#[derive(Clone, Copy)]
pub(crate) struct Open {
    pub f: f64,
    pub g: f64,
    pub node: usize,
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
