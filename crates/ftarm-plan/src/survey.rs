//! Dose maps from survey readings: dose rates measured at points of the cell, interpolated into
//! a field that the planner's cost and the dose metrics use like the sources' field.
//!
//! The interpolation works on the logarithm of the rate, as rates span orders of magnitude
//! (a rate is then always positive, and halfway between 1 and 100 uSv/h reads 10, not 50):
//! - inverse-distance weighting (Shepard): ln r(x) = sum_i w_i ln r_i / sum_i w_i with
//!   w_i = |x - x_i|^-p (p = `power`, 2 by default), exact at the readings;
//! - radial basis functions: ln r(x) = sum_i a_i |x - x_i| + c0 + c . x, the polyharmonic
//!   (biharmonic in 3-D) spline with a linear term, through every reading, the weights solved
//!   once (Energies 2022 and Nucl. Eng. Des. 2024 build dose maps from readings this way).
//!
//! Either is clamped to the range of the readings: away from them neither extrapolates to a
//! rate no reading has shown. Measured rates already include whatever shielding there is, so
//! the obstacles' attenuation does not apply to the map.

use crate::error::{Result, input};
use nalgebra::{DMatrix, DVector, Vector3};

/// The most readings an RBF map may hold (its weights come from a dense (N + 4)^2 solve).
pub const MAX_RBF_READINGS: usize = 4000;

/// How readings are interpolated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Interpolation {
    /// Inverse-distance weighting with this power (> 0).
    InverseDistance {
        /// The power p of the weights |x - x_i|^-p.
        power: f64,
    },
    /// The polyharmonic radial-basis spline |r| with a linear term.
    RadialBasis,
}

impl Interpolation {
    /// The method's name in a scene file: `"idw"` or `"rbf"`.
    pub fn name(&self) -> &'static str {
        match self {
            Interpolation::InverseDistance { .. } => "idw",
            Interpolation::RadialBasis => "rbf",
        }
    }
}

/// A dose-rate map from readings.
#[derive(Clone, Debug, PartialEq)]
pub struct Survey {
    /// Where the readings were taken (m, base frame).
    pub points: Vec<Vector3<f64>>,
    /// The dose rates read there (Sv/h, > 0).
    pub rates: Vec<f64>,
    /// The interpolation.
    pub method: Interpolation,
    log_rates: Vec<f64>,
    /// RBF: the weights a_i, then c0 and c (empty for IDW).
    weights: Vec<f64>,
    log_range: (f64, f64),
}

impl Survey {
    /// A map through `rates` (Sv/h, each > 0 and finite) read at `points`; errors name
    /// `readings[i].position`, `readings[i].dose_rate` or `method`.
    pub fn new(
        points: Vec<Vector3<f64>>,
        rates: Vec<f64>,
        method: Interpolation,
    ) -> Result<Survey> {
        if points.len() != rates.len() {
            return Err(input(
                "readings",
                format!("{} positions but {} dose rates", points.len(), rates.len()),
            ));
        }
        if points.is_empty() {
            return Err(input("readings", "a survey needs at least one reading"));
        }
        for (i, (p, r)) in points.iter().zip(&rates).enumerate() {
            if !p.iter().all(|x| x.is_finite()) {
                return Err(input(
                    &format!("readings[{i}].position"),
                    format!("must be finite, got {:?}", p.as_slice()),
                ));
            }
            if !(r.is_finite() && *r > 0.0 && *r <= crate::dose::MAX_DOSE_RATE) {
                return Err(input(
                    &format!("readings[{i}].dose_rate"),
                    format!(
                        "must be above 0 and at most {:e} Sv/h (the map is interpolated in log \
                         space), got {r}",
                        crate::dose::MAX_DOSE_RATE
                    ),
                ));
            }
        }
        for i in 0..points.len() {
            for j in 0..i {
                if (points[i] - points[j]).norm() < 1e-9 {
                    return Err(input(
                        &format!("readings[{i}].position"),
                        format!("is the position of readings[{j}]: give each point once"),
                    ));
                }
            }
        }
        let log_rates: Vec<f64> = rates.iter().map(|r| r.ln()).collect();
        let log_range = log_rates
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        let weights = match method {
            Interpolation::InverseDistance { power } => {
                if !(power.is_finite() && power > 0.0) {
                    return Err(input("power", format!("must be above 0, got {power}")));
                }
                Vec::new()
            }
            Interpolation::RadialBasis => rbf_weights(&points, &log_rates)?,
        };
        Ok(Survey {
            points,
            rates,
            method,
            log_rates,
            weights,
            log_range,
        })
    }

    /// The interpolated dose rate at x (Sv/h).
    pub fn rate(&self, x: &Vector3<f64>) -> f64 {
        let v = match self.method {
            Interpolation::InverseDistance { power } => {
                let (mut num, mut den) = (0.0, 0.0);
                for (p, v) in self.points.iter().zip(&self.log_rates) {
                    let d = (x - p).norm();
                    if d < 1e-12 {
                        return v.exp();
                    }
                    let w = d.powf(-power);
                    num += w * v;
                    den += w;
                }
                num / den
            }
            Interpolation::RadialBasis => {
                let n = self.points.len();
                let a = &self.weights;
                let mut v = a[n] + a[n + 1] * x.x + a[n + 2] * x.y + a[n + 3] * x.z;
                for (p, w) in self.points.iter().zip(a) {
                    v += w * (x - p).norm();
                }
                v
            }
        };
        v.clamp(self.log_range.0, self.log_range.1).exp()
    }
}

