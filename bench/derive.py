"""Closed-form derivation speed: robodyn against SymPyBotics, plain SymPy and Corke's toolbox.

    .venv/bin/python bench/derive.py [--limit SECONDS] [--sympybotics-python PATH]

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
- SymPyBotics (symbolic PUMA only): not on PyPI, so it is not a dependency of
  robodyn; give `--sympybotics-python` the python of a throwaway virtualenv
  that has it (its public source, `pip install`ed with numpy<2 and a SymPy it
  works with). The driver below builds its own standard-DH PUMA 560 (the same
  DH table, every inertial parameter symbolic: its barycentric L, l, m, 60
  symbols; gravity -g symbolic; no friction) and runs the steps of
  `RobotDynCode(rbtdef)` one by one, each with its CSE (`Subexprs`): geometry,
  kinematics, τ, G, Coriolis vector, Coriolis matrix, M -- the counterpart of
  robodyn's recursive form (D, C, N, G, τ) -- and then its regressor H, which
  robodyn's recursive form does not build (shown apart).

Every driver reports wall time and CPU time (`time.process_time`, this process
only): on a shared machine the wall time also counts the waiting for a core, so
the speed-ups are given on CPU time, with the wall-time ratio beside them.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import textwrap
import time

ROBODYN = """
import json, time, robodyn
robot = {robot}
t0, c0 = time.perf_counter(), time.process_time()
model = robot.derive(method="{method}")
text = json.dumps(model.to_json())
print(json.dumps({{"seconds": time.perf_counter() - t0, "cpu": time.process_time() - c0,
                  "chars": len(text), "method": model.method,
                  "form": "recursive" if model.subexpressions else "expanded"}}))
"""

SYMBOLIC_PUMA = """robodyn.from_dict({"convention": "standard", "gravity": [0, 0, "-g"], "joints": [
    {"name": f"q{k}", "type": "revolute", "alpha": alpha, "a": a, "d": d,
     "link": {"mass": f"m{k}", "com": [f"cx{k}", f"cy{k}", f"cz{k}"],
              "inertia": {key: f"I{key}{k}" for key in ("xx", "yy", "zz", "xy", "xz", "yz")}}}
    for k, (alpha, a, d) in enumerate(zip(["pi/2", 0, "-pi/2", "pi/2", "-pi/2", 0],
                                          [0, 0.4318, 0.0203, 0, 0, 0],
                                          [0, 0, 0.15005, 0.4318, 0, 0]), start=1)]})"""

# SymPyBotics' own PUMA 560: the DH table of SYMBOLIC_PUMA (alpha, a, d, theta), standard DH.
SYMPYBOTICS = """
import json, time, sympy, sympybotics
from sympybotics.symcode import Subexprs
t0, c0 = time.perf_counter(), time.process_time()
pi = sympy.pi
rbtdef = sympybotics.RobotDef("PUMA 560", [
    (pi / 2, 0, 0, "q"), (0, 0.4318, 0, "q"), (-pi / 2, 0.0203, 0.15005, "q"),
    (pi / 2, 0, 0.4318, "q"), (-pi / 2, 0, 0, "q"), (0, 0, 0, "q")], dh_convention="standard")
rbtdef.frictionmodel = None
rbtdef.gravityacc = sympy.Matrix([0, 0, -sympy.Symbol("g")])
geo = sympybotics.geometry.Geometry(rbtdef)
kin = sympybotics.kinematics.Kinematics(rbtdef, geo)
dyn = sympybotics.dynamics.Dynamics(rbtdef, geo)
chars, steps = 0, {}
def code(name, generate, result):
    global chars
    c = time.process_time()
    se = Subexprs()
    generate(se.collect)
    chars += len(str(se.get(getattr(dyn, result))))
    steps[name] = time.process_time() - c
for args in (("tau", dyn.gen_invdyn, "invdyn"), ("G", dyn.gen_gravityterm, "g"),
             ("c", dyn.gen_coriolisterm, "c"), ("C", dyn.gen_coriolismatrix, "C"),
             ("M", dyn.gen_inertiamatrix, "M")):
    code(*args)
out = {"seconds": time.perf_counter() - t0, "cpu": time.process_time() - c0, "chars": chars,
       "parameters": len(rbtdef.dynparms())}
w, c = time.perf_counter(), time.process_time()
code("H", dyn.gen_regressor, "H")
out["regressor"] = {"seconds": time.perf_counter() - w, "cpu": time.process_time() - c}
out["steps"] = steps
print(json.dumps(out))
"""

PLAIN_SYMPY = """
import json, time, sympy as sp, robodyn
from robodyn.robot.frames import link_transform, joint_axis_frame
robot = {robot}
t0, c0 = time.perf_counter(), time.process_time()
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
print(json.dumps({{"seconds": time.perf_counter() - t0, "cpu": time.process_time() - c0,
                  "chars": len(str(D)) + len(str(C)) + len(str(G))}}))
