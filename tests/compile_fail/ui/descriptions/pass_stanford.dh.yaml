# Stanford (Scheinman) arm, RRPRRR -- standard Denavit-Hartenberg table.
#
# Source: P. Corke, Robotics Toolbox for MATLAB, model script mdl_stanford (standard DH; kinematic
# data from Stanford AIM-177 "Modelling, trajectory calculation and servoing of a computer
# controlled arm", Figure 2.3, as tabulated by Paul, "Robot Manipulators: Mathematics, Programming
# and Control", 1981). Joint limits are that model's qlim (Dobrotin & Scheinman, IJCAI 1973):
# prismatic boom 12 in .. 50 in = 0.3048 .. 1.27 m (Corke's estimate).
# Joint names are ours (the model does not name its joints).
#
# Joint 3 is prismatic with a constant theta = -90 deg (d3 = q3 + 0). The source has no separate
# tool transform: its end point is d6 = 0.263 m out along the joint-6 axis (on that axis, off the
# wrist centre), so base and tool are identity here.
# Expected independent errors: 28 full pose, 23 position only.
robot: stanford
angle_unit: deg
joints:
  - name: waist
    type: revolute
    theta: 0.0
    d: 0.412
    a: 0.0
    alpha: -90.0
    limits: [-170.0, 170.0]
  - name: shoulder
    type: revolute
    theta: 0.0
    d: 0.154
    a: 0.0
    alpha: 90.0
    limits: [-170.0, 170.0]
  - name: boom
    type: prismatic
    theta: -90.0
    d: 0.0
    a: 0.0
    alpha: 0.0
    limits: [0.3048, 1.27]
  - name: wrist_roll
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.0
    alpha: -90.0
    limits: [-170.0, 170.0]
  - name: wrist_pitch
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.0
    alpha: 90.0
    limits: [-90.0, 90.0]
  - name: wrist_rotate
    type: revolute
    theta: 0.0
    d: 0.263
    a: 0.0
    alpha: 0.0
    limits: [-170.0, 170.0]
