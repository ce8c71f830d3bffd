//! Local refinement of a path under Eq. 1: a pattern search on its interior waypoints.
//!
//! The path is first split so that no edge is longer than `spacing`; then each interior
//! waypoint in turn tries a step of +-`step` in each joint, and keeps the first that lowers the
//! Eq. 1 cost of its two edges (sampled as the shortcuts sample them) while the waypoint stays
//! free and within the limits and both edges pass the edge check. A sweep over the path that
//! keeps no step halves the step, down to `min_step`. Deterministic: no sampling, no clock (the
//! sweeps are counted), so a query gives the same path on any machine.
//!
//! Under the certified edge check with mesh shapes, a step's edges are first only screened
//! (plain checks [`SCREEN`] apart), and the path found is then proven edge by edge: most steps
//! are moved again later, so proving each as it is taken (two certified edges per step) was
//! most of the search's time on mesh arms. An edge that does not prove (a graze between the
//! screen's checks) sends the search back to the path it started from, its waypoints' steps
//! proven as they are taken; if another edge then fails, every step is. The path returned is
//! always proven free.
//!
//! What keeps it cheap without changing what it finds: a waypoint whose steps all failed
//! waits until a neighbour moves (a step's outcome depends on the waypoint, its neighbours and
//! the step size alone, so its steps would fail again); the terms at each waypoint are measured
//! once, and so are those at each trial point and the cost of each trial edge (a waypoint
//! retried after one neighbour moved tries the same edges towards the other); so is each
//! step's outcome, by its waypoint's and its neighbours' coordinates (a search sent back by
//! an edge that did not prove replays the steps it shares with the one before, their costs
//! and screens known, up to where the two part); a step is costed only while the lower bound
//! l1 times the length not yet measured leaves room for it to pay, piece by piece; and with b
//! in the cost, a new step is first costed with b's clearance penalty taken as 0 (no distance
//! queries), and goes no further when even that bound does not pay.
//!
//! It finds a local optimum near the path it starts from: the length-only path refined under
//! the full Eq. 1 bends away from the sources and the obstacles, but stays on its side of every
//! obstacle.

use super::cost::{CostModel, PointCost, Unmeasured};
use super::shortcut::pieces;
use super::{SCREEN, distance};
use crate::collision::{CollisionData, CollisionWorld, EdgeMode};
use rustc_hash::FxHashMap;

/// Options of the refinement.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RefineOptions {
    /// Longest edge before refining (rad): the path is split to this.
    pub spacing: f64,
    /// First step of a waypoint's joint (rad).
    pub step: f64,
    /// The step below which it stops (rad).
    pub min_step: f64,
    /// Most sweeps over the path.
    pub max_sweeps: usize,
}

impl Default for RefineOptions {
    fn default() -> Self {
        RefineOptions {
            spacing: 0.3,
            step: 0.2,
            min_step: 0.025,
            max_sweeps: 24,
        }
    }
}

impl RefineOptions {
    /// Checks the values; errors name `refine.FIELD`.
    pub fn validate(&self) -> crate::Result<()> {
        for (name, v) in [
            ("spacing", self.spacing),
            ("step", self.step),
            ("min_step", self.min_step),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(crate::error::input(
                    &format!("refine.{name}"),
                    format!("must be above 0 (rad), got {v}"),
                ));
            }
        }
        Ok(())
    }
}

/// `path` split so that no edge is longer than `spacing`; its waypoints are kept exactly.
pub(crate) fn split(path: &[Vec<f64>], spacing: f64) -> Vec<Vec<f64>> {
    let mut out = vec![path[0].clone()];
    for e in path.windows(2) {
        let n = (super::distance(&e[0], &e[1]) / spacing)
            .ceil()
            .clamp(1.0, 1e6) as usize;
        for k in 1..n {
            let s = k as f64 / n as f64;
            out.push(
                e[0].iter()
                    .zip(&e[1])
                    .map(|(a, b)| a + s * (b - a))
                    .collect(),
            );
        }
        // Not a + 1 (b - a), which may differ from b in the last bit.
        out.push(e[1].clone());
    }
    out
}

