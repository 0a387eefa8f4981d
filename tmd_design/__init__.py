"""tmd_design: mode-coupling stability analysis and robust tuned-mass-damper design.

The pipeline runs one way: a problem (YAML, validated) builds a symbolic CasADi model, studies
evaluate it (LAPACK eigenvalues, IPOPT solves, integrators), results are frozen dataclasses, and the
report writes them out.
"""

__version__ = "0.1.0"
