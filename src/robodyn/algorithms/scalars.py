"""What the algorithms need of a scalar beyond + - * /: exact-zero tests, duals, linear forms.

`is_zero(x)` is True only where x is known to be exactly zero while the
algorithm runs (a Python number 0, an empty trigonometric polynomial, SymPy's
0, a structural zero of CasADi): the recursions skip such products, which is
where a DH twist of 0 or π/2 saves half the work. Arrays and traced values
are never "known" zero unless they are plain numbers.

`Dual` carries a value and tangents (forward-mode differentiation over any
scalar kind): the Coriolis matrix is ½ ∂C/∂q̇, Ḋ the derivative of D along q̇,
and ∂τ/∂q, ∂τ/∂q̇ come from running RNEA on duals.

`LinearForm` is a linear combination Σ_p c_p π_p of parameters with scalar
coefficients: τ is linear in each link's mass, first moment and inertia, so
RNEA run with those parameters as linear forms gives the regressor Y with
τ = Y π.
"""
from __future__ import annotations

import numbers


def is_zero(x) -> bool:
    """x is exactly zero, known without evaluating anything."""
    t = type(x)
    if t is float or t is int:           # the common case first: this runs millions of times
        return x == 0
    if isinstance(x, numbers.Number):
        return x == 0
    test = getattr(x, "is_zero", None)
    if test is True:                     # SymPy: a property, True only for an exact zero
        return True
    if callable(test):                   # TrigPoly, Dual, LinearForm, CasADi SX/MX
        try:
            return bool(test())
        except Exception:                # noqa: BLE001 - an opaque value is simply not known zero
            return False
    return False


def mul(a, b):
    """a·b, skipping exact zeros and ones (the result of a skipped product is the int 0)."""
    ta, tb = type(a), type(b)
    if (ta is float or ta is int) and (tb is float or tb is int):
        return a * b
    if is_zero(a) or is_zero(b):
        return 0
    if isinstance(a, numbers.Number):
        if a == 1:
            return b
        if a == -1:
            return -b
    if isinstance(b, numbers.Number):
        if b == 1:
            return a
        if b == -1:
            return -a
    return a * b


def add(a, b):
    if is_zero(a):
        return b
    if is_zero(b):
        return a
    return a + b


def sub(a, b):
    if is_zero(b):
        return a
    if is_zero(a):
        return -b
    return a - b


# -- forward-mode differentiation ------------------------------------------------
class Dual:
    """value + Σ_k tangent_k ε_k over any scalar kind (ε_j ε_k = 0)."""
    __slots__ = ("value", "tangent")
    __array_ufunc__ = None               # NumPy arrays defer to us: array · Dual is a Dual

    def __init__(self, value, tangent):
        self.value = value
        self.tangent = list(tangent)

    @staticmethod
    def seed(values, k_of=None, size=None, scale=1):
        """Duals of `values` with tangent e_{k_of(i)} (or e_i) · scale, of `size` directions."""
        n = len(values)
        size = n if size is None else size
        out = []
        for i, v in enumerate(values):
            t = [0] * size
            t[i if k_of is None else k_of(i)] = scale
            out.append(Dual(v, t))
        return out

    def is_zero(self) -> bool:
        return is_zero(self.value) and all(is_zero(t) for t in self.tangent)

    def _lift(self, o):
        return o if isinstance(o, Dual) else Dual(o, [0] * len(self.tangent))

    def __add__(self, o):
        o = self._lift(o)
        return Dual(add(self.value, o.value), [add(a, b) for a, b in zip(self.tangent, o.tangent)])

    __radd__ = __add__

    def __sub__(self, o):
        o = self._lift(o)
        return Dual(sub(self.value, o.value), [sub(a, b) for a, b in zip(self.tangent, o.tangent)])

    def __rsub__(self, o):
        return self._lift(o) - self

    def __neg__(self):
        return Dual(-self.value if not is_zero(self.value) else 0,
                    [-t if not is_zero(t) else 0 for t in self.tangent])

    def __pos__(self):
        return self

    def __mul__(self, o):
        if not isinstance(o, Dual):
            return Dual(mul(self.value, o), [mul(t, o) for t in self.tangent])
        return Dual(mul(self.value, o.value),
                    [add(mul(self.value, b), mul(a, o.value))
                     for a, b in zip(self.tangent, o.tangent)])

    __rmul__ = __mul__

    def __truediv__(self, o):
        if not isinstance(o, Dual):
            return Dual(self.value / o, [0 if is_zero(t) else t / o for t in self.tangent])
        # (a/b)' = (a' − (a/b) b') / b
        q = self.value / o.value
        return Dual(q, [0 if (is_zero(a) and is_zero(b)) else sub(a, mul(q, b)) / o.value
                        for a, b in zip(self.tangent, o.tangent)])

    def __rtruediv__(self, o):
        return self._lift(o) / self

    def __repr__(self):
        return f"Dual({self.value!r}, {self.tangent!r})"


def dual_sincos(sincos, x):
    """(sin x, cos x) for a Dual x, given the scalar kind's sincos of its value."""
    if not isinstance(x, Dual):
        return sincos(x)
    s, c = dual_sincos(sincos, x.value)
    return (Dual(s, [mul(c, t) for t in x.tangent]),
            Dual(c, [-mul(s, t) if not is_zero(t) else 0 for t in x.tangent]))


def value_of(x):
    return x.value if isinstance(x, Dual) else x


def tangents_of(x, size: int) -> list:
    return x.tangent if isinstance(x, Dual) else [0] * size


# -- linear forms in parameters ---------------------------------------------------
class LinearForm:
    """Σ_p coeff[p] · π_p, coefficients of any scalar kind, sparse (dict p -> coeff)."""
    __slots__ = ("coeff",)
    __array_ufunc__ = None               # array · LinearForm is a LinearForm, not an object array

    def __init__(self, coeff: dict | None = None):
        self.coeff = {p: c for p, c in (coeff or {}).items() if not is_zero(c)}

    @staticmethod
    def parameter(p: int) -> "LinearForm":
        return LinearForm({p: 1})

    def is_zero(self) -> bool:
        return not self.coeff

    def _combine(self, o, sign):
        if not isinstance(o, LinearForm):
            if is_zero(o):
                return self
            raise TypeError("a linear form plus a constant is not linear in the parameters")
        out = dict(self.coeff)
        for p, c in o.coeff.items():
            out[p] = add(out[p], c if sign > 0 else -c) if p in out else (c if sign > 0 else -c)
        return LinearForm(out)

    def __add__(self, o):
        return self._combine(o, 1)

    def __radd__(self, o):
        return self._combine(o, 1)

    def __sub__(self, o):
        return self._combine(o, -1)

    def __rsub__(self, o):
        return (-self)._combine(o, 1)

    def __neg__(self):
        return LinearForm({p: -c for p, c in self.coeff.items()})

    def __mul__(self, o):
        if isinstance(o, LinearForm):
            raise TypeError("a product of two linear forms is not linear in the parameters")
        if is_zero(o):
            return 0
        return LinearForm({p: mul(c, o) for p, c in self.coeff.items()})

    __rmul__ = __mul__

    def __repr__(self):
        return f"LinearForm({self.coeff!r})"
