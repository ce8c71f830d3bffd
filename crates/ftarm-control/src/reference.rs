//! The reference a controller tracks: a trajectory sampled in time (t, q, qd, qdd), read at any
//! time by linear interpolation, and held at rest at its last sample afterwards.

use crate::error::{Result, input};

#[derive(Clone, Debug)]
pub struct Reference {
    pub t: Vec<f64>,
    pub q: Vec<Vec<f64>>,
    pub qd: Vec<Vec<f64>>,
    pub qdd: Vec<Vec<f64>>,
}

impl Reference {
    /// Checks shapes, finiteness and increasing times.
    pub fn new(
        t: Vec<f64>,
        q: Vec<Vec<f64>>,
        qd: Vec<Vec<f64>>,
        qdd: Vec<Vec<f64>>,
        dof: usize,
    ) -> Result<Reference> {
        if t.is_empty() {
            return Err(input("trajectory", "has no samples"));
        }
        for (name, rows) in [("q", &q), ("qd", &qd), ("qdd", &qdd)] {
            if rows.len() != t.len() {
                return Err(input(
                    &format!("trajectory.{name}"),
                    format!("{} rows for {} times", rows.len(), t.len()),
                ));
            }
            if let Some(k) = rows
                .iter()
                .position(|r| r.len() != dof || !r.iter().all(|v| v.is_finite()))
            {
                return Err(input(
                    &format!("trajectory.{name}[{k}]"),
                    format!("expected {dof} finite values"),
                ));
            }
        }
        if let Some(k) =
            (1..t.len()).find(|&k| t[k] <= t[k - 1] || !t[k].is_finite() || t[k - 1].is_nan())
        {
            return Err(input(
                &format!("trajectory.t[{k}]"),
                "times must be finite and increasing",
            ));
        }
        Ok(Reference { t, q, qd, qdd })
    }

    pub fn duration(&self) -> f64 {
        self.t[self.t.len() - 1] - self.t[0]
    }

    /// q, qd, qdd at time `time` (from the trajectory's first time), into the outputs.
    pub fn at(&self, time: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let t = self.t[0] + time;
        let n = self.t.len();
        if t >= self.t[n - 1] {
            q.copy_from_slice(&self.q[n - 1]);
            qd.iter_mut().for_each(|v| *v = 0.0);
            qdd.iter_mut().for_each(|v| *v = 0.0);
            return;
        }
        if t <= self.t[0] {
            q.copy_from_slice(&self.q[0]);
            qd.copy_from_slice(&self.qd[0]);
            qdd.copy_from_slice(&self.qdd[0]);
            return;
        }
        let k = self.t.partition_point(|&x| x <= t) - 1;
        let s = (t - self.t[k]) / (self.t[k + 1] - self.t[k]);
        for j in 0..q.len() {
            q[j] = self.q[k][j] + s * (self.q[k + 1][j] - self.q[k][j]);
            qd[j] = self.qd[k][j] + s * (self.qd[k + 1][j] - self.qd[k][j]);
            qdd[j] = self.qdd[k][j] + s * (self.qdd[k + 1][j] - self.qdd[k][j]);
        }
    }
}
