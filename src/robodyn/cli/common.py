"""What every command shares: the user-error type, loading robots, reading numbers from options."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

EXIT_BAD_INPUT = 2


class UserError(Exception):
    """Anything the user can fix: printed as one message, exit status 2."""


# -- loading -----------------------------------------------------------------
def load_robot(source: str):
    """A robot file, a URDF or a shipped model's name; bad input becomes a UserError."""
    from .. import load
    from ..robot.library import names, resolve
    from ..robot.parse import RobotFileError
    path = resolve(source)
    if not path.exists():
        hint = f" (shipped models: {', '.join(names())})" if "/" not in source else ""
        raise UserError(f"{source}: no such file or shipped model{hint}")
    try:
        return load(path)
    except RobotFileError as exc:
        raise UserError(str(exc)) from None


# -- numbers of options --------------------------------------------------------
def parse_number(label: str, text: str) -> float:
    """One number of an option (expressions such as pi/2 allowed); UserError naming `label`."""
    from ..robot.expr import ExpressionError, parse_scalar
    try:
        value = parse_scalar(text)
    except ExpressionError as exc:
        raise UserError(f"{label}: {exc}") from None
    if value.free_symbols:
        raise UserError(f"{label}: expected a number, got {text!r}")
    if not math.isfinite(float(value)):
        raise UserError(f"{label}: {text!r} is not a finite double-precision number")
    return float(value)


def parse_sets(robot, items: list[str]) -> dict:
    """--set NAME=VALUE items: {name: number}, each a parameter of `robot`, still physical."""
    out = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise UserError(f"--set {item!r}: expected NAME=VALUE")
        if name not in {p.name for p in robot.parameters}:
            known = ", ".join(p.name for p in robot.parameters) or "none"
            raise UserError(f"--set {item!r}: {robot.source} has no parameter {name!r} "
                            f"(parameters: {known})")
        out[name] = parse_number(f"--set {item!r}", text)
    from ..robot.parse import RobotFileError, check_values
    try:
        check_values(robot, out)
    except RobotFileError as exc:
        raise UserError(f"{exc} (with --set {', '.join(items)})") from None
    return out


def parse_vector(option: str, items: list[str] | None, n: int, joints) -> np.ndarray | None:
    """One number per joint, or None when the option was not given."""
    if items is None:
        return None
    if len(items) != n:
        raise UserError(f"--{option}: expected {n} values (one per joint: "
                        f"{', '.join(j.name for j in joints)}), got {len(items)}")
    return np.array([parse_number(f"--{option} value {k + 1} ({joints[k].name})", text)
                     for k, text in enumerate(items)])


def parse_numbers(option: str, items, count=None) -> np.ndarray | None:
    """Numbers of an option (expressions like pi/2 allowed; inf and none for limits)."""
    if items is None:
        return None
    if count is not None and len(items) not in ((count,) if isinstance(count, int) else count):
        want = count if isinstance(count, int) else " or ".join(str(c) for c in count)
        raise UserError(f"--{option}: expected {want} values, got {len(items)}")
    out = []
    for k, text in enumerate(items):
        word = str(text).strip().lower()
        if word in ("inf", "+inf", "-inf", "none"):
            out.append(float("nan") if word == "none" else float(word))
            continue
        out.append(parse_number(f"--{option} value {k + 1}", text))
    return np.array(out)


def parse_force(items, order: str = "book") -> np.ndarray:
    """Six numbers of --force, in the given order's meaning (UserError otherwise)."""
    names = "tx ty tz fx fy fz" if order == "book" else "fx fy fz tx ty tz"
    if len(items) != 6:
        raise UserError(f"--force: expected 6 values ({names}), got {len(items)}")
    return parse_numbers("force", items, 6)


def finite_result(what: str, out: dict) -> dict:
    """Every number a command prints is finite: else a UserError naming the entry."""
    # inputs first, then the terms, the sums last: name what overflowed first
    order = sorted(out, key=lambda k: ("tau" in k or k == "qdd", k not in ("q", "qd")))
    for key in order:
        value = out[key]
        if isinstance(value, (list, tuple, float, int, np.ndarray)) and not isinstance(value, bool):
            a = np.asarray(value)
            if a.dtype.kind in "fc" and not np.all(np.isfinite(a)):
                raise UserError(f"{what}: {key} overflows double precision at this state "
                                "(inputs too large?)")
            if a.dtype.kind == "c":
                raise UserError(f"{what}: {key} is not real")
    return out


# -- deriving with progress ------------------------------------------------------
def derive_model(robot, method: str):
    from ..derive import derive
    progress = _progress_printer() if sys.stderr.isatty() else None
    return derive(robot, method=method, progress=progress)


def _progress_printer():
    import time
    t0 = time.perf_counter()

    def tick(stage: str):
        elapsed = time.perf_counter() - t0
        if elapsed > 1.0:
            print(f"\r  {elapsed:6.1f} s  {stage:<30}", end="", file=sys.stderr, flush=True)
        if stage == "done" and elapsed > 1.0:
            print(file=sys.stderr)
    return tick


# all-or-nothing writing lives below the command line, for the library too
from ..outputs import OutputError, StagedOutputs, staged_outputs, write_files  # noqa: E402,F401
