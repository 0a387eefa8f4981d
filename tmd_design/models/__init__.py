"""Symbolic CasADi model families."""

from .base import SymbolicModel, state_matrix, state_matrix_sx
from .friction_2dof import SEED_NOMINAL, friction_oscillator
from .matrix_model import matrix_model
from .tmd import SEED_TMD_RATIOS, TMDAttachment, host_mass, tmd_parameter_names, tmd_ratios, tmd_si, with_tmds

__all__ = [
    "SEED_TMD_RATIOS",
    "SEED_NOMINAL",
    "SymbolicModel",
    "TMDAttachment",
    "friction_oscillator",
    "host_mass",
    "matrix_model",
    "state_matrix",
    "state_matrix_sx",
    "tmd_parameter_names",
    "tmd_ratios",
    "tmd_si",
    "with_tmds",
]
