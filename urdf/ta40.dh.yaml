# TA-40 6-DOF manipulator -- standard Denavit-Hartenberg table.
#
# Source: ta40's docs/design.md ("The TA-40 description"), restating the kinematic model of
# chapter 2 of the TA-40 calibration thesis (seed/000_2bf5686b8148ec02.txt).
#
# ASSUMED GEOMETRY: the manufacturer's drawing of the TA-40 (the source's Figure 2) is not
# available. These numbers are an ASSUMED nominal geometry of a 6-DOF arm of the TA-40's class
# (shoulder azimuth, shoulder pitch, elbow, spherical wrist). They are NOT the real TA-40
# dimensions and must be replaced when the real table is supplied.
#
# Convention: A_i = Rz(theta_i) * Tz(d_i) * Tx(a_i) * Rx(alpha_i); revolute theta_i = q_i + theta.
# Base and tool are omitted (identity): the tool frame is DH frame 6 (centre of the flange).
# Must stay equal (FK to 1e-12) to urdf/ta40.urdf.
robot: ta40
angle_unit: deg
joints:
  - name: shoulder_azimuth
    type: revolute
    theta: 0.0
    d: 0.290
    a: 0.140
    alpha: -90.0
    limits: [-120.0, 120.0]
  - name: shoulder_pitch
    type: revolute
    theta: -90.0
    d: 0.0
    a: 0.700
    alpha: 0.0
    limits: [-30.0, 120.0]
  - name: elbow_pitch
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.085
    alpha: -90.0
    limits: [-135.0, 60.0]
  - name: wrist_roll
    type: revolute
    theta: 0.0
    d: 0.650
    a: 0.0
    alpha: 90.0
    limits: [-180.0, 180.0]
  - name: wrist_pitch
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.0
    alpha: -90.0
    limits: [-110.0, 110.0]
  - name: wrist_rotate        # continuous: no limits
    type: revolute
    theta: 0.0
    d: 0.200
    a: 0.0
    alpha: 0.0
