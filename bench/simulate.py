"""Simulation speed: robodyn against Pinocchio + SciPy and MuJoCo, side by side in one process.

    /work/wt/py bench/simulate.py            # or .venv/bin/python bench/simulate.py
    ... --quick                              # fewer repetitions, smaller batches

1. One simulation: the free PUMA 560 (friction off) for 10 s, RK45 at rtol 1e-8,
   atol 1e-10, samples at 100 Hz. robodyn.simulate (the compiled model, the loop
   in C) against Pinocchio's `aba` called from SciPy's solve_ivp with the same
   method and tolerances (the Pinocchio model is built from the same DH table,
   tests/test_numeric_pinocchio.to_pinocchio). Both are compared with a
   reference at rtol 1e-13 (DOP853 on Pinocchio) over the samples.
2. Batched rollouts: the UR5 URDF of example-robot-data, free motion, RK4 with
   dt = 1 ms, N rollouts x 1000 steps. robodyn.rollout on `ur5_urdf` against
   `mujoco.rollout` on the URDF (visual and collision tags removed, contacts and
   limits disabled, damping zeroed), with 1 thread each and then 2 each
   (MuJoCo: one MjData per thread). The two are first checked to agree.
3. A sweep of 24 runs (PUMA 560, computed torque along a quintic, 5 s, DOP853 at
   rtol 1e-11; kp x kd x target of joint 1 = 4 x 3 x 2) with 1 and 2 Dask workers;
   the cluster is started and warmed up (one sweep) before the timed sweep, so the
   time is the runs'.

Each time is the best of a few repetitions; the machine is shared, so the load
average is printed with the results. Nothing here runs in the tests.
"""
from __future__ import annotations

import argparse
import os
import re
import sys
import sysconfig
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT / "tests"))

import robodyn  # noqa: E402

Q0 = np.array([0.0, 0.5, -0.5, 0.0, 0.3, 0.0])


