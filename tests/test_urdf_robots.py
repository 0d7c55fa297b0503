"""Every serial chain of every robot of example-robot-data, against Pinocchio's URDF parser.

Chains (see urdf_reference): every path from the root link to a leaf link, one
per distinct set of moving joints, with the leaf as `tip` (413 chains in the 66
files that have a moving joint: legs, arms, heads, every finger, wheels). For
each, `robodyn.robot.urdf` builds the modified-DH robot from the whole file and
`pinocchio.buildModelFromXML` reads the file cut down to that chain (the path
plus its rigidly attached side branches); their τ (RNEA), D (CRBA) and q̈
(ABA) must agree at random states.

τ and D: relative 1e-12 of the largest entry. What remains (≤ 4e-13) has two
sources, both chosen: angles within 1e-12 rad of k π/2 are read as k π/2 by
robodyn and as written by Pinocchio (anymal_c and kinova write π as
3.14159265359, 2.1e-13 off), and axes within 1e-9 rad of parallel are taken as
parallel (centauro's legs are 2e-13 rad off; exact DH would put their common
normal 1e12 m away, where double precision has no digits left). With
`angle_tolerance=0` the first source goes and the largest difference is 1e-13.

q̈ (ABA) for torques τ: robodyn's q̈ must satisfy Pinocchio's equations of
motion, |D q̈ + h - τ| ≤ 1e-12 (|D| |q̈| + |h| + |τ|) (the backward error, which
conditioning does not touch), and q̈ itself must agree to relative 1e-12 times
κ = |D⁻¹| (|D| |q̈| + |τ| + |h|) / |q̈| (2-norms, Pinocchio's numbers), the
standard bound for a perturbed linear system. κ is large for hands and wrists
(tiny link inertias next to an arm's: 143 chains above 1e3, up to 7e6), yet the
measured q̈ differences stay below 1e-12 in all chains but icub's imu_frame
(2.3e-11, κ 6.9e6). Chains whose D is singular (romeo_laas_small's grippers end
in massless links) have no forward dynamics: checked for τ and D only.

Refusals are part of the check: a chain is refused exactly when the file says
something robodyn cannot model, read here from the XML independently — two
moving joints of the chain driven by one joint through <mimic> (pr2, romeo,
talos, tiago_pro grippers), or a link of the chain whose inertia is not positive
semi-definite (romeo_laas_small's hip). Links that break only the triangle
inequality (allegro, alex, romeo, pr2, hyq) are refused with a message that names
the opt-out, and the chain is then compared with `triangle_inequality=False`.
"""
from __future__ import annotations

import numpy as np
import pytest

from robodyn.numeric import RecursiveNumeric, rnea
from robodyn.robot.parse import RobotFileError
from robodyn.robot.urdf import load_urdf, read_urdf, urdf_robot

from robots_random import random_states
from urdf_reference import (chain_to, erd_file, erd_robots_folder, erd_urdfs, link_inertias, pin_chain,
                            serial_chains)

RTOL = 1e-12
SINGULAR = 1e13          # cond(D) beyond which a chain has no forward dynamics to compare


def assert_close(actual, expected, rtol=RTOL, what=""):
    expected = np.asarray(expected, dtype=float)
    scale = float(np.abs(expected).max()) or 1.0
    err = float(np.abs(np.asarray(actual) - expected).max()) / scale
    assert err <= rtol, f"{what}: relative difference {err:.2e} > {rtol:.0e}"


def inertia_problems(chain):
    """link -> 'psd' or 'triangle' for the chain's links the file gives impossible inertias."""
    out = {}
    for name, (mass, inertia) in link_inertias(chain).items():
        eig = np.linalg.eigvalsh(inertia)
        tol = 1e-12 * max(1.0, float(np.abs(eig).max()))
        e1, e2, e3 = sorted(eig)
        if e1 < -tol:
            out[name] = "psd"
        elif mass > 0 and e1 + e2 < e3 - tol:
            out[name] = "triangle"
    return out


def expected_refusal(chain, problems, triangle: bool):
    if chain.coupled:
        return "mimic"
    if any(p == "psd" for p in problems.values()):
        return "psd"
    if triangle and problems:
        return "triangle"
    return None


def check_refusal(exc: RobotFileError, chain, problems, kind):
    msg = str(exc)
    assert msg.startswith(str(chain.path)), msg
    if kind == "mimic":
        first, second = chain.coupled
        assert "mimic" in msg and f"'{first}'" in msg and f"'{second}'" in msg, msg
        assert "link '" in msg, msg
    else:
        named = [link for link, p in problems.items() if f"link '{link}'" in msg]
        assert named, msg
        assert ("positive semi-definite" if kind == "psd" else "triangle") in msg, msg
        if kind == "triangle":
            assert "triangle_inequality=False" in msg, msg


def fd_amplification(D, qdd, tau, h) -> float:
    """κ: how much a relative change of D, τ or h can grow in the solution q̈ of D q̈ = τ - h."""
    x = float(np.linalg.norm(qdd)) or 1.0
    return float(np.linalg.norm(np.linalg.inv(D), 2)
                 * (np.linalg.norm(D, 2) * x + np.linalg.norm(tau) + np.linalg.norm(h)) / x)


