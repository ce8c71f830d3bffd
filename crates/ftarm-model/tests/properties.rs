//! Properties every correct rigid-body implementation has, on the UR5 and on a tree with every
//! joint kind.

#![allow(clippy::needless_range_loop)]

mod common;
use common::*;
use ftarm_model::*;
use nalgebra::{DMatrix, DVector};

#[test]
fn tree_structure_is_depth_first_with_fixed_joints_folded() {
    let m = tree();
    assert_eq!(m.dof(), 5);
    assert_eq!(&m.joint_names[1..], &["j1", "j2", "j3", "fa", "fb"]);
    assert_eq!(&m.parents[1..], &[0, 1, 2, 3, 3]);
    assert_eq!(m.subtree_end, vec![5, 5, 5, 5, 4, 5]);
    // palm (0.3 kg) merged into j3's body with l3 (0.8 kg)
    assert!((m.inertias[3].mass - 1.1).abs() < 1e-12);
    assert_eq!(m.frames[m.frame_id("tip").unwrap()].parent_joint, 3);
    assert!(m.limits[3].lower.is_infinite() && m.limits[3].upper.is_infinite());
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let mut r = rng(1);
        for _ in 0..50 {
            let (q, _, _) = random_state(&model, &mut r);
            let m = crba(&model, &mut data, &q).clone();
            assert!(
                (&m - m.transpose()).amax() < 1e-14,
                "{name}: M not symmetric"
            );
            let eig = m.symmetric_eigenvalues();
            assert!(eig.min() > 0.0, "{name}: M not positive definite: {eig}");
        }
    }
}

#[test]
fn the_vector_crba_equals_the_portable_one() {
    // On a CPU with AVX2 and FMA `crba` runs the 4-wide kernel: it must give the portable
    // recursion's M, on every joint kind (the tree has unaligned and prismatic axes).
    for (name, model) in models() {
        let (mut d1, mut d2) = (Data::new(&model), Data::new(&model));
        let mut r = rng(7);
        for _ in 0..50 {
            let (q, _, _) = random_state(&model, &mut r);
            let fast = crba(&model, &mut d1, &q).clone();
            let portable = algorithms::crba::crba_scalar(&model, &mut d2, &q);
            let scale = portable.amax().max(1.0);
            assert!(
                (&fast - portable).amax() < 1e-13 * scale,
                "{name}: {}",
                (&fast - portable).amax()
            );
        }
    }
}

#[test]
fn the_vector_forward_kinematics_equals_the_portable_one() {
    for (name, model) in models() {
        let (mut d1, mut d2) = (Data::new(&model), Data::new(&model));
        let mut r = rng(8);
        for _ in 0..50 {
            let (q, _, _) = random_state(&model, &mut r);
            forward_kinematics(&model, &mut d1, &q);
            algorithms::kinematics::forward_kinematics_scalar(&model, &mut d2, &q);
            for i in 0..model.njoints() {
                let (a, b) = (&d1.o_m_i[i], &d2.o_m_i[i]);
                let err = (a.rotation - b.rotation)
                    .amax()
                    .max((a.translation - b.translation).amax());
                assert!(err < 1e-14, "{name}, joint {i}: {err}");
            }
            // One frame's pose, computed along its supporting joints only.
            for f in 0..model.frames.len() {
                let x = frame_forward_kinematics(&model, &mut d1, &q, f);
                let y = frame_placement(&model, &d2, f);
                let err = (x.rotation - y.rotation)
                    .amax()
                    .max((x.translation - y.translation).amax());
                assert!(err < 1e-14, "{name}, frame {f}: {err}");
            }
        }
    }
}

