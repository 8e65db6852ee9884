<?xml version="1.0"?>
<!--
  Universal Robots UR5 (kinematics only).

  Source: ur_description package (ROS-Industrial universal_robot stack), ur5.urdf.xacro
  (Universal Robots), expanded by hand with joint_limited = false: property pi = 3.14159265, so
  pi/2 is written 1.570796325 and 2*pi is 6.2831853, exactly as xacro evaluates the vendor file.
  Values from that file (its comment cites urcontrol.conf): d1 = 0.089159, a2 = -0.42500,
  a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823, shoulder_offset = 0.13585 and
  elbow_offset = -0.1197 ("measured from model"), wrist_1_length = d4 - elbow_offset -
  shoulder_offset = 0.093. The vendor file gives the elbow +/-pi even when joint_limited is false;
  kept as written. Visuals, collisions, inertials, transmissions and Gazebo tags are omitted.

  Frames kept from the vendor file: base (ROS base_link to the UR controller's 'Base' frame,
  rotated by -pi about z), ee_link (ee_fixed_joint) and tool0 ("frame coincident with all-zeros
  TCP on UR controller"). The tree therefore has three leaves; the arm is the chain
  base_link -> tool0 (select it with tip = "tool0").

  Point of this file: joints 2, 3, 4 (shoulder_lift, elbow, wrist_1) have consecutive parallel axes.
-->
<robot name="ur5">
  <link name="base_link"/>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0.0 0.0 0.089159" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853" upper="6.2831853" effort="150.0" velocity="3.15"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="shoulder_link"/>

  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0.0 0.13585 0.0" rpy="0.0 1.570796325 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2831853" upper="6.2831853" effort="150.0" velocity="3.15"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="upper_arm_link"/>

  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0.0 -0.1197 0.425" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="150.0" velocity="3.15"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="forearm_link"/>

  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0.0 0.0 0.39225" rpy="0.0 1.570796325 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2831853" upper="6.2831853" effort="28.0" velocity="3.2"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="wrist_1_link"/>

  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0.0 0.093 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853" upper="6.2831853" effort="28.0" velocity="3.2"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="wrist_2_link"/>

  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0.0 0.0 0.09465" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2831853" upper="6.2831853" effort="28.0" velocity="3.2"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="wrist_3_link"/>

  <joint name="ee_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="ee_link"/>
    <origin xyz="0.0 0.0823 0.0" rpy="0.0 0.0 1.570796325"/>
  </joint>

  <link name="ee_link"/>

  <!-- ROS base_link to UR 'Base' Coordinates transform -->
  <link name="base"/>
  <joint name="base_link-base_fixed_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 -3.14159265"/>
    <parent link="base_link"/>
    <child link="base"/>
  </joint>

  <!-- Frame coincident with all-zeros TCP on UR controller -->
  <link name="tool0"/>
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed">
    <origin xyz="0 0.0823 0" rpy="-1.570796325 0 0"/>
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
  </joint>
</robot>
