# SYNTHETIC TEST GEOMETRY (numbers invented): a UR-type arm (axes 2, 3, 4 parallel, axes 5 and 6
# meeting) in a less regular form than the UR's: joint-angle offsets, axis 4 anti-parallel to
# axis 3 (alpha3 = 180), offsets d2, d3 and a4 along and across the parallel axes, non-right
# twists alpha1 = 70, alpha4 = 60, alpha5 = -110, alpha6 = 30, a6 != 0 and narrower limits.
# Exercises the general formulas of the generated three-parallel IK (tests/tests/ik/families.rs).
robot: three_parallel_skew
angle_unit: deg
joints:
  - { name: j1, type: revolute, theta: 10.0, d: 0.20, a: 0.05, alpha: 70.0, limits: [-170.0, 170.0] }
  - { name: j2, type: revolute, theta: -20.0, d: 0.04, a: 0.45, alpha: 0.0, limits: [-180.0, 180.0] }
  - { name: j3, type: revolute, theta: 15.0, d: -0.03, a: 0.38, alpha: 180.0, limits: [-160.0, 160.0] }
  - { name: j4, type: revolute, theta: 5.0, d: 0.11, a: 0.03, alpha: 60.0, limits: [-200.0, 200.0] }
  - { name: j5, type: revolute, theta: -8.0, d: 0.09, a: 0.0, alpha: -110.0, limits: [-180.0, 180.0] }
  - { name: j6, type: revolute, theta: 12.0, d: 0.08, a: 0.02, alpha: 30.0, limits: [-350.0, 350.0] }