#[test]
fn rnea_equals_m_qdd_plus_nle_and_aba_inverts_it() {
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let mut r = rng(2);
        for _ in 0..50 {
            let (q, qd, qdd) = random_state(&model, &mut r);
            let tau = rnea(&model, &mut data, &q, &qd, &qdd).to_vec();
            let m = crba(&model, &mut data, &q).clone();
            let nle = DVector::from_column_slice(nonlinear_effects(&model, &mut data, &q, &qd));
            let via_m = &m * DVector::from_column_slice(&qdd) + &nle;
            assert!(
                (via_m - DVector::from_column_slice(&tau)).amax() < 1e-10,
                "{name}: M qdd + nle != rnea"
            );
            let c = coriolis_matrix(&model, &mut data, &q, &qd).clone();
            let g = DVector::from_column_slice(gravity(&model, &mut data, &q));
            assert!(
                (&c * DVector::from_column_slice(&qd) + &g - &nle).amax() < 1e-10,
                "{name}: C qd + G != nle"
            );
            let back = aba(&model, &mut data, &q, &qd, &tau);
            for k in 0..model.dof() {
                assert!(
                    (back[k] - qdd[k]).abs() < 1e-9,
                    "{name}: ABA(RNEA(qdd)) != qdd at {k}"
                );
            }
            let minv = minverse(&model, &mut data, &q).clone();
            assert!(
                (&minv * &m - DMatrix::identity(model.dof(), model.dof())).amax() < 1e-10,
                "{name}: Minv M != I"
            );
        }
    }
}

#[test]
fn dm_dt_minus_two_c_is_skew_symmetric() {
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let mut r = rng(3);
        let h = 1e-6;
        for _ in 0..20 {
            let (q, qd, _) = random_state(&model, &mut r);
            let qp: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + h * b).collect();
            let qm: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - h * b).collect();
            let mp = crba(&model, &mut data, &qp).clone();
            let mm = crba(&model, &mut data, &qm).clone();
            let mdot = (mp - mm) / (2.0 * h);
            let c = coriolis_matrix(&model, &mut data, &q, &qd).clone();
            let n = &mdot - 2.0 * &c;
            let asym = (&n + n.transpose()).amax();
            assert!(asym < 1e-6, "{name}: dM/dt - 2C not skew: {asym:e}");
            // and dM/dt = C + C^T, a stronger statement of the same property
            assert!(
                (&mdot - (&c + c.transpose())).amax() < 1e-6,
                "{name}: dM/dt != C + C^T"
            );
        }
    }
}

#[test]
fn jacobian_matches_finite_differences_of_fk() {
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let frame = model.default_frame();
        let mut r = rng(4);
        let h = 1e-7;
        let dof = model.dof();
        for _ in 0..20 {
            let (q, _, _) = random_state(&model, &mut r);
            let mut jac = vec![0.0; 6 * dof];
            frame_jacobian(
                &model,
                &mut data,
                &q,
                frame,
                ReferenceFrame::LocalWorldAligned,
                &mut jac,
            );
            let mut jloc = vec![0.0; 6 * dof];
            frame_jacobian(
                &model,
                &mut data,
                &q,
                frame,
                ReferenceFrame::Local,
                &mut jloc,
            );
            let x0 = frame_forward_kinematics(&model, &mut data, &q, frame);
            for k in 0..dof {
                let mut qp = q.clone();
                qp[k] += h;
                let mut qm = q.clone();
                qm[k] -= h;
                let xp = frame_forward_kinematics(&model, &mut data, &qp, frame);
                let xm = frame_forward_kinematics(&model, &mut data, &qm, frame);
                let dp = (xp.translation - xm.translation) / (2.0 * h);
                let dr = (xp.rotation - xm.rotation) / (2.0 * h) * x0.rotation.transpose();
                let w = nalgebra::Vector3::new(dr[(2, 1)], dr[(0, 2)], dr[(1, 0)]);
                for a in 0..3 {
                    assert!(
                        (jac[6 * k + a] - dp[a]).abs() < 1e-6,
                        "{name}: J linear [{a},{k}]"
                    );
                    assert!(
                        (jac[6 * k + 3 + a] - w[a]).abs() < 1e-6,
                        "{name}: J angular [{a},{k}]"
                    );
                }
                let lin_local = x0.rotation.transpose() * dp;
                for a in 0..3 {
                    assert!(
                        (jloc[6 * k + a] - lin_local[a]).abs() < 1e-6,
                        "{name}: LOCAL J [{a},{k}]"
                    );
                }
            }
        }
    }
}

