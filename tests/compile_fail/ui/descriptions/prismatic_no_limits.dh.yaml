# compile-fail case: the prismatic joint `slide` has no `limits`.
robot: prismatic_no_limits
angle_unit: deg
joints:
  - name: turn
    type: revolute
    theta: 0.0
    d: 0.1
    a: 0.0
    alpha: 0.0
  - name: slide
    type: prismatic
    theta: 0.0
    d: 0.0
    a: 0.0
    alpha: 0.0