/// The refined path and its Eq. 1 cost (sampled every `sample` rad per joint). `path`'s own
/// edges must be free under `mode`: a step is checked only where it differs from them.
pub fn refine(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    costs: &mut CostModel<'_>,
    path: &[Vec<f64>],
    mode: EdgeMode,
    sample: f64,
    options: &RefineOptions,
) -> (Vec<Vec<f64>>, f64) {
    let p = split(path, options.spacing);
    // The terms at each waypoint, measured once: an edge's last sample is its end.
    let at: Vec<PointCost> = p.iter().map(|q| costs.weighed_at(cd, q)).collect();
    let edge: Vec<f64> = (0..p.len() - 1)
        .map(|k| {
            edge_cost(
                costs,
                cd,
                &p[k],
                &p[k + 1],
                &at[k + 1],
                sample,
                f64::INFINITY,
                None,
            )
            .expect("no bound to exceed")
        })
        .collect();
    if p.len() < 3 {
        let total = edge.iter().sum();
        return (p, total);
    }
    let mut memo = Memo {
        sample,
        points: FxHashMap::default(),
        edges: FxHashMap::default(),
        key: Vec::new(),
        steps: FxHashMap::default(),
        step_key: Vec::new(),
    };
    // Each step proven as it is taken costs most of the search where the shapes are meshes
    // (two certified edges per step, most of them moved again later, each distance bound an
    // iterative query). There steps are screened instead, and the path found is proven; where
    // an edge does not prove, the search is run again with its waypoints' steps proven, then
    // with every step's (the proof by construction). Primitives' bounds are closed forms: a
    // search run again would cost more than the proofs it saves.
    let screened = mode == EdgeMode::Certified && world.has_meshes();
    let mut careful = vec![!screened; p.len()];
    let mut first_attempt = true;
    loop {
        let every_step_proven = careful.iter().all(|&c| c);
        let (mut q, mut at_q, mut edge_q) = (p.clone(), at.clone(), edge.clone());
        let moved = search(
            world,
            cd,
            costs,
            &mut memo,
            &mut q,
            &mut at_q,
            &mut edge_q,
            mode,
            &careful,
            options,
        );
        let blocked: Vec<usize> = if every_step_proven {
            Vec::new()
        } else {
            (0..q.len() - 1)
                .filter(|&k| {
                    (moved[k] || moved[k + 1]) && !cd.check_edge(world, &q[k], &q[k + 1], mode).free
                })
                .collect()
        };
        if blocked.is_empty() {
            let total = edge_q.iter().sum();
            return (q, total);
        }
        if first_attempt {
            for k in blocked {
                careful[k] = true;
                careful[k + 1] = true;
            }
        } else {
            careful.fill(true);
        }
        first_attempt = false;
    }
}

