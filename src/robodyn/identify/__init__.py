"""Identification: base parameters, excitation trajectories, estimation of a physical robot file."""
from .base import BaseParameterError, BaseParameters, base_parameters

__all__ = ["BaseParameters", "BaseParameterError", "base_parameters"]
