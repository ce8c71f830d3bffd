//! The extreme learning machine (Eqs. 7-10) and OS-ELM.

use ftarm_control::{Elm, OsElm};
use rand::{Rng, SeedableRng};

fn target(x: &[f64]) -> Vec<f64> {
    vec![x[0].sin() + 0.5 * (2.0 * x[1]).cos(), x[0] * x[1]]
}

fn samples(n: usize, seed: u64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let x: Vec<Vec<f64>> = (0..n)
        .map(|_| vec![rng.random_range(-1.5..1.5), rng.random_range(-1.5..1.5)])
        .collect();
    let y = x.iter().map(|x| target(x)).collect();
    (x, y)
}

#[test]
fn the_batch_fit_learns_a_smooth_function_and_is_the_pseudo_inverse_solution() {
    let (x, y) = samples(400, 1);
    let mut elm = Elm::new(2, 40, 2, 7).unwrap();
    elm.fit(&x, &y, 1e-10).unwrap();
    let (xt, yt) = samples(200, 2);
    let mut out = [0.0; 2];
    let worst = xt
        .iter()
        .zip(&yt)
        .map(|(x, y)| {
            elm.predict(x, &mut out);
            (out[0] - y[0]).abs().max((out[1] - y[1]).abs())
        })
        .fold(0.0, f64::max);
    assert!(worst < 2e-2, "{worst}");
    // ridge 0: the Moore-Penrose solution, as nalgebra's pseudo-inverse gives it.
    let mut plain = Elm::new(2, 40, 2, 7).unwrap();
    plain.fit(&x, &y, 0.0).unwrap();
    let mut h = vec![0.0; 40];
    let j = nalgebra::DMatrix::from_fn(x.len(), 40, |r, c| {
        plain.hidden(&x[r], &mut h);
        h[c]
    });
    let t = nalgebra::DMatrix::from_fn(y.len(), 2, |r, c| y[r][c]);
    let reference = j.clone().pseudo_inverse(1e-12 * 400.0 * j.norm()).unwrap() * t;
    let fitted = |e: &Elm, r: &nalgebra::DMatrix<f64>| {
        // Compare the fits (residuals), which do not depend on the null space.
        (&j * &e.rho - &j * r).norm()
    };
    assert!(
        fitted(&plain, &reference) < 1e-6,
        "{}",
        fitted(&plain, &reference)
    );
}

#[test]
fn os_elm_reaches_the_ridge_solution_and_forgets_when_asked() {
    let (x, y) = samples(300, 3);
    let ridge = 1e-3;
    let mut batch = Elm::new(2, 25, 2, 11).unwrap();
    batch.fit(&x, &y, ridge).unwrap();
    let mut online = OsElm::new(Elm::new(2, 25, 2, 11).unwrap(), ridge, 1.0).unwrap();
    for (xi, yi) in x.iter().zip(&y) {
        online.update(xi, yi);
    }
    let diff = (&online.elm.rho - &batch.rho).norm() / batch.rho.norm();
    assert!(diff < 1e-6, "{diff}");
    // A target that steps from 1 to 3: forgetting follows it, equal weights average it.
    let run = |mu: f64| {
        let mut m = OsElm::new(Elm::new(2, 10, 1, 5).unwrap(), 1e-2, mu).unwrap();
        for k in 0..1000 {
            let level = if k < 500 { 1.0 } else { 3.0 };
            m.update(&x[k % x.len()], &[level]);
        }
        let mut out = [0.0];
        m.predict(&x[0], &mut out);
        out[0]
    };
    // Directional forgetting forgets only along the samples' activations: it follows the step
    // most of the way in 500 samples, where equal weights stay halfway.
    assert!((run(0.98) - 3.0).abs() < 0.3, "{}", run(0.98));
    assert!((run(1.0) - 2.0).abs() < 0.3, "{}", run(1.0));
    // No windup: inputs that excite only part of the hidden layer's space for a long time
    // leave P bounded by its start (P / mu every sample would multiply it by 1e8 here).
    let mut m = OsElm::new(Elm::new(2, 10, 1, 5).unwrap(), 1e-2, 0.98).unwrap();
    for k in 0..1000 {
        m.update(&[0.3, 0.1 * (k % 3) as f64], &[1.0]);
    }
    let worst = (0..10).map(|i| m.p[(i, i)]).fold(0.0, f64::max);
    assert!(worst <= 1.0 / 1e-2 + 1e-9, "{worst}");
    // Seeded random layer; bad settings are named.
    let (a, b) = (Elm::new(2, 5, 1, 1).unwrap(), Elm::new(2, 5, 1, 1).unwrap());
    let (mut ha, mut hb) = (vec![0.0; 5], vec![0.0; 5]);
    a.hidden(&[0.3, -0.2], &mut ha);
    b.hidden(&[0.3, -0.2], &mut hb);
    assert_eq!(ha, hb);
    let e = OsElm::new(a, 1e-3, 1.5).err().unwrap().to_string();
    assert!(e.contains("forgetting"), "{e}");
    let e = Elm::new(2, 0, 1, 0).err().unwrap().to_string();
    assert!(e.contains("hidden"), "{e}");
}
