//! A model-based Kalman filter per joint: the state (q, qd) and the acceleration the nominal
//! model does not explain, w, from the measured positions and the torque sent.
//!
//! Per joint, over one control period with the nominal acceleration a = ABA(q, qd, tau_sent)
//! held: q+ = q + dt qd + dt^2/2 (a + w), qd+ = qd + dt (a + w), w+ = w + xi (a random walk of
//! standard deviation `disturbance_rate` sqrt(dt) per period), y = q + nu (encoder noise).
//! The gains are the steady state of the Riccati recursion, computed once. The lumped fault
//! torque is d = M(q) w (the torque that explains the unexplained accelerations): a lower-noise
//! estimate than the momentum observer's when the speed comes from differentiated encoders.
//!
//! A joint whose sensor is known to be faulty (Eq. 22: y = (1 - alpha) q + beta) switches to an
//! extended filter on (q, qd, w, alpha, beta) (see [`SensorFilter`]).

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

type Vector5 = SVector<f64, 5>;

/// The finest measurement the filters assume: one count of an 18-bit encoder (2 pi / 2^18 rad),
/// so that a simulation without noise does not make them trust the model beyond any real arm.
pub const ENCODER_RESOLUTION: f64 = 2.0 * std::f64::consts::PI / 262_144.0;

/// How far (rad or m) a joint with a faulty sensor must have moved from where the fault began
/// before its gain error alpha is learnt.
const MIN_EXCURSION: f64 = 0.02;
type Matrix5 = SMatrix<f64, 5, 5>;

/// Steady-state gain of the (q, qd, w) filter for period `dt`, noise variance `r`, and random
/// walk variance `qw` per period of w.
fn steady_gain(dt: f64, r: f64, qw: f64) -> (Vector3<f64>, f64) {
    let f = Matrix3::new(1.0, dt, 0.5 * dt * dt, 0.0, 1.0, dt, 0.0, 0.0, 1.0);
    let mut p = Matrix3::identity();
    let mut k = Vector3::zeros();
    let mut s = r;
    for _ in 0..100_000 {
        let mut pp = f * p * f.transpose();
        pp[(2, 2)] += qw;
        s = pp[(0, 0)] + r;
        let k_new = pp.column(0) / s;
        p = pp - k_new * pp.row(0);
        let done = (k_new - k).norm() <= 1e-13 * k_new.norm();
        k = k_new;
        if done {
            break;
        }
    }
    (k, s)
}

/// The extended filter of a joint whose sensor has failed, on state (q, qd, w, alpha, c) with
/// y = (1 - alpha) (q - q0) + q0 + c: q0 is the position at the onset and c = beta - alpha q0
/// the jump the fault made there. Written so, alpha only matters as the joint moves away from
/// q0: a joint that holds still says nothing of alpha, and needs nothing of it to be corrected.
/// alpha is identified only as far as the model's motion (the nominal acceleration plus the
/// slowly varying w) disagrees with the measured one; its prior keeps it from absorbing motion.
#[derive(Clone, Debug)]
pub struct SensorFilter {
    pub x: Vector5,
    pub p: Matrix5,
    pub q0: f64,
    /// The largest |alpha| the estimate may take (the estimate is held at it beyond).
    pub alpha_max: f64,
    /// Whether alpha is estimated at all (a prior of 0 holds it at 0: the offset alone).
    pub estimates_alpha: bool,
}

pub struct JointKalman {
    dt: f64,
    r: f64,
    /// The random walk variance of w per period.
    qw: f64,
    gain: Vector3<f64>,
    innovation_var: f64,
    /// Per joint: q, qd, w.
    pub x: Vec<Vector3<f64>>,
    pub sensor: Vec<Option<SensorFilter>>,
    started: bool,
}

impl JointKalman {
    /// `noise`: the encoder's standard deviation (rad or m, floored at [`ENCODER_RESOLUTION`]);
    /// `disturbance_rate`:
    /// how fast the unexplained acceleration may change (rad/s^2 per sqrt(s)).
    pub fn new(dof: usize, dt: f64, noise: f64, disturbance_rate: f64) -> JointKalman {
        let r = noise.max(ENCODER_RESOLUTION).powi(2);
        let qw = disturbance_rate.powi(2) * dt;
        let (gain, innovation_var) = steady_gain(dt, r, qw);
        JointKalman {
            dt,
            r,
            qw,
            gain,
            innovation_var,
            x: vec![Vector3::zeros(); dof],
            sensor: vec![None; dof],
            started: false,
        }
    }

    pub fn reset(&mut self) {
        self.x.iter_mut().for_each(|x| *x = Vector3::zeros());
        self.sensor.iter_mut().for_each(|s| *s = None);
        self.started = false;
    }

    /// The variance of a healthy joint's innovation.
    pub fn innovation_var(&self) -> f64 {
        self.innovation_var
    }

