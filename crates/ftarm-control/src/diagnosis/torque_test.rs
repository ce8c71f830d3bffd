//! Each joint's test for a torque on its own row, from the unexplained accelerations of every
//! joint: a generalised likelihood-ratio test with nuisance torques.
//!
//! The window estimates c2 carry the encoder noise independently on each joint. A torque F on
//! joint i accelerates every joint by a_i F, a_i = M^-1 e_i, so the least-squares estimate of
//! F is (u^T c2) / |u|^2 with noise sigma / |u|, u being a_i less its part in the span of the
//! nuisance directions: the accelerations of the joints already known (or alarmed) to be faulty,
//! whose torque is unknown (a_k), and of joints whose sensor is faulty, whose acceleration
//! is unknown (e_k). With every other joint a nuisance the estimate is row i of M c2 (the
//! residual that decouples the joints exactly), whose noise is sigma |M e_i|; with none it is
//! the projection along a_i, whose noise is sigma / |M^-1 e_i|, never more (Cauchy-Schwarz:
//! 1 = e_i^T M M^-1 e_i <= |M e_i| |M^-1 e_i|) and on the UR5 typically 1.6-3.5 times less.
//!
//! In torque terms the estimate is w . d with d = M c2 (less its baseline) and w = M^-1 u /
//! |u|^2, w_i = 1: a torque error of at most D_k on each row k moves it by at most
//! sum_k |w_k| D_k.

/// What a direction of the nuisance span is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Nuisance {
    /// Not a nuisance: the joint's actuator and sensor are as modelled.
    None,
    /// An unknown torque on the joint (its actuator is faulty, or alarmed).
    Torque,
    /// An unknown acceleration of the joint (its sensor is faulty).
    Acceleration,
}

/// Scratch for the tests of one arm (no allocation per tick).
pub struct TorqueTest {
    n: usize,
    /// M^-1, row-major.
    minv: Vec<f64>,
    /// An orthonormal basis of the nuisance span, one direction per row.
    basis: Vec<f64>,
    rank: usize,
    u: Vec<f64>,
}

/// One joint's test: its estimate is `accelerations` . c2 = `torques` . d, with noise
/// `noise_gain` times the accelerations' (independent on each joint).
pub struct Test<'a> {
    /// u / |u|^2: an acceleration error e moves the estimate by this . e.
    pub accelerations: &'a [f64],
    /// M^-1 u / |u|^2: a torque error d moves it by this . d (1 on the joint's own row).
    pub torques: &'a [f64],
    pub noise_gain: f64,
}

impl TorqueTest {
    pub fn new(n: usize) -> TorqueTest {
        TorqueTest {
            n,
            minv: vec![0.0; n * n],
            basis: vec![0.0; n * n],
            rank: 0,
            u: vec![0.0; 2 * n],
        }
    }

    /// Prepare for a tick: M^-1 (filled by the caller's `inverse`, row-major) and the nuisance
    /// of each joint.
    pub fn prepare(&mut self, inverse: impl Fn(usize, &mut [f64]), nuisance: &[Nuisance]) {
        let n = self.n;
        for k in 0..n {
            inverse(k, &mut self.minv[k * n..(k + 1) * n]);
        }
        self.rank = 0;
        for (k, kind) in nuisance.iter().enumerate() {
            // Modified Gram-Schmidt, the new direction written in the next row of the basis.
            let (done, rest) = self.basis.split_at_mut(self.rank * n);
            let v = &mut rest[..n];
            match kind {
                Nuisance::None => continue,
                Nuisance::Torque => v.copy_from_slice(&self.minv[k * n..(k + 1) * n]),
                Nuisance::Acceleration => {
                    v.iter_mut().for_each(|x| *x = 0.0);
                    v[k] = 1.0;
                }
            }
            let scale = norm(v);
            let left = remove_span(done, v);
            // What is left of a direction already in the span is rounding.
            if left > 1e-9 * scale {
                v.iter_mut().for_each(|y| *y /= left);
                self.rank += 1;
            }
        }
    }

