<?xml version="1.0"?>
<!--
  skew_tilted: SYNTHETIC TEST GEOMETRY (not a real robot; numbers invented for testing, no source).

  A 6R arm meant to exercise the general case of the URDF -> DH conversion:
    - tilted base: the first joint origin (base_link -> link_1) has non-zero rpy;
    - most joint origins carry rpy rotations;
    - consecutive axes that are skew (neither parallel nor intersecting): every consecutive pair
      here is skew at q = 0 (joint_2/joint_3 are nearly parallel, tilted by about 0.1 rad);
    - non-unit axis vectors: joint_1 axis "0 0 2.5" (|a| = 2.5) and joint_4 axis "1 1 0"
      (|a| = sqrt 2); they must be normalised (URDF joint motion is a rotation about the unit axis);
    - a negative axis (joint_5 "0 -1 0");
    - a fixed tool0 with a translated and rotated origin.
-->
<robot name="skew_tilted">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="link_2"/>
  <link name="link_3"/>
  <link name="link_4"/>
  <link name="link_5"/>
  <link name="link_6"/>
  <link name="tool0"/>

  <joint name="joint_1" type="revolute">
    <origin xyz="0.05 -0.03 0.25" rpy="0.12 -0.08 0.3"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 2.5"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="300" velocity="2.0"/>
  </joint>

  <joint name="joint_2" type="revolute">
    <origin xyz="0.12 0.07 0.28" rpy="0.3 0 -0.2"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="2.356194490192345" effort="300" velocity="2.0"/>
  </joint>

  <joint name="joint_3" type="revolute">
    <origin xyz="0.03 -0.05 0.55" rpy="0 0.1 0.05"/>
    <parent link="link_2"/>
    <child link="link_3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6179938779914944" upper="1.3962634015954636" effort="200" velocity="2.5"/>
  </joint>

  <joint name="joint_4" type="revolute">
    <origin xyz="0.4 0.02 0.06" rpy="0 0 -0.1"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="1 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="60" velocity="3.5"/>
  </joint>

  <joint name="joint_5" type="revolute">
    <origin xyz="0.1 0.01 0" rpy="0.2 0 0"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="60" velocity="3.5"/>
  </joint>

  <joint name="joint_6" type="revolute">
    <origin xyz="0.08 0 0.015" rpy="0 0 0.15"/>
    <parent link="link_5"/>
    <child link="link_6"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="30" velocity="4.0"/>
  </joint>

  <joint name="joint_6-tool0" type="fixed">
    <origin xyz="0.05 0.01 0.02" rpy="0 1.5707963267948966 0"/>
    <parent link="link_6"/>
    <child link="tool0"/>
  </joint>
</robot>
