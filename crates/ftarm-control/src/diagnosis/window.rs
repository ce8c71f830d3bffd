//! The sliding-window estimate of a joint's unexplained acceleration, the detector's residual.
//!
//! Two kernels: a constant unexplained acceleration over the window ([`Kernel::new`]), or a step
//! of it at a given onset within the window ([`Kernel::step`], the monitor's).
//!
//! Over the last N samples y_0..y_{N-1} (period dt) with the nominal model's acceleration a_m
//! over the period before sample m, the positions the model alone gives from rest at 0 are
//! p_i = sum_{m=1..i} a_m dt^2 (i - m + 1/2). y - p = c0 + c1 t + c2 t^2 / 2 is fitted by least
//! squares: c2, the mean acceleration the model does not explain over the window, is linear in
//! the samples, c2 = sum h_i y_i - sum g_m a_m, with h the last row of the design matrix's
//! pseudo-inverse and g_m = sum_{i >= m} h_i dt^2 (i - m + 1/2). An unexplained acceleration
//! u applied over the window gives c2 = sum g_m u_m: the same kernel makes the regressors of
//! the fault hypotheses (see `classify`). Unlike a recursive filter, the window forgets a
//! sample after N periods, so a fault's signature is complete N periods after its onset.

use nalgebra::DMatrix;

pub struct Kernel {
    pub h: Vec<f64>,
    pub g: Vec<f64>,
    /// The standard deviation of c2 per unit of measurement noise.
    pub noise_gain: f64,
    /// The largest |c2| a unit step of unexplained acceleration gives, whatever its onset in
    /// the window (at least 1: a step that has filled the window gives the kernel's full
    /// response).
    pub step_gain: f64,
}

impl Kernel {
    /// The kernel of an `n`-sample window (n >= 4) at period `dt`.
    pub fn new(n: usize, dt: f64) -> Kernel {
        let a = DMatrix::from_fn(n, 3, |i, c| {
            let t = i as f64 * dt;
            [1.0, t, 0.5 * t * t][c]
        });
        let pinv = a
            .pseudo_inverse(1e-300)
            .expect("the window's design matrix has full rank");
        let h: Vec<f64> = (0..n).map(|i| pinv[(2, i)]).collect();
        Kernel::from_h(h, dt)
    }

    /// The kernel of a step in acceleration `onset` samples before the end of an `n`-sample
    /// window (a generalised likelihood-ratio test at that onset): y - p = c0 + c1 t + c r(t)
    /// with r(t) = max(0, t - t_onset)^2 / 2, c by least squares. Fitting only the step (not a
    /// constant acceleration over the window) leaves less noise and sees a fresh step sooner;
    /// a steady unexplained acceleration gives a constant output, which the baseline removes.
    pub fn step(n: usize, onset: usize, dt: f64) -> Kernel {
        let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let t_on = t[n - 1] - onset as f64 * dt;
        let r = nalgebra::DVector::from_fn(n, |i, _| 0.5 * (t[i] - t_on).max(0.0).powi(2));
        let a = DMatrix::from_fn(n, 2, |i, c| if c == 0 { 1.0 } else { t[i] });
        // r's part orthogonal to (1, t).
        let coef = a
            .clone()
            .svd(true, true)
            .solve(&r, 1e-300)
            .expect("the window's design matrix has full rank");
        let rt = &r - &a * coef;
        let h: Vec<f64> = (rt.clone() / rt.norm_squared()).iter().copied().collect();
        Kernel::from_h(h, dt)
    }

    fn from_h(h: Vec<f64>, dt: f64) -> Kernel {
        let n = h.len();
        let g: Vec<f64> = (0..n)
            .map(|m| {
                if m == 0 {
                    return 0.0;
                }
                (m..n)
                    .map(|i| h[i] * dt * dt * ((i - m) as f64 + 0.5))
                    .sum()
            })
            .collect();
        let noise_gain = h.iter().map(|v| v * v).sum::<f64>().sqrt();
        // A step c samples back: c2 = sum of g over the last c intervals.
        let step_gain = (0..n)
            .map(|c| g[n - c..].iter().sum::<f64>().abs())
            .fold(1.0f64, f64::max);
        Kernel {
            h,
            g,
            noise_gain,
            step_gain,
        }
    }

    pub fn len(&self) -> usize {
        self.h.len()
    }

