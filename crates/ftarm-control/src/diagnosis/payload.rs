//! The mass of an unknown payload at the tool, identified online by least squares while no
//! fault is suspected (payload identification as in Khalil and Dombre, ch. 12, with the arm's
//! own inertial parameters known and one parameter left).
//!
//! A point mass m at the tool point needs the torque m v, v = J^T (J qdd + Jdot qd - g) (J the
//! tool point's linear Jacobian). A model that already carries an estimate m_hat of it leaves
//! the torque M w it does not explain (w: its unexplained acceleration), with
//! M w = (m_hat - m) v; so each tick gives, on every joint i, y_i = m_hat v_i - (M w)_i = m v_i.
//! The estimate minimises sum over ticks and joints of (y_i - m v_i)^2 / s_i, s_i = sum_k M_ik^2
//! (the torque noise of joint i grows with its row of M, as the residual's does), and stays
//! within [0, `payload_max`].

/// The running least-squares estimate of the payload's mass.
#[derive(Clone, Debug, Default)]
pub struct PayloadEstimate {
    /// sum of v_i^2 / s_i.
    vv: f64,
    /// sum of v_i y_i / s_i.
    vy: f64,
    /// sum of y_i^2 / s_i.
    yy: f64,
    /// Terms summed (joints times ticks).
    terms: usize,
    /// Ticks learnt from.
    ticks: usize,
}

impl PayloadEstimate {
    /// Ticks of data before the estimate is used: until then it says 0.
    pub const MIN_TICKS: usize = 50;

    /// Learn one tick: `v` the torque of 1 kg at the tool per joint, `y` = m_hat v - M w, `s`
    /// each joint's weight denominator (sum_k M_ik^2).
    pub fn add(&mut self, v: &[f64], y: &[f64], s: &[f64]) {
        for ((vi, yi), si) in v.iter().zip(y).zip(s) {
            if *si > 0.0 {
                self.vv += vi * vi / si;
                self.vy += vi * yi / si;
                self.yy += yi * yi / si;
                self.terms += 1;
            }
        }
        self.ticks += 1;
    }

    /// The estimate (kg), within [0, `max`]; 0 before [`Self::MIN_TICKS`] ticks or without
    /// excitation.
    pub fn mass(&self, max: f64) -> f64 {
        if self.ticks < Self::MIN_TICKS || self.vv <= 0.0 {
            return 0.0;
        }
        (self.vy / self.vv).clamp(0.0, max)
    }

    /// The estimate's standard deviation (kg) from the scatter of the fit, every term taken as
    /// independent (infinite before two terms or without excitation).
    pub fn std(&self) -> f64 {
        if self.terms < 2 || self.vv <= 0.0 {
            return f64::INFINITY;
        }
        let rss = (self.yy - self.vy * self.vy / self.vv).max(0.0);
        (rss / (self.terms - 1) as f64 / self.vv).sqrt()
    }

    /// Forget everything learnt.
    pub fn reset(&mut self) {
        *self = PayloadEstimate::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_mass_from_noisy_torques_and_stays_in_its_bounds() {
        let mut e = PayloadEstimate::default();
        let mut state = 12345u64;
        let mut noise = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for k in 0..1000 {
            let t = k as f64 * 1e-3;
            let v = [9.8 * t.cos(), 4.0 + t.sin(), 0.5];
            let s = [4.0, 1.0, 0.01];
            let y: Vec<f64> = v
                .iter()
                .zip(&s)
                .map(|(vi, si)| 1.3 * vi + si * noise())
                .collect();
            if k < PayloadEstimate::MIN_TICKS {
                assert_eq!(e.mass(2.0), 0.0);
            }
            e.add(&v, &y, &s);
        }
        assert!((e.mass(2.0) - 1.3).abs() < 0.02, "{}", e.mass(2.0));
        assert_eq!(e.mass(1.0), 1.0);
        // The noise is uniform on +-s/2 per joint: its scatter gives the estimate's spread.
        let std = e.std();
        assert!(std > 1e-4 && std < 0.01, "{std}");
        assert!(
            (e.mass(2.0) - 1.3).abs() < 5.0 * std,
            "{} {std}",
            e.mass(2.0)
        );
        e.reset();
        assert_eq!(e.mass(2.0), 0.0);
        assert_eq!(e.std(), f64::INFINITY);
    }
}
