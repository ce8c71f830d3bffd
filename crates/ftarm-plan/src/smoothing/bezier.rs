//! Bezier curves of any degree in any dimension (Eqs. 2-3) and their curvature (Eq. 4,
//! generalised from the plane to n dimensions).

/// The Bernstein polynomial C_{i,n}(t) = n! / (i! (n - i)!) t^i (1 - t)^(n - i) (Eq. 3).
pub fn bernstein(i: usize, n: usize, t: f64) -> f64 {
    if i > n {
        return 0.0;
    }
    let mut binom = 1.0;
    for k in 0..i.min(n - i) {
        binom = binom * (n - k) as f64 / (k + 1) as f64;
    }
    binom * t.powi(i as i32) * (1.0 - t).powi((n - i) as i32)
}

/// O(t) = sum_i o_i C_{i,n}(t), t in [0, 1] (Eq. 2), with control points o_i.
#[derive(Clone, Debug, PartialEq)]
pub struct Bezier {
    pub control: Vec<Vec<f64>>,
}

impl Bezier {
    pub fn new(control: Vec<Vec<f64>>) -> Bezier {
        assert!(!control.is_empty(), "a Bezier curve needs a control point");
        Bezier { control }
    }

    pub fn degree(&self) -> usize {
        self.control.len() - 1
    }

    pub fn dim(&self) -> usize {
        self.control[0].len()
    }

    /// O(t).
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        let n = self.degree();
        out.iter_mut().for_each(|x| *x = 0.0);
        for (i, p) in self.control.iter().enumerate() {
            let c = bernstein(i, n, t);
            for (o, x) in out.iter_mut().zip(p) {
                *o += c * x;
            }
        }
    }

    /// The hodograph: O'(t) is a Bezier curve of degree n - 1 with points n (o_{i+1} - o_i).
    pub fn derivative(&self) -> Bezier {
        let n = self.degree();
        if n == 0 {
            return Bezier::new(vec![vec![0.0; self.dim()]]);
        }
        Bezier::new(
            self.control
                .windows(2)
                .map(|w| {
                    w[1].iter()
                        .zip(&w[0])
                        .map(|(b, a)| n as f64 * (b - a))
                        .collect()
                })
                .collect(),
        )
    }
}

/// Curvature of a curve with velocity v = O' and acceleration a = O'' (Eq. 4 in n dimensions):
/// |v x a| / |v|^3 with |v x a|^2 = |v|^2 |a|^2 - (v . a)^2. In the plane this is Eq. 4's
/// |x' y'' - y' x''| / (x'^2 + y'^2)^1.5.
pub fn curvature(v: &[f64], a: &[f64]) -> f64 {
    let vv: f64 = v.iter().map(|x| x * x).sum();
    let aa: f64 = a.iter().map(|x| x * x).sum();
    let va: f64 = v.iter().zip(a).map(|(x, y)| x * y).sum();
    if vv <= 0.0 {
        return 0.0;
    }
    (vv * aa - va * va).max(0.0).sqrt() / vv.powf(1.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bernstein_polynomials_sum_to_one() {
        for n in 0..8 {
            for k in 0..=10 {
                let t = k as f64 / 10.0;
                let s: f64 = (0..=n).map(|i| bernstein(i, n, t)).sum();
                assert!((s - 1.0).abs() < 1e-12);
            }
        }
        assert!((bernstein(2, 4, 0.5) - 6.0 / 16.0).abs() < 1e-15);
    }

    #[test]
    fn endpoints_derivative_and_curvature() {
        let b = Bezier::new(vec![
            vec![0.0, 0.0],
            vec![1.0, 2.0],
            vec![3.0, 0.0],
            vec![4.0, 1.0],
        ]);
        let mut p = [0.0; 2];
        b.eval(0.0, &mut p);
        assert_eq!(p, [0.0, 0.0]);
        b.eval(1.0, &mut p);
        assert_eq!(p, [4.0, 1.0]);
        // The hodograph against finite differences.
        let d = b.derivative();
        let (mut a, mut c, mut v) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        let (t, h) = (0.37, 1e-6);
        b.eval(t - h, &mut a);
        b.eval(t + h, &mut c);
        d.eval(t, &mut v);
        for k in 0..2 {
            assert!(((c[k] - a[k]) / (2.0 * h) - v[k]).abs() < 1e-6);
        }
        // The quadratic Bezier with control points (-1,1), (0,-1), (1,1) is the parabola
        // y = x^2 (x = 2t - 1): curvature 2 at its vertex; a line has none.
        let para = Bezier::new(vec![vec![-1.0, 1.0], vec![0.0, -1.0], vec![1.0, 1.0]]);
        let (d1, d2) = (para.derivative(), para.derivative().derivative());
        let (mut v, mut acc) = ([0.0; 2], [0.0; 2]);
        d1.eval(0.5, &mut v);
        d2.eval(0.5, &mut acc);
        assert!((curvature(&v, &acc) - 2.0).abs() < 1e-12);
        assert_eq!(curvature(&[1.0, 1.0, 0.0], &[2.0, 2.0, 0.0]), 0.0);
        // A circle of radius 2 (in 3-D): curvature 1/2.
        let (r, w) = (2.0f64, 0.7f64);
        let v = [-r * w.sin(), r * w.cos(), 0.0];
        let acc = [-r * w.cos(), -r * w.sin(), 0.0];
        assert!((curvature(&v, &acc) - 0.5).abs() < 1e-12);
    }
}
