//! Support points of a convex hull by hill climbing over its vertex graph, for GJK.
//!
//! parry's `ConvexPolyhedron` finds a support point by scanning every vertex; the UR5's link
//! hulls have 170-220. On a convex polytope, a linear function has no local maximum on the
//! vertex-edge graph that is not global (the simplex method's argument), so walking to a better
//! neighbour until none is better finds the support point. A walk starts from the previous
//! answer (GJK asks in slowly turning directions); when that is not the answer, it goes on
//! from the support vertex stored for the direction's cell of a cube map (1,536 cells) if that
//! is higher than the first step: a few steps. Ties (a face or an edge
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
    /// The support vertex of the centre direction of each cell of a cube map (6 faces of
    /// `CUBE` x `CUBE` cells; see `cube_cell`): where a walk goes on when the hint is not the
    /// answer and this is higher than the hint's first step. A cell's vertex is at most a few
    /// steps from any of its directions'.
    cube: Vec<u32>,
}

/// Cells per side of each face of the start table's cube map.
const CUBE: usize = 16;

/// The cube-map cell of a direction: the face of its largest coordinate (and that sign), and
/// the cell of the other two coordinates divided by it, each in [-1, 1].
fn cube_cell(d: Vector) -> usize {
    let a = [d.x.abs(), d.y.abs(), d.z.abs()];
    let axis = if a[0] >= a[1] && a[0] >= a[2] {
        0
    } else if a[1] >= a[2] {
        1
    } else {
        2
    };
    let c = [d.x, d.y, d.z];
    let (u, v) = (c[(axis + 1) % 3] / a[axis], c[(axis + 2) % 3] / a[axis]);
    let bin = |x: f64| (((x + 1.0) * 0.5 * CUBE as f64) as usize).min(CUBE - 1);
    let face = 2 * axis + (c[axis] < 0.0) as usize;
    (face * CUBE + bin(u)) * CUBE + bin(v)
}

/// The centre direction of cube-map cell `k` (the inverse of `cube_cell` at the cell's middle).
fn cube_centre(k: usize) -> Vector {
    let (face, rest) = (k / (CUBE * CUBE), k % (CUBE * CUBE));
    let centre = |i: usize| (i as f64 + 0.5) / CUBE as f64 * 2.0 - 1.0;
    let (u, v) = (centre(rest / CUBE), centre(rest % CUBE));
    let axis = face / 2;
    let mut c = [0.0; 3];
    c[axis] = if face % 2 == 1 { -1.0 } else { 1.0 };
    c[(axis + 1) % 3] = u;
    c[(axis + 2) % 3] = v;
    Vector::new(c[0], c[1], c[2])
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
        let scan = |d: Vector| {
            points
                .iter()
                .enumerate()
                .fold((0u32, f64::NEG_INFINITY), |best, (i, p)| {
                    let v = p.dot(d);
                    if v > best.1 { (i as u32, v) } else { best }
                })
                .0
        };
        let cube = (0..6 * CUBE * CUBE).map(|k| scan(cube_centre(k))).collect();
        ClimbingHull {
            points,
            offsets,
            neighbours,
            hint: AtomicU32::new(0),
            cube,
        }
    }

    fn adjacent(&self, v: u32) -> &[u32] {
        &self.neighbours[self.offsets[v as usize] as usize..self.offsets[v as usize + 1] as usize]
    }

    /// The index of a support vertex in direction `dir`.
    pub fn support_vertex(&self, dir: Vector) -> u32 {
        let mut v = self.hint.load(Ordering::Relaxed);
        let mut best = self.points[v as usize].dot(dir);
        // The cube map's start is looked up only once the hint turns out not to be the
        // answer (late GJK iterations ask again in nearly the same direction).
        let mut from_hint = true;
        // The last pass over v's neighbours (none better) also tells whether one ties.
        let tie = loop {
            let (mut next, mut tie) = (v, false);
            for &n in self.adjacent(v) {
                let d = self.points[n as usize].dot(dir);
                if d > best {
                    best = d;
                    next = n;
                } else if d == best {
                    tie = true;
                }
            }
            if next == v {
                break tie;
            }
            v = next;
            if std::mem::take(&mut from_hint) {
                let b = self.cube[cube_cell(dir)];
                let db = self.points[b as usize].dot(dir);
                if db > best {
                    (v, best) = (b, db);
                }
            }
        };
        // The lowest index among the vertices tied at the maximum (connected on a face); the
        // usual case, no tie, allocates nothing.
        let tied = |u: u32| self.points[u as usize].dot(dir) == best;
        if !tie {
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
