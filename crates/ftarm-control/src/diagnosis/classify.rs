//! The type of an actuator fault, from the measured motion it leaves after it is detected.
//!
//! Three hypotheses, each with one unknown, for the fault torque d on joint i from an onset c:
//! additive (Eq. 21), d(t) = F; an additive fault that grows (an incipient fault, such as a
//! drift), d(t) = s (t - c); loss of effectiveness, d(t) = -rho tau_sent(t). The two additive
//! ones are one class, whose name the diagnosis gives. The test is a
//! generalised likelihood ratio on the measured positions themselves, whose noise is white
//! (a fit to overlapping windows' estimates would see the same noise many times over):
//!
//! - over the span, each joint's measured position less the model's (the nominal acceleration
//!   a_m over the period before sample m, integrated from rest: sum_m a_m dt^2 (s - m + 1/2))
//!   leaves z_k, which is a polynomial in time (the unknown initial position and speed, and a
//!   slowly varying unexplained acceleration such as a payload's weight) plus M^-1 e_i
//!   integrated twice against d;
//! - the joints are combined along M^-1 e_i (z = w . z_k with w = M^-1 e_i / |M^-1 e_i|^2, the
//!   least-squares projection for a torque on joint i), so z = polynomial + theta phi + noise
//!   with phi(s) = sum_{m >= c} u_m dt^2 (s - m + 1/2), u = 1, (m - c) dt or -tau_sent;
//! - theta by least squares after the polynomial is projected out; the hypothesis and onset with
//!   the smaller residual sum of squares win. Each value is the least-squares one within its
//!   bounds (rho in [0, 1]; an additive torque no larger than the actuator's effort limit).
//!
//! The two differ where the command moves after the onset: a loss of effectiveness follows
//! each tick's command, an additive fault does not. The longer the span after the onset, the
//! surer the call: on the fault-tolerance benchmark, 60 samples after the alarm name every
//! fault right over 200 seeds, 33 samples miss one additive fault in 120 (seed 12).
//!
//! An unknown payload leaves a share of every command unexplained (-(I - M M_t^-1) tau), which
//! looks like a loss of effectiveness that was there before the fault. Fitting each command's
//! share as nuisance columns over the span was tried and named more faults wrong on the
//! benchmark (7 in 60 runs against 3), so the polynomial is the only nuisance.

use nalgebra::{DMatrix, DVector};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Hypothesis {
    /// A constant torque F from the onset.
    Additive,
    /// A torque growing at s N m/s from the onset (its value: s).
    AdditiveRamp,
    Effectiveness,
}

