"""Compiled robodyn against Pinocchio and Corke's Robotics Toolbox, in one process.

    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE .venv/bin/python bench/numeric.py

For the PUMA 560, the UR5 and the 7-joint Panda (robodyn's library files), and
for inverse dynamics, mass matrix, Coriolis matrix, gravity, forward
dynamics, the derivatives of inverse and forward dynamics and the
inertial-parameter regressor, it times

  robodyn   `compile_model(robot)`: one call from Python, and batches of 1,000
            and 100,000 states (one call each; the loop over states is in C,
            on 2 OpenMP threads; also 1 thread for 100,000). The derivatives
            and the regressor live in a second library, compiled on their
            first call: that call is made (and checked) before any timing.
  pin       Pinocchio from Python, one call per state in a loop over distinct
            states (rnea, crba, computeCoriolisMatrix, computeGeneralizedGravity,
            aba, computeRNEADerivatives, computeABADerivatives,
            computeJointTorqueRegressor)
  rtb       Corke's toolbox on a batch array (rne, inertia, coriolis, gravload,
            accel; friction off, motor inertia zero but for the UR5's 0.05), its
            own model of the arm; it has no derivatives or regressor

and prints states per second and the ratios the issue sets targets for:
batch / Pinocchio, batch / Corke, and Pinocchio's time per call / robodyn's.
Each figure is the best of several repetitions (the machine is shared; the
load average is printed). The UR5 file has no link inertias, so its mass
matrix is singular; here every UR5 joint gets an armature of 0.05 kg m² (all
three libraries see the same model). Before timing, robodyn's results are
checked against Pinocchio's on 50 states. Nothing here runs in the tests.
"""
from __future__ import annotations

import argparse
import dataclasses
import os
import platform
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT / "tests"))

import robodyn  # noqa: E402
from robodyn.codegen import compile_model  # noqa: E402

DERIVATIVES = ("inverse_dynamics_derivatives", "forward_dynamics_derivatives")
FUNCTIONS = ("inverse_dynamics", "mass_matrix", "coriolis_matrix", "gravity", "forward_dynamics",
             *DERIVATIVES, "regressor")
SHORT = {"inverse_dynamics": "inverse dyn.", "mass_matrix": "mass matrix",
         "coriolis_matrix": "Coriolis matrix", "gravity": "gravity",
         "forward_dynamics": "forward dyn.", "inverse_dynamics_derivatives": "inverse dyn. derivatives",
         "forward_dynamics_derivatives": "forward dyn. derivatives", "regressor": "regressor"}
ARGS = {"inverse_dynamics": 3, "mass_matrix": 1, "coriolis_matrix": 2, "gravity": 1,
        "forward_dynamics": 3, "inverse_dynamics_derivatives": 3,
        "forward_dynamics_derivatives": 3, "regressor": 3}
ROBOTS = (("PUMA 560", "puma560", "Puma560"), ("UR5", "ur5", "UR5"), ("Panda (7)", "panda", "Panda"))


def best_time(fn, repeat=5, min_time=0.05):
    """Best seconds per call of fn(), each repetition looping until min_time has passed."""
    fn()
    loops = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(loops):
            fn()
        dt = time.perf_counter() - t0
        if dt >= min_time:
            break
        loops *= 2 if dt == 0 else max(2, int(min_time / dt * 1.2))
    best = dt / loops
    for _ in range(repeat - 1):
        t0 = time.perf_counter()
        for _ in range(loops):
            fn()
        best = min(best, (time.perf_counter() - t0) / loops)
    return best


def with_armature(robot, value):
    joints = tuple(dataclasses.replace(j, armature=sp.Float(value))
                   if float(j.armature) == 0 else j for j in robot.joints)
    return dataclasses.replace(robot, joints=joints)


def load_robot(name):
    robot = robodyn.load(name)
    if name == "ur5":
        robot = with_armature(robot, 0.05)
    return robot


