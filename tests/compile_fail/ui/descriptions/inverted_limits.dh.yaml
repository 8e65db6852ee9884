# compile-fail case: `limits` of joint_2 has lower >= upper.
robot: inverted_limits
angle_unit: deg
joints:
  - name: joint_1
    type: revolute
    theta: 0.0
    d: 0.1
    a: 0.0
    alpha: 90.0
    limits: [-90.0, 90.0]
  - name: joint_2
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.3
    alpha: 0.0
    limits: [45.0, 45.0]
