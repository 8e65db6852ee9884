# Unimation PUMA 560 -- standard Denavit-Hartenberg table.
#
# Source: P. Corke, Robotics Toolbox for MATLAB, model script mdl_puma560 (standard DH, "params of
# 8/95"; kinematics after Paul's link twists, d3 = 150.05 mm per Corke & Armstrong-Helouvry,
# "A search for consensus among model parameters reported for the PUMA 560 robot", ICRA 1994).
# Joint limits are the qlim of that model (Wang & Chen, IEEE Trans. Robotics and Automation 7(4), 1991).
# Joint names are ours (the model does not name its joints).
#
# Tool (ours, not in the source): [0.05, 0.02, 0.1] m in frame 6, off the joint-6 axis.
# Expected independent errors: 30 full pose, 27 position only.
robot: puma560_offset_tool
angle_unit: deg
tool:
  xyz: [0.05, 0.02, 0.1]
  rpy: [0.0, 0.0, 0.0]
joints:
  - name: waist
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.0
    alpha: 90.0
    limits: [-160.0, 160.0]
  - name: shoulder
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.4318
    alpha: 0.0
    limits: [-45.0, 225.0]
  - name: elbow
    type: revolute
    theta: 0.0
    d: 0.15005
    a: 0.0203
    alpha: -90.0
    limits: [-225.0, 45.0]
  - name: wrist_rotation
    type: revolute
    theta: 0.0
    d: 0.4318
    a: 0.0
    alpha: 90.0
    limits: [-110.0, 170.0]
  - name: wrist_bend
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.0
    alpha: -90.0
    limits: [-100.0, 100.0]
  - name: flange_rotation
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.0
    alpha: 0.0
    limits: [-266.0, 266.0]
