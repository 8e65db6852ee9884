<?xml version="1.0"?>
<!--
  Test description of ta40-calib's URDF export (SYNTHETIC: the TA-40's assumed geometry of
  urdf/ta40.urdf without the fixed tool0 frame): the tip link is link_6 itself, so the error of the
  last DH frame needs an added joint; the fixed joint upper_arm has no <origin> element (URDF's default: identity)
  and joint_2 writes its origin as a start/end pair.
-->
<robot name="tip_without_tool">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="link_2"/>
  <link name="link_3"/>
  <link name="link_4"/>
  <link name="link_5"/>
  <link name="link_6"/>

  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="1000" velocity="1.5"/>
  </joint>
  <!-- <joint name="joint_2"> (a comment that looks like a joint) -->
  <joint name="joint_2" type="revolute">
    <origin rpy="0 0 0" xyz="0.140 0 0.290"></origin>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5235987755982988" upper="2.0943951023931953" effort="1000" velocity="1.5"/>
  </joint>
  <!-- an adapter link between joint_2 and joint_3 (a fixed joint without <origin>) -->
  <link name="elbow_mount"/>
  <joint name="upper_arm" type="fixed">
    <parent link="link_2"/>
    <child link="elbow_mount"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <origin xyz="0 0 0.700"/>
    <parent link="elbow_mount"/>
    <child link="link_3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.356194490192345" upper="1.0471975511965976" effort="600" velocity="1.5"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <origin xyz="0.250 0 0.085" rpy="0 0 0"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.1"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <origin xyz="0.400 0 0" rpy="0 0 0"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.9198621771937625" upper="1.9198621771937625" effort="150" velocity="3.1"/>
  </joint>
  <joint name="joint_6" type="continuous">
    <origin xyz="0.200 0 0" rpy="0 0 0"/>
    <parent link="link_5"/>
    <child link="link_6"/>
    <axis xyz="1 0 0"/>
    <limit effort="80" velocity="3.1"/>
  </joint>
</robot>
