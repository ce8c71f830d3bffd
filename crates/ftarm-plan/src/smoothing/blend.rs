//! Smoothing a waypoint path with Bezier corner blends (Eqs. 2-4), each proven collision-free.
//!
//! Every interior corner P_i is replaced by the quadratic Bezier curve with control points
//! (P_i - d u_in, P_i, P_i + d u_out), tangent to both segments, with d the blend length
//! (at most `blend` times the shorter of the two segments, and at most `max_blend`). The
//! straight parts left between blends are pieces of the original (certified) edges. A blend is
//! certified as a chain of chords, each with the tube the curve can stray from it (a quadratic
//! deviates from its chord by at most |O''| dt^2 / 8 per joint); chords that cannot be proven
//! are split, and where a blend still cannot be proven, d is halved (less blending) until it
//! can, or the corner is kept as it was.

use super::bezier::{Bezier, curvature};
use crate::collision::{CollisionData, CollisionWorld};

/// Options of the smoother.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SmoothOptions {
    /// Largest share of the shorter adjacent segment a blend may take (<= 0.5).
    pub blend: f64,
    /// Largest blend length (rad).
    pub max_blend: f64,
    /// Halvings of a blend tried before the corner is kept.
    pub retries: usize,
}

impl Default for SmoothOptions {
    fn default() -> Self {
        SmoothOptions {
            blend: 0.45,
            max_blend: 0.6,
            retries: 6,
        }
    }
}

impl SmoothOptions {
    /// Check every option's range; the error names the option.
    pub fn validate(&self) -> crate::Result<()> {
        if !(self.blend.is_finite() && self.blend > 0.0 && self.blend <= 0.5) {
            return Err(crate::error::input(
                "blend",
                format!("must be in (0, 0.5], got {}", self.blend),
            ));
        }
        if !(self.max_blend.is_finite() && self.max_blend > 0.0) {
            return Err(crate::error::input(
                "max_blend",
                format!("must be positive, got {}", self.max_blend),
            ));
        }
        Ok(())
    }
}

/// One piece of a smoothed path.
#[derive(Clone, Debug)]
pub enum Piece {
    Line { a: Vec<f64>, b: Vec<f64> },
    Blend(Bezier),
}

/// A smoothed path: lines and corner blends, joined with continuous tangents where blended.
#[derive(Clone, Debug)]
pub struct SmoothPath {
    pub pieces: Vec<Piece>,
    /// Corners kept unblended because no blend could be proven free.
    pub corners_kept: usize,
}

/// A sample of a path by joint-space arc length s: q(s), dq/ds, d2q/ds2.
#[derive(Clone, Debug)]
pub struct PathSample {
    pub s: f64,
    pub q: Vec<f64>,
    pub dq: Vec<f64>,
    pub ddq: Vec<f64>,
}

