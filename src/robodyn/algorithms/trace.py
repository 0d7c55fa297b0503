"""A small expression tracer: algorithms run on it once and leave a DAG of scalar operations.

Values are Python floats (constants: the robot's numbers) or `Node`s of a
`Graph`. Every operation folds constants and prunes exact zeros, ones and
signs when it is traced (0·x = 0, 1·x = x, x − x = 0, −(−x) = x, a + (−b) =
a − b, c₁(c₂x) = (c₁c₂)x, ...), and every node is hash-consed: an operation
on the same operands returns the node that already exists, so common
subexpressions are shared as they are built (value numbering) and no
separate CSE pass is needed. Commutative operands are put in a canonical
order first, so a·b and b·a are one node.

Only the nodes an output depends on are printed (`Graph.schedule`), so an
algorithm may compute more than a function needs.

Forward-mode differentiation (`Graph.derivatives`) runs on the DAG itself;
the Coriolis matrix comes from it (see `algorithms.coriolis_matrix`).
"""
from __future__ import annotations

import math
from fractions import Fraction
from typing import Iterable, Sequence, Union

# op codes
INPUT, SIN, COS, NEG, ADD, SUB, MUL, DIV, SIGN = "in", "sin", "cos", "neg", "+", "-", "*", "/", "sign"
UNARY = (SIN, COS, NEG, SIGN)


class Node:
    """One scalar of the trace. Use arithmetic operators with floats and other Nodes."""
    __slots__ = ("g", "i", "op", "a", "b")

    def __init__(self, g: "Graph", i: int, op: str, a, b):
        self.g, self.i, self.op, self.a, self.b = g, i, op, a, b

    # an operand the tracer does not know (a Dual, a LinearForm) handles the operation itself
    def __add__(self, o):
        return self.g.add(self, o) if isinstance(o, _OPERANDS) else NotImplemented

    __radd__ = __add__

    def __sub__(self, o):
        return self.g.sub(self, o) if isinstance(o, _OPERANDS) else NotImplemented

    def __rsub__(self, o):
        return self.g.sub(o, self) if isinstance(o, _OPERANDS) else NotImplemented

    def __mul__(self, o):
        return self.g.mul(self, o) if isinstance(o, _OPERANDS) else NotImplemented

    __rmul__ = __mul__

    def __truediv__(self, o):
        return self.g.div(self, o) if isinstance(o, _OPERANDS) else NotImplemented

    def __rtruediv__(self, o):
        return self.g.div(o, self) if isinstance(o, _OPERANDS) else NotImplemented

    def __neg__(self):
        return self.g.neg(self)

    def __pos__(self):
        return self

    def __repr__(self):
        if self.op == INPUT:
            return f"<{self.a}>"
        return f"<t{self.i} {self.op}>"


Value = Union[float, Node]
_OPERANDS = (Node, int, float, Fraction)


def is_const(x) -> bool:
    return not isinstance(x, Node)


def _order(a, b):
    """Canonical operand order of a commutative op: constants first, then by node index."""
    if isinstance(a, Node) and (not isinstance(b, Node) or b.i < a.i):
        return b, a
    return a, b