def pinocchio_loops(robot, states):
    import pinocchio as pin
    from test_numeric_pinocchio import to_pinocchio
    model = to_pinocchio(robot)
    data = model.createData()
    q, qd, qdd = (list(np.ascontiguousarray(a)) for a in states)
    calls = {
        "inverse_dynamics": lambda: [pin.rnea(model, data, a, b, c) for a, b, c in zip(q, qd, qdd)],
        "mass_matrix": lambda: [pin.crba(model, data, a) for a in q],
        "coriolis_matrix": lambda: [pin.computeCoriolisMatrix(model, data, a, b) for a, b in zip(q, qd)],
        "gravity": lambda: [pin.computeGeneralizedGravity(model, data, a) for a in q],
        "forward_dynamics": lambda: [pin.aba(model, data, a, b, c) for a, b, c in zip(q, qd, qdd)],
        "inverse_dynamics_derivatives": lambda: [pin.computeRNEADerivatives(model, data, a, b, c)
                                                 for a, b, c in zip(q, qd, qdd)],
        "forward_dynamics_derivatives": lambda: [pin.computeABADerivatives(model, data, a, b, c)
                                                 for a, b, c in zip(q, qd, qdd)],
        "regressor": lambda: [pin.computeJointTorqueRegressor(model, data, a, b, c)
                              for a, b, c in zip(q, qd, qdd)],
    }
    return model, data, calls


def corke_robot(cls_name, armature=0.0):
    import roboticstoolbox as rtb
    r = getattr(rtb.models.DH, cls_name)().nofriction(True, True)
    for link in r.links:
        link.Jm = armature / float(link.G) ** 2 if link.G else armature
    return r


def corke_calls(r, states):
    q, qd, qdd = states
    return {
        "inverse_dynamics": lambda k: r.rne(q[:k], qd[:k], qdd[:k]),
        "mass_matrix": lambda k: r.inertia(q[:k]),
        "coriolis_matrix": lambda k: r.coriolis(q[:k], qd[:k]),
        "gravity": lambda k: r.gravload(q[:k]),
        "forward_dynamics": lambda k: r.accel(q[:k], qd[:k], qdd[:k]),
    }


CORKE_BATCH = {"inverse_dynamics": 10000, "mass_matrix": 200, "coriolis_matrix": 4,
               "gravity": 500, "forward_dynamics": 100}


def check_against_pinocchio(num, robot, states):
    from test_numeric_pinocchio import PinocchioRef
    ref = PinocchioRef(robot)
    q, qd, qdd = (a[:50] for a in states)
    pairs = {
        "inverse_dynamics": (num.inverse_dynamics(q, qd, qdd), ref.tau(q, qd, qdd) + ref.friction(qd)),
        "mass_matrix": (num.mass_matrix(q), ref.D(q)),
        "coriolis_matrix": (num.coriolis_matrix(q, qd), ref.N(q, qd)),
        "gravity": (num.gravity(q), ref.G(q)),
        "forward_dynamics": (num.forward_dynamics(q, qd, qdd),
                             ref.qdd(q, qd, qdd - ref.friction(qd))),
    }
    return max(float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300)) for a, b in pairs.values())


