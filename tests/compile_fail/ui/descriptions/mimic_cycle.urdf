<?xml version="1.0"?>
<!-- compile-fail case: joint_1 and joint_2 (both on the chain) mimic each other: no joint is independent -->
<robot name="mimic">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="link_2"/>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
    <mimic joint="joint_2" multiplier="0.5" offset="0"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
    <mimic joint="joint_1" multiplier="2" offset="0"/>
  </joint>
  <joint name="tool0_joint" type="fixed">
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="tool0"/>
  </joint>
</robot>
