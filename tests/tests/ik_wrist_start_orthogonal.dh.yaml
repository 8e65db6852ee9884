# A made-up 6R arm with an ORTHOGONAL spherical wrist at the start (axes 1, 2, 3 meet in one point:
# a1 = a2 = 0, d2 = 0, alpha1 = 90, alpha2 = -90 deg: axes 1 and 3 align at theta2 = 0), then an arm of
# two links with a5 != 0 and sin(alpha5) != 0, on a tilted, shifted base with a tool off the
# joint-6 axis. Read backwards it is a Pieper arm in the general case (the quartic): the test of
# the singular continuum flags of the reversed chain (tests/tests/ik/continuum.rs). Not a real robot.
robot: ik_wrist_start_orthogonal
angle_unit: deg
base:
  xyz: [0.05, 0.1, 0.2]
  rpy: [-8.0, 12.0, 40.0]
tool:
  xyz: [0.03, -0.02, 0.12]
  rpy: [0.0, 15.0, -30.0]
joints:
  - { name: j1, type: revolute, theta: 10.0, d: 0.35, a: 0.0, alpha: 90.0, limits: [-170.0, 170.0] }
  - { name: j2, type: revolute, theta: 0.0, d: 0.0, a: 0.0, alpha: -90.0, limits: [-120.0, 120.0] }
  - { name: j3, type: revolute, theta: -20.0, d: 0.12, a: 0.05, alpha: 90.0, limits: [-170.0, 170.0] }
  - { name: j4, type: revolute, theta: 90.0, d: 0.0, a: 0.45, alpha: 0.0, limits: [-150.0, 150.0] }
  - { name: j5, type: revolute, theta: 0.0, d: 0.02, a: 0.38, alpha: 90.0, limits: [-170.0, 170.0] }
  - { name: j6, type: revolute, theta: 0.0, d: 0.10, a: 0.0, alpha: 0.0, limits: [-350.0, 350.0] }
