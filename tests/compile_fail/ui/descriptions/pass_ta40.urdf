<?xml version="1.0"?>
<!--
  TA-40 6-DOF manipulator, written the way ROS-Industrial vendor URDFs are written
  (ABB / KUKA / Fanuc support packages: un-rotated link frames, joint axes along +x/+y/+z,
  base_link ... link_6, flange frame tool0).

  Source: ta40's docs/design.md ("The TA-40 description"), restating the kinematic model of
  chapter 2 of the TA-40 calibration thesis (seed/000_2bf5686b8148ec02.txt).

  ASSUMED GEOMETRY: the manufacturer's drawing of the TA-40 (the source's Figure 2) is not
  available. This is an ASSUMED nominal geometry of a 6-DOF arm of the TA-40's class (shoulder
  azimuth, shoulder pitch, elbow, spherical wrist), NOT the real TA-40 dimensions. Effort and
  velocity limits are placeholders as well.

  Same arm as urdf/ta40.dh.yaml: for every q (same signs, joint_i = DH joint i), the pose of tool0
  equals DH frame 6 (B = T_tool = identity) to rounding. Zero pose (q = 0, i.e. DH theta_2 = -90 deg):
  upper arm vertical, forearm horizontal along +x, wrist centre at (0.790, 0, 1.075),
  flange centre (tool0) at (0.990, 0, 1.075).
    joint_1 shoulder azimuth: +z through the base origin
    joint_2 shoulder pitch:   +y at (0.140, 0, 0.290)    (a1 = 0.140 forward, d1 = 0.290 up)
    joint_3 elbow pitch:      +y 0.700 above joint_2      (a2)
    joint_4 wrist roll:       +x, 0.085 above joint_3     (a3), along the forearm
    joint_5 wrist pitch:      +y at the wrist centre, 0.650 from the elbow along the forearm (d4)
    joint_6 wrist rotate:     +x at the flange, 0.200 beyond the wrist centre (d6)
  tool0 = DH frame 6: z out of the flange (+x at zero pose), x up (+z at zero pose).
  The joint_4 origin (0.250 along the forearm) is only a place on its axis; any point on the axis
  gives the same kinematics.
-->
<robot name="ta40">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="link_2"/>
  <link name="link_3"/>
  <link name="link_4"/>
  <link name="link_5"/>
  <link name="link_6"/>
  <link name="tool0"/>

  <!-- shoulder azimuth -->
  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="1000" velocity="1.5707963267948966"/>
  </joint>

  <!-- shoulder pitch -->
  <joint name="joint_2" type="revolute">
    <origin xyz="0.140 0 0.290" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5235987755982988" upper="2.0943951023931953" effort="1000" velocity="1.5707963267948966"/>
  </joint>

  <!-- elbow pitch -->
  <joint name="joint_3" type="revolute">
    <origin xyz="0 0 0.700" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="link_3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.356194490192345" upper="1.0471975511965976" effort="600" velocity="1.5707963267948966"/>
  </joint>

  <!-- wrist roll -->
  <joint name="joint_4" type="revolute">
    <origin xyz="0.250 0 0.085" rpy="0 0 0"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.141592653589793"/>
  </joint>

  <!-- wrist pitch -->
  <joint name="joint_5" type="revolute">
    <origin xyz="0.400 0 0" rpy="0 0 0"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.9198621771937625" upper="1.9198621771937625" effort="150" velocity="3.141592653589793"/>
  </joint>

  <!-- wrist rotate (continuous) -->
  <joint name="joint_6" type="continuous">
    <origin xyz="0.200 0 0" rpy="0 0 0"/>
    <parent link="link_5"/>
    <child link="link_6"/>
    <axis xyz="1 0 0"/>
    <limit effort="80" velocity="3.141592653589793"/>
  </joint>

  <!-- flange frame = DH frame 6: z_tool0 = +x_link6, x_tool0 = +z_link6, y_tool0 = -y_link6 -->
  <joint name="joint_6-tool0" type="fixed">
    <origin xyz="0 0 0" rpy="0 -1.5707963267948966 3.141592653589793"/>
    <parent link="link_6"/>
    <child link="tool0"/>
  </joint>
</robot>
