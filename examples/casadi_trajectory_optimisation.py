"""Minimum-torque point-to-point motion of the book's RR arm with CasADi's Opti (multiple shooting).

    .venv/bin/python examples/casadi_trajectory_optimisation.py

robodyn's forward dynamics as a casadi.Function (robot.casadi()) is the model of
each RK4 shooting step; IPOPT (shipped with casadi) solves the problem.
"""
import casadi as ca
import numpy as np

import robodyn


def solve(steps: int = 40, duration: float = 1.0, target=(np.pi / 2, 0.0)) -> dict:
    robot = robodyn.load("rr_planar")
    fd = robot.casadi().forward_dynamics
    n, dt = robot.n, duration / steps
    opti = ca.Opti()
    X = opti.variable(2 * n, steps + 1)            # [q; qd] at each knot
    U = opti.variable(n, steps)                    # torque on each interval

    def f(x, u):
        return ca.vertcat(x[n:], fd(x[:n], x[n:], u))

    for k in range(steps):                         # RK4 shooting constraints
        x, u = X[:, k], U[:, k]
        k1 = f(x, u)
        k2 = f(x + dt / 2 * k1, u)
        k3 = f(x + dt / 2 * k2, u)
        k4 = f(x + dt * k3, u)
        opti.subject_to(X[:, k + 1] == x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4))
    opti.subject_to(X[:, 0] == 0)
    opti.subject_to(X[:n, -1] == ca.DM(target))
    opti.subject_to(X[n:, -1] == 0)
    opti.minimize(ca.sumsqr(U) * dt)
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes"})
    sol = opti.solve()
    x = np.array(sol.value(X))
    return {"q": x[:n].T, "qd": x[n:].T, "tau": np.array(sol.value(U)).reshape(n, steps).T,
            "dt": dt}


if __name__ == "__main__":
    result = solve()
    peak = np.abs(result["tau"]).max(axis=0)
    print(f"rr_planar to (pi/2, 0) in 1 s: peak torques {peak[0]:.3f} N m, {peak[1]:.3f} N m")
