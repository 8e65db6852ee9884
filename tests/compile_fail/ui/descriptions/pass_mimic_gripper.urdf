<?xml version="1.0"?>
<!--
  mimic_gripper: a UR5-like 6R arm carrying an adaptive parallel-link two-finger gripper, with
  the calibrated chain running through the gripper's coupled finger joints to a fingertip pad.
  TEST GEOMETRY. Licence: written for ta40 (MIT OR Apache-2.0, as the workspace).

  Source: arm numbers follow the UR5 of the ur_description package, ur5.urdf.xacro (Universal
  Robots), with pi/2 written exactly (1.5707963267948966), as in gripper_tree.urdf. The gripper
  has the kinematic layout of a Robotiq 2F-85-class adaptive gripper (values invented, of that
  size): per finger an outer knuckle driven by `finger_joint` and an inner finger whose joint
  mimics it with multiplier -1 about a parallel axis, so the four-bar keeps the pad parallel to
  the palm while it closes (0 .. 0.8 rad). The inner knuckles close the four-bars; they mimic
  `finger_joint` too, off the chain.

  Chain: base_link -> left_inner_finger_pad (tip = "left_inner_finger_pad"): six arm joints,
  `finger_joint` (independent) and `left_inner_finger_joint` (coupled: q = -1 * q_finger_joint).
  DOF 7, eight DH rows. The other branches (right finger, inner knuckles, tool0) are off it.
-->
<robot name="mimic_gripper">
  <link name="base_link"/>
  <link name="shoulder_link"/>
  <link name="upper_arm_link"/>
  <link name="forearm_link"/>
  <link name="wrist_1_link"/>
  <link name="wrist_2_link"/>
  <link name="wrist_3_link"/>
  <link name="gripper_base"/>
  <link name="tool0"/>
  <link name="left_outer_knuckle"/>
  <link name="left_outer_finger"/>
  <link name="left_inner_finger"/>
  <link name="left_inner_finger_pad"/>
  <link name="left_inner_knuckle"/>
  <link name="right_outer_knuckle"/>
  <link name="right_outer_finger"/>
  <link name="right_inner_finger"/>
  <link name="right_inner_knuckle"/>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.15"/>
  </joint>

  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0.13585 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.15"/>
  </joint>

  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 -0.1197 0.425" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150.0" velocity="3.15"/>
  </joint>

  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0 0 0.39225" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.2"/>
  </joint>

  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0.093 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.2"/>
  </joint>

  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.2"/>
  </joint>

  <!-- gripper mounted on the flange: gripper_base z points out of the flange -->
  <joint name="gripper_mount_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="gripper_base"/>
    <origin xyz="0 0.0823 0" rpy="-1.5707963267948966 0 0"/>
  </joint>

  <!-- TCP between the closed fingertips -->
  <joint name="gripper_base-tool0" type="fixed">
    <parent link="gripper_base"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>

  <!-- left finger: the driven knuckle, then the inner finger coupled to it (parallel axes) -->
  <joint name="finger_joint" type="revolute">
    <parent link="gripper_base"/>
    <child link="left_outer_knuckle"/>
    <origin xyz="0 -0.0306011 0.054904" rpy="0 0 3.141592653589793"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.8" effort="1000" velocity="2.0"/>
  </joint>

  <joint name="left_outer_finger_joint" type="fixed">
    <parent link="left_outer_knuckle"/>
    <child link="left_outer_finger"/>
    <origin xyz="0 0.0315 -0.0041" rpy="0 0 0"/>
  </joint>

  <joint name="left_inner_finger_joint" type="revolute">
    <parent link="left_outer_finger"/>
    <child link="left_inner_finger"/>
    <origin xyz="0 0.0061 0.0471" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0" effort="1000" velocity="2.0"/>
    <mimic joint="finger_joint" multiplier="-1" offset="0"/>
  </joint>

  <joint name="left_inner_finger_pad_joint" type="fixed">
    <parent link="left_inner_finger"/>
    <child link="left_inner_finger_pad"/>
    <origin xyz="0 -0.0220203 0.03242" rpy="0 0 0"/>
  </joint>

  <joint name="left_inner_knuckle_joint" type="revolute">
    <parent link="gripper_base"/>
    <child link="left_inner_knuckle"/>
    <origin xyz="0 -0.0127 0.06142" rpy="0 0 3.141592653589793"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.8" effort="1000" velocity="2.0"/>
    <mimic joint="finger_joint" multiplier="1" offset="0"/>
  </joint>

  <!-- right finger: mirrored, every joint follows finger_joint -->
  <joint name="right_outer_knuckle_joint" type="revolute">
    <parent link="gripper_base"/>
    <child link="right_outer_knuckle"/>
    <origin xyz="0 0.0306011 0.054904" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.8" effort="1000" velocity="2.0"/>
    <mimic joint="finger_joint" multiplier="1" offset="0"/>
  </joint>

  <joint name="right_outer_finger_joint" type="fixed">
    <parent link="right_outer_knuckle"/>
    <child link="right_outer_finger"/>
    <origin xyz="0 0.0315 -0.0041" rpy="0 0 0"/>
  </joint>

  <joint name="right_inner_finger_joint" type="revolute">
    <parent link="right_outer_finger"/>
    <child link="right_inner_finger"/>
    <origin xyz="0 0.0061 0.0471" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0" effort="1000" velocity="2.0"/>
    <mimic joint="finger_joint" multiplier="-1" offset="0"/>
  </joint>

  <joint name="right_inner_knuckle_joint" type="revolute">
    <parent link="gripper_base"/>
    <child link="right_inner_knuckle"/>
    <origin xyz="0 0.0127 0.06142" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.8" effort="1000" velocity="2.0"/>
    <mimic joint="finger_joint" multiplier="1" offset="0"/>
  </joint>
</robot>
