# compile-fail case: two joints are called `elbow`.
robot: duplicate_joint
angle_unit: deg
joints:
  - name: shoulder
    type: revolute
    theta: 0.0
    d: 0.1
    a: 0.0
    alpha: 90.0
  - name: elbow
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.3
    alpha: 0.0
  - name: elbow
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.2
    alpha: 0.0
