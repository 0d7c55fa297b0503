"""Each dynamics algorithm written once, over any kind of scalar.

The recursions here use only `+ - * /` on their scalars, the sine and cosine
of the joint angles (supplied by the chain), and exact-zero tests to skip
work. So the same `rnea` runs on Python floats, NumPy batches, exact
trigonometric polynomials (the closed-form derivation), SymPy, the code
tracer (generated C), CasADi and JAX — as Pinocchio templates each algorithm
on its `Scalar` and spatial_v2's `ID.m` runs on doubles, symbols and CasADi.

    chain = Chain.from_robot(robot)            # the joint-frame constants, exact, once
    fl = chain.cast(float_scalars(values))      # ... as floats (or any other kind)
    tau = rnea(fl, q, qd, qdd)                  # q, qd, qdd: lists of scalars

Modules, one algorithm each: chain (constants, joint transforms), rnea (inverse
dynamics), crba (mass matrix), coriolis (Christoffel matrix, Ḋ), forward_dynamics
(LDLᵀ solve), derivatives (∂τ/∂q, ∂τ/∂q̇, ∂q̈), regressor (τ = Y π), kinematics
(frames, Jacobians); scalars (exact-zero tests, dual numbers, linear forms) and
vec3 (the 3-vector algebra they share).
"""
from .chain import Chain, CastChain, ScalarKind
from .coriolis import coriolis_matrix, mass_matrix_dot
from .crba import crba
from .forward_dynamics import SingularMassMatrix, forward_dynamics, ldlt_solve
from .rnea import bias, coriolis, friction, gravity, inverse_dynamics, rnea

__all__ = ["Chain", "CastChain", "ScalarKind", "rnea", "inverse_dynamics", "friction", "gravity",
           "coriolis", "bias", "crba", "coriolis_matrix", "mass_matrix_dot", "forward_dynamics",
           "ldlt_solve", "SingularMassMatrix"]
