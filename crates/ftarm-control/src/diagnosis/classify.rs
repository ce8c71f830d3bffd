//! The type of an actuator fault, from the residual torque it leaves after it is detected.
//!
//! Two hypotheses, each with one unknown, for the fault torque on the joint from an onset c:
//! additive (Eq. 21), d(t) = F; loss of effectiveness, d(t) = -rho tau_sent(t). The residual
//! (the window estimate of the unexplained torque less its pre-fault baseline) is the window
//! kernel applied to d (see `window`), so each hypothesis gives a regressor phi(s) =
//! sum_m g_m u(s - N + 1 + m) with u = 1 or -tau_sent after c, and its parameter by least
//! squares. Onsets are scanned over the candidates; the hypothesis and onset with the smaller
//! residual sum of squares win (rho outside [0, 1] being no loss of effectiveness). They differ once the command moves, which a compensating
//! controller makes it do as soon as it reacts.

use super::window::Kernel;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Hypothesis {
    Additive,
    Effectiveness,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    pub hypothesis: Hypothesis,
    /// F (N m) or rho.
    pub value: f64,
    /// The onset (index into the histories).
    pub onset: usize,
    /// The residual sum of squares relative to the residual's own sum of squares.
    pub relative_rss: f64,
}

/// `residual[s]` and `tau[s]` (the torque sent over the period before sample s) for the same
/// samples, oldest first; onsets tried: `onsets`; fitted over samples `from..residual.len()`.
pub fn classify(
    residual: &[f64],
    tau: &[f64],
    kernel: &Kernel,
    onsets: std::ops::Range<usize>,
    from: usize,
) -> Option<Fit> {
    let n = kernel.len();
    let from = from.max(n - 1);
    if from >= residual.len() || tau.len() != residual.len() {
        return None;
    }
    let total: f64 = residual[from..].iter().map(|r| r * r).sum();
    let mut best: Option<Fit> = None;
    for c in onsets {
        for hypothesis in [Hypothesis::Additive, Hypothesis::Effectiveness] {
            let (mut pp, mut pr) = (0.0, 0.0);
            for (s, r) in residual.iter().enumerate().skip(from) {
                let mut phi = 0.0;
                for m in 1..n {
                    let e = s + 1 + m - n;
                    if e >= c {
                        phi += kernel.g[m]
                            * match hypothesis {
                                Hypothesis::Additive => 1.0,
                                Hypothesis::Effectiveness => -tau[e],
                            };
                    }
                }
                pp += phi * phi;
                pr += phi * r;
            }
            if pp <= 0.0 {
                continue;
            }
            let value = pr / pp;
            // A loss of effectiveness loses between none and all of the command.
            if hypothesis == Hypothesis::Effectiveness && !(0.0..=1.0).contains(&value) {
                continue;
            }
            let rss = (total - value * pr).max(0.0);
            let fit = Fit {
                hypothesis,
                value,
                onset: c,
                relative_rss: rss / total.max(f64::MIN_POSITIVE),
            };
            if best.is_none_or(|b| fit.relative_rss < b.relative_rss) {
                best = Some(fit);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The residual a fault of each kind leaves, with a command that moves after the onset.
    fn residual_of(h: Hypothesis, value: f64, onset: usize, tau: &[f64], k: &Kernel) -> Vec<f64> {
        let n = k.len();
        (0..tau.len())
            .map(|s| {
                (1..n)
                    .filter(|m| s + 1 + m >= n && s + 1 + m - n >= onset)
                    .map(|m| {
                        let e = s + 1 + m - n;
                        k.g[m]
                            * match h {
                                Hypothesis::Additive => value,
                                Hypothesis::Effectiveness => -value * tau[e],
                            }
                    })
                    .sum()
            })
            .collect()
    }

    #[test]
    fn tells_additive_from_loss_of_effectiveness() {
        let k = Kernel::new(25, 1e-3);
        // The command ramps by 20 N m after the onset at 40, as a compensation makes it.
        let tau: Vec<f64> = (0..80)
            .map(|s| -50.0 - 20.0 * ((s as f64 - 40.0) / 15.0).clamp(0.0, 1.0))
            .collect();
        for (h, v) in [
            (Hypothesis::Additive, 20.0),
            (Hypothesis::Effectiveness, 0.4),
        ] {
            let r = residual_of(h, v, 40, &tau, &k);
            let fit = classify(&r, &tau, &k, 30..50, 30).unwrap();
            assert_eq!(fit.hypothesis, h);
            assert!((fit.value - v).abs() < 1e-6 * v.abs().max(1.0), "{fit:?}");
            assert_eq!(fit.onset, 40);
        }
    }
}
