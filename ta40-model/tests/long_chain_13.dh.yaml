# A 13-joint serial chain (synthetic): one more joint than the IK's fixed-size chain holds.
robot: long_chain_13
angle_unit: deg
joints:
  - { name: j1, type: revolute, theta: 0, d: 0.05, a: 0.1, alpha: 90, limits: [-170, 170] }
  - { name: j2, type: revolute, theta: 0, d: 0.06, a: 0.1, alpha: -90, limits: [-170, 170] }
  - { name: j3, type: revolute, theta: 0, d: 0.07, a: 0.1, alpha: 90, limits: [-170, 170] }
  - { name: j4, type: revolute, theta: 0, d: 0.08, a: 0.1, alpha: -90, limits: [-170, 170] }
  - { name: j5, type: revolute, theta: 0, d: 0.09, a: 0.1, alpha: 90, limits: [-170, 170] }
  - { name: j6, type: revolute, theta: 0, d: 0.10, a: 0.1, alpha: -90, limits: [-170, 170] }
  - { name: j7, type: revolute, theta: 0, d: 0.11, a: 0.1, alpha: 90, limits: [-170, 170] }
  - { name: j8, type: revolute, theta: 0, d: 0.12, a: 0.1, alpha: -90, limits: [-170, 170] }
  - { name: j9, type: revolute, theta: 0, d: 0.13, a: 0.1, alpha: 90, limits: [-170, 170] }
  - { name: j10, type: revolute, theta: 0, d: 0.14, a: 0.1, alpha: -90, limits: [-170, 170] }
  - { name: j11, type: revolute, theta: 0, d: 0.15, a: 0.1, alpha: 90, limits: [-170, 170] }
  - { name: j12, type: revolute, theta: 0, d: 0.16, a: 0.1, alpha: -90, limits: [-170, 170] }
  - { name: j13, type: revolute, theta: 0, d: 0.17, a: 0.1, alpha: 90, limits: [-170, 170] }
