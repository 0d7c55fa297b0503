"""robodyn.simulate and the controllers, each against an independently derived value.

- energy conservation of the unforced, frictionless PUMA 560;
- free fall of the textbook's RR arm against an integration of the book's own
  closed-form equations (eqs. 1.5.18-19 with the values of example 1.5.1, typed
  in below as plain NumPy);
- computed torque with the exact model tracks a quintic (the error dynamics
  ë + Kd ė + Kp e = 0 start at rest at zero);
- computed torque with masses ×1.5 in its model: the steady-state error theory
  predicts, D̂ Kp e = G − Ĝ;
- PD + gravity compensation settles a 3-joint arm on its set-point;
- PD alone settles at the fixed point q = q_d − Kp⁻¹ G(q) (solved here with
  scipy.optimize), i.e. e = Kp⁻¹ G(q) at the final pose;
- PID with anti-windup; torque limits; joint limits (stop and clamp, with the
  impact law); Coulomb friction smoothing against the analytic deceleration;
  the power balance E(T) − E(0) = ∫ q̇ᵀ (τ − b) dt.
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

import robodyn
from robodyn.numeric import RecursiveNumeric
from robodyn.sim import (PD, PID, ComputedTorque, ConstantTorque, Controller, Kinematics,
                         PDGravity, quintic, simulate, wrong_model_computed_torque)
from robodyn.sim.control import scaled_model

ROOT = Path(__file__).resolve().parents[1]
RR = ROOT / "examples" / "rr_planar.yaml"


def arm3():
    """A 3-joint arm: the PUMA 560's waist, shoulder and elbow (gravity on joints 2, 3)."""
    puma = robodyn.load("puma560")
    return replace(puma, joints=puma.joints[:3], name="PUMA 560 arm (joints 1-3)")


def one_link(gravity, coulomb=0.0, viscous=0.0):
    return robodyn.from_dict({
        "name": "one link", "convention": "modified", "gravity": gravity,
        "joints": [{"name": "th", "type": "revolute",
                    "friction": {"coulomb": coulomb, "viscous": viscous},
                    "link": {"mass": 1.0, "com": [0.5, 0, 0], "inertia": [0.0, 0.02, 0.02]}}]})


# -- energy ------------------------------------------------------------------------------
@pytest.mark.slow
def test_unforced_frictionless_puma_conserves_energy():
    """5 s of free motion from rest: |E(t) − E(0)| ≤ 1e-6 of the energy that changes form.

    "Relative" is taken against the largest kinetic energy reached (≈ 20 J here):
    the potential energy has an arbitrary zero, so |E(0)| is no scale. With DOP853
    at rtol = atol = 1e-10 the observed drift is ~1e-10 relative; 1e-6 is the
    acceptance bound, orders above it, while a wrong sign or a missing term in D, C,
    G or P shows up at O(1).
    """
    puma = robodyn.load("puma560")
    assert all(j.coulomb == 0 and j.viscous == 0 for j in puma.subs().joints)
    res = simulate(puma, None, duration=5.0, rate=100, q0=[0.0, -0.6, 0.9, 0.3, -0.4, 0.2],
                   method="DOP853", rtol=1e-10, atol=1e-10, friction=False)
    assert res.status == "done" and res.t[-1] == pytest.approx(5.0)
    assert res.kinetic.max() > 5.0                                # it really moved
    drift = np.abs(res.energy - res.energy[0]).max() / res.kinetic.max()
    assert drift < 1e-6
    np.testing.assert_array_equal(res.tau, 0.0)


# -- the book's RR arm -----------------------------------------------------------------------
def rr_book_rhs(t, y, l1=0.4, l2=0.3, m1=2.0, m2=1.2, g=9.81):
    """Eqs. 1.5.18-19 of the book (example 1.5.1, textbook-notes.md errata), τ = 0."""
    th1, th2, w1, w2 = y
    c1, c2, s2, c12 = np.cos(th1), np.cos(th2), np.sin(th2), np.cos(th1 + th2)
    D11 = m1 * l1 ** 2 + m2 * (l1 ** 2 + l2 ** 2 + 2 * l1 * l2 * c2)
    D12 = m2 * (l2 ** 2 + l1 * l2 * c2)
    D22 = m2 * l2 ** 2
    C1 = -m2 * l1 * l2 * s2 * (2 * w1 * w2 + w2 ** 2)
    C2 = m2 * l1 * l2 * s2 * w1 ** 2
    G1 = g * (m1 * l1 * c1 + m2 * l1 * c1 + m2 * l2 * c12)
    G2 = g * m2 * l2 * c12
    acc = np.linalg.solve([[D11, D12], [D12, D22]], [-C1 - G1, -C2 - G2])
    return [w1, w2, acc[0], acc[1]]


