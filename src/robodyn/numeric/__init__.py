"""Numeric evaluation: the recursive algorithms on NumPy, closed forms compiled to NumPy, batched."""
from .base import NumericDynamics, NumericError
from .kinds import numeric_chain, parameter_table
from .recursive import RecursiveNumeric, rnea
from .symbolic import SymbolicNumeric  # (opens the door model.numeric)

__all__ = ["NumericDynamics", "NumericError", "RecursiveNumeric", "SymbolicNumeric", "rnea", "numeric_chain",
           "parameter_table"]
