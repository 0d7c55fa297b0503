"""Closed-form derivation speed: robodyn against plain SymPy and Corke's toolbox, one run.

    .venv/bin/python bench/derive.py [--limit SECONDS]

Each measurement runs in a fresh subprocess (no warm caches, a hard time limit)
on the same robot: the PUMA 560 (Corke's parameters, standard DH), the same
PUMA with every inertial parameter symbolic (mass, COM, six inertia entries
per link), and the 7-joint Franka Panda (modified DH, Gaz et al. 2019).

- robodyn: `robot.derive()` (method chosen automatically) plus the JSON of
  `robodyn derive --json` (D, C, N, G, τ as strings); and `method="recursive"`
  (Newton-Euler as shared subexpressions, what SymPyBotics produces).
- plain SymPy Lagrange-Euler: written below the textbook way (0_iT products,
  A_i = ∂h_i/∂q, D = Σ m AᵀA + BᵀIB, Christoffel C, G) with `trigsimp`;
  stopped at the limit.
- Corke's toolbox (roboticstoolbox-python): `rne` with SymPy symbols (τ only,
  unsimplified); it has a symbolic PUMA model but no symbolic Panda.
SymPyBotics (not on PyPI) is quoted from an earlier measurement: ~12 s
for the symbolic-inertia PUMA 560 model on this kind of machine.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import textwrap
import time

ROBODYN = """
import json, time, robodyn
robot = {robot}
t0 = time.perf_counter()
model = robot.derive(method="{method}")
text = json.dumps(model.to_json())
print(json.dumps({{"seconds": time.perf_counter() - t0, "chars": len(text),
                  "method": model.method, "form": "recursive" if model.subexpressions else "expanded"}}))
"""

SYMBOLIC_PUMA = """robodyn.from_dict({"convention": "standard", "gravity": [0, 0, "-g"], "joints": [
    {"name": f"q{k}", "type": "revolute", "alpha": alpha, "a": a, "d": d,
     "link": {"mass": f"m{k}", "com": [f"cx{k}", f"cy{k}", f"cz{k}"],
              "inertia": {key: f"I{key}{k}" for key in ("xx", "yy", "zz", "xy", "xz", "yz")}}}
    for k, (alpha, a, d) in enumerate(zip(["pi/2", 0, "-pi/2", "pi/2", "-pi/2", 0],
                                          [0, 0, 0.4318, 0.0203, 0, 0],
                                          [0, 0, 0.15005, 0.4318, 0, 0]), start=1)]})"""

PLAIN_SYMPY = """
import json, time, sympy as sp, robodyn
from robodyn.robot.frames import link_transform, joint_axis_frame
robot = {robot}
t0 = time.perf_counter()
n, q, qd = robot.n, robot.q, robot.qd
T = [sp.eye(4)]
for j, qi in zip(robot.joints, q):
    T.append((T[-1] * link_transform(j, qi, robot.convention)).applyfunc(sp.trigsimp))
D = sp.zeros(n, n)
G = sp.zeros(n, 1)
for i, j in enumerate(robot.joints):
    h = (T[i + 1] * sp.Matrix([*j.link.com, 1]))[:3, 0]
    A = h.jacobian(q)
    B = sp.zeros(3, n)
    for k in range(i + 1):
        if robot.joints[k].type == "revolute":
            B[:, k] = T[joint_axis_frame(robot, k)][:3, 2]
    R = T[i + 1][:3, :3]
    D += j.link.mass * A.T * A + B.T * (R * j.link.inertia * R.T) * B
    G -= j.link.mass * A.T * robot.gravity
D = D.applyfunc(lambda e: sp.trigsimp(sp.expand(e)))
C = sp.Matrix([sum((D[i, j].diff(q[k]) - D[k, j].diff(q[i]) / 2) * qd[k] * qd[j]
                   for k in range(n) for j in range(n)) for i in range(n)])
C = C.applyfunc(lambda e: sp.trigsimp(sp.expand(e)))
print(json.dumps({{"seconds": time.perf_counter() - t0, "chars": len(str(D)) + len(str(C)) + len(str(G))}}))
"""

CORKE = """
import json, time, sympy as sp, roboticstoolbox as rtb
robot = {robot}
q, qd, qdd = sp.symbols("q1:{n1}"), sp.symbols("qd1:{n1}"), sp.symbols("qdd1:{n1}")
t0 = time.perf_counter()
tau = robot.rne(q, qd, qdd, gravity=[0, 0, 9.81])
print(json.dumps({{"seconds": time.perf_counter() - t0, "chars": len(str(tau))}}))
"""

CASES = [
    ("PUMA 560, numeric parameters", 'robodyn.load("puma560")', "rtb.models.DH.Puma560()", 6),
    ("PUMA 560, symbolic inertial parameters", SYMBOLIC_PUMA, "rtb.models.DH.Puma560(symbolic=True)", 6),
    ("Franka Panda (7 joints), numeric", 'robodyn.load("panda")', None, 7),
]


def run(code: str, limit: float) -> dict:
    t0 = time.perf_counter()
    try:
        p = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                           text=True, timeout=limit)
    except subprocess.TimeoutExpired:
        return {"seconds": None, "note": f"stopped at {limit:.0f} s"}
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or ["failed"])[-1]
        return {"seconds": None, "note": last[:60]}
    out = json.loads(p.stdout.strip().splitlines()[-1])
    out["wall"] = time.perf_counter() - t0
    return out


def fmt(r: dict) -> str:
    if r.get("seconds") is None:
        return r["note"]
    return f"{r['seconds']:7.2f} s  ({r['chars'] / 1e6:.2f} M chars)"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limit", type=float, default=120.0, help="time limit per peer run (s)")
    args = ap.parse_args()
    print(f"{'robot':40} {'tool':28} {'time (derivation + output)':34} robodyn speed-up")
    for title, robodyn_robot, corke_robot, n in CASES:
        ours = run(ROBODYN.format(robot=robodyn_robot, method="auto"), args.limit)
        recursive = run(ROBODYN.format(robot=robodyn_robot, method="recursive"), args.limit)
        peers = {"plain SymPy Lagrange-Euler": run(PLAIN_SYMPY.format(robot=robodyn_robot), args.limit)}
        if corke_robot:
            peers["Corke rne (tau only)"] = run(CORKE.format(robot=corke_robot, n1=n + 1), args.limit)
        print(f"{title:40} {'robodyn auto (' + ours.get('form', '?') + ')':28} {fmt(ours)}")
        if ours.get("form") != "recursive":
            print(f"{'':40} {'robodyn recursive':28} {fmt(recursive)}")
        for name, r in peers.items():
            if ours.get("seconds") and r.get("seconds"):
                ratio = f"{r['seconds'] / ours['seconds']:.1f}x"
            elif ours.get("seconds"):
                ratio = f"> {args.limit / ours['seconds']:.0f}x"
            else:
                ratio = "-"
            print(f"{'':40} {name:28} {fmt(r):34} {ratio}")
    print("SymPyBotics (field notes, same machine kind): PUMA 560 symbolic inertia, tau/M/C/G "
          "code with CSE ~12 s -- the counterpart of robodyn's recursive form")


if __name__ == "__main__":
    main()
