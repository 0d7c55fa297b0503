"""Help texts every command shares (one wording, one set of units) and the deprecated-alias action.

Units are SI throughout: a joint value is in rad (revolute) or m (prismatic), its rate
in rad/s or m/s, its acceleration in rad/s^2 or m/s^2, its generalised force in N·m or N.
"""
from __future__ import annotations

import argparse
import sys

ROBOT = ("robot file (YAML), URDF file, or the name of a shipped model "
         "(list them with `robodyn models`)")
SET = ("give parameter NAME the value VALUE instead of the file's `values` entry "
       "(repeatable; VALUE may be an expression such as pi/2)")
JSON = "print one JSON object on standard output instead of text"

Q = "joint positions, one per joint: rad (revolute) or m (prismatic)"
QD = "joint velocities, one per joint: rad/s or m/s (default 0)"
QDD = "joint accelerations, one per joint: rad/s^2 or m/s^2 (default 0)"
TAU = "joint torques/forces, one per joint: N·m (revolute) or N (prismatic)"
FORCE = ("tool wrench, 6 values: moments in N·m about the base axes, forces in N at the tool "
         "point (order: see --force-order)")
FORCE_ORDER = ("order of the 6 --force values: book = [tx ty tz fx fy fz] (moment first, "
               "default), conventional = [fx fy fz tx ty tz]")
METHOD = ("auto (default): Lagrange-Euler up to 3 joints, Newton-Euler beyond, kept as "
          "subexpressions (recursive) from 7 joints or when full expansion is too large; "
          "lagrange: the textbook's steps; newton-euler: expanded; recursive: subexpressions")


class DeprecatedAlias(argparse.Action):
    """An old option spelling kept for scripts: hidden from --help, stores like the new one."""

    def __init__(self, option_strings, dest, replacement: str, **kwargs):
        self.replacement = replacement
        kwargs.setdefault("default", argparse.SUPPRESS)    # the new option sets the default
        super().__init__(option_strings, dest, help=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        print(f"robodyn: note: {option_string} is deprecated; use {self.replacement}",
              file=sys.stderr)
        setattr(namespace, self.dest, values)
