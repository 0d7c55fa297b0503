# Textbook example 1.5.1 (Bingül & Küçük, Robot Dinamiği): two-link planar arm,
# point masses at the link ends, zero inertia tensors, gravity along -y of frame 0.
name: {en: "RR planar arm (textbook example 1.5.1)", tr: "RR düzlemsel kol (kitabın örneği 1.5.1)"}
convention: modified
gravity: [0, -g, 0]
joints:
  - name: theta1
    type: revolute
    link: {mass: m1, com: [l1, 0, 0], inertia: 0}
  - name: theta2
    type: revolute
    a: l1
    link: {mass: m2, com: [l2, 0, 0], inertia: 0}
tool: {xyz: [l2, 0, 0]}
values:            # a desk-sized arm: 40 cm and 30 cm links
  l1: 0.4
  l2: 0.3
  m1: 2.0
  m2: 1.2
  g: 9.81
