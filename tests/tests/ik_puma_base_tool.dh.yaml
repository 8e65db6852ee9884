# PUMA 560 (standard DH as urdf/puma560.dh.yaml) on a tilted, shifted base with a rotated tool
# off the joint-6 axis: exercises B and T_tool in the IK tests (tests/tests/ik_suite.rs).
robot: puma560_base_tool
angle_unit: deg
base:
  xyz: [0.3, -0.2, 0.5]
  rpy: [10.0, -20.0, 35.0]
tool:
  xyz: [0.03, -0.02, 0.12]
  rpy: [15.0, 0.0, -40.0]
joints:
  - { name: waist, type: revolute, theta: 0.0, d: 0.0, a: 0.0, alpha: 90.0, limits: [-160.0, 160.0] }
  - { name: shoulder, type: revolute, theta: 0.0, d: 0.0, a: 0.4318, alpha: 0.0, limits: [-45.0, 225.0] }
  - { name: elbow, type: revolute, theta: 0.0, d: 0.15005, a: 0.0203, alpha: -90.0, limits: [-225.0, 45.0] }
  - { name: wrist_rotation, type: revolute, theta: 0.0, d: 0.4318, a: 0.0, alpha: 90.0, limits: [-110.0, 170.0] }
  - { name: wrist_bend, type: revolute, theta: 0.0, d: 0.0, a: 0.0, alpha: -90.0, limits: [-100.0, 100.0] }
  - { name: flange_rotation, type: revolute, theta: 0.0, d: 0.0, a: 0.0, alpha: 0.0, limits: [-266.0, 266.0] }