fn rk4_step(model: &Model, data: &mut Data, q: &mut [f64], qd: &mut [f64], dt: f64) {
    let n = model.dof();
    let tau = vec![0.0; n];
    let f = |data: &mut Data, q: &[f64], qd: &[f64]| {
        (qd.to_vec(), aba(model, data, q, qd, &tau).to_vec())
    };
    let add =
        |x: &[f64], k: &[f64], s: f64| x.iter().zip(k).map(|(a, b)| a + s * b).collect::<Vec<_>>();
    let (k1q, k1v) = f(data, q, qd);
    let (k2q, k2v) = f(data, &add(q, &k1q, dt / 2.0), &add(qd, &k1v, dt / 2.0));
    let (k3q, k3v) = f(data, &add(q, &k2q, dt / 2.0), &add(qd, &k2v, dt / 2.0));
    let (k4q, k4v) = f(data, &add(q, &k3q, dt), &add(qd, &k3v, dt));
    for i in 0..n {
        q[i] += dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
        qd[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
}

#[test]
fn energy_is_conserved_in_free_motion() {
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let mut r = rng(5);
        let (mut q, mut qd, _) = random_state(&model, &mut r);
        // the tree's fingers are prismatic: start them inside their stroke
        for v in qd.iter_mut() {
            *v *= 0.5;
        }
        let energy = |data: &mut Data, q: &[f64], qd: &[f64]| {
            kinetic_energy(&model, data, q, qd) + potential_energy(&model, data, q)
        };
        let e0 = energy(&mut data, &q, &qd);
        let t0 = kinetic_energy(&model, &mut data, &q, &qd);
        let m = crba(&model, &mut data, &q).clone();
        let qdv = DVector::from_column_slice(&qd);
        assert!(
            (0.5 * qdv.dot(&(&m * &qdv)) - t0).abs() < 1e-10,
            "{name}: T != qd^T M qd / 2"
        );
        let mut scale = e0.abs();
        for _ in 0..2000 {
            rk4_step(&model, &mut data, &mut q, &mut qd, 1e-3);
            scale = scale.max(kinetic_energy(&model, &mut data, &q, &qd));
        }
        let e1 = energy(&mut data, &q, &qd);
        let rel = (e1 - e0).abs() / scale;
        assert!(
            rel < 1e-6,
            "{name}: energy drift {rel:e} over 2 s (E0 = {e0}, E1 = {e1})"
        );
    }
}

#[test]
fn ik_round_trip() {
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let frame = model.default_frame();
        let mut r = rng(6);
        let mut ok = 0;
        for trial in 0..20 {
            let (q_true, _, _) = random_state(&model, &mut r);
            let target = frame_forward_kinematics(&model, &mut data, &q_true, frame);
            let q0 = vec![0.1; model.dof()];
            let opts = IkOptions {
                seed: trial,
                ..IkOptions::default()
            };
            let res = ik(&model, &mut data, &target, frame, &q0, &opts);
            if model.dof() >= 6 {
                assert!(res.success, "{name}: IK failed: {res:?}");
            }
            if res.success {
                ok += 1;
                let got = frame_forward_kinematics(&model, &mut data, &res.q, frame);
                assert!((got.translation - target.translation).norm() < 1e-6);
                if model.dof() >= 6 {
                    assert!((got.rotation - target.rotation).amax() < 1e-5);
                }
            }
            let pos = IkOptions {
                position_only: true,
                seed: trial,
                ..IkOptions::default()
            };
            let res = ik(&model, &mut data, &target, frame, &q0, &pos);
            assert!(res.success, "{name}: position-only IK failed: {res:?}");
            let got = frame_forward_kinematics(&model, &mut data, &res.q, frame);
            assert!((got.translation - target.translation).norm() < 1e-6);
            for (k, qk) in res.q.iter().enumerate() {
                let l = &model.limits[k + 1];
                assert!(
                    *qk >= l.lower && *qk <= l.upper,
                    "{name}: IK left the joint limits"
                );
            }
        }
        assert!(ok > 0, "{name}: no full-pose IK succeeded");
    }
}

