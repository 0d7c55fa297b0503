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
from . import check  # noqa: F401  (model.check)
from .numeric import casadi_backend, jax_backend  # noqa: F401  (robot.casadi, robot.jax)
from .codegen.compile import compile_model  # noqa: F401  (robot.compile, model.compile)
from . import report  # noqa: F401  (model.text, model.latex: how a DynamicModel prints)
from .derive import DynamicModel  # robot.derive(); the name `derive` stays the subpackage
from .robot import Robot, RobotFileError, from_dict, load_file, loads
from .sim import rollout, simulate, sweep
from .identify import identify  # noqa: E402  (also opens the door robot.base_parameters)

__version__ = "0.1.0"


def load(source: str | Path, tip: str | None = None, **urdf_options) -> Robot:
    """A robot from a robot file (YAML), a URDF file (.urdf) or the name of a shipped model.

    For a URDF, `tip` names the link the chain ends at (needed for trees: an arm
    with a gripper, a humanoid), e.g. ``robodyn.load("panda.urdf", tip="panda_link8")``;
    `angle_tolerance=` and `triangle_inequality=` are passed on to
    `robodyn.robot.urdf.load_urdf`, which says what they do. Robot files and
    shipped models take no options (a TypeError otherwise).
    """
    from .robot.library import resolve
    if Path(source).suffix.lower() == ".urdf":
        from .robot.urdf import load_urdf
        return load_urdf(source, tip=tip, **urdf_options)
    if tip is not None or urdf_options:
        given = ", ".join(["tip"] * (tip is not None) + sorted(urdf_options))
        raise TypeError(f"load({str(source)!r}): {given} only apply to URDF files (.urdf)")
    return load_file(resolve(source))


__all__ = ["load", "loads", "from_dict", "Robot", "DynamicModel", "RobotFileError",
           "simulate", "rollout", "sweep", "identify", "__version__"]
