//! A repeated task: a trajectory run out and back several times, as a pick-and-place cycle
//! does. The way back is the way out reversed in time, q(T - t) with qd negated and qdd
//! unchanged, so each cycle is continuous in q, qd and qdd where the trajectory is at rest.

use crate::error::{Result, input};
use crate::retime::Trajectory;

/// The speed (rad/s or m/s) below which a trajectory's end counts as at rest.
const AT_REST: f64 = 1e-9;

impl Trajectory {
    /// `cycles` round trips (out, then back to the start) along this trajectory, which must
    /// start and end at rest (as [`crate::retime`]'s do); 1 cycle is out and back once.
    pub fn round_trips(&self, cycles: usize) -> Result<Trajectory> {
        if cycles == 0 {
            return Err(input("cycles", "must be at least 1"));
        }
        let n = self.t.len();
        if n < 2 {
            return Err(input(
                "trajectory",
                "needs at least two samples to be repeated",
            ));
        }
        for (end, k) in [("start", 0), ("end", n - 1)] {
            if let Some(v) = self.qd[k].iter().find(|v| v.abs() > AT_REST) {
                return Err(input(
                    "trajectory",
                    format!("must be at rest at its {end} to be repeated (a speed of {v} there)"),
                ));
            }
        }
        let dof = self.q[0].len();
        // Each cycle adds 2 (n - 1) samples of t and three joint vectors.
        let samples = (2 * (n - 1)) as f64 * cycles as f64 + 1.0;
        ftarm_model::limits::check_samples(samples, 8 + 3 * (24 + 8 * dof))
            .map_err(|e| input("cycles", format!("{cycles} cycles of {n} samples {e}")))?;
        let (t0, span) = (self.t[0], self.t[n - 1] - self.t[0]);
        let mut out = Trajectory::default();
        out.t.push(0.0);
        out.q.push(self.q[0].clone());
        out.qd.push(self.qd[0].clone());
        out.qdd.push(self.qdd[0].clone());
        for c in 0..cycles {
            let begin = 2.0 * span * c as f64;
            for k in 1..n {
                out.t.push(begin + self.t[k] - t0);
                out.q.push(self.q[k].clone());
                out.qd.push(self.qd[k].clone());
                out.qdd.push(self.qdd[k].clone());
            }
            for k in (0..n - 1).rev() {
                out.t.push(begin + 2.0 * span - (self.t[k] - t0));
                out.q.push(self.q[k].clone());
                out.qd.push(self.qd[k].iter().map(|v| -v).collect());
                out.qdd.push(self.qdd[k].clone());
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line() -> Trajectory {
        // q = s(t) with s a smooth rest-to-rest profile on [0, 1] s.
        let mut tr = Trajectory::default();
        for k in 0..=10 {
            let t = k as f64 / 10.0;
            let (s, sd, sdd) = (
                3.0 * t * t - 2.0 * t * t * t,
                6.0 * t - 6.0 * t * t,
                6.0 - 12.0 * t,
            );
            tr.t.push(t);
            tr.q.push(vec![s, 2.0 * s]);
            tr.qd.push(vec![sd, 2.0 * sd]);
            tr.qdd.push(vec![sdd, 2.0 * sdd]);
        }
        tr
    }

    #[test]
    fn round_trips_go_out_and_back_reversed_in_time() {
        let tr = line();
        let r = tr.round_trips(3).unwrap();
        assert_eq!(r.t.len(), 1 + 3 * 20);
        assert!((r.duration() - 6.0).abs() < 1e-12);
        assert!(r.t.windows(2).all(|w| w[1] > w[0]));
        for (k, &t) in r.t.iter().enumerate() {
            // Within a cycle of 2 s, out over the first second and back over the second.
            let phase = t % 2.0;
            let (u, sign) = if phase <= 1.0 {
                (phase, 1.0)
            } else {
                (2.0 - phase, -1.0)
            };
            let s = 3.0 * u * u - 2.0 * u * u * u;
            let sd = sign * (6.0 * u - 6.0 * u * u);
            let sdd = 6.0 - 12.0 * u;
            assert!((r.q[k][1] - 2.0 * s).abs() < 1e-12, "q at {t}");
            assert!((r.qd[k][1] - 2.0 * sd).abs() < 1e-12, "qd at {t}");
            assert!((r.qdd[k][0] - sdd).abs() < 1e-12, "qdd at {t}");
        }
        assert_eq!(r.q.last().unwrap(), &tr.q[0]);
    }

    #[test]
    fn only_a_rest_to_rest_trajectory_is_repeated() {
        let mut tr = line();
        assert!(tr.round_trips(0).is_err());
        tr.qd[10][0] = 0.1;
        let e = tr.round_trips(2).unwrap_err().to_string();
        assert!(e.contains("at rest at its end"), "{e}");
        let e = line().round_trips(usize::MAX).unwrap_err().to_string();
        assert!(e.contains("cycles"), "{e}");
    }
}
