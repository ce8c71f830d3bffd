//! The built-in UR5 against Pinocchio 4.1.0's values for example-robot-data's ur5_robot.urdf.

#![allow(clippy::needless_range_loop)]

use ftarm_model::*;
use serde_json::Value;

const TOL: f64 = 1e-9;

fn reference() -> Value {
    let text = include_str!("data/ur5_dynamics_pinocchio.json");
    serde_json::from_str(text).unwrap()
}

fn vecf(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn mat(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(vecf).collect()
}

fn assert_close(what: &str, state: &str, got: f64, want: f64) {
    assert!(
        (got - want).abs() <= TOL,
        "{state}: {what}: got {got}, want {want} (diff {:e})",
        (got - want).abs()
    );
}

fn assert_mat(what: &str, state: &str, got: &nalgebra::DMatrix<f64>, want: &[Vec<f64>]) {
    for (r, row) in want.iter().enumerate() {
        for (c, w) in row.iter().enumerate() {
            assert_close(&format!("{what}[{r},{c}]"), state, got[(r, c)], *w);
        }
    }
}

#[test]
fn model_parameters_match_pinocchio_parse() {
    let model = builtin("ur5").unwrap();
    let r = reference();
    let joints = r["model"]["joints"].as_array().unwrap();
    assert_eq!(model.dof(), joints.len());
    for (k, j) in joints.iter().enumerate() {
        let i = k + 1;
        assert_eq!(model.joint_names[i], j["name"].as_str().unwrap());
        assert_eq!(model.parents[i], j["parent"].as_u64().unwrap() as usize);
        let rr = mat(&j["placement_in_parent_R"]);
        let p = vecf(&j["placement_in_parent_p"]);
        for a in 0..3 {
            assert_close(
                "placement p",
                &model.joint_names[i],
                model.placements[i].translation[a],
                p[a],
            );
            for b in 0..3 {
                assert_close(
                    "placement R",
                    &model.joint_names[i],
                    model.placements[i].rotation[(a, b)],
                    rr[a][b],
                );
            }
        }
        let y = &model.inertias[i];
        assert_close(
            "mass",
            &model.joint_names[i],
            y.mass,
            j["inertia_mass"].as_f64().unwrap(),
        );
        let c = vecf(&j["inertia_com_in_joint_frame"]);
        let ic = mat(&j["inertia_rotational_about_com_in_joint_frame"]);
        for a in 0..3 {
            assert_close("com", &model.joint_names[i], y.com[a], c[a]);
            for b in 0..3 {
                assert_close(
                    "inertia",
                    &model.joint_names[i],
                    y.rot_inertia[(a, b)],
                    ic[a][b],
                );
            }
        }
        assert_eq!(model.limits[i].effort, j["effort_limit"].as_f64().unwrap());
        assert_eq!(
            model.limits[i].velocity,
            j["velocity_limit"].as_f64().unwrap()
        );
        assert_eq!(model.limits[i].lower, j["lower"].as_f64().unwrap());
        assert_eq!(model.limits[i].upper, j["upper"].as_f64().unwrap());
    }
}

#[test]
fn dynamics_match_pinocchio() {
    let model = builtin("ur5").unwrap();
    let mut data = Data::new(&model);
    let tool = model.frame_id("tool0").unwrap();
    let r = reference();
    for s in r["states"].as_array().unwrap() {
        let name = s["name"].as_str().unwrap();
        let (q, qd, tau) = (vecf(&s["q"]), vecf(&s["qd"]), vecf(&s["tau"]));
        assert_mat("M", name, crba(&model, &mut data, &q), &mat(&s["M"]));
        assert_mat(
            "C",
            name,
            coriolis_matrix(&model, &mut data, &q, &qd),
            &mat(&s["C"]),
        );
        let cqd = &data.c * nalgebra::DVector::from_column_slice(&qd);
        for (k, w) in vecf(&s["C_qd"]).iter().enumerate() {
            assert_close(&format!("C qd[{k}]"), name, cqd[k], *w);
        }
        for (k, w) in vecf(&s["G"]).iter().enumerate() {
            assert_close(
                &format!("G[{k}]"),
                name,
                gravity(&model, &mut data, &q)[k],
                *w,
            );
        }
        for (k, w) in vecf(&s["nle"]).iter().enumerate() {
            assert_close(
                &format!("nle[{k}]"),
                name,
                nonlinear_effects(&model, &mut data, &q, &qd)[k],
                *w,
            );
        }
        for (k, w) in vecf(&s["qdd_aba"]).iter().enumerate() {
            assert_close(
                &format!("ABA[{k}]"),
                name,
                aba(&model, &mut data, &q, &qd, &tau)[k],
                *w,
            );
        }
        assert_mat(
            "Minv",
            name,
            minverse(&model, &mut data, &q),
            &mat(&s["Minv"]),
        );
        let pose = frame_forward_kinematics(&model, &mut data, &q, tool);
        let (rr, p) = (mat(&s["tool0_oMf_R"]), vecf(&s["tool0_oMf_p"]));
        for a in 0..3 {
            assert_close("tool0 p", name, pose.translation[a], p[a]);
            for b in 0..3 {
                assert_close("tool0 R", name, pose.rotation[(a, b)], rr[a][b]);
            }
        }
        let mut jac = vec![0.0; 6 * model.dof()];
        frame_jacobian(
            &model,
            &mut data,
            &q,
            tool,
            ReferenceFrame::LocalWorldAligned,
            &mut jac,
        );
        let jw = mat(&s["J_tool0_LWA"]);
        for (row, wr) in jw.iter().enumerate() {
            for (col, w) in wr.iter().enumerate() {
                assert_close(&format!("J[{row},{col}]"), name, jac[6 * col + row], *w);
            }
        }
    }
}
