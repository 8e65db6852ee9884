# compile-fail case: `d` of joint_2 is infinite.
robot: inf_field
angle_unit: deg
joints:
  - name: joint_1
    type: revolute
    theta: 0.0
    d: 0.1
    a: 0.0
    alpha: 90.0
  - name: joint_2
    type: revolute
    theta: 0.0
    d: .inf
    a: 0.3
    alpha: 0.0
