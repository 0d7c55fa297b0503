"""Simulation, control, Cartesian dynamics and pictures of the arm.

    >>> import robodyn
    >>> from robodyn.sim import control, trajectory
    >>> robot = robodyn.load("rr_planar")
    >>> ref = trajectory.quintic([0, 0], [1.0, -0.5], 2.0)
    >>> num = robodyn.sim.JacobianDynamics(robot)
    >>> ctl = control.ComputedTorque(num, kp=100, kd=20, reference=ref)
    >>> result = robodyn.simulate(num, ctl, duration=3.0, rate=100)
    >>> result.to_csv("trajectory.csv")

Modules: kinematics (frames, Jacobians), dynamics (the simulator's plant
model), cartesian (τ = Jᵀ F, Λ, μ, p), trajectory, control, integrate
(`simulate`), plots and animate (Matplotlib; imported on use). The commands
`robodyn simulate | animate | wrench` are in robodyn.cli.
"""
from .cartesian import CartesianDynamics, joint_torques
from .control import (PD, PID, ComputedTorque, ConstantTorque, Controller, PDGravity,
                      scaled_model, wrong_model_computed_torque)
from .dynamics import JacobianDynamics
from .integrate import SimulationResult, simulate
from .kinematics import Kinematics
from .trajectory import Setpoint, Trajectory, cubic, lspb, make_trajectory, quintic, via_points

__all__ = ["simulate", "SimulationResult", "Kinematics", "JacobianDynamics",
           "CartesianDynamics", "joint_torques", "Controller", "ConstantTorque", "PD",
           "PDGravity", "PID", "ComputedTorque", "scaled_model", "wrong_model_computed_torque",
           "Trajectory", "Setpoint", "cubic", "quintic", "lspb", "via_points", "make_trajectory"]
