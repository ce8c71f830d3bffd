//! Support points of a convex hull by hill climbing over its vertex graph, for GJK.
//!
//! parry's `ConvexPolyhedron` finds a support point by scanning every vertex; the UR5's link
//! hulls have 170-220. On a convex polytope, a linear function has no local maximum on the
//! vertex-edge graph that is not global (the simplex method's argument), so walking to a better
//! neighbour until none is better finds the support point; starting from the previous answer
//! (GJK asks in slowly turning directions) takes a few steps. Ties (a face or an edge
//! perpendicular to the direction) end at the lowest-index vertex of the tied plateau, so the
//! answer does not depend on where the walk started.

use parry3d_f64::math::Vector;
use parry3d_f64::shape::{ConvexPolyhedron, SupportMap};
use std::sync::atomic::{AtomicU32, Ordering};

/// A convex hull with vertex adjacency (compressed rows) and a start hint.
pub struct ClimbingHull {
    points: Vec<Vector>,
    offsets: Vec<u32>,
    neighbours: Vec<u32>,
    /// The last support vertex (any thread's): where the next walk may start.
    hint: AtomicU32,
    /// The support vertex of each octant's diagonal direction (index: the signs of x, y, z as
    /// bits): the other place a walk may start, whichever of the two is higher.
    octant: [u32; 8],
}

impl ClimbingHull {
    pub fn new(hull: &ConvexPolyhedron) -> ClimbingHull {
        let points = hull.points().to_vec();
        let mut adjacency: Vec<Vec<u32>> = vec![Vec::new(); points.len()];
        for e in hull.edges() {
            let [a, b] = e.vertices;
            if !adjacency[a as usize].contains(&b) {
                adjacency[a as usize].push(b);
                adjacency[b as usize].push(a);
            }
        }
        let mut offsets = vec![0u32];
        let mut neighbours = Vec::new();
        for adj in &mut adjacency {
            adj.sort_unstable();
            neighbours.extend_from_slice(adj);
            offsets.push(neighbours.len() as u32);
        }
        let octant = std::array::from_fn(|k| {
            let d = Vector::new(
                if k & 1 != 0 { -1.0 } else { 1.0 },
                if k & 2 != 0 { -1.0 } else { 1.0 },
                if k & 4 != 0 { -1.0 } else { 1.0 },
            );
            let scan = |best: (u32, f64), (i, p): (usize, &Vector)| {
                let v = p.dot(d);
                if v > best.1 { (i as u32, v) } else { best }
            };
            points
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), scan)
                .0
        });
        ClimbingHull {
            points,
            offsets,
            neighbours,
            hint: AtomicU32::new(0),
            octant,
        }
    }

    fn adjacent(&self, v: u32) -> &[u32] {
        &self.neighbours[self.offsets[v as usize] as usize..self.offsets[v as usize + 1] as usize]
    }

    /// The index of a support vertex in direction `dir`.
    pub fn support_vertex(&self, dir: Vector) -> u32 {
        let k =
            (dir.x < 0.0) as usize | ((dir.y < 0.0) as usize) << 1 | ((dir.z < 0.0) as usize) << 2;
        let (a, b) = (self.hint.load(Ordering::Relaxed), self.octant[k]);
        let (da, db) = (
            self.points[a as usize].dot(dir),
            self.points[b as usize].dot(dir),
        );
        let (mut v, mut best) = if da >= db { (a, da) } else { (b, db) };
        loop {
            let mut next = v;
            for &n in self.adjacent(v) {
                let d = self.points[n as usize].dot(dir);
                if d > best {
                    best = d;
                    next = n;
                }
            }
            if next == v {
                break;
            }
            v = next;
        }
        // The lowest index among the vertices tied at the maximum (connected on a face); the
        // usual case, no tie, allocates nothing.
        let tied = |u: u32| self.points[u as usize].dot(dir) == best;
        if !self.adjacent(v).iter().any(|&n| tied(n)) {
            self.hint.store(v, Ordering::Relaxed);
            return v;
        }
        let mut lowest = v;
        let mut stack = vec![v];
        let mut seen = vec![v];
        while let Some(u) = stack.pop() {
            for &n in self.adjacent(u) {
                if !seen.contains(&n) && tied(n) {
                    seen.push(n);
                    stack.push(n);
                    lowest = lowest.min(n);
                }
            }
        }
        self.hint.store(lowest, Ordering::Relaxed);
        lowest
    }
}

impl SupportMap for ClimbingHull {
    fn local_support_point(&self, dir: Vector) -> Vector {
        self.points[self.support_vertex(dir) as usize]
    }
}