    pub fn is_empty(&self) -> bool {
        self.h.is_empty()
    }
}

/// One joint's last N (position, acceleration) samples.
pub struct Window {
    y: Vec<f64>,
    a: Vec<f64>,
    head: usize,
    filled: usize,
}

impl Window {
    pub fn new(n: usize) -> Window {
        Window {
            y: vec![0.0; n],
            a: vec![0.0; n],
            head: 0,
            filled: 0,
        }
    }

    pub fn clear(&mut self) {
        self.filled = 0;
        self.head = 0;
    }

    /// Add a sample: the position and the nominal acceleration over the period before it.
    pub fn push(&mut self, y: f64, a: f64) {
        let n = self.y.len();
        self.y[self.head] = y;
        self.a[self.head] = a;
        self.head = (self.head + 1) % n;
        self.filled = (self.filled + 1).min(n);
    }

    /// c2 of kernel `k` over the window's last k.len() samples, once they are there.
    pub fn estimate(&self, k: &Kernel) -> Option<f64> {
        let (n, l) = (self.y.len(), k.len());
        if self.filled < l || l > n {
            return None;
        }
        // The oldest sample sits at head; the kernel's first is l samples before the newest.
        let first = (self.head + n - l) % n;
        let y0 = self.y[first];
        let part = |ys: &[f64], as_: &[f64], hs: &[f64], gs: &[f64]| -> f64 {
            // Positions relative to the oldest keep the sum well conditioned.
            ys.iter()
                .zip(as_)
                .zip(hs.iter().zip(gs))
                .map(|((y, a), (h, g))| h * (y - y0) - g * a)
                .sum::<f64>()
        };
        // The kernel's samples run from `first` to the end of the buffer, then wrap.
        let split = (n - first).min(l);
        let mut c2 = part(
            &self.y[first..first + split],
            &self.a[first..first + split],
            &k.h[..split],
            &k.g[..split],
        );
        if split < l {
            c2 += part(
                &self.y[..l - split],
                &self.a[..l - split],
                &k.h[split..],
                &k.g[split..],
            );
        }
        Some(c2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_the_unexplained_acceleration_and_the_kernel_sums_to_one() {
        let dt = 1e-3;
        let k = Kernel::new(25, dt);
        assert!((k.g.iter().sum::<f64>() - 1.0).abs() < 1e-9);
        let mut w = Window::new(25);
        // True acceleration a + u, the model knows a: c2 = u.
        let (mut q, mut v) = (0.3, -0.2);
        for i in 0..40 {
            let a = (i as f64 * 0.1).sin();
            let u = 2.5;
            q += dt * v + 0.5 * dt * dt * (a + u);
            v += dt * (a + u);
            w.push(q, a);
        }
        assert!((w.estimate(&k).unwrap() - 2.5).abs() < 1e-6);
        // A longer buffer serves the same kernel over its last samples.
        let mut long = Window::new(60);
        let (mut q, mut v) = (0.3, -0.2);
        for i in 0..90 {
            let a = (i as f64 * 0.1).sin();
            q += dt * v + 0.5 * dt * dt * (a + 1.5);
            v += dt * (a + 1.5);
            long.push(q, a);
        }
        assert!((long.estimate(&k).unwrap() - 1.5).abs() < 1e-6);
    }

    #[test]
    fn the_step_kernel_sees_a_step_at_its_onset_and_ignores_linear_motion() {
        let dt = 1e-3;
        let k = Kernel::step(60, 15, dt);
        let mut w = Window::new(60);
        // Known accelerations and any linear motion give nothing; a step of u at the kernel's
        // onset gives u.
        let (mut q, mut v) = (0.3, -0.2);
        for i in 0..120 {
            let a = (i as f64 * 0.05).cos();
            let u = if i >= 120 - 15 { 4.0 } else { 0.0 };
            q += dt * v + 0.5 * dt * dt * (a + u);
            v += dt * (a + u);
            w.push(q, a);
            if i == 100 {
                assert!(w.estimate(&k).unwrap().abs() < 1e-6);
            }
        }
        assert!(
            (w.estimate(&k).unwrap() - 4.0).abs() < 1e-6,
            "{}",
            w.estimate(&k).unwrap()
        );
        // Less noise than the whole-window fit of 25 samples.
        assert!(k.noise_gain < Kernel::new(25, dt).noise_gain);
    }
}
