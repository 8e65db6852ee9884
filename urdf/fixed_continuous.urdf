<?xml version="1.0"?>
<!--
  fixed_continuous: 6-DOF arm with fixed joints between moving joints and continuous joints.
  SYNTHETIC TEST GEOMETRY (numbers invented, of a realistic size; no source).

  Chain base_link -> tool0 (20 cm pedestal, 6 revolute/continuous joints, 4 fixed joints):
    base_link -[pedestal_joint, fixed]-> pedestal
      -[joint_1]-> link_1 -[joint_2]-> link_2
      -[joint_2_fixed, fixed: upper-arm adapter turned 90 deg about its length]-> link_2_adapter
      -[joint_3]-> link_3 -[joint_4, continuous, origin turns the frame back]-> link_4
      -[joint_5]-> link_5
      -[joint_5_fixed, fixed: wrist adapter turned 30 deg about the joint-6 axis]-> wrist_adapter
      -[joint_6, continuous]-> link_6 -[joint_6-tool0, fixed]-> tool0
  Joint 3's axis is written "1 0 0" in the rotated adapter frame; physically it is parallel to
  joint 2's axis (both are pitch axes), so joints 2 and 3 are parallel.
-->
<robot name="fixed_continuous">
  <link name="base_link"/>
  <link name="pedestal"/>
  <link name="link_1"/>
  <link name="link_2"/>
  <link name="link_2_adapter"/>
  <link name="link_3"/>
  <link name="link_4"/>
  <link name="link_5"/>
  <link name="wrist_adapter"/>
  <link name="link_6"/>
  <link name="tool0"/>

  <joint name="pedestal_joint" type="fixed">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="pedestal"/>
  </joint>

  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <parent link="pedestal"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="500" velocity="2.0"/>
  </joint>

  <joint name="joint_2" type="revolute">
    <origin xyz="0.15 0 0.2" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="2.6179938779914944" effort="500" velocity="2.0"/>
  </joint>

  <joint name="joint_2_fixed" type="fixed">
    <origin xyz="0 0.04 0.35" rpy="0 0 1.5707963267948966"/>
    <parent link="link_2"/>
    <child link="link_2_adapter"/>
  </joint>

  <joint name="joint_3" type="revolute">
    <origin xyz="-0.04 0 0.25" rpy="0 0 0"/>
    <parent link="link_2_adapter"/>
    <child link="link_3"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.356194490192345" upper="1.2217304763960306" effort="300" velocity="2.5"/>
  </joint>

  <joint name="joint_4" type="continuous">
    <origin xyz="0 -0.12 0.05" rpy="0 0 -1.5707963267948966"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="1 0 0"/>
    <limit effort="100" velocity="3.5"/>
  </joint>

  <joint name="joint_5" type="revolute">
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="100" velocity="3.5"/>
  </joint>

  <joint name="joint_5_fixed" type="fixed">
    <origin xyz="0.06 0 0" rpy="0.5235987755982988 0 0"/>
    <parent link="link_5"/>
    <child link="wrist_adapter"/>
  </joint>

  <joint name="joint_6" type="continuous">
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <parent link="wrist_adapter"/>
    <child link="link_6"/>
    <axis xyz="1 0 0"/>
    <limit effort="50" velocity="4.0"/>
  </joint>

  <joint name="joint_6-tool0" type="fixed">
    <origin xyz="0.01 0 0" rpy="0 1.5707963267948966 0"/>
    <parent link="link_6"/>
    <child link="tool0"/>
  </joint>
</robot>
