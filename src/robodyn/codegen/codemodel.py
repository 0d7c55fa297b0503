"""Trace every function of the model, keep the cheapest formulation, hand it to the printers.

`generate(robot_or_chain)` returns a `CodeModel`: per function the traced
graph, its arguments and outputs, and the operation counts. The printers
(`printers.py`) turn it into C, Python, Octave or Julia.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field

from ..algorithms.chain import CastChain
from ..algorithms.trace import Graph, Node, count_ops
from ..numeric.kinds import numeric_chain
from .algorithms import Options, SingularMassMatrix, trace

# name: (arguments, output name, output shape kind, one-line doc); the kinds are
# "vector" (n), "matrix" (n x n), "stack2"/"stack3" (2 or 3 n x n matrices, stored as one
# 2n x n or 3n x n matrix) and "regressor" (n x p); matrices are row-major
FUNCTIONS = {
    "inverse_dynamics": (("q", "qd", "qdd"), "tau", "vector",
                         "tau = D(q) qdd + C(q, qd) + G(q) + b(qd) (armature and friction included)"),
    "mass_matrix": (("q",), "D", "matrix",
                    "D(q), the symmetric joint-space inertia matrix (armature on the diagonal)"),
    "coriolis_matrix": (("q", "qd"), "N", "matrix",
                        "N(q, qd) of the Christoffel symbols: C = N qd and dD/dt - 2N skew-symmetric"),
    "coriolis": (("q", "qd"), "c", "vector", "C(q, qd), the Coriolis and centrifugal torques"),
    "gravity": (("q",), "g", "vector", "G(q), the gravity torques (the holding torque at rest)"),
    "friction": (("qd",), "b", "vector", "b(qd) = viscous qd + coulomb sign(qd)"),
    "forward_dynamics": (("q", "qd", "tau"), "qdd", "vector",
                         "qdd with D(q) qdd = tau - C(q, qd) - G(q) - b(qd) (unrolled LDL^T solve)"),
}
# generated on request (robot.compile() builds them on first use; `robodyn codegen` prints all)
EXTRA_FUNCTIONS = {
    "inverse_dynamics_derivatives": (("q", "qd", "qdd"), "dtau", "stack2",
                                     "[dtau/dq; dtau/dqd] of tau = D qdd + C + G + b, two n x n "
                                     "blocks stacked (row i of a block: tau_i)"),
    "forward_dynamics_derivatives": (("q", "qd", "tau"), "dqdd", "stack3",
                                     "[dqdd/dq; dqdd/dqd; inverse of D(q)], three n x n blocks"),
    "regressor": (("q", "qd", "qdd"), "Y", "regressor",
                  "Y(q, qd, qdd) with tau = Y pi, pi the standard inertial parameters per link "
                  "(m, m c, inertia about the link frame's origin) plus armature and friction"),
}
ALL_FUNCTIONS = {**FUNCTIONS, **EXTRA_FUNCTIONS}
ARG_DOC = {"q": "joint positions", "qd": "joint velocities", "qdd": "joint accelerations",
           "tau": "joint torques/forces"}


@dataclass
class Function:
    name: str
    args: tuple[str, ...]
    output: str
    kind: str                      # see FUNCTIONS: vector, matrix, stack2, stack3, regressor
    doc: str
    graph: Graph
    values: list                   # flat outputs (floats or Nodes)
    nodes: list[Node]              # schedule
    ops: dict
    options: Options | None
    route: str = "recursive"       # or "symbolic": traced from a DynamicModel's closed form

    rows: int = 0                  # the output is `rows` values, or a rows x cols matrix
    cols: int | None = None

    @property
    def size(self) -> int:
        return len(self.values)

    @property
    def shape(self) -> tuple:
        return (self.rows,) if self.cols is None else (self.rows, self.cols)


def output_shape(kind: str, n: int, size: int) -> tuple[int, int | None]:
    """(rows, cols) of a function's flat output of `size` values (cols None: a vector)."""
    if kind == "vector":
        return n, None
    if kind == "regressor":
        return n, size // n
    blocks = {"matrix": 1, "stack2": 2, "stack3": 3}[kind]
    return blocks * n, n


@dataclass
class CodeModel:
    name: str
    n: int
    revolute: list[bool]
    functions: dict[str, Function] = field(default_factory=dict)
    unavailable: dict[str, str] = field(default_factory=dict)     # name: why not generated

    def op_table(self) -> str:
        rows = [f"{'function':<28} {'add':>6} {'mul':>6} {'div':>4} {'neg':>4} {'trig':>5} "
                f"{'flops':>6}"]
        for f in self.functions.values():
            o = f.ops
            rows.append(f"{f.name:<28} {o['add']:>6} {o['mul']:>6} {o['div']:>4} {o['neg']:>4} "
                        f"{o['trig']:>5} {o['flops']:>6}")
        for name, why in self.unavailable.items():
            rows.append(f"{name:<28} not generated: {why}")
        return "\n".join(rows)