impl Hypothesis {
    /// 0 for the additive class, 1 for a loss of effectiveness: the margin is between classes.
    fn class(self) -> usize {
        match self {
            Hypothesis::Additive | Hypothesis::AdditiveRamp => 0,
            Hypothesis::Effectiveness => 1,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    pub hypothesis: Hypothesis,
    /// F (N m), s (N m/s) or rho.
    pub value: f64,
    /// The onset (index into the series).
    pub onset: usize,
    /// The residual sum of squares relative to z's own (both after the nuisance columns).
    pub relative_rss: f64,
    /// How much worse the other class fits at its best onset (its value unconstrained):
    /// the F statistic (rss_other - rss) / (rss / (samples - columns)), one degree of freedom,
    /// both within their bounds.
    pub margin: f64,
    /// The value's standard error (the residual's variance over the regressor's energy).
    pub value_std: f64,
}

/// `u` integrated twice from rest at sample `from`: out[s] = sum_{from < m <= s} u_m dt^2
/// (s - m + 1/2), `u[m]` acting over the period before sample m; `u`'s length.
pub fn double_integral(u: &[f64], from: usize, dt: f64) -> Vec<f64> {
    let mut out = vec![0.0; u.len()];
    // out[s] = out[s - 1] + dt v[s - 1] + u_s dt^2 / 2 with v[s] = v[s - 1] + u_s dt.
    let (mut p, mut v) = (0.0, 0.0);
    for s in from + 1..u.len() {
        p += dt * v + 0.5 * dt * dt * u[s];
        v += dt * u[s];
        out[s] = p;
    }
    out
}

/// The positions' share along the fault's direction: z[s] = sum_k w_k (y_k[s] - y_k[from] -
/// the model's motion from rest at `from`), for samples `from..`; `measured[k]` and `nominal[k]`
/// (the model's acceleration over the period before each sample) per joint.
pub fn projected_motion(
    measured: &[&[f64]],
    nominal: &[&[f64]],
    w: &[f64],
    from: usize,
    dt: f64,
) -> Vec<f64> {
    let len = measured.first().map_or(0, |y| y.len());
    let mut z = vec![0.0; len];
    for ((y, a), wk) in measured.iter().zip(nominal).zip(w) {
        if *wk == 0.0 {
            continue;
        }
        let model = double_integral(a, from, dt);
        for s in from..len {
            z[s] += wk * (y[s] - y[from] - model[s]);
        }
    }
    z.drain(..from);
    z
}

/// The nuisance columns over `rows` samples: 1, t, t^2, t^3 (time scaled to the span), the
/// initial position and speed and a slowly varying unexplained acceleration.
pub fn nuisance(rows: usize) -> DMatrix<f64> {
    DMatrix::from_fn(rows, 4, |r, p| {
        (r as f64 / rows.max(1) as f64).powi(p as i32)
    })
}

/// An orthonormal basis of the span of `x`'s columns (scaled to unit norm first; directions with
/// singular values below 1e-9 of the largest left out).
fn basis(x: &DMatrix<f64>) -> DMatrix<f64> {
    if x.ncols() == 0 || x.nrows() == 0 {
        return DMatrix::zeros(x.nrows(), 0);
    }
    let mut xs = x.clone();
    for mut c in xs.column_iter_mut() {
        let norm = c.norm();
        if norm > 0.0 {
            c /= norm;
        }
    }
    let svd = xs.svd(true, false);
    let u = svd.u.expect("U was asked for");
    let smax = svd.singular_values.max();
    let keep: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| svd.singular_values[i] > 1e-9 * smax)
        .collect();
    u.select_columns(&keep)
}

/// `z` over the samples `from..` (see [`projected_motion`]), `tau` the joint's torque sent
/// (`tau[m]` over the period before sample m, every sample), `nuisance` one row per sample of z
/// (see [`nuisance`]); onsets tried: `onsets` (sample indices, after `from`), and for a
/// growing torque, whose start shows only as it grows, every sample from `from + 1` to the
/// end of `onsets`.
/// Each hypothesis is fitted within its bounds: rho in [0, 1], and an additive torque no
/// larger than `max_torque` (the actuator's effort limit; a growing one at the end of the
/// span; NaN or negative: no bound). Where the command is saturated or constant the two
/// classes fit alike, and a lock or a free joint would otherwise be named an additive fault
/// larger than the actuator can give; a free joint (rho = 1, on its bound) would be named an
/// additive fault whenever noise put its estimate above 1.
pub fn classify(
    z: &[f64],
    tau: &[f64],
    nuisance: &DMatrix<f64>,
    onsets: std::ops::Range<usize>,
    from: usize,
    dt: f64,
    max_torque: f64,
) -> Option<Fit> {
    let rows = z.len();
    if rows == 0 || nuisance.nrows() != rows || tau.len() != from + rows || onsets.start <= from {
        return None;
    }
    let max_torque = if max_torque >= 0.0 {
        max_torque
    } else {
        f64::INFINITY
    };
    let q = basis(nuisance);
    let mut zr = DVector::from_column_slice(z);
    let c = q.tr_mul(&zr);
    zr -= &q * c;
    let total = zr.norm_squared();
    let neg_tau: Vec<f64> = tau.iter().map(|t| -t).collect();
    let ones = vec![1.0; tau.len()];
    let mut ramp = vec![0.0; tau.len()];
    let mut best: Option<Fit> = None;
    // Each class' least residual over the onsets, whatever its value.
    let mut least = [f64::INFINITY; 2];
    for onset in from + 1..onsets.end {
        let step_onset = onsets.contains(&onset);
        for (m, r) in ramp.iter_mut().enumerate() {
            *r = m.saturating_sub(onset - 1) as f64 * dt;
        }
        for hypothesis in [
            Hypothesis::Additive,
            Hypothesis::AdditiveRamp,
            Hypothesis::Effectiveness,
        ] {
            if hypothesis != Hypothesis::AdditiveRamp && !step_onset {
                continue;
            }
            let u = match hypothesis {
                Hypothesis::Additive => &ones,
                Hypothesis::AdditiveRamp => &ramp,
                Hypothesis::Effectiveness => &neg_tau,
            };
            // The fault acts from the period ending at sample `onset`: rest at onset - 1.
            let phi = double_integral(u, onset - 1, dt);
            let mut p = DVector::from_column_slice(&phi[from..]);
            let c = q.tr_mul(&p);
            p -= &q * c;
            let (pp, pr) = (p.norm_squared(), p.dot(&zr));
            if pp <= 0.0 {
                continue;
            }
            // The least-squares value within the hypothesis' bounds: with one unknown, the
            // bound itself where the free estimate lies beyond it (a free joint's rho = 1 sits
            // on its bound, and noise puts half its estimates above it).
            let value = match hypothesis {
                Hypothesis::Additive => (pr / pp).clamp(-max_torque, max_torque),
                Hypothesis::AdditiveRamp => {
                    let limit = max_torque / ((from + rows - onset) as f64 * dt).max(dt);
                    (pr / pp).clamp(-limit, limit)
                }
                Hypothesis::Effectiveness => (pr / pp).clamp(0.0, 1.0),
            };
            let rss = (total - 2.0 * value * pr + value * value * pp).max(0.0);
            // The regressor's energy, for the value's standard error once the best is known.
            let energy = pp;
            let h = hypothesis.class();
            least[h] = least[h].min(rss);
            let fit = Fit {
                hypothesis,
                value,
                onset,
                relative_rss: rss / total.max(f64::MIN_POSITIVE),
                margin: 0.0,
                value_std: energy,
            };
            if best.is_none_or(|b| fit.relative_rss < b.relative_rss) {
                best = Some(fit);
            }
        }
    }
    let dof = rows.saturating_sub(q.ncols() + 2).max(1) as f64;
    best.map(|mut b| {
        let rss = b.relative_rss * total;
        let other = least[1 - b.hypothesis.class()];
        b.margin = (other - rss) / (rss / dof).max(f64::MIN_POSITIVE);
        // value_std held the regressor's energy until now.
        b.value_std = (rss / dof / b.value_std).sqrt();
        b
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1e-3;

    /// A deterministic pseudo-random sequence, uniform in [mean - amplitude / 2, mean +
    /// amplitude / 2].
    fn chatter(len: usize, mean: f64, amplitude: f64, seed: u64) -> Vec<f64> {
        let mut x = seed;
        (0..len)
            .map(|_| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                mean + amplitude * ((x >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
            })
            .collect()
    }

    /// z of a joint (unit inverse inertia) moving at 0.2 rad/s from `from`, with an unexplained
    /// torque `d` (`d[m]` over the period before sample m) and measurement noise `noise`.
    fn motion(d: &[f64], from: usize, noise: &[f64]) -> Vec<f64> {
        let push = double_integral(d, from, DT);
        (from..d.len())
            .map(|s| 0.2 * (s - from) as f64 * DT + push[s] + noise[s] - noise[from])
            .collect()
    }

    /// The fault torque of hypothesis `h` of size `v` from `onset`, with a payload's weight.
    fn fault(h: Hypothesis, v: f64, onset: usize, tau: &[f64]) -> Vec<f64> {
        (0..tau.len())
            .map(|m| {
                3.0 + match (h, m >= onset) {
                    (_, false) => 0.0,
                    (Hypothesis::Additive, true) => v,
                    (Hypothesis::AdditiveRamp, true) => v * (m + 1 - onset) as f64 * DT,
                    (Hypothesis::Effectiveness, true) => -v * tau[m],
                }
            })
            .collect()
    }

    #[test]
    fn an_additive_torque_beyond_the_actuators_limit_is_not_the_answer() {
        let (len, onset, from) = (220, 160, 60);
        let tau = chatter(len, -55.0, 70.0, 3);
        let x = nuisance(len - from);
        let z = motion(
            &fault(Hypothesis::Additive, -160.0, onset, &tau),
            from,
            &[0.0; 220],
        );
        let unbounded =
            classify(&z, &tau, &x, onset - 20..onset + 5, from, DT, f64::INFINITY).unwrap();
        assert_eq!(unbounded.hypothesis, Hypothesis::Additive, "{unbounded:?}");
        assert!((unbounded.value + 160.0).abs() < 1e-6, "{unbounded:?}");
        // With the actuator's limit at 150 N m, no additive fit beyond it is given.
        let bounded = classify(&z, &tau, &x, onset - 20..onset + 5, from, DT, 150.0).unwrap();
        let size = match bounded.hypothesis {
            Hypothesis::Additive => bounded.value.abs(),
            Hypothesis::AdditiveRamp => (bounded.value * (len - bounded.onset) as f64 * DT).abs(),
            Hypothesis::Effectiveness => 0.0,
        };
        assert!(size <= 150.0, "{bounded:?}");
        assert!(bounded.relative_rss > unbounded.relative_rss, "{bounded:?}");
        // Within the limit, an additive fault is still named one, at its size.
        let z = motion(
            &fault(Hypothesis::Additive, -60.0, onset, &tau),
            from,
            &[0.0; 220],
        );
        let fit = classify(&z, &tau, &x, onset - 20..onset + 5, from, DT, 150.0).unwrap();
        assert_eq!(fit.hypothesis, Hypothesis::Additive, "{fit:?}");
        assert!((fit.value + 60.0).abs() < 1e-6, "{fit:?}");
    }

    #[test]
    fn the_values_standard_error_is_its_spread_over_noise_draws() {
        // rho = 0.5, inside its bounds; the noise large enough that the estimate spreads.
        let (len, onset, from) = (220, 160, 60);
        let tau = chatter(len, -55.0, 70.0, 5);
        let x = nuisance(len - from);
        let (mut values, mut stds) = (Vec::new(), Vec::new());
        for seed in 0..200 {
            let noise = chatter(len, 0.0, 3e-4 * 12f64.sqrt(), 500 + seed);
            let z = motion(
                &fault(Hypothesis::Effectiveness, 0.5, onset, &tau),
                from,
                &noise,
            );
            let fit = classify(&z, &tau, &x, onset..onset + 1, from, DT, f64::INFINITY).unwrap();
            if fit.hypothesis == Hypothesis::Effectiveness {
                values.push(fit.value);
                stds.push(fit.value_std);
            }
        }
        assert!(
            values.len() > 190,
            "{} of 200 named a loss of effectiveness",
            values.len()
        );
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let spread = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let said = stds.iter().sum::<f64>() / n;
        assert!(
            (0.75..1.33).contains(&(said / spread)),
            "standard error {said}, spread {spread}"
        );
    }

    #[test]
    fn a_free_joint_is_a_whole_loss_of_effectiveness_even_where_noise_puts_rho_above_one() {
        // A joint that applies none of its command: rho = 1 on the bound, so about half the
        // noise draws put the unconstrained estimate above it; the fit within [0, 1] is still
        // the best one there is.
        let (len, onset, from) = (220, 160, 60);
        let tau = chatter(len, -55.0, 70.0, 4);
        let x = nuisance(len - from);
        let mut above = 0;
        for seed in 0..20 {
            let noise = chatter(len, 0.0, 3e-4 * 12f64.sqrt(), 200 + seed);
            let z = motion(
                &fault(Hypothesis::Effectiveness, 1.0, onset, &tau),
                from,
                &noise,
            );
            let fit =
                classify(&z, &tau, &x, onset - 20..onset + 5, from, DT, f64::INFINITY).unwrap();
            assert_eq!(
                fit.hypothesis,
                Hypothesis::Effectiveness,
                "seed {seed}: {fit:?}"
            );
            assert!((0.9..=1.0).contains(&fit.value), "seed {seed}: {fit:?}");
            above += usize::from(fit.value == 1.0);
        }
        // The bound was reached: the case the test is about occurred.
        assert!(above >= 3, "{above} of 20 at rho = 1");
    }

    #[test]
    fn the_double_integral_is_the_motion_from_rest() {
        // A constant u: u t^2 / 2 exactly at the samples.
        let p = double_integral(&[2.0; 11], 0, 0.1);
        assert!((p[10] - 0.5 * 2.0 * 1.0).abs() < 1e-12, "{}", p[10]);
        assert_eq!(p[0], 0.0);
    }

    #[test]
    fn tells_additive_from_loss_of_effectiveness_and_finds_the_onset() {
        let (len, onset, from) = (220, 160, 60);
        // A chattering command that a compensating controller shifts by 20 N m at the onset.
        let tau: Vec<f64> = chatter(len, -55.0, 70.0, 1)
            .iter()
            .enumerate()
            .map(|(s, t)| t - if s >= onset { 20.0 } else { 0.0 })
            .collect();
        let x = nuisance(len - from);
        for (h, v) in [
            (Hypothesis::Additive, 20.0),
            (Hypothesis::Effectiveness, 0.4),
        ] {
            let z = motion(&fault(h, v, onset, &tau), from, &[0.0; 220]);
            let fit =
                classify(&z, &tau, &x, onset - 20..onset + 5, from, DT, f64::INFINITY).unwrap();
            assert_eq!(fit.hypothesis, h, "{fit:?}");
            assert_eq!(fit.onset, onset, "{fit:?}");
            assert!((fit.value - v).abs() < 1e-6 * v, "{fit:?}");
        }
    }

    #[test]
    fn a_growing_torque_is_told_from_a_loss_of_effectiveness_from_wherever_it_began() {
        // A controller that pushes back: the command follows the fault, so a loss of
        // effectiveness could pass for it but for the command's chatter.
        let (len, from) = (220, 60);
        let x = nuisance(len - from);
        let noise = chatter(len, 0.0, 1e-4 * 12f64.sqrt(), 11);
        // The ramp begins before the step onsets tried (the last 25 samples).
        for (onset, rate) in [(165, 300.0), (180, -400.0)] {
            let tau: Vec<f64> = chatter(len, -30.0, 40.0, 5)
                .iter()
                .enumerate()
                .map(|(m, t)| t - rate * m.saturating_sub(onset - 1) as f64 * DT)
                .collect();
            let z = motion(
                &fault(Hypothesis::AdditiveRamp, rate, onset, &tau),
                from,
                &noise,
            );
            let fit = classify(&z, &tau, &x, 195..221, from, DT, f64::INFINITY).unwrap();
            assert_eq!(fit.hypothesis, Hypothesis::AdditiveRamp, "{fit:?}");
            assert!((fit.onset as i64 - onset as i64).abs() <= 3, "{fit:?}");
            assert!((fit.value - rate).abs() < 0.1 * rate.abs(), "{fit:?}");
            assert!(fit.margin > 25.0, "{fit:?}");
        }
    }

    #[test]
    fn with_encoder_noise_the_call_is_still_right() {
        // 1e-4 rad of noise on the positions; the command's chatter tells the two apart.
        let (len, onset, from) = (220, 160, 60);
        let tau = chatter(len, -55.0, 70.0, 2);
        let x = nuisance(len - from);
        for seed in 0..10 {
            // Uniform noise of deviation 1e-4.
            let noise = chatter(len, 0.0, 1e-4 * 12f64.sqrt(), 100 + seed);
            for (h, v) in [
                (Hypothesis::Additive, 20.0),
                (Hypothesis::Effectiveness, 0.4),
            ] {
                let z = motion(&fault(h, v, onset, &tau), from, &noise);
                let fit =
                    classify(&z, &tau, &x, onset - 20..onset + 5, from, DT, f64::INFINITY).unwrap();
                assert_eq!(fit.hypothesis, h, "seed {seed}: {fit:?}");
                assert!((fit.value - v).abs() < 0.1 * v, "seed {seed}: {fit:?}");
            }
        }
    }

    #[test]
    fn the_margin_is_large_where_the_command_tells_them_apart_and_small_where_it_cannot() {
        let (len, onset, from) = (220, 160, 60);
        let x = nuisance(len - from);
        let noise = chatter(len, 0.0, 1e-4 * 12f64.sqrt(), 7);
        // A chattering command: each hypothesis wins by far more than five sigma.
        let tau = chatter(len, -55.0, 70.0, 3);
        for (h, v) in [
            (Hypothesis::Additive, 20.0),
            (Hypothesis::Effectiveness, 0.4),
        ] {
            let z = motion(&fault(h, v, onset, &tau), from, &noise);
            let fit =
                classify(&z, &tau, &x, onset - 20..onset + 5, from, DT, f64::INFINITY).unwrap();
            assert_eq!(fit.hypothesis, h);
            assert!(fit.margin > 25.0, "{fit:?}");
        }
        // A constant command: -rho tau is a constant torque too, so neither can win.
        let flat = vec![-50.0; len];
        let z = motion(
            &fault(Hypothesis::Additive, 20.0, onset, &flat),
            from,
            &noise,
        );
        let fit = classify(
            &z,
            &flat,
            &x,
            onset - 20..onset + 5,
            from,
            DT,
            f64::INFINITY,
        )
        .unwrap();
        assert!(fit.margin.abs() < 1.0, "{fit:?}");
    }
}
