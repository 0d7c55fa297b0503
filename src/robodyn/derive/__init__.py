"""Closed-form derivations of τ = D(q) q̈ + C(q, q̇) + G(q) + b(q̇); each method one module."""
from __future__ import annotations

from ..registry import provides
from ..robot.model import Robot
from .model import DynamicModel

METHODS = ("auto", "lagrange", "newton-euler", "recursive")
# up to this many joints `auto` follows the book (Lagrange-Euler, every step recorded);
# beyond it the recursive Newton-Euler is 3-4x faster (PUMA 560 fully symbolic: 3.4 s vs 11.6 s)
AUTO_LAGRANGE_MAX_JOINTS = 3
# from this many joints `auto` keeps the recursion as subexpressions (a 7-joint arm with full
# inertia tensors expands to hundreds of thousands of terms per entry: Panda 239 s, 127 MB)
AUTO_RECURSIVE_MIN_JOINTS = 7
# below that, `auto` expands Newton-Euler unless its products make more terms than this in
# all (fully symbolic PUMA 560: 0.42 M, numeric PUMA 560: 0.11 M)
AUTO_TERM_BUDGET = 1_500_000


@provides("robot.derive")
def derive(robot: Robot, method: str = "auto", progress=None) -> DynamicModel:
    """Derive the closed-form model.

    method: 'lagrange' (the book's steps), 'newton-euler' (expanded closed form),
    'recursive' (Newton-Euler kept as named subexpressions, for large arms), or
    'auto': Lagrange-Euler up to 3 joints, else Newton-Euler, falling back to the
    recursive form when full expansion would be too large (a 7-joint arm with full
    inertia tensors: hundreds of thousands of terms per entry).
    """
    if method in ("lagrange", "lagrange-euler", "le"):
        from .lagrange import lagrange_euler
        return lagrange_euler(robot, progress=progress)
    if method in ("newton-euler", "ne", "rnea"):
        from .newton_euler import newton_euler
        return newton_euler(robot, progress=progress)
    if method == "recursive":
        from .structured import newton_euler_structured
        return newton_euler_structured(robot, progress=progress)
    if method == "auto":
        if robot.n <= AUTO_LAGRANGE_MAX_JOINTS:
            return derive(robot, "lagrange", progress)
        if robot.n >= AUTO_RECURSIVE_MIN_JOINTS:
            return derive(robot, "recursive", progress)
        from .trigpoly import ExpressionTooLarge, term_budget
        try:
            with term_budget(AUTO_TERM_BUDGET):
                return derive(robot, "newton-euler", progress)
        except ExpressionTooLarge:
            if progress:
                progress("too large to expand: recursive form")
            return derive(robot, "recursive", progress)
    raise ValueError(f"unknown method {method!r} (use {', '.join(METHODS)})")


__all__ = ["derive", "DynamicModel", "METHODS"]
