"""Symbolic CasADi model families: the friction oscillator, matrix models, TMDs attached."""

from .base import SymbolicModel, state_matrix, state_matrix_sx
from .friction_2dof import SEED_NOMINAL, friction_oscillator
from .matrix_model import matrix_model
from .tmd import host_mass, stamp_tmd, with_tmds

__all__ = [
    "SEED_NOMINAL",
    "SymbolicModel",
    "friction_oscillator",
    "host_mass",
    "matrix_model",
    "stamp_tmd",
    "state_matrix",
    "state_matrix_sx",
    "with_tmds",
]
