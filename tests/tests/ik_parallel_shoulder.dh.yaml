# A made-up 6R arm for the IK tests (tests/tests/ik_suite.rs): axes 1 and 2 parallel
# (sin alpha1 = 0, a1 != 0: Pieper's special case where theta3 follows from the wrist centre's
# height), with an orthogonal spherical wrist. Not a real robot.
robot: ik_parallel_shoulder
angle_unit: deg
joints:
  - { name: j1, type: revolute, theta: 0.0, d: 0.40, a: 0.30, alpha: 0.0 }
  - { name: j2, type: revolute, theta: 0.0, d: 0.05, a: 0.35, alpha: 90.0 }
  - { name: j3, type: revolute, theta: 0.0, d: 0.0, a: 0.25, alpha: -90.0 }
  - { name: j4, type: revolute, theta: 0.0, d: 0.30, a: 0.0, alpha: 90.0 }
  - { name: j5, type: revolute, theta: 0.0, d: 0.0, a: 0.0, alpha: -90.0 }
  - { name: j6, type: revolute, theta: 0.0, d: 0.10, a: 0.0, alpha: 0.0 }