def best(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def load():
    return " ".join(f"{x:.1f}" for x in os.getloadavg())


# -- 1. one simulation ---------------------------------------------------------------
def single(repeat):
    import pinocchio as pin
    from scipy.integrate import solve_ivp

    from test_numeric_pinocchio import to_pinocchio
    robot = robodyn.load("puma560")
    model = to_pinocchio(robot)
    data = model.createData()
    zero = np.zeros(6)

    def rhs(t, y):
        return np.concatenate((y[6:], pin.aba(model, data, y[:6], y[6:], zero)))
    grid = np.arange(1001) / 100.0
    y0 = np.concatenate((Q0, zero))

    def peer():
        return solve_ivp(rhs, (0, 10.0), y0, method="RK45", rtol=1e-8, atol=1e-10, t_eval=grid)

    def ours():
        return robodyn.simulate(robot, None, duration=10.0, rate=100, q0=Q0, rtol=1e-8,
                                atol=1e-10, friction=False)
    ours()                                      # compiles (once, cached) and warms up
    t_ours, res = best(ours, repeat)
    t_peer, sol = best(peer, max(1, repeat // 2))
    # accuracy: the free PUMA is chaotic (the wrist spins up), so trajectories at rtol 1e-8
    # and 1e-13 part after a few seconds whatever the integrator; compare them over the
    # first second, and the energy (conserved exactly) over all 10 s
    ref = solve_ivp(rhs, (0, 10.0), y0, method="DOP853", rtol=1e-13, atol=1e-13, t_eval=grid)
    early = grid <= 1.0
    err_ours = np.abs(res.q - ref.y[:6].T)[early].max()
    err_peer = np.abs(sol.y[:6].T - ref.y[:6].T)[early].max()
    energy = _energy(robot)
    drift_ours = np.abs(energy(res.q, res.qd) - energy(Q0[None], np.zeros((1, 6)))).max()
    drift_peer = np.abs(energy(sol.y[:6].T, sol.y[6:].T) - energy(Q0[None], np.zeros((1, 6)))).max()
    print("1. free PUMA 560, 10 s, RK45 rtol 1e-8 atol 1e-10, 1001 samples")
    print(f"   robodyn.simulate (C loop, {res.engine})  {t_ours * 1e3:8.1f} ms  "
          f"{res.nfev} evaluations  max |q - q_ref| (t <= 1 s) {err_ours:.2e}  "
          f"max |E - E0| {drift_ours:.2e} J")
    print(f"   Pinocchio aba + solve_ivp        {t_peer * 1e3:8.1f} ms  "
          f"{sol.nfev} evaluations  max |q - q_ref| (t <= 1 s) {err_peer:.2e}  "
          f"max |E - E0| {drift_peer:.2e} J")
    print(f"   ratio: {t_peer / t_ours:.1f}x faster (goal 5x); error ratio "
          f"{err_ours / err_peer:.2f}, energy-drift ratio {drift_ours / drift_peer:.2f} "
          f"(<= 1: no less accurate)")
    return t_peer / t_ours


def _energy(robot):
    """E(q, q̇) = ½ q̇ᵀ D q̇ + P(q), the same function for both trajectories."""
    from robodyn.sim.kinematics import Kinematics
    num, kin = robot.compile(), Kinematics(robot)

    def energy(q, qd):
        D = num.mass_matrix(np.ascontiguousarray(q))
        return 0.5 * np.einsum("mi,mij,mj->m", qd, D, qd) + kin.potential_energy(q)
    return energy


# -- 2. rollouts ---------------------------------------------------------------------
def ur5_urdf() -> Path:
    return (Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share" /
            "example-robot-data" / "robots" / "ur_description" / "urdf" / "ur5_robot.urdf")


def mujoco_ur5(dt):
    import mujoco
    text = re.sub(r"<visual>.*?</visual>|<collision>.*?</collision>", "",
                  ur5_urdf().read_text(), flags=re.S)
    m = mujoco.MjModel.from_xml_string(text)
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_LIMIT
    m.dof_damping[:] = 0.0
    m.opt.timestep = dt
    return m


def rollouts(N, repeat):
    import mujoco
    from mujoco import rollout as mj_rollout
    steps, dt = 1000, 1e-3
    m = mujoco_ur5(dt)
    d = mujoco.MjData(m)
    rng = np.random.default_rng(0)
    q0 = rng.uniform(-1, 1, (N, 6))
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    init = np.zeros((N, mujoco.mj_stateSize(m, spec)))
    for i in range(N):
        mujoco.mj_resetData(m, d)
        d.qpos[:] = q0[i]
        mujoco.mj_getState(m, d, init[i], spec)
    ur5 = robodyn.load("ur5_urdf")
    check = robodyn.rollout(ur5, q0[:4], steps=steps, dt=dt)
    state, _ = mj_rollout.rollout(m, d, init[:4], None, nstep=steps)
    agree = np.abs(check.q[:, 1:] - state[:, :, 1:7]).max()
    print(f"2. UR5 URDF, RK4, dt 1 ms, {N} rollouts x {steps} steps "
          f"(robodyn and MuJoCo agree to {agree:.1e} over 1000 steps)")
    ratios = {}
    for threads in (1, 2):
        datas = [mujoco.MjData(m) for _ in range(threads)]
        t_mj, _ = best(lambda: mj_rollout.rollout(m, datas if threads > 1 else datas[0], init,
                                                  None, nstep=steps), repeat)
        t_rd, _ = best(lambda: robodyn.rollout(ur5, q0, steps=steps, dt=dt, threads=threads),
                       repeat)
        ratios[threads] = t_mj / t_rd
        print(f"   {threads} thread(s): robodyn.rollout {N * steps / t_rd / 1e6:6.2f} M steps/s, "
              f"mujoco.rollout {N * steps / t_mj / 1e6:6.3f} M steps/s: "
              f"{t_mj / t_rd:.1f}x (goal 10x)")
    return ratios


# -- 3. sweep -------------------------------------------------------------------------
def sweeps():
    from dask.distributed import Client, LocalCluster
    base = {"controller": "computed-torque", "trajectory": "quintic",
            "target": [0.8, -0.3, 0.5, 0.6, -0.4, 0.7], "duration": 5.0, "rate": 100,
            "method": "DOP853", "rtol": 1e-11, "atol": 1e-13}
    params = {"kp": "25:400:4", "kd": "10,20,40", "target_1": "0.4,0.8"}
    times, tables = {}, {}
    for workers in (1, 2):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0")
        client = Client(cluster)
        robodyn.sweep("puma560", params, base=base, client=client)          # warm up
        t0 = time.perf_counter()
        tables[workers] = robodyn.sweep("puma560", params, base=base, client=client)
        times[workers] = time.perf_counter() - t0
        client.close()
        cluster.close()
    same = tables[1].rows == tables[2].rows
    print(f"3. sweep of {len(tables[1])} runs (PUMA 560, computed torque along a quintic, 5 s, "
          f"DOP853 rtol 1e-11): 1 worker {times[1]:.2f} s, 2 workers {times[2]:.2f} s: "
          f"speed-up {times[1] / times[2]:.2f}x; tables identical: {same}")
    return times[1] / times[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--skip", nargs="*", default=[], choices=["single", "rollout", "sweep"])
    args = ap.parse_args()
    repeat = 2 if args.quick else 5
    print(f"load average before: {load()}  (CPUs: {os.cpu_count()})")
    out = {}
    if "single" not in args.skip:
        out["single"] = single(repeat)
    if "rollout" not in args.skip:
        out["rollout"] = rollouts(64 if args.quick else 256, repeat)
    if "sweep" not in args.skip:
        out["sweep"] = sweeps()
    print(f"load average after: {load()}")
    if "single" in out and "rollout" in out:
        print(f"ratios: simulate {out['single']:.1f}x Pinocchio + solve_ivp; rollout "
              f"{out['rollout'][1]:.1f}x (1 thread) / {out['rollout'][2]:.1f}x (2 threads) "
              f"mujoco.rollout" + (f"; sweep 1 -> 2 workers {out['sweep']:.2f}x"
                                   if "sweep" in out else ""))


if __name__ == "__main__":
    main()
