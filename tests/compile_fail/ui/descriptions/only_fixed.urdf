<?xml version="1.0"?>
<!-- compile-fail case: the chain base_link -> tool0 has only fixed joints. -->
<robot name="only_fixed">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="tool0"/>
  <joint name="mount" type="fixed">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
  </joint>
  <joint name="flange" type="fixed">
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="tool0"/>
  </joint>
</robot>
