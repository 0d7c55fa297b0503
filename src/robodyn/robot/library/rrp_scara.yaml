# RRP SCARA arm (the RRP example the book's introduction promises).
# Two revolute joints about vertical axes, then a vertical prismatic quill.
# Modified DH: joint 3 slides along z3, which points down (alpha = pi).
# Links are uniform bars (COM at the middle, I = m L^2 / 12 about the bar's
# transverse axes); the quill is a slender rod. Values are those of a
# mid-size SCARA (reach 0.6 m, about 20 kg arm), e.g. the class of Epson G6 / Yamaha YK600.
name: {en: "RRP SCARA arm", tr: "RRP SCARA kolu"}
convention: modified
gravity: [0, 0, -g]
joints:
  - name: theta1
    type: revolute
    d: d1
    link: {mass: m1, com: [l1/2, 0, 0], inertia: {xx: Ix1, yy: Iy1, zz: Iz1}}
  - name: theta2
    type: revolute
    a: l1
    link: {mass: m2, com: [l2/2, 0, 0], inertia: {xx: Ix2, yy: Iy2, zz: Iz2}}
  - name: d3
    type: prismatic
    alpha: pi
    a: l2
    link: {mass: m3, com: [0, 0, l3/2], inertia: {xx: Ix3, yy: Iy3, zz: Iz3}}
tool: {xyz: [0, 0, l3]}
values:
  d1: 0.4
  l1: 0.325
  l2: 0.275
  l3: 0.2
  m1: 7.0
  m2: 4.5
  m3: 1.0
  Ix1: 0.01
  Iy1: 0.0616
  Iz1: 0.0616
  Ix2: 0.005
  Iy2: 0.0284
  Iz2: 0.0284
  Ix3: 0.0033
  Iy3: 0.0033
  Iz3: 0.0001
  g: 9.81
