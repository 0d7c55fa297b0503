"""The inertial-parameter regressor: τ = Y(q, q̇, q̈) π, from RNEA run on linear forms.

τ is linear in each link's ten standard parameters — about the origin of the
robot file's own link frame i, in its axes (Pinocchio's order):

    π_i = [m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz],   I = I_c − m [c]×²

and in each joint's armature and viscous and Coulomb friction coefficients
(those columns exist only where the robot has the term). Giving the chain
these parameters as `LinearForm`s and running the unchanged `rnea` gives τ_j as
Σ_p Y_jp π_p; Y is read off the coefficients. Frame i and the joint frame J_i
differ by the constant `after_i` (A_R, A_p: the identity in modified DH), so
the chain's constants are, with h1 = A_R h, d = A_p,

    h_J = h1 + m d,     I_J = A_R I A_Rᵀ − (d h1ᵀ + h1 dᵀ − 2 (h1·d) 1) − m [d]×²,

both linear in π_i.
"""
from __future__ import annotations

import sympy as sp

from .rnea import friction, rnea
from .scalars import LinearForm, add, mul, sub
from .vec3 import dot, matvec, skew_squared

LINK_PARAMETERS = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")
_I_INDEX = {(0, 0): 4, (0, 1): 5, (1, 1): 6, (0, 2): 7, (1, 2): 8, (2, 2): 9}


def parameter_layout(exact_chain) -> list[tuple[str, int, str]]:
    """[(name, joint index, kind)] of the regressor's columns, in order."""
    out = []
    for i in range(exact_chain.n):
        out += [(f"{p}{i + 1}", i, p) for p in LINK_PARAMETERS]
    for key, label in (("armature", "Ia"), ("viscous", "fv"), ("coulomb", "fc")):
        for i, x in enumerate(getattr(exact_chain, key)):
            if not (x.is_number and x == 0):
                out.append((f"{label}{i + 1}", i, key))
    return out


def standard_parameters(robot, values=None, numeric: bool = True):
    """(names, π) of `robot`: numbers (with the file's values and `values`) or SymPy expressions."""
    from .chain import Chain
    exact = Chain.from_robot(robot)
    names, pi = [], []
    for name, i, kind in parameter_layout(exact):
        joint = robot.joints[i]
        m, c = sp.sympify(joint.link.mass), sp.Matrix(joint.link.com)
        I = sp.Matrix(joint.link.inertia) - m * (c * c.T - (c.T * c)[0] * sp.eye(3))
        if kind == "m":
            v = m
        elif kind in ("mx", "my", "mz"):
            v = m * c["xyz".index(kind[1])]
        elif kind.startswith("I"):
            r, k = "xyz".index(kind[1]), "xyz".index(kind[2])
            v = I[r, k]
        else:
            v = getattr(exact, kind)[i]
        names.append(name)
        pi.append(sp.expand(v))
    if not numeric:
        return names, pi
    import numpy as np
    table = dict(robot.values)
    for k, v in (values or {}).items():
        table[robot.symbol(k) if isinstance(k, str) else k] = v
    return names, np.array([float(sp.sympify(v).xreplace(table)) for v in pi])


def _linear_chain(chain):
    """`chain` with every inertial parameter a LinearForm over the regressor's columns."""
    layout = parameter_layout(chain.exact)
    index = {(i, kind): p for p, (_, i, kind) in enumerate(layout)}
    mass, h, I = [], [], []
    for i in range(chain.n):
        P = lambda kind: LinearForm.parameter(index[(i, kind)])  # noqa: E731
        m = P("m")
        hi = [P("mx"), P("my"), P("mz")]
        Ii = [[P("I" + "xyz"[min(r, k)] + "xyz"[max(r, k)]) for k in range(3)] for r in range(3)]
        A = chain.after[i]
        AR = [row[:3] for row in A[:3]]
        d = [A[r][3] for r in range(3)]
        h1 = matvec(AR, hi)
        hJ = [add(h1[r], mul(m, d[r])) for r in range(3)]
        # A_R I A_Rᵀ − (d h1ᵀ + h1 dᵀ − 2 (h1·d) 1) − m [d]×²
        RI = [[dot(AR[r], [Ii[k][c] for k in range(3)]) for c in range(3)] for r in range(3)]
        IJ = [[dot(RI[r], AR[c]) for c in range(3)] for r in range(3)]
        hd = dot(h1, d)
        d2 = skew_squared(d)
        for r in range(3):
            for c in range(3):
                shift = add(mul(d[r], h1[c]), mul(h1[r], d[c]))
                if r == c:
                    shift = sub(shift, mul(2, hd))
                IJ[r][c] = sub(sub(IJ[r][c], shift), mul(m, d2[r][c]))
        mass.append(m)
        h.append(hJ)
        I.append(IJ)
    extra = {}
    for key in ("armature", "viscous", "coulomb"):
        extra[key] = [LinearForm.parameter(index[(i, key)]) if (i, key) in index else 0
                      for i in range(chain.n)]
    return chain.replace(mass=mass, h=h, I=I, **extra), len(layout)


def regressor(chain, q, qd, qdd):
    """Y as an n x p list of lists of scalars, τ = Y π with π of `standard_parameters`."""
    lin, p = _linear_chain(chain)
    tau = rnea(lin, q, qd, qdd)
    b = friction(lin, qd)
    Y = []
    for t, f in zip(tau, b):
        total = add(t, f)
        coeff = total.coeff if isinstance(total, LinearForm) else {}
        Y.append([coeff.get(k, 0) for k in range(p)])
    return Y


__all__ = ["regressor", "standard_parameters", "parameter_layout", "LINK_PARAMETERS"]
