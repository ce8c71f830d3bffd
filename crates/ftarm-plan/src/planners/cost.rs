//! The cost of Eq. 1, f = l1 a + l2 b + l3 c, accumulated edge by edge along a path.
//!
//! Per edge of joint-space length L (rad) ending at configuration q:
//! - a (operation cost) = L;
//! - b (motion-performance penalty) = L * (p_clear + p_manip + p_limit) / 3, each in [0, 1]:
//!   p_clear = max(0, 1 - d / d_safe) for the clearance d to the obstacles (d_safe = 5 cm; the
//!   arm's own links sit closer than that to each other by design), p_manip =
//!   max(0, 1 - w / (0.1 w_max)) for Yoshikawa's manipulability w (w_max: the largest over a
//!   fixed sample of configurations), p_limit = max over joints of max(0, 1 - m_j / (0.05
//!   range_j)) for the distance m_j to the nearer limit. These are the three conditions of the
//!   motion-performance metric MP: b is 0 where a sample counts towards MP.
//! - c (radiation) = L * rate(q) / rate_ref, with rate(q) = sum_k w_k rate(x_k(q)) the weighted
//!   mean dose rate at the arm's dose points (by default each joint's actuator and the tool:
//!   see [`dose_points`](crate::dose_points)), relative to the larger of its values at the
//!   start and the goal (so that c is on a's scale). l3 = 0.5 with l1 = 0.5 thus trades 1 rad
//!   of joint travel for 1 rad spent at the endpoints' dose rate.

use crate::collision::{CollisionData, CollisionWorld};
use crate::dose::DoseField;
use crate::dose_points::ArmPoints;
use ftarm_model::{
    Data, Model, forward_kinematics, manipulability, manipulability_from_kinematics,
};
use rand::{Rng, SeedableRng};

/// The clearance below which b's penalty starts (m): the MP threshold.
pub const SAFE_CLEARANCE: f64 = 0.05;
/// Share of the maximum manipulability below which b's penalty starts.
pub const MANIPULABILITY_SHARE: f64 = 0.1;
/// Share of a joint's range from either limit below which b's penalty starts.
pub const LIMIT_SHARE: f64 = 0.05;

/// Weights (l1, l2, l3) of Eq. 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weights(pub [f64; 3]);

impl Weights {
    /// Checks Eq. 1's conditions: each l_i in [0, 1] and their sum 1.
    pub fn new(l: [f64; 3]) -> crate::Result<Weights> {
        if l.iter().any(|x| !(0.0..=1.0).contains(x)) || (l.iter().sum::<f64>() - 1.0).abs() > 1e-9
        {
            return Err(crate::error::input(
                "weights",
                format!("(l1, l2, l3) must each lie in [0, 1] and sum to 1 (Eq. 1), got {l:?}"),
            ));
        }
        Ok(Weights(l))
    }
}

/// The arm's largest Yoshikawa manipulability at frame `tool`, estimated as the largest over a
/// fixed sample of 512 configurations within the limits (each joint within [-pi, pi]); computed
/// once per world and frame.
pub fn max_manipulability(
    world: &CollisionWorld,
    tool: usize,
    data: &mut Data,
    jac: &mut [f64],
) -> f64 {
    let cache = &world.manipulability_max;
    if let Some(&(_, w)) = cache.lock().unwrap().iter().find(|(f, _)| *f == tool) {
        return w;
    }
    let model = &*world.model;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x5eed);
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    let mut q = vec![0.0; model.dof()];
    let mut w_max: f64 = 0.0;
    for _ in 0..512 {
        for j in 0..q.len() {
            let (a, b) = (
                lo[j].max(-std::f64::consts::PI),
                hi[j].min(std::f64::consts::PI),
            );
            q[j] = if b > a { rng.random_range(a..b) } else { a };
        }
        w_max = w_max.max(manipulability(model, data, &q, tool, false, jac));
    }
    cache.lock().unwrap().push((tool, w_max));
    w_max
}

/// Evaluates b and c at configurations (with its own workspaces).
#[derive(Clone)]
pub struct CostModel<'a> {
    pub world: &'a CollisionWorld,
    pub weights: Weights,
    pub dose: DoseField,
    pub tool: usize,
    /// Where the dose rate is taken.
    pub points: ArmPoints,
    w_max: f64,
    rate_ref: f64,
    data: Data,
    jac: Vec<f64>,
    positions: Vec<nalgebra::Vector3<f64>>,
}

