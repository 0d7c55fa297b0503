"""Base parameters: the combinations of the standard parameters that the torques determine.

τ = Y π is linear in the standard parameters π (robodyn.algorithms.regressor),
but the columns of Y are linearly dependent: a point mass at the origin of
frame j moves link j-1 exactly as a change of link j-1's first moment and
inertia would, some columns vanish (the mass of a link turning about a
vertical axis), and so on. Stacking Y over random states gives W; a column
is *independent* when it raises the rank of the columns chosen before it.
The order tried is the standard parameters' own (link 1 first; m, m·c, then
the inertia in Pinocchio's order; armature and friction last), which is the
order in which Khalil's grouping rules remove M_j, MZ_j, YY_j of a revolute
joint into the parameters of link j-1. With B the independent columns and
D the rest, W_D = W_B β, so

    τ = Y_B π_B + Y_D π_D = Y_B (π_B + β π_D) = (Y P) (K π),

P the p x r selection of the columns B (the base regressor Y P applies to any
model's Y: NumPy, CasADi, JAX) and K = [1 | β] the base-parameter map.

β comes exactly where it can: the regressor is run once more on exact
scalars, the robot's kinematic symbols kept as polynomial variables (lengths,
offsets, g) and every number as a rational, at states with rational sine and
cosine (Pythagorean points, s = 2t/(1+t²), c = (1-t²)/(1+t²)). Solving W_B β
= W_D over the field of rational functions gives β in the robot's own
symbols (`Izz1 + a2**2*m2 + ...`). When that is impossible (a twist given as
a float, a symbol inside a sine) or too large, β is the numeric least-squares
solution, rounded nowhere.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import sympy as sp

from ..algorithms.chain import Chain, ScalarKind
from ..algorithms.regressor import parameter_layout, regressor
from ..registry import provides

RANK_TOLERANCE = 1e-8       # residual of a unit column against the chosen ones: dependent below
ZERO_COLUMN = 1e-10         # a column this small next to the largest is zero (unidentifiable)
EXACT_GENERATORS_MAX = 8    # kinematic symbols kept as variables; beyond, numbers are used


class BaseParameterError(ValueError):
    """The robot cannot give base parameters (no numbers for its kinematics, no motion)."""


@dataclass
class BaseParameters:
    """The identifiable combinations π_b = K π of a robot's standard parameters π."""
    robot_name: str
    standard_names: list          # the p names of π
    independent: list             # r indices into π: the columns B of the base regressor
    K: np.ndarray                 # (r, p) numeric base map
    beta_exact: list | None       # r x p SymPy coefficients (exact), None when numeric only
    standard_values: np.ndarray | None    # π of the robot's numbers, when it has them
    exact: bool                   # whether K came from exact arithmetic

    @property
    def count(self) -> int:
        return len(self.independent)

    @property
    def P(self) -> np.ndarray:
        """(p, r) selection of the independent columns: Y_base = Y P."""
        P = np.zeros((len(self.standard_names), self.count))
        P[self.independent, range(self.count)] = 1.0
        return P

    @property
    def names(self) -> list:
        """A base parameter keeps its leading standard parameter's name, with R when regrouped."""
        out = []
        for row, j in enumerate(self.independent):
            grouped = np.count_nonzero(self.K[row]) > 1
            out.append(self.standard_names[j] + ("R" if grouped else ""))
        return out

    def base_regressor(self, Y):
        """Y (..., n, p) of any model (NumPy, CasADi, JAX) -> the base regressor Y P (..., n, r)."""
        if isinstance(Y, np.ndarray):
            return Y[..., self.independent]
        return Y @ self.P

    @property
    def values(self) -> np.ndarray | None:
        return None if self.standard_values is None else self.K @ self.standard_values

    def expressions(self) -> list:
        """Each base parameter as a SymPy expression in the standard parameters' names."""
        syms = [sp.Symbol(s) for s in self.standard_names]
        out = []
        for row in range(self.count):
            if self.beta_exact is not None:
                coeffs = self.beta_exact[row]
            else:
                coeffs = [_number(c) for c in self.K[row]]
            out.append(sp.Add(*[c * s for c, s in zip(coeffs, syms) if c != 0]))
        return out

    def to_dict(self) -> dict:
        values = self.values
        rows = []
        for k, (name, expr) in enumerate(zip(self.names, self.expressions())):
            rows.append({"name": name, "expression": str(expr),
                         "value": None if values is None else float(values[k])})
        return {"robot": self.robot_name, "count": self.count, "standard_count":
                len(self.standard_names), "exact": self.exact, "base_parameters": rows}


def _number(c: float):
    """A numeric coefficient for printing: 12 digits, exact ±1 and 0 as integers."""
    if abs(c) < 1e-300:
        return 0
    if abs(abs(c) - 1) < 1e-12:
        return sp.Integer(1 if c > 0 else -1)
    return sp.Float(float(c), 12)