    /// Joint i's test, or None if a torque on it cannot be told from the nuisances.
    pub fn test(&mut self, i: usize) -> Option<Test<'_>> {
        let n = self.n;
        let (u, w) = self.u.split_at_mut(n);
        u.copy_from_slice(&self.minv[i * n..(i + 1) * n]);
        let scale = norm(u);
        let left = remove_span(&self.basis[..self.rank * n], u);
        if left.is_nan() || left <= 1e-9 * scale {
            return None;
        }
        let left2 = left * left;
        u.iter_mut().for_each(|x| *x /= left2);
        // w = M^-1 u / |u|^2 (M^-1 is symmetric).
        for (k, wk) in w.iter_mut().enumerate() {
            let row = &self.minv[k * n..(k + 1) * n];
            *wk = row.iter().zip(u.iter()).map(|(x, y)| x * y).sum::<f64>();
        }
        Some(Test {
            accelerations: u,
            torques: w,
            noise_gain: 1.0 / left,
        })
    }
}

/// Take from v its part along each orthonormal row of `basis`; the norm of what is left.
fn remove_span(basis: &[f64], v: &mut [f64]) -> f64 {
    for b in basis.chunks_exact(v.len()) {
        let p: f64 = b.iter().zip(v.iter()).map(|(x, y)| x * y).sum();
        v.iter_mut().zip(b).for_each(|(y, x)| *y -= p * x);
    }
    norm(v)
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// A mass matrix of the UR5's scales, strongly coupled, and its inverse.
    fn mass() -> (DMatrix<f64>, DMatrix<f64>) {
        let m = DMatrix::from_row_slice(
            4,
            4,
            &[
                1.75, 0.42, 0.25, 0.02, //
                0.42, 0.85, 0.25, 0.02, //
                0.25, 0.25, 0.24, 0.02, //
                0.02, 0.02, 0.02, 0.017,
            ],
        );
        let inv = m.clone().try_inverse().unwrap();
        (m, inv)
    }

    fn prepared(nuisance: &[Nuisance]) -> TorqueTest {
        let (_, inv) = mass();
        let mut t = TorqueTest::new(4);
        t.prepare(
            |k, row| row.copy_from_slice(inv.row(k).transpose().as_slice()),
            nuisance,
        );
        t
    }

    #[test]
    fn with_every_other_joint_a_nuisance_the_test_is_the_row_of_m_c2() {
        let (m, _) = mass();
        for i in 0..4 {
            let mut nuisance = [Nuisance::Torque; 4];
            nuisance[i] = Nuisance::None;
            let mut t = prepared(&nuisance);
            let test = t.test(i).unwrap();
            for k in 0..4 {
                let e = if k == i { 1.0 } else { 0.0 };
                assert!(
                    (test.torques[k] - e).abs() < 1e-9,
                    "{i} {k}: {:?}",
                    test.torques
                );
                // u / |u|^2 is then row i of M.
                assert!((test.accelerations[k] - m[(i, k)]).abs() < 1e-9);
            }
            assert!((test.noise_gain - m.row(i).norm()).abs() < 1e-9);
        }
    }

    #[test]
    fn without_nuisances_the_test_has_less_noise_and_sees_its_joints_torque_whole() {
        let (m, inv) = mass();
        let mut t = prepared(&[Nuisance::None; 4]);
        for i in 0..4 {
            let test = t.test(i).unwrap();
            assert!((test.torques[i] - 1.0).abs() < 1e-9);
            assert!((test.noise_gain - 1.0 / inv.column(i).norm()).abs() < 1e-9);
            assert!(test.noise_gain < m.row(i).norm());
        }
        // On the joint coupled most (the third), the row test's noise is over three times the
        // joint test's.
        let test = t.test(2).unwrap();
        assert!(m.row(2).norm() > 3.0 * test.noise_gain);
    }

    #[test]
    fn a_nuisance_joints_torque_and_a_faulty_sensors_acceleration_move_no_other_test() {
        let (m, _) = mass();
        let nuisance = [
            Nuisance::None,
            Nuisance::Torque,
            Nuisance::None,
            Nuisance::Acceleration,
        ];
        let mut t = prepared(&nuisance);
        for i in [0, 2] {
            let test = t.test(i).unwrap();
            // A torque on joint 1 (d = e_1) is not seen.
            assert!(test.torques[1].abs() < 1e-9, "{:?}", test.torques);
            // An acceleration error on joint 3 (its torque M e_3) is not seen either.
            let seen: f64 = (0..4).map(|k| test.torques[k] * m[(k, 3)]).sum();
            assert!(seen.abs() < 1e-9);
            assert!(test.accelerations[3].abs() < 1e-9);
            assert!((test.torques[i] - 1.0).abs() < 1e-9);
        }
        // A joint whose direction the nuisances span cannot be tested.
        let mut all = prepared(&[Nuisance::Acceleration; 4]);
        assert!(all.test(0).is_none());
    }
}
