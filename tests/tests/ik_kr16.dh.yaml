# KUKA KR 16 (KR C2 generation) as a standard DH table from its published geometry: axis 2
# 675 mm above the floor and 260 mm in front of axis 1, upper arm 680 mm, forearm offset 35 mm,
# forearm 670 mm, wrist centre to flange 158 mm (spherical wrist). Joint zeros and signs are this
# table's (not the controller's); the limits are the datasheet's ranges (A1 ±185°, A2 −155…35°,
# A3 −130…154°, A4 ±350°, A5 ±130°, A6 ±350°). A spherical-wrist arm for the calibrated-IK tests
# (tests/tests/ik/calibrated_all.rs).
robot: kr16
angle_unit: deg
joints:
  - { name: a1, type: revolute, theta: 0.0, d: 0.675, a: 0.260, alpha: -90.0, limits: [-185.0, 185.0] }
  - { name: a2, type: revolute, theta: -90.0, d: 0.0, a: 0.680, alpha: 0.0, limits: [-155.0, 35.0] }
  - { name: a3, type: revolute, theta: 0.0, d: 0.0, a: 0.035, alpha: -90.0, limits: [-130.0, 154.0] }
  - { name: a4, type: revolute, theta: 0.0, d: 0.670, a: 0.0, alpha: 90.0, limits: [-350.0, 350.0] }
  - { name: a5, type: revolute, theta: 0.0, d: 0.0, a: 0.0, alpha: -90.0, limits: [-130.0, 130.0] }
  - { name: a6, type: revolute, theta: 0.0, d: 0.158, a: 0.0, alpha: 0.0, limits: [-350.0, 350.0] }