# -- numeric structure -----------------------------------------------------------
def kinematic_symbols(robot) -> set:
    """Symbols the regressor depends on: DH constants, offsets, gravity (not the inertias)."""
    found = set()
    for e in robot.gravity:
        found |= sp.sympify(e).free_symbols
    for j in robot.joints:
        for e in (j.alpha, j.a, j.d, j.theta, j.offset):
            found |= sp.sympify(e).free_symbols
    return found - set(robot.q)


def _regressor_values(robot, values=None) -> dict:
    """Numbers for the kinematic symbols: the file's values and `values`; error if missing."""
    table = {k: float(v) for k, v in robot.values.items()}
    for k, v in (values or {}).items():
        table[robot.symbol(k) if isinstance(k, str) else k] = float(v)
    missing = sorted(s.name for s in kinematic_symbols(robot) if s not in table)
    if missing:
        raise BaseParameterError(f"{robot.source}: base parameters need numbers for "
                                 f"{', '.join(missing)} (under 'values' or --set)")
    return table


def random_states(n: int, count: int, seed: int = 7):
    rng = np.random.default_rng(seed)
    return (rng.uniform(-np.pi, np.pi, (count, n)), rng.uniform(-2, 2, (count, n)),
            rng.uniform(-5, 5, (count, n)))


