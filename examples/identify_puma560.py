"""Identification end to end: excite the PUMA 560, measure it with noise, identify, compare.

    .venv/bin/python examples/identify_puma560.py [OUT]      (default out/identify_puma560)

1. The truth: the PUMA 560 of the library, made physical (Corke's link 3 tensor
   breaks the triangle inequality and link 1 has no mass) and given viscous
   and Coulomb friction.
2. `robodyn excite`'s design: a Fourier trajectory minimising cond(W_b).
3. "Measurement": the truth's torques along it (robodyn's inverse dynamics), positions
   quantised like a 17-bit encoder with 1e-4 rad jitter, 1 % torque noise; no
   velocities, no accelerations.
4. `robodyn.identify` from the library's (wrong, unphysical) file, then the identified
   file predicts a trajectory it never saw; the errors are printed.
"""
from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

import numpy as np
import sympy as sp

import robodyn
from robodyn.identify import base_parameters
from robodyn.identify.excitation import FourierTrajectory, design, sampled
from robodyn.identify.output import write_identification
from robodyn.robot.model import Link

RATE, DURATION = 200.0, 10.0
VISCOUS = [1.5, 1.2, 0.9, 0.2, 0.2, 0.1]
COULOMB = [3.0, 2.5, 1.8, 0.4, 0.3, 0.2]


def truth_robot():
    puma = robodyn.load("puma560").subs()
    joints = []
    for i, j in enumerate(puma.joints):
        link = j.link
        if i == 0:             # a massive link 1 with a rigid body's tensor
            link = Link(sp.Float(10.0), link.com, sp.ImmutableMatrix.diag(0.2, 0.35, 0.2))
        if i == 2:             # Izz3 so that 0.066 + Izz3 ≥ 0.086
            link = Link(link.mass, link.com, sp.ImmutableMatrix.diag(0.066, 0.086, 0.03))
        joints.append(dataclasses.replace(j, link=link, viscous=sp.Float(VISCOUS[i]),
                                          coulomb=sp.Float(COULOMB[i])))
    return dataclasses.replace(puma, joints=tuple(joints), validate={}, values={})


def nominal_robot():
    """What the engineer starts from: the library file plus a guess of friction."""
    puma = robodyn.load("puma560")
    joints = tuple(dataclasses.replace(j, viscous=sp.Float(0.5), coulomb=sp.Float(0.5))
                   for j in puma.joints)
    return dataclasses.replace(puma, joints=joints)


def main(out: Path) -> int:
    truth, nominal = truth_robot(), nominal_robot()
    base = base_parameters(nominal, exact=False)
    print(f"{base.count} base parameters ({len(base.standard_names)} standard)")
    t0 = time.perf_counter()
    lower, upper = np.full(6, -2.5), np.full(6, 2.5)
    traj, cond = design(nominal, DURATION, 5, 0.1, lower, upper, np.full(6, 2.0),
                        maxiter=25, base=base)
    print(f"excitation: cond(W_b) = {cond:.4g} ({time.perf_counter() - t0:.1f} s)")
    clean, qdd = sampled(truth, traj, DURATION, RATE)
    rng = np.random.default_rng(0)
    step = 2 * np.pi / 2 ** 17
    q = np.round((clean.q + rng.normal(0, 1e-4, clean.q.shape)) / step) * step
    tau = clean.tau + 0.01 * np.std(clean.tau, axis=0) * rng.normal(size=clean.tau.shape)
    out.mkdir(parents=True, exist_ok=True)
    measured = dataclasses.replace(clean, q=q, tau=tau)
    measured.to_csv(out / "measured.csv")

    result = robodyn.identify(nominal, out / "measured.csv", base=base)
    write_identification(result, out / "identified", "measured.csv",
                         [j.name for j in nominal.joints],
                         header="PUMA 560 identified from noisy simulated data")
    identified = robodyn.load(out / "identified" / "identified.yaml")
    print(f"identify: {result.wall_time:.2f} s for {len(clean.t)} samples; fit error "
          f"{result.relative_error():.3g}; {result.notes[-1]}")

    # a validation trajectory it never saw
    rng = np.random.default_rng(42)
    other = FourierTrajectory(rng.uniform(-0.5, 0.5, 6), rng.uniform(-0.4, 0.4, (6, 5)),
                              rng.uniform(-0.4, 0.4, (6, 5)), 0.1)
    t = np.arange(0, 10, 1 / RATE)
    qv, qdv, qddv = other.evaluate(t)
    tau_true = truth.numeric().inverse_dynamics(qv, qdv, qddv)
    for label, robot in (("library file", nominal), ("identified", identified)):
        tau_hat = robot.numeric().inverse_dynamics(qv, qdv, qddv)
        err = np.linalg.norm(tau_hat - tau_true) / np.linalg.norm(tau_true)
        print(f"validation torque error, {label:>12}: {err:.3%}")
    for name, got, want in (("viscous", [float(j.viscous) for j in identified.joints], VISCOUS),
                            ("coulomb", [float(j.coulomb) for j in identified.joints], COULOMB)):
        print(f"{name}: identified {np.round(got, 3).tolist()}, true {want}")
    true_base = base.K @ truth.standard_parameters()[1]
    wls = robodyn.identify(nominal, out / "measured.csv", base=base, method="wls")
    z = np.abs(wls.base_values - true_base) / wls.base_std
    print(f"WLS base parameters within 1 / 2 standard deviations of the truth: "
          f"{np.mean(z <= 1):.0%} / {np.mean(z <= 2):.0%}")
    print(f"written: {out}/measured.csv, {out}/identified/")
    return 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out/identify_puma560")))