def check_extras_against_pinocchio(num, robot, states):
    """Largest relative difference of the derivatives against Pinocchio's (friction taken out,
    as Pinocchio has none), of τ = Y π against inverse dynamics, and the stacked rank of the
    regressor next to that of computeJointTorqueRegressor (link columns: 10 per link)."""
    import pinocchio as pin
    from test_numeric_pinocchio import PinocchioRef
    ref = PinocchioRef(robot)
    q, qd, qdd = (a[:50] for a in states)
    tau_q, tau_v = num.inverse_dynamics_derivatives(q, qd, qdd)
    tau = ref.tau(q, qd, qdd)
    acc_q, acc_v, inverse = num.forward_dynamics_derivatives(q, qd, tau + ref.friction(qd))
    viscous = np.diag(ref.viscous)
    mine, theirs = [], []
    for k in range(len(q)):
        pin.computeRNEADerivatives(ref.model, ref.data, q[k], qd[k], qdd[k])
        mine += [tau_q[k], tau_v[k] - viscous]
        theirs += [ref.data.dtau_dq.copy(), ref.data.dtau_dv.copy()]
        pin.computeABADerivatives(ref.model, ref.data, q[k], qd[k], tau[k])
        full = np.triu(ref.data.Minv) + np.triu(ref.data.Minv, 1).T     # upper triangle filled
        mine += [acc_q[k], acc_v[k] + inverse[k] @ viscous, inverse[k]]
        theirs += [ref.data.ddq_dq.copy(), ref.data.ddq_dv.copy(), full]
    derivatives = max(float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))
                      for a, b in zip(mine, theirs))
    Y = num.regressor(q, qd, qdd)
    _, pi = robot.standard_parameters()
    torque = num.inverse_dynamics(q, qd, qdd)
    regressor = float(np.abs(Y @ np.asarray(pi, float) - torque).max() / np.abs(torque).max())
    links = 10 * robot.n
    rank = np.linalg.matrix_rank(Y[:, :, :links].reshape(-1, links))
    P = np.concatenate([pin.computeJointTorqueRegressor(ref.model, ref.data, q[k], qd[k], qdd[k])
                        for k in range(len(q))])
    return derivatives, regressor, (rank, np.linalg.matrix_rank(P))