def regressor_stack(robot, values=None, states: int | None = None, seed: int = 7) -> np.ndarray:
    """W: the regressor at random states stacked, (states·n, p)."""
    from ..numeric.recursive import RecursiveNumeric
    table = _regressor_values(robot, values)
    num = RecursiveNumeric(robot, {k: v for k, v in table.items()})
    p = len(parameter_layout(Chain.from_robot(robot)))
    count = states or max(40, 4 * p // robot.n + 10)
    q, qd, qdd = random_states(robot.n, count, seed)
    return num.regressor(q, qd, qdd).reshape(-1, p)


def independent_columns(W: np.ndarray) -> list:
    """Greedy in column order: a column is kept when it is not in the span of those kept."""
    norms = np.linalg.norm(W, axis=0)
    big = norms.max() if norms.size else 0.0
    if big == 0:
        return []
    basis = np.zeros((W.shape[0], 0))
    keep = []
    for j in range(W.shape[1]):
        if norms[j] <= ZERO_COLUMN * big:
            continue
        v = W[:, j] / norms[j]
        for _ in range(2):                  # Gram-Schmidt twice: orthogonal to working precision
            v = v - basis @ (basis.T @ v)
        if np.linalg.norm(v) > RANK_TOLERANCE:
            keep.append(j)
            basis = np.column_stack([basis, v / np.linalg.norm(v)])
    return keep


def numeric_map(W: np.ndarray, independent: list) -> np.ndarray:
    """K (r, p) with W = W_B K: K[:, B] = 1, the other columns by least squares."""
    WB = W[:, independent]
    beta, *_ = np.linalg.lstsq(WB, W, rcond=None)
    beta[np.abs(beta) < 1e-11 * max(1.0, np.abs(beta).max())] = 0.0
    beta[:, independent] = np.eye(len(independent))
    return beta


# -- exact coefficients --------------------------------------------------------------
def _exact_number(x) -> sp.Rational:
    """A SymPy number as an exact rational: a Float by its shortest decimal (the file's digits)."""
    if x.is_Rational:
        return x
    if x.is_Float:
        return sp.Rational(repr(float(x)))
    raise TypeError("not rational")


def _exact_kind(robot, ring, table):
    """Scalars: elements of QQ[kinematic symbols]; joint values are rationals t with
    Pythagorean sine and cosine."""
    gens = set(ring.symbols)

    def constant(e):
        e = sp.sympify(e)
        if not e.free_symbols <= gens:
            e = e.xreplace({s: table[s] for s in e.free_symbols - gens if s in table})
        e = sp.expand(e)
        if e.free_symbols - gens:
            return 0                       # an inertial constant: the regressor replaces it
        e = e.replace(lambda x: x.is_Float, lambda x: _exact_number(x))
        return ring.from_expr(e) if e.free_symbols else ring(_exact_number(e) if e != 0 else 0)

    def sincos(i, t):
        t = t.coeff(1) if hasattr(t, "coeff") and not isinstance(t, (int, Fraction)) else t
        t = sp.Rational(t)
        return ring(2 * t / (1 + t * t)), ring((1 - t * t) / (1 + t * t))

    def sign(x):
        v = x.coeff(1) if hasattr(x, "coeff") else x
        return ring(int(sp.sign(sp.Rational(v))))

    return ScalarKind("exact", constant, sincos, sign)


def exact_rows(robot, r: int, values=None):
    """(ring, rows of the exact regressor at rational states, their numbers), or None."""
    table = {k: sp.Float(v) for k, v in _regressor_values(robot, values).items()}
    gens = sorted(kinematic_symbols(robot), key=lambda s: s.name)
    if len(gens) > EXACT_GENERATORS_MAX:
        return None
    ring = sp.ring(gens or [sp.Symbol("_none")], sp.QQ)[0]
    try:
        chain = Chain.from_robot(robot).cast(_exact_kind(robot, ring, table))
    except (TypeError, ValueError, sp.PolynomialError, sp.CoercionFailed):
        return None
    n = robot.n
    rng = np.random.default_rng(11)
    rows = []
    for _ in range(r // n + 4):
        draw = lambda lo, hi: [ring(sp.Rational(int(rng.integers(lo, hi)), 7)) for _ in range(n)]  # noqa: E731
        try:
            Y = regressor(chain, draw(-20, 21), draw(-14, 15), draw(-35, 36))
        except (TypeError, ValueError, sp.CoercionFailed):
            return None
        rows += [[ring(c) if isinstance(c, (int, Fraction)) else c for c in row] for row in Y]
    point = [sp.QQ.convert(_exact_number(sp.Float(table[g]))) if g in table else sp.QQ(0)
             for g in ring.symbols]
    numbers = np.array([[float(c(*point)) if ring.ngens > 1 else float(c(point[0]))
                         for c in row] for row in rows])
    return ring, rows, numbers, table


def exact_map(exact, independent: list, K_numeric: np.ndarray):
    """β exactly (r x p SymPy expressions) from `exact_rows`, or None where it cannot be."""
    from sympy.polys.matrices import DomainMatrix
    ring, rows, numbers, table = exact
    r, p = len(independent), len(rows[0])
    M = DomainMatrix(rows, (len(rows), p), ring.to_domain())
    every = list(range(len(rows)))
    beta = [[sp.S.Zero] * p for _ in range(r)]
    # one small exact system per column: β_d lives on the base columns the numeric map uses
    for d in range(p):
        support = [k for k in range(r) if K_numeric[k, d] != 0]
        if not support:
            continue
        cols = [independent[k] for k in support]
        chosen = independent_columns(numbers[:, cols].T)
        if len(chosen) < len(cols):
            return None
        try:
            x, den = M.extract(chosen, cols).solve_den(M.extract(chosen, [d]))
        except Exception:      # noqa: BLE001 - a singular exact system: keep the numeric map
            return None
        if M.extract(every, cols).matmul(x) != M.extract(every, [d]) * den:
            return None                     # the rational numbers broke an identity (cos²+sin²)
        den = M.domain.to_sympy(den)
        for k, value in zip(support, x.to_list()):
            beta[k][d] = sp.factor(M.domain.to_sympy(value[0]) / den)
    check = np.array([[float(sp.sympify(x).xreplace(table)) for x in row] for row in beta])
    if not np.allclose(check, K_numeric, rtol=1e-8, atol=1e-8 * max(1.0, np.abs(K_numeric).max())):
        return None
    return beta


def _denominators(beta) -> int:
    """How many coefficients of β divide by a symbol (a base set read best without them)."""
    return sum(1 for row in beta for x in row if sp.denom(x).free_symbols)


def _orders(names: list) -> list:
    """Column orders tried: the standard one, then each link's inertia before its moments."""
    first = list(range(len(names)))
    rank = {"I": 0, "m": 1}
    second = sorted(first, key=lambda j: (_link_of(names[j]), rank.get(names[j][0], 2)
                                          if names[j][:2] not in ("Ia", "fv", "fc") else 3, j))
    return [first, second]


def _link_of(name: str) -> int:
    digits = "".join(ch for ch in reversed(name) if ch.isdigit())[::-1]
    return int(digits) if name[:2] not in ("Ia", "fv", "fc") else 10 ** 6
def base_parameters(robot, values=None, exact: bool = True) -> BaseParameters:
    """The base parameters of `robot` (numbers for its kinematics needed, inertias optional)."""
    W = regressor_stack(robot, values)
    names = [name for name, _, _ in parameter_layout(Chain.from_robot(robot))]
    choice = None
    rows = None
    for order in _orders(names):
        independent = sorted(order[k] for k in independent_columns(W[:, order]))
        if not independent:
            raise BaseParameterError(f"{robot.source}: the torques depend on no parameter")
        K = numeric_map(W, independent)
        beta = None
        if exact:
            rows = rows if rows is not None else exact_rows(robot, len(independent), values)
            beta = exact_map(rows, independent, K) if rows is not None else None
        # exact: fewest coefficients dividing by a symbol; numeric: the smallest coefficients
        score = _denominators(beta) if beta is not None else float(np.abs(K).max())
        if choice is None or score < choice[3]:
            choice = (independent, K, beta, score)
        if exact and (beta is None or choice[3] == 0):
            break
    independent, K, beta, _ = choice
    if beta is not None:
        table = rows[3]
        K = np.array([[float(sp.sympify(x).xreplace(table)) for x in row] for row in beta])
    try:
        std = robot.standard_parameters(values, numeric=True)[1]
    except (TypeError, ValueError, KeyError):
        std = None                          # inertias without numbers: expressions only
    return BaseParameters(robot.name, names, independent, K, beta, std, beta is not None)


@provides("robot.base_parameters")
def robot_base_parameters(robot, values=None, exact: bool = True) -> BaseParameters:
    return base_parameters(robot, values, exact=exact)


__all__ = ["BaseParameters", "BaseParameterError", "base_parameters", "regressor_stack",
           "independent_columns", "numeric_map", "kinematic_symbols"]
