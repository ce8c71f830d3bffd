<?xml version="1.0"?>
<!-- ftarm built-in UR5: the kinematic and inertial parameters published for the Universal Robots
     UR5 (as in ur_description), with capsule and cylinder geometry for collision and display.
     Joint and frame names follow ur_description; the world link is the base frame, z up. -->
<robot name="ur5">
  <material name="ur_blue"><color rgba="0.35 0.55 0.75 1"/></material>
  <material name="ur_grey"><color rgba="0.7 0.7 0.7 1"/></material>
  <link name="world"/>
  <joint name="world_joint" type="fixed"><parent link="world"/><child link="base_link"/><origin rpy="0 0 0" xyz="0 0 0"/></joint>
  <link name="base_link">
    <inertial><mass value="4.0"/><origin rpy="0 0 0" xyz="0 0 0"/><inertia ixx="0.00443333156" ixy="0.0" ixz="0.0" iyy="0.00443333156" iyz="0.0" izz="0.0072"/></inertial>
    <visual><origin rpy="0 0 0" xyz="0 0 0.043"/><geometry><cylinder radius="0.075" length="0.086"/></geometry><material name="ur_grey"/></visual>
    <collision><origin rpy="0 0 0" xyz="0 0 0.043"/><geometry><cylinder radius="0.075" length="0.086"/></geometry></collision>
  </link>
  <link name="shoulder_link">
    <inertial><mass value="3.7"/><origin rpy="0 0 0" xyz="0 0 0"/><inertia ixx="0.010267495893" ixy="0.0" ixz="0.0" iyy="0.010267495893" iyz="0.0" izz="0.00666"/></inertial>
    <visual><origin rpy="0 0 0" xyz="0 0 0"/><geometry><capsule radius="0.06" length="0.09"/></geometry><material name="ur_grey"/></visual>
    <visual><origin rpy="1.5707963267948966 0 0" xyz="0 0.07 0"/><geometry><capsule radius="0.06" length="0.07"/></geometry><material name="ur_grey"/></visual>
    <collision><origin rpy="0 0 0" xyz="0 0 0"/><geometry><capsule radius="0.06" length="0.09"/></geometry></collision>
    <collision><origin rpy="1.5707963267948966 0 0" xyz="0 0.07 0"/><geometry><capsule radius="0.06" length="0.07"/></geometry></collision>
  </link>
  <link name="upper_arm_link">
    <inertial><mass value="8.393"/><origin rpy="0 0 0" xyz="0 0 0.28"/><inertia ixx="0.22689067591" ixy="0.0" ixz="0.0" iyy="0.22689067591" iyz="0.0" izz="0.0151074"/></inertial>
    <visual><origin rpy="0 0 0" xyz="0 0 0.2125"/><geometry><capsule radius="0.058" length="0.425"/></geometry><material name="ur_blue"/></visual>
    <visual><origin rpy="1.5707963267948966 0 0" xyz="0 -0.06 0.425"/><geometry><capsule radius="0.055" length="0.06"/></geometry><material name="ur_blue"/></visual>
    <collision><origin rpy="0 0 0" xyz="0 0 0.2125"/><geometry><capsule radius="0.058" length="0.425"/></geometry></collision>
    <collision><origin rpy="1.5707963267948966 0 0" xyz="0 -0.06 0.425"/><geometry><capsule radius="0.055" length="0.06"/></geometry></collision>
  </link>
  <link name="forearm_link">
    <inertial><mass value="2.275"/><origin rpy="0 0 0" xyz="0 0 0.25"/><inertia ixx="0.049443313556" ixy="0.0" ixz="0.0" iyy="0.049443313556" iyz="0.0" izz="0.004095"/></inertial>
    <visual><origin rpy="0 0 0" xyz="0 0 0.196125"/><geometry><capsule radius="0.045" length="0.39225"/></geometry><material name="ur_blue"/></visual>
    <collision><origin rpy="0 0 0" xyz="0 0 0.196125"/><geometry><capsule radius="0.045" length="0.39225"/></geometry></collision>
  </link>
  <link name="wrist_1_link">
    <inertial><mass value="1.219"/><origin rpy="0 0 0" xyz="0 0 0"/><inertia ixx="0.111172755531" ixy="0.0" ixz="0.0" iyy="0.111172755531" iyz="0.0" izz="0.21942"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0" xyz="0 0.06 0"/><geometry><capsule radius="0.043" length="0.08"/></geometry><material name="ur_grey"/></visual>
    <collision><origin rpy="1.5707963267948966 0 0" xyz="0 0.06 0"/><geometry><capsule radius="0.043" length="0.08"/></geometry></collision>
  </link>
  <link name="wrist_2_link">
    <inertial><mass value="1.219"/><origin rpy="0 0 0" xyz="0 0 0"/><inertia ixx="0.111172755531" ixy="0.0" ixz="0.0" iyy="0.111172755531" iyz="0.0" izz="0.21942"/></inertial>
    <visual><origin rpy="0 0 0" xyz="0 0 0.055"/><geometry><capsule radius="0.043" length="0.07"/></geometry><material name="ur_grey"/></visual>
    <collision><origin rpy="0 0 0" xyz="0 0 0.055"/><geometry><capsule radius="0.043" length="0.07"/></geometry></collision>
  </link>
  <link name="wrist_3_link">
    <inertial><mass value="0.1879"/><origin rpy="0 0 0" xyz="0 0 0"/><inertia ixx="0.0171364731454" ixy="0.0" ixz="0.0" iyy="0.0171364731454" iyz="0.0" izz="0.033822"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0" xyz="0 0.057 0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry><material name="ur_grey"/></visual>
    <collision><origin rpy="1.5707963267948966 0 0" xyz="0 0.057 0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry></collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute"><parent link="base_link"/><child link="shoulder_link"/><origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.089159"/><axis xyz="0 0 1"/><limit effort="150.0" lower="-6.28318530718" upper="6.28318530718" velocity="3.15"/><dynamics damping="0.0" friction="0.0"/></joint>
  <joint name="shoulder_lift_joint" type="revolute"><parent link="shoulder_link"/><child link="upper_arm_link"/><origin rpy="0.0 1.57079632679 0.0" xyz="0.0 0.13585 0.0"/><axis xyz="0 1 0"/><limit effort="150.0" lower="-6.28318530718" upper="6.28318530718" velocity="3.15"/><dynamics damping="0.0" friction="0.0"/></joint>
  <joint name="elbow_joint" type="revolute"><parent link="upper_arm_link"/><child link="forearm_link"/><origin rpy="0.0 0.0 0.0" xyz="0.0 -0.1197 0.425"/><axis xyz="0 1 0"/><limit effort="150.0" lower="-3.14159265359" upper="3.14159265359" velocity="3.15"/><dynamics damping="0.0" friction="0.0"/></joint>
  <joint name="wrist_1_joint" type="revolute"><parent link="forearm_link"/><child link="wrist_1_link"/><origin rpy="0.0 1.57079632679 0.0" xyz="0.0 0.0 0.39225"/><axis xyz="0 1 0"/><limit effort="28.0" lower="-6.28318530718" upper="6.28318530718" velocity="3.2"/><dynamics damping="0.0" friction="0.0"/></joint>
  <joint name="wrist_2_joint" type="revolute"><parent link="wrist_1_link"/><child link="wrist_2_link"/><origin rpy="0.0 0.0 0.0" xyz="0.0 0.093 0.0"/><axis xyz="0 0 1"/><limit effort="28.0" lower="-6.28318530718" upper="6.28318530718" velocity="3.2"/><dynamics damping="0.0" friction="0.0"/></joint>
  <joint name="wrist_3_joint" type="revolute"><parent link="wrist_2_link"/><child link="wrist_3_link"/><origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.09465"/><axis xyz="0 1 0"/><limit effort="28.0" lower="-6.28318530718" upper="6.28318530718" velocity="3.2"/><dynamics damping="0.0" friction="0.0"/></joint>
  <link name="ee_link"/>
  <joint name="ee_fixed_joint" type="fixed"><parent link="wrist_3_link"/><child link="ee_link"/><origin rpy="0.0 0.0 1.57079632679" xyz="0.0 0.0823 0.0"/></joint>
  <link name="tool0"/>
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed"><parent link="wrist_3_link"/><child link="tool0"/><origin rpy="-1.57079632679 0 0" xyz="0 0.0823 0"/></joint>
  <link name="base"/>
  <joint name="base_link-base_fixed_joint" type="fixed"><parent link="base_link"/><child link="base"/><origin rpy="0 0 -3.14159265359" xyz="0 0 0"/></joint>
</robot>