def compare_chain(robot, chain, seed: int) -> dict:
    """τ, D and q̈ of `robot` against Pinocchio's model of `chain`; returns what was measured."""
    assert robot.n == len(chain.joints), chain.id
    ref = pin_chain(chain)
    num = RecursiveNumeric(robot)
    q, qd, qdd = random_states(seed, robot.n, 2)
    tau = rnea(num.chain, q, qd, qdd)
    D = num.mass_matrix(q)
    tau_fd = qd[::-1] * 3.0 - 1.0                          # any torques
    kappa, singular = 0.0, False
    for k in range(len(q)):
        assert_close(tau[k], ref.rnea(q[k], qd[k], qdd[k]), what=f"{chain.id}: tau")
        D_p = ref.mass_matrix(q[k])
        assert_close(D[k], D_p, what=f"{chain.id}: D")
        if np.linalg.cond(D_p) > SINGULAR:
            singular = True
            continue
        mine = num.forward_dynamics(q[k], qd[k], tau_fd[k])
        expected = ref.forward_dynamics(q[k], qd[k], tau_fd[k])
        h = ref.rnea(q[k], qd[k], np.zeros(robot.n)) + ref.friction(qd[k])
        # backward: robodyn's q̈ satisfies Pinocchio's equations of motion to 1e-12
        residual = float(np.linalg.norm(D_p @ mine + h - tau_fd[k]))
        size = float(np.linalg.norm(D_p, 2) * np.linalg.norm(mine) + np.linalg.norm(h)
                     + np.linalg.norm(tau_fd[k]))
        assert residual <= RTOL * size, f"{chain.id}: D q̈ + h - τ = {residual / size:.1e}"
        # forward: q̈ itself, within what the conditioning of D q̈ = τ - h allows
        kap = fd_amplification(D_p, expected, tau_fd[k], h)
        kappa = max(kappa, kap)
        assert_close(mine, expected, rtol=RTOL * max(1.0, kap),
                     what=f"{chain.id}: forward dynamics (kappa {kap:.1e})")
    return {"kappa": kappa, "singular": singular}


def check_file(path, seed=7) -> dict:
    urdf = read_urdf(path)
    counts = {"chains": 0, "compared": 0, "refused": 0, "triangle": 0, "singular": 0}
    for k, chain in enumerate(serial_chains(path)):
        counts["chains"] += 1
        problems = inertia_problems(chain)
        options = {}
        for triangle in (True, False):
            kind = expected_refusal(chain, problems, triangle)
            try:
                robot = urdf_robot(urdf, chain.tip, triangle_inequality=triangle)
            except RobotFileError as exc:
                assert kind is not None, f"{chain.id}: refused: {exc}"
                check_refusal(exc, chain, problems, kind)
                if kind != "triangle":
                    counts["refused"] += 1
                    robot = None
                    break
                counts["triangle"] += 1
                continue
            assert kind is None, f"{chain.id}: accepted although the file has a {kind} problem"
            options["triangle"] = triangle
            break
        if robot is None:
            continue
        assert robot.validate == ({} if options["triangle"] else {"triangle_inequality": False})
        measured = compare_chain(robot, chain, seed + k)
        counts["compared"] += 1
        counts["singular"] += measured["singular"]
    return counts


# -- the sweep ------------------------------------------------------------------------
ALL = [str(p.relative_to(erd_robots_folder())) for p in erd_urdfs()]


@pytest.mark.slow
@pytest.mark.parametrize("relative", ALL)
def test_every_chain_against_pinocchio(relative):
    path = erd_robots_folder() / relative
    counts = check_file(path)
    assert counts["chains"] == counts["compared"] + counts["refused"]
    # without a tip: a serial file loads as its one chain; a tree asks for a tip
    chains = serial_chains(path)
    try:
        robot = load_urdf(path, triangle_inequality=False)
    except RobotFileError as exc:
        if "tip" not in str(exc):
            assert any(c.coupled for c in chains) or "positive semi-definite" in str(exc), exc
    else:
        assert [j.name for j in robot.joints] == list(max((c.joints for c in chains), key=len))


def test_the_sweep_covers_every_robot_and_chain():
    """66 files with moving joints, 413 chains; the chain enumeration itself is plain XML."""
    assert len(ALL) == 66
    assert sum(len(serial_chains(erd_robots_folder() / r)) for r in ALL) == 413


# -- the issue's robots, in the fast suite --------------------------------------------
# refused before (7 of them: the ground body or a dropped branch was validated) and matched
# only to ~1e-10 before (angles within 1e-9 of k π/2 were snapped)
ISSUE_CHAINS = [
    ("tiago.urdf", "arm_tool_link"), ("tiago_no_hand.urdf", "wrist_ft_tool_link"),
    ("pr2.urdf", "r_gripper_palm_link"), ("romeo_small.urdf", "r_gripper"),
    ("b1-z1.urdf", "gripperMover"), ("anymal-kinova.urdf", "j2s6s200_end_effector"),
    ("go1.urdf", "FL_foot"),
    ("ur3_robot.urdf", "ee_link"), ("ur5_robot.urdf", "ee_link"), ("ur10_robot.urdf", "ee_link"),
    ("kinova.urdf", "j2s6s200_end_effector"), ("baxter.urdf", "left_hand_link"),
    ("so101.urdf", "gripper_frame_link"), ("icub.urdf", "r_gripper"),
    ("borinot_flying_arm_2.urdf", "flying_arm_2__ee"),
]


@pytest.mark.parametrize("name, tip", ISSUE_CHAINS, ids=[f"{n}:{t}" for n, t in ISSUE_CHAINS])
def test_issue_chains_against_pinocchio(name, tip):
    path = erd_file(name)
    chain = chain_to(path, tip)
    robot = load_urdf(path, tip=chain.tip, triangle_inequality=not inertia_problems(chain))
    compare_chain(robot, chain, seed=3)