class Graph:
    """Hash-consed scalar expression DAG with trace-time simplification.

    `factor`: rewrite c·x ± c·y as c·(x ± y) when both products have the same
    constant c (saves a multiplication, may lose sharing); `assoc`: move
    constants outwards, (c·x)·y = c·(x·y), so that they meet and fold. The
    generator tries these and keeps the cheapest trace.
    """

    def __init__(self, factor: bool = True, assoc: bool = True, exact: bool = False):
        # exact: constants stay integers and Fractions (the symbolic recursive form, where
        # 1/2 must print as 1/2); otherwise they are floats (generated code)
        self.exact = exact
        self.nodes: list[Node] = []
        self.table: dict = {}
        self.inputs: dict[str, Node] = {}
        self.factor = factor
        self.assoc = assoc

    # -- building ------------------------------------------------------------
    def _node(self, op, a=None, b=None) -> Node:
        key = (op, a, b)
        node = self.table.get(key)
        if node is None:
            node = Node(self, len(self.nodes), op, a, b)
            self.nodes.append(node)
            self.table[key] = node
        return node

    def input(self, name: str) -> Node:
        node = self.inputs.get(name)
        if node is None:
            node = self.inputs[name] = self._node(INPUT, name)
        return node

    def const(self, x):
        if self.exact and isinstance(x, (int, Fraction)):
            x = Fraction(x)
            return x.numerator if x.denominator == 1 else x
        x = float(x)
        return 0.0 if x == 0.0 else x           # no negative zero

    def neg(self, a):
        if is_const(a):
            return self.const(-a)
        if a.op == NEG:
            return a.a
        if a.op == SUB:
            return self.sub(a.b, a.a)
        if a.op == MUL and is_const(a.a):
            return self.mul(-a.a, a.b)
        if a.op == DIV and is_const(a.a):
            return self.div(-a.a, a.b)
        return self._node(NEG, a)

    def add(self, a, b):
        if is_const(a) and is_const(b):
            return self.const(a + b)
        if is_const(a) and a == 0.0:
            return b
        if is_const(b) and b == 0.0:
            return a
        if isinstance(b, Node) and b.op == NEG:
            return self.sub(a, b.a)
        if isinstance(a, Node) and a.op == NEG:
            return self.sub(b, a.a)
        if is_const(b) and b < 0:
            return self.sub(a, -b)
        if is_const(a) and a < 0:
            return self.sub(b, -a)
        if self.factor:
            f = self._factor(a, b, 1.0)
            if f is not None:
                return f
        a, b = _order(a, b)
        return self._node(ADD, a, b)

    def sub(self, a, b):
        if is_const(a) and is_const(b):
            return self.const(a - b)
        if is_const(b) and b == 0.0:
            return a
        if is_const(a) and a == 0.0:
            return self.neg(b)
        if a is b:
            return 0.0
        if isinstance(b, Node) and b.op == NEG:
            return self.add(a, b.a)
        if isinstance(a, Node) and a.op == NEG:
            return self.neg(self.add(a.a, b))
        if is_const(b) and b < 0:
            return self.add(a, -b)
        if self.factor:
            f = self._factor(a, b, -1.0)
            if f is not None:
                return f
        return self._node(SUB, a, b)

    def _factor(self, a, b, sign):
        """c·x + sign·(d·y) with |c| = |d|: c·(x ± y)."""
        if (isinstance(a, Node) and isinstance(b, Node) and a.op == MUL and b.op == MUL
                and is_const(a.a) and is_const(b.a) and abs(a.a) == abs(b.a)):
            c, x, y = a.a, a.b, b.b
            if b.a == a.a:
                inner = self.add(x, y) if sign > 0 else self.sub(x, y)
            else:
                inner = self.sub(x, y) if sign > 0 else self.add(x, y)
            return self.mul(c, inner)
        return None

    def mul(self, a, b):
        if is_const(a) and is_const(b):
            return self.const(a * b)
        a, b = _order(a, b)
        if is_const(a):
            if a == 0.0:
                return 0.0
            if a == 1.0:
                return b
            if a == -1.0:
                return self.neg(b)
            if b.op == NEG:
                return self.mul(-a, b.a)
            if b.op == MUL and is_const(b.a):
                return self.mul(a * b.a, b.b)
            if b.op == DIV and is_const(b.a):
                return self.div(a * b.a, b.b)
            return self._node(MUL, a, b)
        if a.op == NEG and b.op == NEG:
            return self.mul(a.a, b.a)
        if a.op == NEG:
            return self.neg(self.mul(a.a, b))
        if b.op == NEG:
            return self.neg(self.mul(a, b.a))
        if self.assoc:
            if a.op == MUL and is_const(a.a):          # (c x) y = c (x y)
                return self.mul(a.a, self.mul(a.b, b))
            if b.op == MUL and is_const(b.a):
                return self.mul(b.a, self.mul(a, b.b))
        return self._node(MUL, a, b)

    def div(self, a, b):
        if is_const(b):
            if b == 0.0:
                raise ZeroDivisionError("division by an exact zero in a traced expression")
            inv = Fraction(1) / b if self.exact and isinstance(b, (int, Fraction)) else 1.0 / b
            return self.mul(inv, a) if b not in (1.0, -1.0) else self.mul(b, a)
        if is_const(a) and a == 0.0:
            return 0.0
        if isinstance(a, Node) and a.op == NEG:
            return self.neg(self.div(a.a, b))
        if b.op == NEG:
            return self.neg(self.div(a, b.a))
        return self._node(DIV, a, b)

    def sin(self, a):
        if is_const(a):
            return self.const(math.sin(a))
        return self._node(SIN, a)

    def cos(self, a):
        if is_const(a):
            return self.const(math.cos(a))
        return self._node(COS, a)

    def sign(self, a):
        if is_const(a):
            return self.const((a > 0) - (a < 0))
        return self._node(SIGN, a)

    # -- differentiation -------------------------------------------------------
    def derivatives(self, outputs: Sequence[Value], var: Node, seed: float = 1.0) -> list[Value]:
        """d(outputs)/d(var) · seed, by forward mode over the DAG (exact, pruned like the rest)."""
        d: dict[int, Value] = {var.i: seed}
        last = max((o.i for o in outputs if isinstance(o, Node)), default=-1)
        for node in self.nodes[var.i + 1:last + 1]:
            op = node.op
            if op == INPUT:
                continue
            da = d.get(node.a.i, 0.0) if isinstance(node.a, Node) else 0.0
            db = d.get(node.b.i, 0.0) if isinstance(node.b, Node) else 0.0
            if (is_const(da) and da == 0.0) and (is_const(db) and db == 0.0):
                continue
            if op == ADD:
                r = self.add(da, db)
            elif op == SUB:
                r = self.sub(da, db)
            elif op == MUL:
                r = self.add(self.mul(da, node.b), self.mul(node.a, db))
            elif op == DIV:        # (a/b)' = (a' − (a/b) b') / b
                r = self.div(self.sub(da, self.mul(node, db)), node.b)
            elif op == NEG:
                r = self.neg(da)
            elif op == SIN:
                r = self.mul(self.cos(node.a), da)
            elif op == COS:
                r = self.neg(self.mul(self.sin(node.a), da))
            elif op == SIGN:
                r = 0.0
            else:                   # pragma: no cover
                raise ValueError(op)
            if not (is_const(r) and r == 0.0):
                d[node.i] = r
        return [d.get(o.i, 0.0) if isinstance(o, Node) else 0.0 for o in outputs]

    # -- scheduling and counting -------------------------------------------------
    def schedule(self, outputs: Iterable[Value]) -> list[Node]:
        """The nodes the outputs need, in evaluation order (inputs excluded)."""
        need = set()
        stack = [o for o in outputs if isinstance(o, Node)]
        while stack:
            x = stack.pop()
            if x.i in need:
                continue
            need.add(x.i)
            for y in (x.a, x.b):
                if isinstance(y, Node) and y.i not in need:
                    stack.append(y)
        return [self.nodes[i] for i in sorted(need) if self.nodes[i].op != INPUT]


