"""Identification: base parameters, excitation trajectories, estimation of a physical robot file.

    base_parameters(robot)      the identifiable combinations (robot.base_parameters())
    identify(robot, data)       base estimates, a physically consistent full set, a robot
    excitation.design(...)      a Fourier trajectory that makes the base regressor well-conditioned
"""
from .base import BaseParameterError, BaseParameters, base_parameters
from .data import DataError, Motion
from .estimate import METHODS, Identification, IdentificationError, identify

__all__ = ["BaseParameters", "BaseParameterError", "base_parameters", "identify",
           "Identification", "IdentificationError", "DataError", "Motion", "METHODS"]