/// What [`CostModel::without_clearance`] measures at a configuration.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Unmeasured {
    /// The terms with p_clear = 0: a lower bound on the point's cost.
    pub bound: PointCost,
    p_manip: f64,
    p_limit: f64,
}

/// b's terms from the clearance (m), the manipulability and its two other penalties, with the
/// dose rate given: one formula for every path that measures them, so that they agree to the
/// bit.
fn motion_point(clearance: f64, w: f64, p_manip: f64, p_limit: f64, dose_rate: f64) -> PointCost {
    let p_clear = (1.0 - clearance / SAFE_CLEARANCE).clamp(0.0, 1.0);
    PointCost {
        clearance,
        manipulability: w,
        penalty: (p_clear + p_manip + p_limit) / 3.0,
        dose_rate,
        meets_mp: p_clear == 0.0 && p_manip == 0.0 && p_limit == 0.0,
    }
}

/// The terms at one configuration, per unit of edge length.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointCost {
    /// Distance to the nearest obstacle, capped at `SAFE_CLEARANCE` (m).
    pub clearance: f64,
    pub manipulability: f64,
    /// (p_clear + p_manip + p_limit) / 3.
    pub penalty: f64,
    /// Dose rate at the dose points, their weighted mean (Sv/h).
    pub dose_rate: f64,
    /// Whether the configuration meets all three MP conditions.
    pub meets_mp: bool,
}

impl<'a> CostModel<'a> {
    pub fn new(
        world: &'a CollisionWorld,
        weights: Weights,
        dose: DoseField,
        tool: usize,
        points: ArmPoints,
        start: &[f64],
        goal: &[f64],
    ) -> Self {
        let model = &*world.model;
        let mut data = Data::new(model);
        let mut jac = vec![0.0; 6 * model.dof()];
        // Only b (l2 > 0) needs the maximum manipulability.
        let w_max = if weights.0[1] > 0.0 {
            max_manipulability(world, tool, &mut data, &mut jac)
        } else {
            0.0
        };
        let mut m = CostModel {
            world,
            weights,
            dose,
            tool,
            points,
            w_max,
            rate_ref: 1.0,
            data,
            jac,
            positions: Vec::new(),
        };
        let r = m.arm_rate(start).max(m.arm_rate(goal));
        m.rate_ref = if r > 0.0 { r } else { 1.0 };
        m
    }

    fn model(&self) -> &Model {
        &self.world.model
    }

    /// The weighted mean dose rate at the dose points at q (Sv/h).
    fn arm_rate(&mut self, q: &[f64]) -> f64 {
        if self.dose.is_zero() {
            return 0.0;
        }
        self.points
            .positions(&self.world.model, &mut self.data, q, &mut self.positions);
        self.rate_at_positions()
    }

    /// [`arm_rate`](Self::arm_rate) from the joint poses in `kinematics` (at the q wanted).
    fn arm_rate_from(&mut self, kinematics: &Data) -> f64 {
        if self.dose.is_zero() {
            return 0.0;
        }
        self.points
            .positions_from_kinematics(&self.world.model, kinematics, &mut self.positions);
        self.rate_at_positions()
    }

    fn rate_at_positions(&self) -> f64 {
        self.positions
            .iter()
            .zip(&self.points.weights)
            .map(|(x, w)| w * self.dose.rate(x))
            .sum()
    }

    /// Every term at q; `cd` is used for the clearance.
    pub fn at(&mut self, cd: &mut CollisionData, q: &[f64]) -> PointCost {
        let mut pc = self.motion_terms(cd, q);
        pc.dose_rate = self.arm_rate_from(&cd.fk);
        pc
    }

    /// The terms at q that Eq. 1's weights use, the others left at 0: b's (clearance,
    /// manipulability, penalty) only when l2 > 0, c's dose rate only when l3 > 0. What
    /// [`edge`](Self::edge) needs, at the cost of the terms it weighs.
    pub fn weighed_at(&mut self, cd: &mut CollisionData, q: &[f64]) -> PointCost {
        let [_, l2, l3] = self.weights.0;
        if l2 > 0.0 {
            let mut pc = self.motion_terms(cd, q);
            if l3 > 0.0 {
                pc.dose_rate = self.arm_rate_from(&cd.fk);
            }
            pc
        } else if l3 > 0.0 {
            PointCost {
                dose_rate: self.arm_rate(q),
                ..PointCost::default()
            }
        } else {
            PointCost::default()
        }
    }

