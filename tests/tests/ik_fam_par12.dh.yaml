# A SYNTHETIC 6R arm for the IK-family tests (tests/tests/ik/fam_general6r.rs), not a real robot:
# axes 1 and 2 parallel (alpha1 = 0), the only special pair (IkFamily::TwoParallel).
# All other consecutive axis pairs are neither parallel nor intersecting (DH values otherwise
# arbitrary, offsets and twists non-trivial); joints 2, 3, 5 limited, the others free.
robot: ik_fam_par12
angle_unit: deg
joints:
  - { name: j1, type: revolute, theta: 17.3, d: 0.41, a: 0.32, alpha: 0.0 }
  - { name: j2, type: revolute, theta: -48.6, d: -0.09, a: 0.52, alpha: -27.4, limits: [-150.0, 150.0] }
  - { name: j3, type: revolute, theta: 101.2, d: 0.17, a: 0.08, alpha: 112.9, limits: [-165.0, 135.0] }
  - { name: j4, type: revolute, theta: -7.9, d: 0.38, a: 0.06, alpha: -71.5 }
  - { name: j5, type: revolute, theta: 33.4, d: 0.11, a: 0.21, alpha: 48.2, limits: [-120.0, 120.0] }
  - { name: j6, type: revolute, theta: -140.7, d: 0.14, a: 0.05, alpha: -96.3 }
