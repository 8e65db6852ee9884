# UR10-like arm (standard DH as Universal Robots publishes it for the UR10: d1 = 0.1273,
# a2 = -0.612, a3 = -0.5723, d4 = 0.163941, d5 = 0.1157, d6 = 0.0922, alpha1 = 90, alpha4 = 90,
# alpha5 = -90), on a tilted, shifted base with a tool off the joint-6 axis: a second UR-type
# arm for the generated three-parallel IK (tests/tests/ik/families.rs). Limits +/-360 deg as the
# vendor's, the elbow +/-180 deg as in urdf/ur5.urdf.
robot: ur10_base_tool
angle_unit: deg
base:
  xyz: [0.1, -0.05, 0.3]
  rpy: [5.0, -10.0, 30.0]
tool:
  xyz: [0.02, -0.01, 0.15]
  rpy: [10.0, 0.0, -25.0]
joints:
  - { name: shoulder_pan, type: revolute, theta: 0.0, d: 0.1273, a: 0.0, alpha: 90.0, limits: [-360.0, 360.0] }
  - { name: shoulder_lift, type: revolute, theta: 0.0, d: 0.0, a: -0.612, alpha: 0.0, limits: [-360.0, 360.0] }
  - { name: elbow, type: revolute, theta: 0.0, d: 0.0, a: -0.5723, alpha: 0.0, limits: [-180.0, 180.0] }
  - { name: wrist_1, type: revolute, theta: 0.0, d: 0.163941, a: 0.0, alpha: 90.0, limits: [-360.0, 360.0] }
  - { name: wrist_2, type: revolute, theta: 0.0, d: 0.1157, a: 0.0, alpha: -90.0, limits: [-360.0, 360.0] }
  - { name: wrist_3, type: revolute, theta: 0.0, d: 0.0922, a: 0.0, alpha: 0.0, limits: [-360.0, 360.0] }