fn sub(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn axpy(a: &[f64], s: f64, d: &[f64]) -> Vec<f64> {
    a.iter().zip(d).map(|(x, y)| x + s * y).collect()
}

/// Whether the quadratic blend is proven free: chords with their tubes, split up to depth 6.
fn blend_is_free(world: &CollisionWorld, cd: &mut CollisionData, b: &Bezier) -> bool {
    let dim = b.dim();
    // O'' of a quadratic is constant: 2 (o0 - 2 o1 + o2).
    let acc: Vec<f64> = (0..dim)
        .map(|j| 2.0 * (b.control[0][j] - 2.0 * b.control[1][j] + b.control[2][j]).abs())
        .collect();
    let mut stack = vec![(0.0f64, 1.0f64, 0usize)];
    let (mut qa, mut qb) = (vec![0.0; dim], vec![0.0; dim]);
    while let Some((t0, t1, depth)) = stack.pop() {
        let dt = t1 - t0;
        let tube: Vec<f64> = acc.iter().map(|a| a * dt * dt / 8.0).collect();
        b.eval(t0, &mut qa);
        b.eval(t1, &mut qb);
        if cd.check_tube(world, &qa, &qb, &tube).free {
            continue;
        }
        if depth >= 6 {
            return false;
        }
        let tm = 0.5 * (t0 + t1);
        stack.push((t0, tm, depth + 1));
        stack.push((tm, t1, depth + 1));
    }
    true
}

/// Smooth `path` (waypoints whose straight edges are collision-free) with proven blends.
pub fn smooth(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    path: &[Vec<f64>],
    options: &SmoothOptions,
) -> SmoothPath {
    let n = path.len();
    if n < 3 {
        // No corner to blend; a one-configuration path (start = goal) stays there, at rest.
        return SmoothPath::polyline(path);
    }
    let share = options.blend.clamp(0.0, 0.5);
    // For each interior corner: the proven blend length (0: kept as a corner).
    let mut blends: Vec<Option<Bezier>> = vec![None; n];
    let mut kept = 0;
    for i in 1..n - 1 {
        let (din, dout) = (sub(&path[i], &path[i - 1]), sub(&path[i + 1], &path[i]));
        let (lin, lout) = (norm(&din), norm(&dout));
        if lin == 0.0 || lout == 0.0 {
            continue;
        }
        let (uin, uout): (Vec<f64>, Vec<f64>) = (
            din.iter().map(|x| x / lin).collect(),
            dout.iter().map(|x| x / lout).collect(),
        );
        // A straight continuation needs no blend.
        if uin
            .iter()
            .zip(&uout)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            < 1e-12
        {
            continue;
        }
        let mut d = (share * lin.min(lout)).min(options.max_blend);
        let mut proven = None;
        for _ in 0..=options.retries {
            let b = Bezier::new(vec![
                axpy(&path[i], -d, &uin),
                path[i].clone(),
                axpy(&path[i], d, &uout),
            ]);
            if blend_is_free(world, cd, &b) {
                proven = Some(b);
                break;
            }
            d *= 0.5;
        }
        match proven {
            Some(b) => blends[i] = Some(b),
            None => kept += 1,
        }
    }
    let mut pieces = Vec::new();
    let mut cursor = path[0].clone();
    for i in 1..n {
        let target = match &blends[i] {
            Some(b) => b.control[0].clone(),
            None => path[i].clone(),
        };
        if norm(&sub(&target, &cursor)) > 0.0 {
            pieces.push(Piece::Line {
                a: cursor.clone(),
                b: target.clone(),
            });
        }
        cursor = target;
        if let Some(b) = blends[i].take() {
            cursor = b.control[2].clone();
            pieces.push(Piece::Blend(b));
        }
    }
    // Waypoints that never move (all equal): one configuration, at rest.
    if pieces.is_empty() {
        pieces.push(Piece::Line {
            a: path[0].clone(),
            b: path[0].clone(),
        });
    }
    SmoothPath {
        pieces,
        corners_kept: kept,
    }
}

/// Arc length of a blend at `fine` + 1 evenly spaced parameters, by the midpoint rule on |O'(t)|.
fn blend_arc(b: &Bezier, fine: usize) -> Vec<f64> {
    let d1 = b.derivative();
    let mut v = vec![0.0; b.dim()];
    let mut arc = vec![0.0; fine + 1];
    for m in 1..=fine {
        let tm = (m as f64 - 0.5) / fine as f64;
        d1.eval(tm, &mut v);
        arc[m] = arc[m - 1] + norm(&v) / fine as f64;
    }
    arc
}

/// Quadrature points of a blend's arc length.
const ARC_FINE: usize = 256;

impl SmoothPath {
    /// The waypoints joined by straight lines, stopping at every corner (a single waypoint:
    /// a path at rest there).
    pub fn polyline(path: &[Vec<f64>]) -> SmoothPath {
        let mut pieces: Vec<Piece> = path
            .windows(2)
            .map(|w| Piece::Line {
                a: w[0].clone(),
                b: w[1].clone(),
            })
            .collect();
        if let [q] = path {
            pieces.push(Piece::Line {
                a: q.clone(),
                b: q.clone(),
            });
        }
        SmoothPath {
            pieces,
            corners_kept: path.len().saturating_sub(2),
        }
    }

    /// Samples about `ds` apart in joint-space arc length (each piece's ends included), with
    /// the path's derivatives with respect to arc length. `ds` must be positive, and the count
    /// within [`ftarm_model::limits`]; `arg` names it in the error.
    pub fn sample(&self, ds: f64, arg: &str) -> crate::Result<Vec<PathSample>> {
        if !(ds.is_finite() && ds > 0.0) {
            return Err(crate::error::input(
                arg,
                format!("must be positive and finite, got {ds}"),
            ));
        }
        let count: f64 = self
            .pieces
            .iter()
            .map(|p| {
                let len = match p {
                    Piece::Line { a, b } => norm(&sub(b, a)),
                    Piece::Blend(b) => blend_arc(b, ARC_FINE)[ARC_FINE],
                };
                (len / ds).ceil() + 1.0
            })
            .sum();
        let dim = self.dim();
        ftarm_model::limits::check_samples(count, 8 + 3 * (24 + 8 * dim))
            .map_err(|e| crate::error::input(arg, format!("{ds:e} {e}")))?;
        Ok(self.sample_unchecked(ds))
    }

    /// The configurations' length (0 for a path with no pieces).
    fn dim(&self) -> usize {
        match self.pieces.first() {
            Some(Piece::Line { a, .. }) => a.len(),
            Some(Piece::Blend(b)) => b.dim(),
            None => 0,
        }
    }

    fn sample_unchecked(&self, ds: f64) -> Vec<PathSample> {
        let mut out: Vec<PathSample> = Vec::new();
        let mut s0 = 0.0;
        for piece in &self.pieces {
            match piece {
                Piece::Line { a, b } => {
                    let d = sub(b, a);
                    let len = norm(&d);
                    if len == 0.0 {
                        // No motion (a start equal to its goal): one sample at rest, no tangent.
                        if out.is_empty() {
                            let zero = vec![0.0; a.len()];
                            out.push(PathSample {
                                s: s0,
                                q: a.clone(),
                                dq: zero.clone(),
                                ddq: zero,
                            });
                        }
                        continue;
                    }
                    let u: Vec<f64> = d.iter().map(|x| x / len).collect();
                    let k = ((len / ds).ceil() as usize).max(1);
                    let start = if out.is_empty() { 0 } else { 1 };
                    for m in start..=k {
                        let s = len * m as f64 / k as f64;
                        out.push(PathSample {
                            s: s0 + s,
                            q: axpy(a, s, &u),
                            dq: u.clone(),
                            ddq: vec![0.0; a.len()],
                        });
                    }
                    s0 += len;
                }
                Piece::Blend(b) => {
                    let (d1, d2) = (b.derivative(), b.derivative().derivative());
                    let dim = b.dim();
                    // Arc length by fine quadrature of |O'(t)|.
                    let fine = ARC_FINE;
                    let (mut v, mut a, mut q) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
                    let arc = blend_arc(b, fine);
                    let len = arc[fine];
                    let k = ((len / ds).ceil() as usize).max(1);
                    let start = if out.is_empty() { 0 } else { 1 };
                    for m in start..=k {
                        let target = len * m as f64 / k as f64;
                        let idx = arc.partition_point(|x| *x < target).clamp(1, fine);
                        let (l0, l1) = (arc[idx - 1], arc[idx]);
                        let t = ((idx - 1) as f64
                            + if l1 > l0 {
                                (target - l0) / (l1 - l0)
                            } else {
                                0.0
                            })
                            / fine as f64;
                        b.eval(t, &mut q);
                        d1.eval(t, &mut v);
                        d2.eval(t, &mut a);
                        let speed = norm(&v);
                        let u: Vec<f64> = v.iter().map(|x| x / speed).collect();
                        let au: f64 = a.iter().zip(&u).map(|(x, y)| x * y).sum();
                        // d2q/ds2 = (O'' - (O'' . u) u) / |O'|^2.
                        let ddq = a
                            .iter()
                            .zip(&u)
                            .map(|(x, y)| (x - au * y) / (speed * speed))
                            .collect();
                        out.push(PathSample {
                            s: s0 + target,
                            q: q.clone(),
                            dq: u,
                            ddq,
                        });
                    }
                    s0 += len;
                }
            }
        }
        out
    }

    /// Joint-space length.
    pub fn length(&self) -> f64 {
        self.sample_unchecked(0.01).last().map_or(0.0, |p| p.s)
    }

    /// The largest joint-space curvature (Eq. 4 in n dimensions) over the blends (lines have
    /// none; an unblended corner has no finite curvature and is reported as infinite).
    pub fn max_curvature(&self) -> f64 {
        let mut best: f64 = if self.corners_kept > 0 {
            f64::INFINITY
        } else {
            0.0
        };
        for p in &self.pieces {
            if let Piece::Blend(b) = p {
                let (d1, d2) = (b.derivative(), b.derivative().derivative());
                let (mut v, mut a) = (vec![0.0; b.dim()], vec![0.0; b.dim()]);
                for m in 0..=64 {
                    let t = m as f64 / 64.0;
                    d1.eval(t, &mut v);
                    d2.eval(t, &mut a);
                    best = best.max(curvature(&v, &a));
                }
            }
        }
        best
    }
}
