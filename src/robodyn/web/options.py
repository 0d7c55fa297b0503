"""Query parameters -> the `robodyn` command's arguments, checked before any work.

Every choice is matched against the command's own list and every number list is split
into tokens that cannot be read as options (a token starting with '-' that is not a plain
negative number is wrapped in parentheses: '-pi/2' -> '(-pi/2)', the same value).
"""
from __future__ import annotations

import re


class BadRequest(ValueError):
    """A bad query parameter: HTTP 400 with this one line."""


_NUMBER = re.compile(r"-?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")
_TOKEN = re.compile(r"[A-Za-z0-9_.+\-*/()^ ]+")
_SET = re.compile(r"[A-Za-z_][A-Za-z0-9_]*=[A-Za-z0-9_.+\-*/()^ ]+")


def choice(params, name: str, choices: tuple[str, ...], default: str) -> str:
    value = params.get(name, default)
    if value not in choices:
        raise BadRequest(f"{name}={value!r}: use one of {', '.join(choices)}")
    return value


def flag(params, name: str) -> bool:
    value = params.get(name, "").lower()
    if value in ("", "0", "false", "no", "off"):
        return False
    if value in ("1", "true", "yes", "on"):
        return True
    raise BadRequest(f"{name}={value!r}: use true or false")


def numbers(params, name: str) -> list[str] | None:
    """'0.3 -0.5 pi/2' or '0.3,-0.5' -> argument tokens; None when absent."""
    text = params.get(name)
    if text is None or not text.strip():
        return None
    tokens = [t for t in re.split(r"[\s,;]+", text.strip()) if t]
    out = []
    for t in tokens:
        if len(t) > 200 or not _TOKEN.fullmatch(t):
            raise BadRequest(f"{name}: {t[:40]!r} is not a number or an expression")
        out.append(t if not t.startswith("-") or _NUMBER.fullmatch(t) else f"({t})")
    return out


def number(params, name: str, default: float, low: float, high: float) -> str:
    text = params.get(name)
    if text is None or text == "":
        return repr(default)
    try:
        value = float(text)
    except ValueError:
        raise BadRequest(f"{name}={text!r}: expected a number") from None
    if not low <= value <= high:
        raise BadRequest(f"{name}={text!r}: expected a number from {low:g} to {high:g}")
    return repr(value)


def sets(params) -> list[str]:
    out = []
    for item in params.getlist("set"):
        if not _SET.fullmatch(item.strip()):
            raise BadRequest(f"set={item!r}: expected NAME=VALUE")
        out += ["--set", item.strip()]
    return out