#[test]
fn ik_is_deterministic_for_a_seed() {
    let model = builtin("ur5").unwrap();
    let mut data = Data::new(&model);
    let frame = model.default_frame();
    let target =
        frame_forward_kinematics(&model, &mut data, &[0.3, -1.0, 1.2, -0.5, 1.0, 0.2], frame);
    let opts = IkOptions {
        seed: 42,
        restarts: 5,
        ..IkOptions::default()
    };
    let a = ik(
        &model,
        &mut data,
        &target,
        frame,
        &[3.0, 3.0, 3.0, 3.0, 3.0, 3.0],
        &opts,
    );
    let b = ik(
        &model,
        &mut data,
        &target,
        frame,
        &[3.0, 3.0, 3.0, 3.0, 3.0, 3.0],
        &opts,
    );
    assert_eq!(a, b);
}

#[test]
fn reduced_model_matches_the_full_model_with_joints_held() {
    let model = builtin("ur5").unwrap();
    let mut r = rng(7);
    let (q, qd, qdd) = random_state(&model, &mut r);
    let locked = [3usize, 5];
    let red = model.reduced(&locked, &q).unwrap();
    assert_eq!(red.dof(), 4);
    assert_eq!(
        &red.joint_names[1..],
        &[
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "wrist_1_joint",
            "wrist_3_joint"
        ]
    );
    let free: Vec<usize> = (0..6).filter(|k| !locked.contains(&(k + 1))).collect();
    let qr: Vec<f64> = free.iter().map(|&k| q[k]).collect();
    let mut qd_full = qd.clone();
    let mut qdd_full = qdd.clone();
    for &l in &locked {
        qd_full[l - 1] = 0.0;
        qdd_full[l - 1] = 0.0;
    }
    let qdr: Vec<f64> = free.iter().map(|&k| qd_full[k]).collect();
    let qddr: Vec<f64> = free.iter().map(|&k| qdd_full[k]).collect();
    let (mut df, mut dr) = (Data::new(&model), Data::new(&red));
    let mf = crba(&model, &mut df, &q).clone();
    let mr = crba(&red, &mut dr, &qr).clone();
    for (a, &fa) in free.iter().enumerate() {
        for (b, &fb) in free.iter().enumerate() {
            assert!((mr[(a, b)] - mf[(fa, fb)]).abs() < 1e-12, "M[{a},{b}]");
        }
    }
    let tf = rnea(&model, &mut df, &q, &qd_full, &qdd_full).to_vec();
    let tr = rnea(&red, &mut dr, &qr, &qdr, &qddr).to_vec();
    for (a, &fa) in free.iter().enumerate() {
        assert!((tr[a] - tf[fa]).abs() < 1e-10, "tau[{a}]");
    }
    let tool_f = model.frame_id("tool0").unwrap();
    let tool_r = red.frame_id("tool0").unwrap();
    let pf = frame_forward_kinematics(&model, &mut df, &q, tool_f);
    let pr = frame_forward_kinematics(&red, &mut dr, &qr, tool_r);
    assert!((pf.translation - pr.translation).norm() < 1e-12);
    assert_eq!(red.collisions.len(), model.collisions.len());
}