def test_rr_free_fall_matches_the_books_equations():
    q0 = np.array([0.3, 0.5])
    res = simulate(robodyn.load(RR), None, duration=2.0, rate=50, q0=q0, method="DOP853",
                   rtol=1e-11, atol=1e-12)
    ref = solve_ivp(rr_book_rhs, (0, 2.0), [*q0, 0, 0], t_eval=res.t, method="DOP853",
                    rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(res.q, ref.y[:2].T, atol=1e-7)
    np.testing.assert_allclose(res.qd, ref.y[2:].T, atol=1e-6)
    assert np.ptp(res.q[:, 0]) > 1.0                              # a real swing


def test_simulate_accepts_any_numeric_model():
    """Robot, RecursiveNumeric and the compiled closed form (SymbolicNumeric) agree."""
    robot = robodyn.load(RR)
    kw = dict(duration=0.5, rate=20, q0=[0.3, 0.5], rtol=1e-10, atol=1e-12, method="DOP853")
    a = simulate(robot, **kw)
    b = simulate(RecursiveNumeric(robot), **kw)
    c = simulate(robot.derive().numeric(), **kw)
    d = simulate(str(RR), **kw)                                   # a file name works too
    for other in (b, c, d):
        np.testing.assert_allclose(other.q, a.q, atol=1e-8)
        np.testing.assert_allclose(other.energy, a.energy, atol=1e-8)


# -- controllers -----------------------------------------------------------------------------
def test_computed_torque_tracks_a_quintic():
    puma = robodyn.load("puma560")
    num = puma.compile()
    ref = quintic(np.zeros(6), [0.8, -0.5, 0.6, 1.0, -0.7, 0.9], 2.0)
    ctl = ComputedTorque(num, kp=100, kd=20, reference=ref)
    res = simulate(num, ctl, duration=2.2, rate=50, rtol=1e-9, atol=1e-11)
    assert np.abs(res.error).max() < 1e-6
    np.testing.assert_allclose(res.qref[-1], [0.8, -0.5, 0.6, 1.0, -0.7, 0.9])
    # the torque is the inverse dynamics of the reference (independent RNEA)
    tau_ref = RecursiveNumeric(puma).inverse_dynamics(res.qref, res.qdref, res.qddref)
    np.testing.assert_allclose(res.tau, tau_ref, atol=1e-4 * np.abs(tau_ref).max())


def test_computed_torque_with_a_wrong_model():
    """Masses ×1.5 in the model: bounded tracking, and at rest D̂ Kp e = G − Ĝ = −0.5 G."""
    robot = arm3()
    target = np.array([0.4, 0.5, -0.6])
    ref = quintic(np.zeros(3), target, 1.5)
    kp, kd = 144.0, 24.0
    ctl = wrong_model_computed_torque(robot, kp, kd, ref, mass_scale=1.5)
    assert ctl.name == "computed-torque-wrong"
    res = simulate(robot, ctl, duration=3.0, rate=50, rtol=1e-8, atol=1e-10)
    err = np.abs(res.error).max()
    assert 1e-3 < err < 0.2                      # exact model: < 1e-6 (test above)
    # steady state from theory (the model's D̂ and the plant's G, both from RNEA)
    qf = res.q[-1]
    G = RecursiveNumeric(robot).gravity(qf)
    D_hat = RecursiveNumeric(scaled_model(robot, 1.5)).mass_matrix(qf)
    e_theory = np.linalg.solve(kp * D_hat, G - 1.5 * G)
    np.testing.assert_allclose(res.error[-1], e_theory, atol=1e-5)
    assert np.abs(res.qd[-1]).max() < 1e-4


def pd_gains(robot, q, omega=12.0):
    d = np.diag(RecursiveNumeric(robot).mass_matrix(q))
    return omega ** 2 * d, 2 * omega * d


def test_pd_gravity_compensation_settles_on_the_setpoint():
    robot = arm3()
    target = np.array([0.5, -0.4, 0.8])
    kp, kd = pd_gains(robot, target)
    ctl = PDGravity(robot.compile(), kp, kd, target)
    res = simulate(robot, ctl, duration=3.0, rate=50)
    assert np.abs(res.q[-1] - target).max() < 1e-3
    assert np.abs(res.error[0] - target).max() == 0                 # a step from 0
    assert res.controller == "pd-gravity"


def test_pd_leaves_the_steady_state_error_theory_predicts():
    """At rest Kp (q_d − q) = G(q): the error is Kp⁻¹ G(q) at the final pose."""
    robot = arm3()
    target = np.array([0.5, -0.4, 0.8])
    kp, kd = pd_gains(robot, target)
    res = simulate(robot, PD(kp, kd, target), duration=3.0, rate=50, rtol=1e-8, atol=1e-10)
    G = RecursiveNumeric(robot).gravity
    q_star = fsolve(lambda q: kp * (target - q) - G(q), target, xtol=1e-13)
    assert np.abs(target - q_star).max() > 0.05                       # a visible error
    np.testing.assert_allclose(res.q[-1], q_star, atol=1e-6)
    np.testing.assert_allclose(res.error[-1], G(res.q[-1]) / kp, atol=1e-6)


def test_pid_integral_removes_the_gravity_error():
    pend = one_link([0, -9.81, 0])
    target = np.array([0.6])
    ctl = PID(kp=40.0, ki=60.0, kd=8.0, reference=target)
    res = simulate(pend, ctl, duration=6.0, rate=50)
    assert abs(res.error[-1, 0]) < 1e-3
    # the integral state holds the gravity torque: I → G(q_d) = m g l cos q_d
    assert ctl.state[0] == pytest.approx(1.0 * 9.81 * 0.5 * np.cos(0.6), rel=1e-3)
    # PD alone would have kept e = G/kp
    pd = simulate(pend, PD(40.0, 8.0, target), duration=6.0, rate=50)
    assert abs(pd.error[-1, 0]) > 0.05


def test_pid_anti_windup_under_torque_saturation():
    """A turntable (no gravity) stepped 1 rad with |τ| ≤ 1. Without protection the integral
    winds up far beyond what the actuator can give and the arm needs > 8 s to settle
    within 0.01 rad; integral clamping and back-calculation settle within ~3 s."""
    table = one_link([0, 0, -9.81])
    kw = dict(kp=30.0, ki=30.0, kd=6.0, reference=[1.0], torque_limits=1.0)
    settle, peak = {}, {}
    for aw in (None, "clamp", "back-calculation"):
        ctl = PID(**kw, anti_windup=aw, i_limit=0.3 if aw == "clamp" else None)
        res = simulate(table, ctl, duration=8.0, rate=50, torque_limits=1.0)
        assert np.abs(res.tau).max() <= 1.0 + 1e-12
        assert (np.abs(res.tau) >= 1.0 - 1e-9).mean() > 0.1            # saturated for a while
        outside = np.nonzero(np.abs(res.error[:, 0]) > 0.01)[0]
        settle[aw] = res.t[outside[-1]] if outside.size else 0.0
        peak[aw] = np.abs(res.controller_state).max()
    assert settle[None] >= 7.9 and peak[None] > 10.0                  # wound up
    assert settle["clamp"] < 3.0 and peak["clamp"] <= 0.3 * 1.001     # (used value clipped)
    assert settle["back-calculation"] < 3.5 and peak["back-calculation"] < 0.6 * peak[None]
    with pytest.raises(ValueError, match="torque_limits"):
        PID(1, 1, 1, [0.0], anti_windup="back-calculation")


def test_torque_limits_and_a_constant_torque():
    robot = robodyn.load(RR)
    res = simulate(robot, ConstantTorque(2, [5.0, -3.0]), duration=0.5, rate=20,
                   torque_limits=[4.0, 10.0])
    np.testing.assert_array_equal(res.tau, np.tile([4.0, -3.0], (len(res.t), 1)))
    assert res.qref is None and res.error is None


# -- power balance and friction ------------------------------------------------------------------
def test_power_balance_with_friction_and_control():
    """E(T) − E(0) = ∫ q̇ᵀ (τ − b_s(q̇)) dt, b_s the smoothed friction, on a 3-joint random arm."""
    from robots_random import random_robot_dict
    robot = robodyn.from_dict(random_robot_dict(3, types="RPR", convention="standard"))
    eps = 0.05
    kin = Kinematics(robot)
    Fv, Fc = kin.viscous, kin.coulomb
    assert Fc.min() > 0 and Fv.min() > 0
    ctl = PD(20.0, 1.0, [0.5, 0.1, -0.5])
    res = simulate(robot, ctl, duration=1.0, rate=1000, rtol=1e-10, atol=1e-12, method="DOP853",
                   friction_epsilon=eps, qd0=[1.0, -0.5, 2.0])
    power = np.einsum("mi,mi->m", res.qd, res.tau - (Fv * res.qd + Fc * np.tanh(res.qd / eps)))
    work = np.concatenate(([0.0], np.cumsum((power[1:] + power[:-1]) / 2 * np.diff(res.t))))
    scale = np.abs(res.energy - res.energy[0]).max()
    np.testing.assert_allclose(res.energy - res.energy[0], work, atol=1e-4 * scale)


def test_coulomb_friction_smoothing_against_the_analytic_stop():
    """One link about a vertical axis, Coulomb friction F_c, spun at ω0: ω(t) = ω0 − F_c t / I,
    stopping at t* = I ω0 / F_c (the smoothed law equals sign() to 1e-9 for |ω| > 11 ε)."""
    table = one_link([0, 0, -9.81], coulomb=0.3)
    inertia = 0.02 + 1.0 * 0.5 ** 2                    # about the joint axis
    w0 = 2.0
    t_stop = inertia * w0 / 0.3
    for method, eps in (("RK45", 1e-2), ("Radau", 1e-4)):
        res = simulate(table, None, duration=1.5 * t_stop, rate=100, qd0=[w0], method=method,
                       friction_epsilon=eps, rtol=1e-9, atol=1e-11)
        moving = res.t < t_stop - 11 * eps * inertia / 0.3 - 0.02
        np.testing.assert_allclose(res.qd[moving, 0], w0 - 0.3 * res.t[moving] / inertia,
                                   atol=1e-6)
        after = res.t > t_stop + 0.2
        assert np.abs(res.qd[after, 0]).max() < 2 * eps
        # the angle turned: ω0² I / (2 F_c), up to the creep inside the smoothing band
        assert res.q[-1, 0] == pytest.approx(w0 ** 2 * inertia / (2 * 0.3), abs=20 * eps)


# -- joint limits ----------------------------------------------------------------------
def test_joint_limit_stop_at_the_crossing_time():
    q0 = np.array([0.3, 0.5])
    limit = 1.2                                        # the elbow folds up past this
    res = simulate(robodyn.load(RR), None, duration=2.0, rate=50, q0=q0, method="DOP853",
                   rtol=1e-11, atol=1e-12, joint_limits=[[-np.inf, np.inf], [-np.inf, limit]])
    assert res.status == "joint limit"
    assert "theta2" in res.message and "upper" in res.message

    def hit(t, y):
        return y[1] - limit
    hit.terminal = True
    ref = solve_ivp(rr_book_rhs, (0, 2.0), [*q0, 0, 0], method="DOP853", rtol=1e-11,
                    atol=1e-12, events=hit)
    t_hit = ref.t_events[0][0]
    assert res.t[-1] == pytest.approx(t_hit, abs=1e-8)
    assert res.q[-1, 1] == pytest.approx(limit, abs=1e-9)
    assert np.all(res.q[:-1, 1] < limit)
    assert res.events[0]["joint"] == "theta2"


def test_joint_limit_clamp_inelastic_stop_and_release():
    """The elbow of the falling RR arm between hard stops at ±0.3 rad."""
    robot = robodyn.load(RR)
    limit = 0.3
    res = simulate(robot, None, duration=1.5, rate=200, q0=[0.0, 0.0], method="DOP853",
                   rtol=1e-11, atol=1e-12, joint_limits={"theta2": (-limit, limit)},
                   limit_mode="clamp")
    assert res.status == "done" and res.t[-1] == pytest.approx(1.5)
    assert np.abs(res.q[:, 1]).max() <= limit + 1e-9
    hit, release, hit2 = res.events[:3]
    assert (hit["event"], hit["limit"], release["event"]) == ("hit (locked)", "upper", "release")
    assert hit2["limit"] == "lower" and hit["t"] < release["t"] < hit2["t"]
    # the impact: D (q̇⁺ − q̇⁻) is an impulse on joint 2 only, and q̇⁺_2 = 0
    D = RecursiveNumeric(robot).mass_matrix(hit["q_all"])
    jump = D @ (np.array(hit["qd_after"]) - np.array(hit["qd_before"]))
    assert hit["qd_after"][1] == 0.0 and hit["q_all"][1] == limit and hit["qd_before"][1] > 0
    assert abs(jump[0]) < 1e-12 * abs(jump[1])
    # energy: lost in the impact, conserved while locked and after the release (no friction)
    E0 = res.energy[0]
    before = res.t < hit["t"]
    between = (res.t > hit["t"]) & (res.t < hit2["t"])
    np.testing.assert_allclose(res.energy[before], E0, atol=1e-8)
    assert res.energy[between].max() < E0 - 1e-3
    np.testing.assert_allclose(res.energy[between], res.energy[between][0], atol=1e-8)
    locked = (res.t > hit["t"]) & (res.t < release["t"])
    assert locked.sum() > 3
    np.testing.assert_allclose(res.q[locked, 1], limit, atol=1e-12)
    np.testing.assert_allclose(res.qd[locked, 1], 0.0, atol=1e-12)
    # released when the stop would have to pull: the elbow then moves off the stop
    after = (res.t > release["t"]) & (res.t < hit2["t"])
    assert np.all(res.q[after, 1] < limit)


# -- interfaces ----------------------------------------------------------------------
def test_custom_controllers_and_csv(tmp_path):
    class Spring(Controller):
        name = "spring"

        def torque(self, t, q, qd):
            return -20.0 * q - 2.0 * qd

    class Duck:                                         # no base class needed
        def torque(self, t, q, qd):
            return np.zeros(2)

    robot = robodyn.load(RR)
    res = simulate(robot, Spring(), duration=0.5, rate=10, q0=[0.2, 0.1])
    assert res.controller == "spring" and len(res.t) == 6
    res2 = simulate(robot, Duck(), duration=0.5, rate=10, q0=[0.2, 0.1])
    free = simulate(robot, None, duration=0.5, rate=10, q0=[0.2, 0.1])
    # the duck runs in SciPy, free motion in the C loop: the same method and steps, sums
    # in another order (round-off only)
    assert res2.engine == "scipy" and free.engine == "c"
    np.testing.assert_allclose(res2.q, free.q, rtol=1e-12, atol=1e-14)
    path = res.to_csv(tmp_path / "t.csv")
    header = path.read_text().splitlines()[0].split(",")
    assert header == ["t", "q_theta1", "q_theta2", "qd_theta1", "qd_theta2", "tau_theta1",
                      "tau_theta2", "energy"]
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_allclose(table[:, 1:3], res.q, rtol=1e-11)


def test_bad_arguments():
    robot = robodyn.load(RR)
    with pytest.raises(ValueError, match="outside its limits"):
        simulate(robot, None, q0=[0.0, 2.0], joint_limits=[[-1, 1], [-1, 1]])
    with pytest.raises(ValueError, match="method"):
        simulate(robot, None, method="Euler")
    with pytest.raises(ValueError, match="q0: expected 2 values"):
        simulate(robot, None, q0=[0.0])
    with pytest.raises(ValueError, match="duration"):
        simulate(robot, None, duration=-1)
    with pytest.raises(ValueError, match="limit_mode"):
        simulate(robot, None, limit_mode="bounce")
    with pytest.raises(ValueError, match="no joint 'elbow'"):
        simulate(robot, None, joint_limits={"elbow": (0, 1)})


def test_progress_bar_and_the_package_export(capsys):
    assert robodyn.simulate is simulate and "simulate" in robodyn.__all__
    res = robodyn.simulate(robodyn.load(RR), None, duration=0.3, rate=10, progress=True)
    err = capsys.readouterr().err
    assert "simulate [" in err and "100.0 %" in err and err.endswith("\n")
    assert res.status == "done"
    simulate(robodyn.load(RR), None, duration=0.3, rate=10)          # not a terminal: silent
    assert capsys.readouterr().err == ""
