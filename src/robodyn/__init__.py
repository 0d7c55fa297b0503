"""robodyn: robot dynamics in the textbook's notation, derived, evaluated and reported.

    >>> import robodyn
    >>> robot = robodyn.load("examples/rr_planar.yaml")
    >>> model = robot.derive()                # Lagrange-Euler (auto), step by step
    >>> model.D, model.C, model.G, model.tau
    >>> num = model.numeric()                 # NumPy code with the file's values
    >>> num.inverse_dynamics(q, qd, qdd)
"""
from __future__ import annotations

from pathlib import Path

from . import numeric  # noqa: F401  (opens the doors robot.numeric, model.numeric)
from .numeric import casadi_backend, jax_backend  # noqa: F401  (robot.casadi, robot.jax)
from .codegen.compile import compile_model  # noqa: F401  (robot.compile, model.compile)
from .derive import DynamicModel  # robot.derive(); the name `derive` stays the subpackage
from .robot import Robot, RobotFileError, from_dict, load_file, loads
from .sim import simulate

__version__ = "0.1.0"


def load(source: str | Path) -> Robot:
    """A robot from a robot file (YAML), a URDF file (.urdf) or the name of a shipped model."""
    from .robot.library import resolve
    if Path(source).suffix.lower() == ".urdf":
        from .robot.urdf import load_urdf
        return load_urdf(source)
    return load_file(resolve(source))


__all__ = ["load", "loads", "from_dict", "Robot", "DynamicModel", "RobotFileError",
           "simulate", "__version__"]