#[test]
fn manipulability_vanishes_at_a_singularity() {
    let model = builtin("ur5").unwrap();
    let mut data = Data::new(&model);
    let frame = model.default_frame();
    let mut jac = vec![0.0; 36];
    // wrist_2 = 0 aligns the wrist_1 and wrist_3 axes: a wrist singularity
    let w_sing = manipulability(
        &model,
        &mut data,
        &[0.1, -1.0, 1.0, -1.0, 0.0, 0.3],
        frame,
        false,
        &mut jac,
    );
    let w_ok = manipulability(
        &model,
        &mut data,
        &[0.1, -1.0, 1.0, -1.0, 1.2, 0.3],
        frame,
        false,
        &mut jac,
    );
    assert!(w_sing < 1e-6 * w_ok, "{w_sing} vs {w_ok}");
    assert!(w_ok > 1e-3, "{w_ok}");
}

#[test]
fn manipulability_is_the_product_of_the_jacobians_singular_values() {
    // The UR5 (square Jacobian: |det J|), its linear rows and the five-joint tree (det(J J^T))
    // against an SVD of the same Jacobian.
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let dof = model.dof();
        let frame = model.frames.len() - 1;
        let mut jac = vec![0.0; 6 * dof];
        let mut r = rng(7);
        for _ in 0..50 {
            let (q, _, _) = random_state(&model, &mut r);
            for position_only in [false, true] {
                let w = manipulability(&model, &mut data, &q, frame, position_only, &mut jac);
                let full = DMatrix::from_column_slice(6, dof, &jac);
                let rows = if position_only { 3 } else { 6 };
                let j = full.rows(0, rows).into_owned();
                let sv = j.svd(false, false).singular_values;
                let expected: f64 = if dof >= rows {
                    sv.iter().product()
                } else {
                    0.0
                };
                assert!(
                    (w - expected).abs() <= 1e-9 * (1.0 + expected),
                    "{name}, position only {position_only}: {w} vs {expected}"
                );
            }
        }
    }
}

/// With a free axis, IK points the tool's z axis along the target's and reaches the position,
/// while the rotation about that axis stays free: a five-joint arm (the UR5 with its last
/// joint locked) reaches five-dimensional goals that a six-dimensional pose would refuse.
#[test]
fn ik_with_a_free_axis_reaches_position_and_direction_on_five_joints() {
    let full = ftarm_model::builtin::builtin("ur5").unwrap();
    let q = [0.3, -1.2, 1.3, -1.6, -1.4, 0.0];
    let arm = full.reduced(&[6], &q).unwrap();
    let tool = arm.default_frame();
    let mut data = ftarm_model::Data::new(&arm);
    let mut full_data = ftarm_model::Data::new(&full);
    let mut checked = 0;
    for k in 0..10 {
        // A goal the full arm reaches with its last joint elsewhere.
        let mut g = [
            0.1 * k as f64 - 0.5,
            -1.0,
            1.1,
            -1.3,
            -1.2 + 0.05 * k as f64,
            1.0,
        ];
        g[5] = 1.0 + 0.1 * k as f64;
        let target =
            ftarm_model::frame_forward_kinematics(&full, &mut full_data, &g, full.default_frame());
        let axis = IkOptions {
            free_axis: Some([0.0, 0.0, 1.0]),
            seed: k,
            restarts: 50,
            ..IkOptions::default()
        };
        let r = ftarm_model::ik(&arm, &mut data, &target, tool, &q[..5], &axis);
        assert!(r.success, "goal {k}: {r:?}");
        let x = ftarm_model::frame_forward_kinematics(&arm, &mut data, &r.q, tool);
        assert!((x.translation - target.translation).norm() < 1e-5);
        let z =
            (x.rotation * nalgebra::Vector3::z()).dot(&(target.rotation * nalgebra::Vector3::z()));
        assert!(z > 1.0 - 1e-9, "goal {k}: axes at {z}");
        // The whole pose is out of reach: the tool's x axis differs.
        let full_pose = IkOptions {
            seed: k,
            restarts: 5,
            ..IkOptions::default()
        };
        let r6 = ftarm_model::ik(&arm, &mut data, &target, tool, &q[..5], &full_pose);
        assert!(!r6.success, "goal {k}: a 6-D pose reached with 5 joints");
        checked += 1;
    }
    assert_eq!(checked, 10);
}
