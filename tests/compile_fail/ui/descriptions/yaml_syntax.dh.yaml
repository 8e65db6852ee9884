# compile-fail case: YAML syntax error -- a second `:` after the value of `alpha` (line 10).
robot: yaml_syntax
angle_unit: deg
joints:
  - name: joint_1
    type: revolute
    theta: 0.0
    d: 0.1
    a: 0.0
    alpha: 90.0: 0.0
  - name: joint_2
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.3
    alpha: 0.0
