# Universal Robots UR5 with link inertias: converted by `robodyn import-urdf` from the
# ur_description URDF (ROS-Industrial universal_robot; as shipped by the PyPI package
# example-robot-data 6.0.0, robots/ur_description/urdf/ur5_robot.urdf).
# Masses and centres of mass are Universal Robots' published values; the inertias are the
# URDF's uniform-cylinder approximations. Unlike `ur5` (UR's point masses, singular D),
# this model can be simulated. Frames: modified DH on the URDF joint axes.
# The two offsets of -4.9e-12 rad are the URDF's rpy 1.57079632679 (pi/2 - 4.9e-12), read
# as written, as Pinocchio reads it.
name: Universal Robots UR5 (ur_description URDF inertias)
source: "ROS-Industrial ur_description ur5_robot.urdf via example-robot-data 6.0.0; converted by robodyn import-urdf"
convention: modified
gravity: [0, 0, -9.81]
joints:
  - name: shoulder_pan_joint
    type: revolute
    d: 0.089159
    link:
      mass: 3.7
      com: [0, 0, 0]
      inertia: [0.010267495893, 0.010267495893, 0.00666]
  - name: shoulder_lift_joint
    type: revolute
    alpha: -pi/2
    offset: -4.89657334287251e-12
    link:
      mass: 8.393
      com: [0.28, 0, 0.13585]
      inertia: [0.0151074, 0.22689067591, 0.22689067591]
  - name: elbow_joint
    type: revolute
    a: 0.425
    link:
      mass: 2.275
      com: [0.25, 0, 0.01615]
      inertia: [0.004095, 0.049443313556, 0.049443313556]
  - name: wrist_1_joint
    type: revolute
    a: 0.39225
    d: 0.10915
    offset: -4.896591786318936e-12
    link:
      mass: 1.219
      com: [0, 0, -0.093]
      inertia: [0.111172755531, 0.21942, 0.111172755531]
  - name: wrist_2_joint
    type: revolute
    alpha: -pi/2
    d: 0.09465
    link:
      mass: 1.219
      com: [0, 0, -0.09465]
      inertia: [0.111172755531, 0.111172755531, 0.21942]
  - name: wrist_3_joint
    type: revolute
    alpha: pi/2
    link:
      mass: 0.1879
      com: [0, 0, 0]
      inertia: [0.0171364731454, 0.033822, 0.0171364731454]
tool: {xyz: [0, 0, 0], rpy: [pi/2, 0, pi]}
