"""The simulator's plant: the robot's compiled model (the NumPy kernels without a compiler).

`plant_model(robot, values)` compiles (robodyn.codegen, cached on disk by content)
and keeps the model per process; `friction_coefficients` reads the friction law
off a model; the kinematics (frames, centres of mass: the potential energy) are
robodyn.sim.kinematics.Kinematics, cached the same way.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..numeric.base import NumericDynamics, NumericError
from .kinematics import Kinematics


class _Plant:
    """D(q) and C + G of one state, from whatever numeric model was given."""

    def __init__(self, numeric):
        self.numeric = numeric
        self.n = numeric.n
        self._terms = getattr(numeric, "terms", None)

    def terms(self, q, qd):
        if self._terms is not None:
            return self._terms(q, qd)
        num = self.numeric
        return num.mass_matrix(q), num.coriolis(q, qd) + num.gravity(q)


def plant_model(robot, values=None):
    """The simulator's model of a robot: compiled C, or the NumPy kernels without a compiler.

    Compiled libraries are cached on disk (robodyn.codegen) and, within a process,
    here: the same robot and values give the same object.
    """
    import warnings
    key = (id(robot), tuple(sorted((str(k), float(v)) for k, v in (values or {}).items())))
    hit = _PLANTS.get(key)
    if hit is not None and hit[0] is robot:
        return hit[1]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)     # no compiler: NumPy, said below
        model = robot.compile(values)
    _PLANTS[key] = (robot, model)
    if len(_PLANTS) > 64:
        _PLANTS.pop(next(iter(_PLANTS)))
    return model


_PLANTS: dict = {}


def friction_coefficients(numeric):
    """(viscous, coulomb) per joint of b(q̇) = F_v q̇ + F_c sign(q̇), read off `numeric`.

    From the model's chain when it has one (compiled and NumPy models), otherwise
    probed: b(1) = F_v + F_c and b(2) = 2 F_v + F_c per joint.
    """
    chain = getattr(numeric, "chain", None)
    if chain is not None and hasattr(chain, "viscous"):
        return np.array(chain.viscous, dtype=float), np.array(chain.coulomb, dtype=float)
    kin = getattr(numeric, "kinematics", None)
    if isinstance(kin, Kinematics):
        return kin.viscous.copy(), kin.coulomb.copy()
    one = np.ones(numeric.n)
    b1 = np.asarray(numeric.friction(one), dtype=float)
    b2 = np.asarray(numeric.friction(2 * one), dtype=float)
    return b2 - b1, 2 * b1 - b2


def _robot_of(numeric):
    robot = getattr(numeric, "robot", None)
    if robot is None and hasattr(numeric, "model"):
        robot = getattr(numeric.model, "robot", None)
    return robot


def _setup_models(robot_or_numeric, values):
    """(numeric plant, kinematics) for a Robot (or its file / shipped name) or a NumericDynamics."""
    if isinstance(robot_or_numeric, NumericDynamics):
        numeric = robot_or_numeric
        kin = getattr(numeric, "kinematics", None)
        if not isinstance(kin, Kinematics):
            robot = _robot_of(numeric)
            if robot is None:
                raise NumericError("the numeric model does not say which robot it is "
                                   "(no .robot); pass the Robot instead")
            kin = _kinematics(robot, values if values is not None
                              else getattr(numeric, "values", None))
        return numeric, kin
    if isinstance(robot_or_numeric, (str, Path)):
        from .. import load
        robot_or_numeric = load(robot_or_numeric)
    return plant_model(robot_or_numeric, values), _kinematics(robot_or_numeric, values)


def _kinematics(robot, values):
    """Kinematics of the robot (frames, centres of mass: the potential energy), cached."""
    key = ("kinematics", id(robot), tuple(sorted((str(k), float(v))
                                                 for k, v in (values or {}).items())))
    hit = _PLANTS.get(key)
    if hit is not None and hit[0] is robot:
        return hit[1]
    kin = Kinematics(robot, values)
    _PLANTS[key] = (robot, kin)
    return kin



__all__ = ["plant_model", "friction_coefficients"]