/// The pattern search on `p` (with its waypoints' terms `at` and edge costs `edge`): each
/// step's waypoint checked exactly; its edges, for `careful` waypoints, proven under `mode`
/// (a proof where the edges it changes were proven), for the others screened by plain checks
/// [`SCREEN`] apart. Returns which waypoints moved.
#[allow(clippy::too_many_arguments)]
fn search(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    costs: &mut CostModel<'_>,
    memo: &mut Memo,
    p: &mut [Vec<f64>],
    at: &mut [PointCost],
    edge: &mut [f64],
    mode: EdgeMode,
    careful: &[bool],
    options: &RefineOptions,
) -> Vec<bool> {
    let (lo, hi) = (
        world.model.lower_limits().to_vec(),
        world.model.upper_limits().to_vec(),
    );
    let l1 = costs.weights.0[0];
    let mut step = options.step;
    let mut trial = vec![0.0; p[0].len()];
    // Waypoints all of whose steps failed at this step size with their neighbours where they
    // are now: their steps would fail again, so they wait until a neighbour moves (a
    // trial's outcome depends on the three waypoints and the step alone).
    let mut settled = vec![false; p.len()];
    let mut look = FirstLook::default();
    let mut changed = vec![false; p.len()];
    for _ in 0..options.max_sweeps {
        let mut kept = false;
        for i in 1..p.len() - 1 {
            if settled[i] {
                continue;
            }
            let mut moved = false;
            for j in 0..trial.len() {
                for sign in [1.0, -1.0] {
                    trial.copy_from_slice(&p[i]);
                    trial[j] += sign * step;
                    if trial[j] < lo[j] || trial[j] > hi[j] {
                        continue;
                    }
                    let before = edge[i - 1] + edge[i];
                    // Every edge costs at least l1 times its length.
                    let (d0, d1) = (distance(&p[i - 1], &trial), distance(&trial, &p[i + 1]));
                    if l1 * (d0 + d1) >= before {
                        continue;
                    }
                    // An attempt run again replays the steps it shares with the one before.
                    memo.set_step_key(&p[i - 1], &p[i], &trial, &p[i + 1]);
                    let known = memo.steps.get(&memo.step_key[..]).copied();
                    let pays = match known {
                        Some(o) => o.pays,
                        None => {
                            let pays = step_cost(
                                costs,
                                cd,
                                memo,
                                [&p[i - 1], &trial, &p[i + 1]],
                                &at[i + 1],
                                before,
                                &mut look,
                            );
                            let key = memo.step_key.clone();
                            memo.steps.insert(
                                key,
                                StepOutcome {
                                    pays,
                                    screened: None,
                                },
                            );
                            pays
                        }
                    };
                    let Some((at_trial, c0, c1)) = pays else {
                        continue;
                    };
                    // The trial point and its edges differ from the free waypoint and its
                    // free edges in joint j alone.
                    let free = match careful[i] {
                        true => {
                            !cd.in_collision_after_move(world, &trial, j)
                                && cd
                                    .check_edge_after_move(world, &p[i - 1], &trial, mode, j)
                                    .free
                                && cd
                                    .check_edge_after_move(world, &trial, &p[i + 1], mode, j)
                                    .free
                        }
                        false => match known.and_then(|o| o.screened) {
                            Some(free) => free,
                            None => {
                                let free = !cd.in_collision_after_move(world, &trial, j)
                                    && cd.screen_edge_after_move(
                                        world,
                                        &p[i - 1],
                                        &trial,
                                        SCREEN,
                                        j,
                                    )
                                    && cd.screen_edge_after_move(
                                        world,
                                        &trial,
                                        &p[i + 1],
                                        SCREEN,
                                        j,
                                    );
                                if let Some(o) = memo.steps.get_mut(&memo.step_key[..]) {
                                    o.screened = Some(free);
                                }
                                free
                            }
                        },
                    };
                    if !free {
                        continue;
                    }
                    p[i].copy_from_slice(&trial);
                    at[i] = at_trial;
                    edge[i - 1] = c0;
                    edge[i] = c1;
                    kept = true;
                    moved = true;
                    changed[i] = true;
                    break;
                }
            }
            if moved {
                settled[i - 1] = false;
                settled[i + 1] = false;
            } else {
                settled[i] = true;
            }
        }
        if !kept {
            settled.fill(false);
            step /= 2.0;
            if step < options.min_step {
                break;
            }
        }
    }
    changed
}

/// The Eq. 1 terms at a step's trial point and the costs of its two edges `prev -> q -> next`
/// where together they cost less than `before` (its waypoint's two edges now); None where
/// they do not. `at_next`: the terms at `next`.
fn step_cost(
    costs: &mut CostModel<'_>,
    cd: &mut CollisionData,
    memo: &mut Memo,
    [prev, q, next]: [&[f64]; 3],
    at_next: &PointCost,
    before: f64,
    look: &mut FirstLook,
) -> Option<(PointCost, f64, f64)> {
    let sample = memo.sample;
    let l1 = costs.weights.0[0];
    let d1 = distance(q, next);
    // A first look without the clearance (no distance queries), where it is costly and the
    // point is new: most steps that do not pay show it. What it found is used again for the
    // exact cost.
    let looked = costs.measures_clearance() && !memo.has_point(q);
    if looked && !may_pay(costs, prev, q, next, at_next, sample, before, look) {
        return None;
    }
    let at_q = memo.point(costs, cd, q, looked.then_some(&look.at_q));
    let into = looked.then_some(&look.into[..]);
    let c0 = memo.edge(costs, cd, prev, q, &at_q, before - l1 * d1, into)?;
    if c0 + l1 * d1 >= before {
        return None;
    }
    let out_of = looked.then_some(&look.out_of[..]);
    let c1 = memo.edge(costs, cd, q, next, at_next, before - 1e-12 - c0, out_of)?;
    (c0 + c1 < before - 1e-12).then_some((at_q, c0, c1))
}

