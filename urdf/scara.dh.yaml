# Adept Cobra 600 SCARA, RRPR -- standard Denavit-Hartenberg table.
#
# Source: P. Corke, Robotics Toolbox for MATLAB, model script mdl_cobra600 (standard DH, hard-stop
# limits included). Values are representative of a 600 mm-reach SCARA (inner link 0.325 m, outer
# link 0.275 m, 0.210 m quill stroke); they are the toolbox's nominal model, not a calibrated arm.
# Joint names are ours. Joint 4 has no limits in the source, so it is continuous here.
#
# Joint 2 has alpha = 180 deg, so z2 points down and the prismatic quill (joint 3, theta = 0,
# d3 = q3 + 0) extends downwards for positive q3. Base and tool are identity: the end point is
# frame 4's origin, on the joint-4 axis.
# Expected independent errors: 20 full pose, 15 position only.
robot: scara
angle_unit: deg
joints:
  - name: shoulder
    type: revolute
    theta: 0.0
    d: 0.387
    a: 0.325
    alpha: 0.0
    limits: [-50.0, 50.0]
  - name: elbow
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.275
    alpha: 180.0
    limits: [-88.0, 88.0]
  - name: quill
    type: prismatic
    theta: 0.0
    d: 0.0
    a: 0.0
    alpha: 0.0
    limits: [0.0, 0.210]
  - name: wrist_rotate        # continuous: no limits
    type: revolute
    theta: 0.0
    d: 0.0
    a: 0.0
    alpha: 0.0
