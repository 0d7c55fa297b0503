"""Simulation, control, Cartesian dynamics and pictures of the arm.

    >>> import robodyn
    >>> from robodyn.sim import control, trajectory
    >>> robot = robodyn.load("rr_planar")
    >>> ref = trajectory.quintic([0, 0], [1.0, -0.5], 2.0)
    >>> num = robot.compile()                     # the plant: generated C
    >>> ctl = control.ComputedTorque(num, kp=100, kd=20, reference=ref)
    >>> result = robodyn.simulate(num, ctl, duration=3.0, rate=100)
    >>> result.to_csv("trajectory.csv")

    >>> rolls = robodyn.rollout(robot, q0s, steps=1000, dt=1e-3)   # (N, n) starts at once

Modules: kinematics (frames, Jacobians), cartesian (τ = Jᵀ F, Λ, μ, p),
trajectory, control, plant (the compiled model), integrate (`simulate`,
its loop in C), rollout
(`rollout`, batches in C), sweep (`sweep`, on Dask), native (the ctypes side
of the C loops), plots and animate (Matplotlib; imported on use). The
commands `robodyn simulate | sweep | animate | wrench` are in robodyn.cli.
"""
from .cartesian import CartesianDynamics, joint_torques
from .control import (PD, PID, ComputedTorque, ConstantTorque, Controller, PDGravity,
                      scaled_model, wrong_model_computed_torque)
from .integrate import SimulationResult, simulate
from .kinematics import Kinematics
from .plant import plant_model
from .rollout import RolloutResult, rollout
from .sweep import sweep
from .trajectory import Setpoint, Trajectory, cubic, lspb, make_trajectory, quintic, via_points

__all__ = ["simulate", "SimulationResult", "rollout", "RolloutResult", "sweep", "Kinematics",
           "plant_model",
           "CartesianDynamics", "joint_torques", "Controller", "ConstantTorque", "PD",
           "PDGravity", "PID", "ComputedTorque", "scaled_model", "wrong_model_computed_torque",
           "Trajectory", "Setpoint", "cubic", "quintic", "lspb", "via_points", "make_trajectory"]
