"""Doors from the objects of the lower layers to the algorithms of the layers above them.

`robot.derive()`, `robot.compile()`, `model.numeric()` read naturally, but a
Robot must not import the derivation, nor a DynamicModel the numeric code:
imports point down the layers only (robot <- algorithms <- derive <- numeric
<- codegen <- sim/report <- cli). So the layers above register their entry
points here by name, and the methods below call them; `import robodyn`
imports every layer, so the doors are open whenever a Robot exists.
"""
from __future__ import annotations

from typing import Callable

_DOORS: dict[str, Callable] = {}


def provides(name: str):
    """Decorator: `fn` is the implementation behind the door `name` (e.g. "robot.compile")."""
    def register(fn):
        _DOORS[name] = fn
        return fn
    return register


def call(name: str, *args, **kwargs):
    fn = _DOORS.get(name)
    if fn is None:
        import robodyn  # noqa: F401  (importing the package opens every door)
        fn = _DOORS.get(name)
    if fn is None:
        raise AttributeError(f"{name} is not available (its module was not imported)")
    return fn(*args, **kwargs)