def _variants(name: str, search: bool):
    if not search:
        return [Options()]
    # U = [ω̇]× + [ω]×² never lost to the cross products on the library robots, so it is fixed;
    # the other choices move the counts by a few per cent, either way
    base = itertools.product(("factored", "combined"), (True, False), (True, False))
    out = [Options(rotations=r, factor=f, assoc=a) for r, f, a in base]
    if name == "mass_matrix":
        out.append(Options(mass_matrix="rnea"))
    return out


def trace_function(chain: CastChain, name: str, options: Options) -> Function:
    args, output, kind, doc = ALL_FUNCTIONS[name]
    g = Graph(factor=options.factor, assoc=options.assoc)
    values = trace(chain, g, name, options)
    rows, cols = output_shape(kind, chain.n, len(values))
    assert len(values) == rows * (cols or 1)
    nodes = g.schedule(values)
    return Function(name, args, output, kind, doc, g, values, nodes, count_ops(nodes), options,
                    rows=rows, cols=cols)


def _cost(f: Function):
    o = f.ops
    return (o["flops"] + 10 * o["div"] + 20 * o["trig"], len(f.nodes))


def generate(source, values=None, functions=None, search: bool = True) -> CodeModel:
    """Trace the model's functions; with `search`, keep the cheapest of several formulations.

    `source` is a numeric chain, a Robot (numeric, or with `values` for its
    parameters) or a DynamicModel: then its closed form is traced too and each
    function comes from whichever of the closed form and the recursions needs
    less arithmetic (`Function.route`). `values` override the file's values.
    """
    chain = as_chain(source, values)
    model = source if _is_model(source) else None
    cm = CodeModel(chain.name, chain.n, [bool(r) for r in chain.revolute])
    for name in (functions or FUNCTIONS):
        best = None
        seen = set()
        for opt in _variants(name, search):
            if name in ("friction",) and best is not None:
                break
            key = _relevant(name, opt)
            if key in seen:
                continue
            seen.add(key)
            try:
                f = trace_function(chain, name, opt)
            except SingularMassMatrix as exc:
                cm.unavailable[name] = str(exc)
                break
            if best is None or _cost(f) < _cost(best):
                best = f
        if model is not None:
            f = _trace_closed_form(model, values, name)
            if f is not None and (best is None or _cost(f) < _cost(best)):
                best = f
                cm.unavailable.pop(name, None)
        if best is not None:
            cm.functions[name] = best
    return cm


def _relevant(name, opt: Options):
    """The options that can change the trace of `name` (skip duplicate traces)."""
    key = [opt.factor, opt.assoc, opt.rotations]
    if name != "mass_matrix" or opt.mass_matrix == "rnea":
        key.append(opt.u_matrix)
    if name in ("mass_matrix", "forward_dynamics"):
        key.append(opt.mass_matrix)
    return tuple(key)


def _is_model(source) -> bool:
    return all(hasattr(source, a) for a in ("robot", "subexpressions", "D", "N"))


def _trace_closed_form(model, values, name: str) -> Function | None:
    from .symbolic import trace_symbolic
    if name not in FUNCTIONS:
        return None
    args, output, kind, doc = FUNCTIONS[name]
    g = Graph()
    values_out = trace_symbolic(model, values, name, g)
    if values_out is None:
        return None
    nodes = g.schedule(values_out)
    rows, cols = output_shape(kind, model.n, len(values_out))
    return Function(name, args, output, kind, doc, g, values_out, nodes, count_ops(nodes), None,
                    route="symbolic", rows=rows, cols=cols)


def as_chain(source, values=None) -> CastChain:
    """The numeric chain of a Robot, a DynamicModel, a numeric evaluator or a chain itself."""
    if isinstance(source, CastChain):
        if values:
            raise ValueError("values cannot change a chain: pass the robot")
        return source
    robot = getattr(source, "robot", source)          # DynamicModel -> Robot
    chain = getattr(source, "chain", None)
    if isinstance(chain, CastChain) and values is None:
        return chain
    return numeric_chain(robot, values)


__all__ = ["FUNCTIONS", "EXTRA_FUNCTIONS", "ALL_FUNCTIONS", "output_shape", "Function", "CodeModel", "generate", "trace_function", "as_chain"]
