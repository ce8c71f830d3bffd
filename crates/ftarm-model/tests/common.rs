//! Shared test fixtures: the built-in UR5 and a small tree with every joint kind.
#![allow(dead_code)]

use ftarm_model::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A two-finger gripper on a 3-joint arm: revolute (aligned and unaligned axes), prismatic,
/// continuous and fixed joints, a branch, and a link merged through a fixed joint.
pub const TREE_URDF: &str = r#"<robot name="tree">
  <link name="base"/>
  <link name="l1"><inertial><mass value="2.0"/><origin xyz="0.01 0.02 0.15" rpy="0.1 0.2 0.3"/>
    <inertia ixx="0.02" ixy="0.001" ixz="0.002" iyy="0.03" iyz="0.003" izz="0.01"/></inertial></link>
  <link name="l2"><inertial><mass value="1.5"/><origin xyz="0.2 0 0.01" rpy="0 0 0"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="l3"><inertial><mass value="0.8"/><origin xyz="0.05 0.01 0" rpy="0 0.4 0"/>
    <inertia ixx="0.004" ixy="0.0002" ixz="0" iyy="0.003" iyz="0" izz="0.005"/></inertial></link>
  <link name="palm"><inertial><mass value="0.3"/><origin xyz="0 0 0.03" rpy="0 0 0"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
  <link name="finger_a"><inertial><mass value="0.1"/><origin xyz="0 0 0.02" rpy="0 0 0"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.00005"/></inertial></link>
  <link name="finger_b"><inertial><mass value="0.12"/><origin xyz="0 0.01 0.02" rpy="0 0 0"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.00005"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="50" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0.05 0.3" rpy="0.3 0 0"/><axis xyz="0.6 0.8 0"/><limit lower="-2" upper="2" effort="40" velocity="2"/></joint>
  <joint name="j3" type="continuous"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.4 0 0" rpy="0 0 0.5"/><axis xyz="0 1 0"/><limit effort="20" velocity="3"/></joint>
  <joint name="mount" type="fixed"><parent link="l3"/><child link="palm"/>
    <origin xyz="0.1 0 0" rpy="0 1.5707963 0"/></joint>
  <joint name="fa" type="prismatic"><parent link="palm"/><child link="finger_a"/>
    <origin xyz="0 0.02 0.06" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="10" velocity="0.1"/></joint>
  <joint name="fb" type="prismatic"><parent link="palm"/><child link="finger_b"/>
    <origin xyz="0 -0.02 0.06" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="10" velocity="0.1"/></joint>
  <joint name="tipj" type="fixed"><parent link="palm"/><child link="tip"/><origin xyz="0 0 0.1" rpy="0 0 0"/></joint>
</robot>"#;

pub fn tree() -> Model {
    model_from_urdf_str(TREE_URDF, "tree", &MeshResolver::default()).unwrap()
}

pub fn models() -> Vec<(&'static str, Model)> {
    vec![("ur5", builtin("ur5").unwrap()), ("tree", tree())]
}

pub fn random_state(model: &Model, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = model.dof();
    let q = (1..=n)
        .map(|i| {
            let l = &model.limits[i];
            rng.random_range(l.lower.max(-1.5)..=l.upper.min(1.5))
        })
        .collect();
    let qd = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
    let qdd = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
    (q, qd, qdd)
}

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}