    /// Position and speed estimates of joint j.
    pub fn state(&self, j: usize) -> (f64, f64) {
        match &self.sensor[j] {
            Some(s) => (s.x[0], s.x[1]),
            None => (self.x[j][0], self.x[j][1]),
        }
    }

    /// Advance joint j over one period under nominal acceleration `a`, then correct with the
    /// measurement `y`; returns the innovation (measured minus predicted). The first call only
    /// initialises (at y, at rest).
    pub fn update(&mut self, j: usize, a: f64, y: f64) -> f64 {
        let dt = self.dt;
        if let Some(s) = &mut self.sensor[j] {
            let mut f = Matrix5::identity();
            f[(0, 1)] = dt;
            f[(0, 2)] = 0.5 * dt * dt;
            f[(1, 2)] = dt;
            let acc = a + s.x[2];
            s.x[0] += dt * s.x[1] + 0.5 * dt * dt * acc;
            s.x[1] += dt * acc;
            s.p = f * s.p * f.transpose();
            s.p[(2, 2)] += self.qw;
            // alpha and beta drift slowly, if at all.
            if s.estimates_alpha {
                s.p[(3, 3)] += 1e-12;
            }
            s.p[(4, 4)] += 1e-14;
            let (dq, alpha, c) = (s.x[0] - s.q0, s.x[3], s.x[4]);
            let h = Vector5::new(1.0 - alpha, 0.0, 0.0, -dq, 1.0);
            let nu = y - ((1.0 - alpha) * dq + s.q0 + c);
            let ph = s.p * h;
            let var = h.dot(&ph) + self.r;
            let mut k = ph / var;
            // alpha is seen only through the joint's excursion from q0. Closer than that, the
            // measurement says nothing of it that noise and drift could not say as well, so it
            // is a consider parameter (Schmidt-Kalman): kept in the covariance, so the other
            // states allow for it, but not updated. The gain is then not the optimal one, so
            // the covariance takes the Joseph form.
            if dq.abs() < MIN_EXCURSION || !s.estimates_alpha {
                k[3] = 0.0;
            }
            s.x += k * nu;
            s.x[3] = s.x[3].clamp(-s.alpha_max, s.alpha_max);
            let ikh = Matrix5::identity() - k * h.transpose();
            s.p = ikh * s.p * ikh.transpose() + k * k.transpose() * self.r;
            s.p = 0.5 * (s.p + s.p.transpose());
            return nu;
        }
        let x = &mut self.x[j];
        if !self.started {
            *x = Vector3::new(y, 0.0, 0.0);
            return 0.0;
        }
        let acc = a + x[2];
        x[0] += dt * x[1] + 0.5 * dt * dt * acc;
        x[1] += dt * acc;
        let nu = y - x[0];
        *x += self.gain * nu;
        nu
    }

    /// Advance healthy joint j over one period under nominal acceleration `a`, without a
    /// measurement (one held back).
    pub fn coast(&mut self, j: usize, a: f64) {
        let (q, qd) = self.predict(j, a);
        self.x[j][0] = q;
        self.x[j][1] = qd;
    }

    /// Called once every joint had its first update.
    pub fn mark_started(&mut self) {
        self.started = true;
    }

    pub fn is_started(&self) -> bool {
        self.started
    }

    /// Switch joint j to the sensor-fault filter after a jump `jump` (measured minus predicted)
    /// at the predicted position `q`: beta - alpha q = jump is then known closely, alpha only to
    /// `alpha_std` (0: not estimated), and never beyond `alpha_max` in size.
    pub fn enter_sensor_mode(
        &mut self,
        j: usize,
        q: f64,
        jump: f64,
        alpha_std: f64,
        alpha_max: f64,
    ) {
        let (qd, w) = (self.x[j][1], self.x[j][2]);
        let p = Matrix5::from_diagonal(&Vector5::new(
            self.innovation_var,
            1e-4,
            self.qw * 100.0,
            alpha_std * alpha_std,
            self.innovation_var + self.r,
        ));
        self.sensor[j] = Some(SensorFilter {
            x: Vector5::new(q, qd + self.dt * w, w, 0.0, jump),
            p,
            q0: q,
            alpha_max,
            estimates_alpha: alpha_std > 0.0,
        });
    }

    /// The unexplained acceleration w of joint j.
    pub fn unexplained(&self, j: usize) -> f64 {
        match &self.sensor[j] {
            Some(s) => s.x[2],
            None => self.x[j][2],
        }
    }

    /// The estimated (alpha, beta) of joint j's sensor with their standard deviations.
    pub fn sensor_estimate(&self, j: usize) -> Option<[f64; 4]> {
        self.sensor[j].as_ref().map(|s| {
            // beta = c + alpha q0.
            let q0 = s.q0;
            let var_b = s.p[(4, 4)] + q0 * q0 * s.p[(3, 3)] + 2.0 * q0 * s.p[(3, 4)];
            [
                s.x[3],
                s.x[4] + s.x[3] * q0,
                s.p[(3, 3)].sqrt(),
                var_b.max(0.0).sqrt(),
            ]
        })
    }