def fmt_rate(x):
    if x >= 1e6:
        return f"{x / 1e6:.2f} M"
    if x >= 1e3:
        return f"{x / 1e3:.0f} k"
    return f"{x:.0f}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--big", type=int, default=100_000, help="size of the large batch")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--no-corke", action="store_true")
    ap.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    args = ap.parse_args(argv)
    warnings.filterwarnings("ignore")
    import pinocchio as pin

    rng = np.random.default_rng(2024)
    rows = []
    flops_lines = []
    checks = []
    extra_checks = []
    for label, name, corke in ROBOTS:
        robot = load_robot(name)
        n = robot.n
        num = compile_model(robot)
        big = tuple(np.ascontiguousarray(a) for a in (
            rng.uniform(-np.pi, np.pi, (args.big, n)), rng.normal(0, 1.5, (args.big, n)),
            rng.normal(0, 1.5, (args.big, n))))
        small = tuple(a[:1000].copy() for a in big)
        one = tuple(a[0].copy() for a in big)
        checks.append((label, check_against_pinocchio(num, robot, big)))
        # first call of a derivative compiles the second library: here, before any timing
        extra_checks.append((label, *check_extras_against_pinocchio(num, robot, big)))
        _, _, pin_calls = pinocchio_loops(robot, tuple(a[:2000] for a in big))
        rk = None if args.no_corke else corke_robot(corke, 0.05 if name == "ur5" else 0.0)
        ck = None if rk is None else corke_calls(rk, big)
        flops_lines.append((label, n, num.ops["inverse_dynamics"]["flops"]))
        for fn in FUNCTIONS:
            method = getattr(num, fn)
            argn = ARGS[fn]
            t_one = best_time(lambda: method(*one[:argn]), args.repeat)
            num.threads = 2
            t_1k = best_time(lambda: method(*small[:argn]), args.repeat) / 1000
            t_big = best_time(lambda: method(*big[:argn]), args.repeat, 0.2) / args.big
            num.threads = 1
            t_big1 = best_time(lambda: method(*big[:argn]), max(2, args.repeat // 2), 0.2) / args.big
            num.threads = 2
            t_pin = best_time(pin_calls[fn], args.repeat) / 2000
            if ck is not None and fn in CORKE_BATCH:
                k = CORKE_BATCH[fn]
                t_rtb = best_time(lambda: ck[fn](k), max(2, args.repeat // 2), 0.2) / k
            else:
                t_rtb = float("nan")
            ops = num.ops if fn in num.ops else num._extra.ops   # the second library's counts
            rows.append(dict(robot=label, fn=fn, flops=ops[fn]["flops"], one=t_one, b1k=t_1k,
                             big=t_big, big1=t_big1, pin=t_pin, rtb=t_rtb))
        del pin_calls

    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    print(f"# robodyn compiled vs Pinocchio {pin.__version__} and Robotics Toolbox "
          f"(Python {platform.python_version()}, numpy {np.__version__}, "
          f"{os.cpu_count()} CPUs, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f})")
    for label, err in checks:
        print(f"# {label}: robodyn vs Pinocchio, max relative difference {err:.1e} (50 states)")
    for label, deriv, regr, (rank, pin_rank) in extra_checks:
        print(f"# {label}: derivatives vs Pinocchio {deriv:.1e}; tau = Y pi {regr:.1e}; "
              f"stacked regressor rank {rank} (Pinocchio's {pin_rank})")
    head = ["robot", "function", "flops", "robodyn 1 call", "pin 1 call", "batch 1k",
            "batch 100k 1 thr", "batch 100k 2 thr", "pin loop", "rtb batch", "batch/pin",
            "batch/rtb", "1 call pin/robodyn"]
    table = []
    for r in rows:
        best = min(r["big"], r["big1"])
        table.append([r["robot"], SHORT[r["fn"]], str(r["flops"]), f"{r['one'] * 1e6:.2f} µs",
                      f"{r['pin'] * 1e6:.2f} µs", fmt_rate(1 / r["b1k"]), fmt_rate(1 / r["big1"]),
                      fmt_rate(1 / r["big"]), fmt_rate(1 / r["pin"]),
                      "-" if r["rtb"] != r["rtb"] else fmt_rate(1 / r["rtb"]),
                      f"{r['pin'] / best:.0f}x",
                      "-" if r["rtb"] != r["rtb"] else f"{r['rtb'] / best:.0f}x",
                      f"{r['pin'] / r['one']:.1f}x"])
    widths = [max(len(h), *(len(t[i]) for t in table)) for i, h in enumerate(head)]
    if args.markdown:
        print("| " + " | ".join(head) + " |")  # noqa
        print("|" + "|".join("---" for _ in head) + "|")
        for t in table:
            print("| " + " | ".join(t) + " |")
    else:
        print("  ".join(h.rjust(w) for h, w in zip(head, widths)))
        for t in table:
            print("  ".join(c.rjust(w) for c, w in zip(t, widths)))
    print()
    for label, n, flops in flops_lines:
        print(f"{label}: generated inverse dynamics {flops} flops per state "
              f"({flops / 900:.2f} of the ~900 of a generic 6-joint RNEA, "
              f"{flops / (150 * n):.2f} of ~150 per joint)")
    print()
    print("states/s (k = 1e3, M = 1e6); batch/pin and batch/rtb use the better of 1 and 2 threads")
    print()
    targets = []
    for r in rows:
        r["big"] = min(r["big"], r["big1"])
        if r["fn"] in ("inverse_dynamics", "forward_dynamics", *DERIVATIVES):
            targets.append((f"{r['robot']} {SHORT[r['fn']]}: batch >= 10x Pinocchio",
                            r["pin"] / r["big"] >= 10))
            if r["rtb"] == r["rtb"]:
                targets.append((f"{r['robot']} {SHORT[r['fn']]}: batch >= 5x Corke",
                                r["rtb"] / r["big"] >= 5))
        if r["fn"] == "coriolis_matrix":
            targets.append((f"{r['robot']} Coriolis matrix: batch >= 10x Pinocchio",
                            r["pin"] / r["big"] >= 10))
        targets.append((f"{r['robot']} {SHORT[r['fn']]}: one call no slower than Pinocchio",
                        r["one"] <= r["pin"]))
    missed = [t for t, ok in targets if not ok]
    print(f"targets met: {len(targets) - len(missed)} of {len(targets)}")
    for t in missed:
        print(f"  missed: {t}")


if __name__ == "__main__":
    main()
