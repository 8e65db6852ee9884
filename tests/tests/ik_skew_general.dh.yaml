# A made-up 6R arm for the IK tests (tests/tests/ik_suite.rs): every DH parameter of joints 1-3
# general (Pieper's quartic with all terms), theta offsets, a non-orthogonal spherical wrist
# (alpha4 = 60, alpha5 = -75 deg) and a6, d6, alpha6 all non-zero. Not a real robot.
robot: ik_skew_general
angle_unit: deg
joints:
  - { name: j1, type: revolute, theta: 10.0, d: 0.30, a: 0.15, alpha: 70.0 }
  - { name: j2, type: revolute, theta: -25.0, d: 0.08, a: 0.45, alpha: 20.0 }
  - { name: j3, type: revolute, theta: 5.0, d: -0.06, a: 0.09, alpha: -100.0 }
  - { name: j4, type: revolute, theta: 0.0, d: 0.50, a: 0.0, alpha: 60.0 }
  - { name: j5, type: revolute, theta: 15.0, d: 0.0, a: 0.0, alpha: -75.0 }
  - { name: j6, type: revolute, theta: 0.0, d: 0.15, a: 0.02, alpha: 30.0 }
