"""The dynamics as pure JAX functions: the algorithms of robodyn.algorithms run on jax arrays.

    >>> m = robodyn.load("puma560").jax()
    >>> f = jax.jit(m.inverse_dynamics); f(q, qd, qdd)
    >>> jax.vmap(m.mass_matrix)(Q)             # a batch; jax.jacfwd(m.inverse_dynamics)(q, qd, qdd)

Each function takes arrays of shape (n,) — vmap them for batches — and, when
some parameters have no number, one more argument `p` (the vector of
`model.parameters`). They run on whatever device JAX has. For double
precision switch JAX's 64-bit mode on yourself, before creating arrays:
`jax.config.update("jax_enable_x64", True)` (robodyn never changes it).
"""
from __future__ import annotations

import types


from .. import algorithms as alg
from ..algorithms.chain import Chain, ScalarKind
from ..algorithms.regressor import regressor, standard_parameters
from ..registry import provides
from .casadi_backend import SIGNATURES, known_values
from .lift import lift


class JaxModel:
    """Pure functions inverse_dynamics, forward_dynamics, mass_matrix, gravity, coriolis,
    coriolis_matrix, regressor (the same names and arguments as the CasADi model)."""

    def __init__(self, robot, values=None):
        import jax.numpy as jnp
        self.robot, self.n = robot, robot.n
        table = known_values(robot, values)
        free = [p for p in robot.parameters if p not in table]
        self.parameters = [p.name for p in free]
        exact = Chain.from_robot(robot.subs({k: v for k, v in table.items()}, use_file_values=False))
        ops = types.SimpleNamespace(sin=jnp.sin, cos=jnp.cos, tan=jnp.tan, sqrt=jnp.sqrt,
                                    exp=jnp.exp, log=jnp.log, asin=jnp.arcsin, acos=jnp.arccos,
                                    atan=jnp.arctan, atan2=jnp.arctan2, abs=jnp.abs,
                                    sign=jnp.sign, pow=jnp.power)

        def chain_for(p):
            symbols = {s: p[k] for k, s in enumerate(free)}
            kind = ScalarKind("jax", lambda e: lift(e, symbols, ops),
                              lambda i, x: (jnp.sin(x), jnp.cos(x)), jnp.sign)
            return exact.cast(kind)

        vec = lambda v: jnp.stack([jnp.asarray(x, dtype=_dtype(jnp)) for x in v])  # noqa: E731
        mat = lambda rows: jnp.stack([vec(r) for r in rows])  # noqa: E731
        bodies = {
            "inverse_dynamics": lambda c, a: vec(alg.inverse_dynamics(c, a[0], a[1], a[2])),
            "forward_dynamics": lambda c, a: vec(alg.forward_dynamics(c, a[0], a[1], a[2])),
            "mass_matrix": lambda c, a: mat(alg.crba(c, a[0])),
            "gravity": lambda c, a: vec(alg.gravity(c, a[0])),
            "coriolis": lambda c, a: vec(alg.coriolis(c, a[0], a[1])),
            "coriolis_matrix": lambda c, a: mat(alg.coriolis_matrix(c, a[0], a[1])),
            "regressor": lambda c, a: mat(regressor(c, a[0], a[1], a[2])),
        }
        n = self.n
        for name, (args, _) in SIGNATURES.items():
            setattr(self, name, _function(name, len(args), bool(free), bodies[name], chain_for, n,
                                          args))

    def standard_parameters(self, values=None):
        return standard_parameters(self.robot, values, numeric=not self.parameters)

    def __repr__(self):
        extra = f", parameters {self.parameters}" if self.parameters else ""
        return f"<JaxModel of {self.robot.name!r}: {self.n} joints{extra}>"


def _dtype(jnp):
    import jax
    return jnp.float64 if jax.config.jax_enable_x64 else jnp.float32


def _function(name, nargs, with_p, body, chain_for, n, args):
    """A pure function of `nargs` arrays (n,) (and p), with a docstring naming them."""
    fixed = chain_for([]) if not with_p else None

    def f(*arrays):
        if len(arrays) != nargs + with_p:
            raise TypeError(f"{name}({', '.join(args + (('p',) if with_p else ()))}) takes "
                            f"{nargs + with_p} arrays, got {len(arrays)}")
        chain = chain_for(arrays[nargs]) if with_p else fixed
        split = [[a[i] for i in range(n)] for a in arrays[:nargs]]
        return body(chain, split)

    f.__name__ = name
    f.__doc__ = f"{name}({', '.join(args + (('p',) if with_p else ()))}): arrays of shape ({n},)."
    return f


@provides("robot.jax")
def robot_jax(robot, values=None) -> JaxModel:
    return JaxModel(robot, values)


__all__ = ["JaxModel"]