/// The spline's weights: [Phi P; P^T 0] [a; c] = [f; 0] with Phi_ij = |x_i - x_j| and the rows
/// of P = [1, x, y, z]. With fewer than four readings, or readings in a plane, the linear term
/// is not determined; it is then left out (constant term only).
fn rbf_weights(points: &[Vector3<f64>], values: &[f64]) -> Result<Vec<f64>> {
    let n = points.len();
    if n > MAX_RBF_READINGS {
        return Err(input(
            "method",
            format!(
                "rbf takes at most {MAX_RBF_READINGS} readings, got {n}: use idw for larger surveys"
            ),
        ));
    }
    for terms in [4usize, 1] {
        let size = n + terms;
        let mut m = DMatrix::<f64>::zeros(size, size);
        let mut f = DVector::<f64>::zeros(size);
        for i in 0..n {
            for j in 0..n {
                m[(i, j)] = (points[i] - points[j]).norm();
            }
            let row = [1.0, points[i].x, points[i].y, points[i].z];
            for k in 0..terms {
                m[(i, n + k)] = row[k];
                m[(n + k, i)] = row[k];
            }
            f[i] = values[i];
        }
        if let Some(sol) = m.lu().solve(&f) {
            if sol.iter().all(|x| x.is_finite()) {
                let mut w: Vec<f64> = sol.iter().copied().collect();
                w.resize(n + 4, 0.0);
                // A nearly singular system (the readings in a plane) solves to huge weights
                // that cancel: check it reproduces the readings before trusting it.
                let ok = (0..n).all(|i| {
                    let x = &points[i];
                    let mut v = w[n] + w[n + 1] * x.x + w[n + 2] * x.y + w[n + 3] * x.z;
                    for (p, a) in points.iter().zip(&w) {
                        v += a * (x - p).norm();
                    }
                    (v - values[i]).abs() < 1e-6 * (1.0 + values[i].abs())
                });
                if ok {
                    return Ok(w);
                }
            }
        }
    }
    Err(input(
        "method",
        "the rbf system of these readings is singular: use idw",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Vec<Vector3<f64>> {
        let mut p = Vec::new();
        for i in 0..4 {
            for j in 0..4 {
                for k in 0..3 {
                    p.push(Vector3::new(i as f64 * 0.3, j as f64 * 0.3, k as f64 * 0.3));
                }
            }
        }
        p
    }

    #[test]
    fn both_methods_pass_through_the_readings_and_stay_within_their_range() {
        let points = grid();
        let rates: Vec<f64> = points.iter().map(|p| 1e-3 * (1.0 + 10.0 * p.x)).collect();
        for method in [
            Interpolation::InverseDistance { power: 2.0 },
            Interpolation::RadialBasis,
        ] {
            let s = Survey::new(points.clone(), rates.clone(), method).unwrap();
            for (p, r) in points.iter().zip(&rates) {
                assert!((s.rate(p) / r - 1.0).abs() < 1e-6, "{method:?}");
            }
            let far = s.rate(&Vector3::new(50.0, 0.0, 0.0));
            assert!((1e-3 - 1e-12..=1e-2 + 1e-12).contains(&far), "{far}");
        }
    }

    #[test]
    fn a_log_linear_field_is_reproduced_between_readings_by_the_spline() {
        // ln r linear in x: the spline's linear term is exact, inverse distance is not.
        let points = grid();
        let truth = |p: &Vector3<f64>| (-4.0 + 3.0 * p.x - p.z).exp();
        let rates: Vec<f64> = points.iter().map(truth).collect();
        let s = Survey::new(points, rates, Interpolation::RadialBasis).unwrap();
        let x = Vector3::new(0.45, 0.2, 0.35);
        assert!((s.rate(&x) / truth(&x) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn bad_readings_are_errors_naming_them() {
        let p = vec![Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0)];
        let idw = Interpolation::InverseDistance { power: 2.0 };
        let cases = [
            (
                Survey::new(p.clone(), vec![1.0, 0.0], idw),
                "readings[1].dose_rate",
            ),
            (Survey::new(p.clone(), vec![1.0], idw), "readings"),
            (
                Survey::new(
                    vec![Vector3::zeros(), Vector3::zeros()],
                    vec![1.0, 2.0],
                    idw,
                ),
                "readings[1].position",
            ),
            (
                Survey::new(
                    p.clone(),
                    vec![1.0, 2.0],
                    Interpolation::InverseDistance { power: 0.0 },
                ),
                "power",
            ),
        ];
        for (r, field) in cases {
            let e = r.unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
        // Two readings (no linear term can be fitted): the spline falls back to a constant.
        let s = Survey::new(p, vec![1.0, 4.0], Interpolation::RadialBasis).unwrap();
        assert!((s.rate(&Vector3::new(0.5, 0.0, 0.0)) - 2.0).abs() < 1e-9);
    }
}