/// What a step came to, by the coordinates of its waypoint's neighbours, the waypoint and the
/// trial point (a step's outcome depends on those and on nothing else).
#[derive(Clone, Copy)]
struct StepOutcome {
    /// The trial's terms and its two edges' costs where the step pays; None where it does not.
    pays: Option<(PointCost, f64, f64)>,
    /// Whether the trial point is free and its edges pass the screen (None: not looked at).
    screened: Option<bool>,
}

/// The terms at the trial points and the costs of the trial edges measured so far, by their
/// exact coordinates: a waypoint retried after one neighbour moved tries the same points and
/// the same edges towards the other (both are functions of their coordinates alone, so the
/// path found is the same).
struct Memo {
    /// The edges' sampling step (rad).
    sample: f64,
    points: FxHashMap<Vec<u64>, PointCost>,
    edges: FxHashMap<Vec<u64>, f64>,
    key: Vec<u64>,
    /// The steps' outcomes so far, by [`set_step_key`](Memo::set_step_key)'s key.
    steps: FxHashMap<Vec<u64>, StepOutcome>,
    step_key: Vec<u64>,
}

impl Memo {
    fn set_step_key(&mut self, prev: &[f64], at: &[f64], q: &[f64], next: &[f64]) {
        self.step_key.clear();
        self.step_key.extend(
            prev.iter()
                .chain(at)
                .chain(q)
                .chain(next)
                .map(|x| x.to_bits()),
        );
    }

    fn has_point(&mut self, q: &[f64]) -> bool {
        self.key.clear();
        self.key.extend(q.iter().map(|x| x.to_bits()));
        self.points.contains_key(&self.key[..])
    }

    fn point(
        &mut self,
        costs: &mut CostModel<'_>,
        cd: &mut CollisionData,
        q: &[f64],
        looked: Option<&Unmeasured>,
    ) -> PointCost {
        self.key.clear();
        self.key.extend(q.iter().map(|x| x.to_bits()));
        if let Some(pc) = self.points.get(&self.key[..]) {
            return *pc;
        }
        let pc = match looked {
            Some(u) => costs.with_clearance(cd, q, u),
            None => costs.weighed_at(cd, q),
        };
        self.points.insert(self.key.clone(), pc);
        pc
    }

    #[allow(clippy::too_many_arguments)]
    fn edge(
        &mut self,
        costs: &mut CostModel<'_>,
        cd: &mut CollisionData,
        a: &[f64],
        b: &[f64],
        at_b: &PointCost,
        give_up_above: f64,
        looked: Option<&[Unmeasured]>,
    ) -> Option<f64> {
        self.key.clear();
        self.key.extend(a.iter().chain(b).map(|x| x.to_bits()));
        if let Some(c) = self.edges.get(&self.key[..]) {
            return Some(*c);
        }
        // Only costs measured in full are kept.
        let c = edge_cost(costs, cd, a, b, at_b, self.sample, give_up_above, looked)?;
        self.edges.insert(self.key.clone(), c);
        Some(c)
    }
}

/// The terms [`CostModel::without_clearance`] found for a step: at the moved point, and at
/// the samples inside its two edges, in order.
#[derive(Default)]
struct FirstLook {
    at_q: Unmeasured,
    into: Vec<Unmeasured>,
    out_of: Vec<Unmeasured>,
}

