<?xml version="1.0"?>
<!-- A Z1-type arm for the IK tests: the joint layout of a Unitree Z1 (axes z, y, y, y, z, x:
     joints 2, 3, 4 parallel, axes 5 and 6 meeting, axis 4 offset from axis 5), with link lengths
     of its size written for this project (not the vendor's file).
     Licence: MIT OR Apache-2.0, as the rest of this repository. -->
<robot name="z1_type">
  <link name="link00"/>
  <link name="link01"/>
  <link name="link02"/>
  <link name="link03"/>
  <link name="link04"/>
  <link name="link05"/>
  <link name="link06"/>
  <joint name="joint1" type="revolute">
    <parent link="link00"/><child link="link01"/>
    <origin xyz="0 0 0.0585" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6179" upper="2.6179" effort="30" velocity="3.14"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link01"/><child link="link02"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="2.9670" effort="60" velocity="3.14"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link02"/><child link="link03"/>
    <origin xyz="-0.35 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.8797" upper="0" effort="30" velocity="3.14"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link03"/><child link="link04"/>
    <origin xyz="0.218 0 0.057" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5184" upper="1.5184" effort="30" velocity="3.14"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link04"/><child link="link05"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.3439" upper="1.3439" effort="30" velocity="3.14"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link05"/><child link="link06"/>
    <origin xyz="0.0492 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-2.7925" upper="2.7925" effort="30" velocity="3.14"/>
  </joint>
</robot>
