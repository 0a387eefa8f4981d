"""YAML ``certificates`` section: frozen-time interval certificate and arbitrary-variation LMIs."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from .base import NonNegative, ParameterName, Positive, Range, Strict


class LMICertificateSpec(Strict):
    """Common quadratic Lyapunov function certificates (cvxpy, solver fixed to Clarabel)."""

    enabled: bool = True
    solver: Literal["CLARABEL"] = "CLARABEL"  # SCS returned inaccurate statuses on these SDPs
    min_decay_rate_per_s: NonNegative = 0.0  # decay rate the widest interval must be certified with
    max_half_width: Annotated[float, Field(gt=0.0, lt=1.0)] = 0.9  # widest [1 - w, 1 + w] searched
    width_tolerance: Annotated[float, Field(gt=0.0, lt=0.5)] = 1e-3
    decay_rate_rtol: Annotated[float, Field(gt=0.0, lt=0.5)] = 1e-3
    max_condition: Annotated[float, Field(gt=1.0)] = 1e4  # bound on cond(P)


class CertificatesSpec(Strict):
    """Stability certificates over a drift range of one parameter.

    ``parameter`` drifts as a factor r on its nominal value: ``ky_drift`` (default, the model's
    drift target) or an SI parameter name; ``range`` is the range of r (r in [0.7, 1.3] means the
    parameter in [0.7, 1.3] x its value). D and K must be affine in it.
    """

    enabled: bool = True
    parameter: ParameterName = "ky_drift"
    range: Range = (0.7, 1.3)
    reference_omega_rad_per_s: Positive | None = None  # None: the problem's reference frequency
    decay_rate_rtol: Annotated[float, Field(gt=0.0, lt=0.5)] = 1e-7
    grid_points: Annotated[int, Field(ge=0, le=2_000_001)] = 20001  # LAPACK reference grid; 0 disables it
    frozen_max_half_width: Annotated[float, Field(gt=0.0, lt=1.0)] = 0.9
    lmi: LMICertificateSpec = LMICertificateSpec()

    @model_validator(mode="after")
    def _positive_factors(self) -> "CertificatesSpec":
        if self.range[0] <= 0:
            raise ValueError(f"range factors must be > 0 (r scales a physical parameter), got {self.range}")
        if self.grid_points == 1:
            raise ValueError("grid_points must be 0 (off) or >= 2")
        return self
