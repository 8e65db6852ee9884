<?xml version="1.0"?>
<!--
  gripper_tree: a UR5-like 6R arm carrying a parallel two-finger gripper. TEST GEOMETRY.

  Source: arm numbers follow the UR5 of the ur_description package, ur5.urdf.xacro (Universal
  Robots), with pi/2 written exactly (1.5707963267948966) instead of the vendor's 1.570796325.
  The gripper (mount, finger stroke 0 .. 0.0425 m, TCP 0.145 m out of the flange) is invented,
  representative of a parallel-jaw gripper of that size.

  The URDF is a tree, not a chain: wrist_3_link -> gripper_base (fixed), and gripper_base has three
  children: left_finger (prismatic left_finger_joint), right_finger (prismatic right_finger_joint,
  mimicking left_finger_joint with multiplier 1) and tool0 (fixed, the TCP between the fingertips).
  Leaves: left_finger, right_finger, tool0. The serial chain to model is base_link -> tool0; the
  macro selects it with tip = "tool0", and the finger joints are not part of it.
-->
<robot name="gripper_tree">
  <link name="base_link"/>
  <link name="shoulder_link"/>
  <link name="upper_arm_link"/>
  <link name="forearm_link"/>
  <link name="wrist_1_link"/>
  <link name="wrist_2_link"/>
  <link name="wrist_3_link"/>
  <link name="gripper_base"/>
  <link name="left_finger"/>
  <link name="right_finger"/>
  <link name="tool0"/>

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

  <joint name="left_finger_joint" type="prismatic">
    <parent link="gripper_base"/>
    <child link="left_finger"/>
    <origin xyz="0 0.0125 0.105" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.0425" effort="40.0" velocity="0.05"/>
  </joint>

  <joint name="right_finger_joint" type="prismatic">
    <parent link="gripper_base"/>
    <child link="right_finger"/>
    <origin xyz="0 -0.0125 0.105" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.0425" effort="40.0" velocity="0.05"/>
    <mimic joint="left_finger_joint" multiplier="1" offset="0"/>
  </joint>

  <!-- TCP between the fingertips -->
  <joint name="gripper_base-tool0" type="fixed">
    <parent link="gripper_base"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.145" rpy="0 0 0"/>
  </joint>
</robot>