    /// Joint j's measurement `y` corrected for its sensor fault (y itself for a healthy one).
    pub fn corrected(&self, j: usize, y: f64) -> f64 {
        match &self.sensor[j] {
            None => y,
            Some(s) => (y - s.q0 - s.x[4]) / (1.0 - s.x[3]) + s.q0,
        }
    }

    /// Joint j's healthy filter's prediction (q, qd) one period on under nominal acceleration
    /// `a`, before this tick's correction.
    pub fn predict(&self, j: usize, a: f64) -> (f64, f64) {
        let dt = self.dt;
        let x = &self.x[j];
        let acc = a + x[2];
        (x[0] + dt * x[1] + 0.5 * dt * dt * acc, x[1] + dt * acc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracks_a_constant_unexplained_acceleration() {
        let dt = 1e-3;
        let mut k = JointKalman::new(1, dt, 1e-4, 30.0);
        let (mut q, mut v) = (0.2, 0.0);
        k.update(0, 0.0, q);
        k.mark_started();
        for _ in 0..300 {
            q += dt * v + 0.5 * dt * dt * 3.0;
            v += dt * 3.0;
            k.update(0, 0.0, q);
        }
        assert!((k.x[0][2] - 3.0).abs() < 1e-3, "{}", k.x[0][2]);
        assert!((k.x[0][1] - v).abs() < 1e-4);
    }

    #[test]
    fn a_sensor_on_a_joint_that_holds_still_leaves_alpha_at_its_prior() {
        let dt = 1e-3;
        let mut k = JointKalman::new(1, dt, 1e-4, 30.0);
        let q = -1.87;
        k.update(0, 0.0, q);
        k.mark_started();
        let (alpha, beta) = (0.05, 0.01);
        k.enter_sensor_mode(0, q, -alpha * q + beta, 0.02, 0.5);
        let mut rng = 12345u64;
        for _ in 0..1500 {
            // A little noise and a 1 mrad wander: nothing that tells alpha from beta.
            rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1);
            let noise = 1e-4 * (((rng >> 33) as f64 / (1u64 << 31) as f64) - 0.5);
            k.update(0, 0.0, (1.0 - alpha) * q + beta + noise);
        }
        let [a, b, sa, _] = k.sensor_estimate(0).unwrap();
        assert_eq!(a, 0.0);
        assert!((sa - 0.02).abs() < 1e-6, "{sa}");
        // The jump itself is known.
        assert!(((b - a * q) - (beta - alpha * q)).abs() < 1e-4);
    }

    #[test]
    fn sensor_filter_separates_gain_and_offset_on_a_moving_joint() {
        let dt = 1e-3;
        let mut k = JointKalman::new(1, dt, 1e-6, 0.01);
        let (alpha, beta) = (0.05, 0.01);
        let (mut q, mut v) = (0.5, 0.0);
        k.update(0, 0.0, q);
        k.mark_started();
        k.enter_sensor_mode(0, q, -alpha * q + beta, 0.1, 0.5);
        for i in 0..2000 {
            let a = 2.0 * (i as f64 * dt * 3.0).sin();
            q += dt * v + 0.5 * dt * dt * a;
            v += dt * a;
            k.update(0, a, (1.0 - alpha) * q + beta);
        }
        let [a, b, _, _] = k.sensor_estimate(0).unwrap();
        assert!((a - alpha).abs() < 5e-3, "alpha {a}");
        assert!((b - beta).abs() < 1e-3, "beta {b}");
        // What is left of the position is alpha's error over the excursion from 0.5.
        let bound = 1e-5 + 1.5 * (a - alpha).abs() * (q - 0.5).abs();
        assert!((k.state(0).0 - q).abs() < bound, "{} vs {q}", k.state(0).0);
    }

    #[test]
    fn alpha_never_passes_its_bound() {
        // A sensor that reads 0.2 of the motion: alpha 0.8, beyond the bound of 0.5.
        let dt = 1e-3;
        let mut k = JointKalman::new(1, dt, 1e-6, 0.01);
        let (mut q, mut v) = (0.5, 0.0);
        k.update(0, 0.0, q);
        k.mark_started();
        k.enter_sensor_mode(0, q, 0.0, 0.3, 0.5);
        let mut top = 0.0f64;
        for i in 0..2000 {
            let a = 2.0 * (i as f64 * dt * 3.0).sin();
            q += dt * v + 0.5 * dt * dt * a;
            v += dt * a;
            k.update(0, a, 0.5 + 0.2 * (q - 0.5));
            top = top.max(k.sensor_estimate(0).unwrap()[0].abs());
        }
        assert!(top <= 0.5, "{top}");
        // It goes as far as the bound lets it.
        assert!(top > 0.45, "{top}");
    }
}