def count_ops(nodes: Iterable[Node]) -> dict:
    """{'add', 'mul', 'div', 'neg', 'trig', 'sign', 'flops'}; flops = add + mul + div + neg."""
    c = {"add": 0, "mul": 0, "div": 0, "neg": 0, "trig": 0, "sign": 0}
    for x in nodes:
        op = x.op
        if op in (ADD, SUB):
            c["add"] += 1
        elif op == MUL:
            c["mul"] += 1
        elif op == DIV:
            c["div"] += 1
        elif op == NEG:
            c["neg"] += 1
        elif op in (SIN, COS):
            c["trig"] += 1
        elif op == SIGN:
            c["sign"] += 1
    c["flops"] = c["add"] + c["mul"] + c["div"] + c["neg"]
    return c


def evaluate(graph: Graph, outputs: Sequence[Value], inputs: dict) -> list[float]:
    """Evaluate outputs with Python floats (a reference interpreter for tests)."""
    val = {n.i: float(inputs[name]) for name, n in graph.inputs.items() if name in inputs}

    def v(x):
        return val[x.i] if isinstance(x, Node) else x

    for node in graph.schedule(outputs):
        op = node.op
        a = v(node.a)
        b = v(node.b) if node.b is not None else None
        if op == ADD:
            r = a + b
        elif op == SUB:
            r = a - b
        elif op == MUL:
            r = a * b
        elif op == DIV:
            r = a / b
        elif op == NEG:
            r = -a
        elif op == SIN:
            r = math.sin(a)
        elif op == COS:
            r = math.cos(a)
        else:
            r = float((a > 0) - (a < 0))
        val[node.i] = r
    return [v(o) for o in outputs]


__all__ = ["Graph", "Node", "Value", "count_ops", "evaluate", "is_const"]
