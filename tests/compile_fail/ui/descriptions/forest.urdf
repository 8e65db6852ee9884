<?xml version="1.0"?>
<!-- compile-fail case: two trees (roots base_link and stand); no chain joins their links. -->
<robot name="forest">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="stand"/>
  <link name="camera"/>
  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <origin xyz="0.05 0 0.1" rpy="0 0 0"/>
    <parent link="stand"/>
    <child link="camera"/>
  </joint>
</robot>