"""

CORKE = """
import json, time, sympy as sp, roboticstoolbox as rtb
robot = {robot}
q, qd, qdd = sp.symbols("q1:{n1}"), sp.symbols("qd1:{n1}"), sp.symbols("qdd1:{n1}")
t0, c0 = time.perf_counter(), time.process_time()
tau = robot.rne(q, qd, qdd, gravity=[0, 0, 9.81])
print(json.dumps({{"seconds": time.perf_counter() - t0, "cpu": time.process_time() - c0,
                  "chars": len(str(tau))}}))
"""

CASES = [
    ("PUMA 560, numeric parameters", 'robodyn.load("puma560")', "rtb.models.DH.Puma560()", 6),
    ("PUMA 560, symbolic inertial parameters", SYMBOLIC_PUMA, "rtb.models.DH.Puma560(symbolic=True)", 6),
    ("Franka Panda (7 joints), numeric", 'robodyn.load("panda")', None, 7),
]


def run(code: str, limit: float, python: str = sys.executable) -> dict:
    t0 = time.perf_counter()
    try:
        p = subprocess.run([python, "-c", textwrap.dedent(code)], capture_output=True,
                           text=True, timeout=limit)
    except subprocess.TimeoutExpired:
        return {"seconds": None, "note": f"stopped at {limit:.0f} s (wall)"}
    except OSError as exc:
        return {"seconds": None, "note": f"cannot run {python}: {exc.strerror}"}
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or ["failed"])[-1]
        return {"seconds": None, "note": last[:60]}
    out = json.loads(p.stdout.strip().splitlines()[-1])
    out["wall"] = time.perf_counter() - t0
    return out


def fmt(r: dict) -> str:
    if r.get("seconds") is None:
        return r["note"]
    return f"{r['cpu']:6.2f} s cpu, {r['seconds']:6.2f} s wall ({r['chars'] / 1e6:.2f} M chars)"


def speedup(peer: dict, ours: dict, limit: float) -> str:
    """peer / ours on CPU time (wall-time ratio beside it); a lower bound when the peer was stopped."""
    if not ours.get("seconds"):
        return "-"
    if not peer.get("seconds"):
        return f"> {limit / ours['seconds']:.0f}x (wall)" if "stopped" in peer.get("note", "") else "-"
    return f"{peer['cpu'] / ours['cpu']:.1f}x (wall {peer['seconds'] / ours['seconds']:.1f}x)"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limit", type=float, default=120.0, help="time limit per peer run (s)")
    ap.add_argument("--sympybotics-python", metavar="PATH",
                    help="python of a virtualenv with SymPyBotics (symbolic PUMA 560 only)")
    ap.add_argument("--sympybotics-limit", type=float, default=600.0,
                    help="time limit of the SymPyBotics run (s, wall)")
    args = ap.parse_args()
    load = os.getloadavg()
    print(f"# load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} CPUs; "
          "speed-ups on CPU time")
    print(f"{'robot':40} {'tool':30} {'time (derivation + output)':44} robodyn speed-up")
    sympybotics = None
    for title, robodyn_robot, corke_robot, n in CASES:
        ours = run(ROBODYN.format(robot=robodyn_robot, method="auto"), args.limit)
        recursive = run(ROBODYN.format(robot=robodyn_robot, method="recursive"), args.limit)
        peers = []         # (name, result, robodyn run it is compared with)
        if robodyn_robot is SYMBOLIC_PUMA and args.sympybotics_python:
            sympybotics = run(SYMPYBOTICS, args.sympybotics_limit, args.sympybotics_python)
            peers.append(("SymPyBotics tau/M/c/C/G, CSE", sympybotics, recursive))
        peers.append(("plain SymPy Lagrange-Euler",
                      run(PLAIN_SYMPY.format(robot=robodyn_robot), args.limit), ours))
        if corke_robot:
            peers.append(("Corke rne (tau only)",
                          run(CORKE.format(robot=corke_robot, n1=n + 1), args.limit), ours))
        print(f"{title:40} {'robodyn auto (' + ours.get('form', '?') + ')':30} {fmt(ours)}")
        if ours.get("form") != "recursive":
            print(f"{'':40} {'robodyn recursive':30} {fmt(recursive)}")
        for name, r, reference in peers:
            against = " vs recursive" if reference is recursive else ""
            print(f"{'':40} {name:30} {fmt(r):44} {speedup(r, reference, args.limit)}{against}")
    if sympybotics and sympybotics.get("seconds"):
        h = sympybotics["regressor"]
        steps = ", ".join(f"{k} {v:.2f}" for k, v in sympybotics["steps"].items())
        print(f"SymPyBotics {sympybotics['parameters']} parameters; its regressor H on top: "
              f"{h['cpu']:.2f} s cpu, {h['seconds']:.2f} s wall (not in robodyn's recursive "
              f"form); CPU s per step: {steps}")
    elif not args.sympybotics_python:
        print("SymPyBotics: not measured (give --sympybotics-python); measured earlier: ~12 s for the "
              "symbolic-inertia PUMA 560, tau/M/C/G code with CSE")


if __name__ == "__main__":
    main()
