<?xml version="1.0"?>
<!-- compile-fail case: a tree with two leaves (tool0, camera), used without `tip`. -->
<robot name="tree">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="tool0"/>
  <link name="camera"/>
  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="tool0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <origin xyz="0.05 0 0.1" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="camera"/>
  </joint>
</robot>