    /// b's terms at q (the dose rate left at 0).
    /// It leaves `cd`'s joint poses at q (the clearance query places the arm there), which
    /// the manipulability and the dose points then share.
    fn motion_terms(&mut self, cd: &mut CollisionData, q: &[f64]) -> PointCost {
        let clearance = cd.clearance_capped(self.world, q, SAFE_CLEARANCE, true);
        let model = &*self.world.model;
        let w = manipulability_from_kinematics(model, &cd.fk, self.tool, false, &mut self.jac);
        let (p_manip, p_limit) = self.manipulability_and_limit_penalties(w, q);
        motion_point(clearance, w, p_manip, p_limit, 0.0)
    }

    /// b's p_manip for manipulability `w`, and its p_limit at q.
    fn manipulability_and_limit_penalties(&self, w: f64, q: &[f64]) -> (f64, f64) {
        let w_ref = MANIPULABILITY_SHARE * self.w_max;
        let p_manip = if w_ref > 0.0 {
            (1.0 - w / w_ref).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let mut p_limit: f64 = 0.0;
        for (j, x) in q.iter().enumerate() {
            let l = &self.model().limits[j + 1];
            let range = l.upper - l.lower;
            if range.is_finite() && range > 0.0 {
                let margin = (x - l.lower).min(l.upper - x);
                p_limit = p_limit.max((1.0 - margin / (LIMIT_SHARE * range)).clamp(0.0, 1.0));
            }
        }
        (p_manip, p_limit)
    }

    /// Whether b's clearance is costly to measure here: with l2 > 0, where
    /// [`without_clearance`](Self::without_clearance) stands in for a first look.
    pub fn measures_clearance(&self) -> bool {
        self.weights.0[1] > 0.0
    }

    /// The terms at q with the clearance's penalty taken as 0 (`bound`), so that
    /// [`edge`](Self::edge) gives a lower bound on its value for
    /// [`weighed_at`](Self::weighed_at)'s terms (each penalty and rate is the same but p_clear,
    /// which is at least 0); [`with_clearance`](Self::with_clearance) completes them. No
    /// distance query: the joint poses are this model's own.
    pub fn without_clearance(&mut self, q: &[f64]) -> Unmeasured {
        let [_, l2, l3] = self.weights.0;
        let model = &*self.world.model;
        forward_kinematics(model, &mut self.data, q);
        let mut u = Unmeasured::default();
        if l2 > 0.0 {
            let w =
                manipulability_from_kinematics(model, &self.data, self.tool, false, &mut self.jac);
            (u.p_manip, u.p_limit) = self.manipulability_and_limit_penalties(w, q);
            // As motion_terms sums them, with p_clear = 0: rounding keeps the order.
            u.bound.penalty = (0.0 + u.p_manip + u.p_limit) / 3.0;
            u.bound.manipulability = w;
        }
        if l3 > 0.0 && !self.dose.is_zero() {
            self.points
                .positions_from_kinematics(model, &self.data, &mut self.positions);
            u.bound.dose_rate = self.rate_at_positions();
        }
        u
    }

    /// [`weighed_at`](Self::weighed_at)'s terms at q (the same to the bit) from those
    /// [`without_clearance`](Self::without_clearance) found there: the clearance is measured,
    /// nothing else again.
    pub fn with_clearance(
        &mut self,
        cd: &mut CollisionData,
        q: &[f64],
        u: &Unmeasured,
    ) -> PointCost {
        if !self.measures_clearance() {
            return self.weighed_at(cd, q);
        }
        let clearance = cd.clearance_capped(self.world, q, SAFE_CLEARANCE, true);
        let b = &u.bound;
        motion_point(
            clearance,
            b.manipulability,
            u.p_manip,
            u.p_limit,
            b.dose_rate,
        )
    }

    /// Eq. 1 for an edge of length `len` ending where `end` was evaluated.
    pub fn edge(&self, len: f64, end: &PointCost) -> f64 {
        let [l1, l2, l3] = self.weights.0;
        len * (l1 + l2 * end.penalty + l3 * end.dose_rate / self.rate_ref)
    }
}
