# Textbook example 1.5.2: RPP cylindrical robot, centres of mass at the link
# middles, principal inertia tensors. Frames exactly as the book's eq. 1.5.20:
# 1_2T = Tz(d2), 2_3T = Rx(90°) Tx(l1) Tz(d3).
name: {en: "RPP cylindrical robot (textbook example 1.5.2)", tr: "RPP silindirik robot (kitabın örneği 1.5.2)"}
convention: modified
gravity: [0, 0, -g]
joints:
  - name: theta1
    type: revolute
    link: {mass: m1, com: [0, 0, l2/2], inertia: [Ixx1, Iyy1, Izz1]}
  - name: d2
    type: prismatic
    link: {mass: m2, com: [l1/2, 0, 0], inertia: [Ixx2, Iyy2, Izz2]}
  - name: d3
    type: prismatic
    alpha: pi/2
    a: l1
    link: {mass: m3, com: [0, 0, -l3/2], inertia: [Ixx3, Iyy3, Izz3]}
values:            # a small cylindrical arm: aluminium column, arm and slider
  l1: 0.5
  l2: 0.8
  l3: 0.6
  m1: 8.0
  m2: 4.0
  m3: 2.0
  Ixx1: 0.45
  Iyy1: 0.45
  Izz1: 0.04
  Ixx2: 0.01
  Iyy2: 0.09
  Izz2: 0.09
  Ixx3: 0.06
  Iyy3: 0.06
  Izz3: 0.002
  g: 9.81