/// Whether the two edges prev -> q -> next may cost less than `before` under Eq. 1, sampled
/// as [`edge_cost`] samples them: false as soon as a lower bound says they cannot. The bound
/// takes b's clearance penalty as 0 at every sample but `next` (whose terms `at_next` are
/// known), and l1 times the length for the pieces not yet looked at; each piece's bound is at
/// most its exact cost, summed in the same order. `look` keeps the terms found, for the exact
/// cost.
#[allow(clippy::too_many_arguments)]
fn may_pay(
    costs: &mut CostModel<'_>,
    prev: &[f64],
    q: &[f64],
    next: &[f64],
    at_next: &PointCost,
    sample: f64,
    before: f64,
    look: &mut FirstLook,
) -> bool {
    look.at_q = costs.without_clearance(q);
    let at_q = look.at_q.bound;
    let bound = Bound {
        l1: costs.weights.0[0],
        before,
    };
    let len1 = distance(q, next);
    let Some(first) = bound.look_inside(costs, prev, q, &at_q, sample, 0.0, len1, &mut look.into)
    else {
        return false;
    };
    let Some(both) = bound.look_inside(
        costs,
        q,
        next,
        at_next,
        sample,
        first,
        0.0,
        &mut look.out_of,
    ) else {
        return false;
    };
    !bound.sure_above(both)
}

/// What a first look must beat: `before`, with l1 per unit of length at least.
struct Bound {
    l1: f64,
    before: f64,
}

impl Bound {
    /// Clear of rounding: a step given up here fails the exact test too.
    fn sure_above(&self, cost: f64) -> bool {
        cost * (1.0 - 1e-9) >= self.before
    }

    /// `spent` plus the lower bound of edge a -> b (its end's piece costed from `at_b`, then
    /// the samples inside it, whose terms go to `found`); None as soon as that, with l1 times
    /// the length not yet looked at and `beyond` more, is sure to be above.
    #[allow(clippy::too_many_arguments)]
    fn look_inside(
        &self,
        costs: &mut CostModel<'_>,
        a: &[f64],
        b: &[f64],
        at_b: &PointCost,
        sample: f64,
        spent: f64,
        beyond: f64,
        found: &mut Vec<Unmeasured>,
    ) -> Option<f64> {
        found.clear();
        let n = pieces(a, b, sample);
        let piece = distance(a, b) / n as f64;
        let mut total = costs.edge(piece, at_b);
        let mut x = a.to_vec();
        for k in 1..n {
            if self.sure_above(spent + total + self.l1 * (piece * (n - k) as f64 + beyond)) {
                return None;
            }
            let s = k as f64 / n as f64;
            for ((x, p), r) in x.iter_mut().zip(a).zip(b) {
                *x = p + s * (r - p);
            }
            let u = costs.without_clearance(&x);
            total += costs.edge(piece, &u.bound);
            found.push(u);
        }
        Some(spent + total)
    }
}

/// Eq. 1 of the straight edge a -> b sampled as [`segment_cost`](super::shortcut::segment_cost)
/// samples it, with the terms at b given (`at_b`); `None` as soon as it is sure to exceed
/// `give_up_above` (the pieces not yet measured cost at least l1 times their length). With
/// `looked`, the terms a first look found at the samples inside the edge are completed
/// instead of measured again.
#[allow(clippy::too_many_arguments)]
fn edge_cost(
    costs: &mut CostModel<'_>,
    cd: &mut CollisionData,
    a: &[f64],
    b: &[f64],
    at_b: &PointCost,
    sample: f64,
    give_up_above: f64,
    looked: Option<&[Unmeasured]>,
) -> Option<f64> {
    let len = distance(a, b);
    let l1 = costs.weights.0[0];
    let uses_terms = costs.weights.0[1] > 0.0 || costs.weights.0[2] > 0.0;
    if !uses_terms {
        return Some(l1 * len);
    }
    let n = pieces(a, b, sample);
    let piece = len / n as f64;
    // Clear of rounding: a trial given up here fails its test on the full cost too.
    let give_up_above = give_up_above + 1e-9 * give_up_above.abs();
    let mut q = a.to_vec();
    let mut total = costs.edge(piece, at_b);
    for k in 1..n {
        if total + l1 * piece * (n - k) as f64 > give_up_above {
            return None;
        }
        let s = k as f64 / n as f64;
        for ((x, p), r) in q.iter_mut().zip(a).zip(b) {
            *x = p + s * (r - p);
        }
        let pc = match looked {
            Some(u) => costs.with_clearance(cd, &q, &u[k - 1]),
            None => costs.weighed_at(cd, &q),
        };
        total += costs.edge(piece, &pc);
    }
    Some(total)
}
