# The TA-40 table (assumed geometry) with joint 5 allowed to move only 1e-12 rad:
# the analytic elimination assumes every joint moves, so it keeps 30 / 25 errors, but data within
# these limits cannot separate the errors around the wrist. The compile-time proof must refuse it.
robot: ta40_narrow
angle_unit: rad
joints:
  - { name: shoulder_azimuth, type: revolute, theta: 0.0, d: 0.290, a: 0.140, alpha: -1.5707963267948966, limits: [-2.0, 2.0] }
  - { name: shoulder_pitch, type: revolute, theta: -1.5707963267948966, d: 0.0, a: 0.700, alpha: 0.0, limits: [-0.5, 2.0] }
  - { name: elbow_pitch, type: revolute, theta: 0.0, d: 0.0, a: 0.085, alpha: -1.5707963267948966, limits: [-2.3, 1.0] }
  - { name: wrist_roll, type: revolute, theta: 0.0, d: 0.650, a: 0.0, alpha: 1.5707963267948966, limits: [-3.1, 3.1] }
  - { name: wrist_pitch, type: revolute, theta: 0.0, d: 0.0, a: 0.0, alpha: -1.5707963267948966, limits: [0.0, 1.0e-12] }
  - { name: wrist_rotate, type: revolute, theta: 0.0, d: 0.200, a: 0.0, alpha: 0.0 }
