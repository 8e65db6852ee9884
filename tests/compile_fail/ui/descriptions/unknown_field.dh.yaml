# compile-fail case: `offset` is not a field of the schema (unknown fields are an error).
robot: unknown_field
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
    d: 0.0
    a: 0.3
    alpha: 0.0
    offset: 0.5
