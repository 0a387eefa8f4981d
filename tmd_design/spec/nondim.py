"""The ``nondimensional`` YAML section: Pi-map and design-map ranges, collapse-check sampling.

All quantities are dimensionless (ratios), so the field names carry no SI unit; ``_deg`` marks
the coupling angle.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from .base import NonNegative, Positive, Range, Strict

GridPoints = Annotated[int, Field(ge=3, le=1001)]


class MarkSpec(Strict):
    """An extra point to mark on the Pi1-Pi2 map (the problem itself is always marked)."""

    label: str
    pi1: NonNegative
    pi2: Positive


class NondimensionalSpec(Strict):
    """Nondimensional study of a friction_2dof problem (scales: m, w0 = sqrt(ky/m))."""

    pi1_range: Range = (0.0, 1.0)
    pi2_range: Range = (0.5, 1.5)
    pi1_points: GridPoints = 81
    pi2_points: GridPoints = 81
    boundary_points: Annotated[int, Field(ge=2, le=1001)] = 41
    mass_ratio_range: Range = (0.005, 0.1)
    damping_ratio_range: Range = (0.0, 0.3)
    design_points: GridPoints = 41
    tuning_ratio: Positive | None = None
    tmd_dof: Literal["x", "y"] = "y"
    collapse_samples: Annotated[int, Field(ge=2, le=100000)] = 200
    collapse_random_seed: Annotated[int, Field(ge=0)] = 0
    collapse_coupling_ratio_range: Range = (0.05, 2.0)
    collapse_alpha_deg_range: Range = (10.0, 80.0)
    collapse_contact_ratio_range: Range = (0.1, 3.0)
    collapse_families: list[Literal["springs", "contact"]] = ["springs", "contact"]
    marks: list[MarkSpec] = []

    @model_validator(mode="after")
    def _ranges_physical(self) -> "NondimensionalSpec":
        if self.pi2_range[0] <= 0:
            raise ValueError("pi2_range must be positive (a frequency ratio)")
        if self.mass_ratio_range[0] <= 0:
            raise ValueError("mass_ratio_range must be positive")
        if self.damping_ratio_range[0] < 0:
            raise ValueError("damping_ratio_range must be non-negative")
        if self.collapse_coupling_ratio_range[0] <= 0 or self.collapse_contact_ratio_range[0] <= 0:
            raise ValueError("collapse ratio ranges are sampled log-uniformly and must be positive")
        lo, hi = self.collapse_alpha_deg_range
        if lo <= 0 or hi >= 90:
            raise ValueError("collapse_alpha_deg_range must lie inside (0, 90) deg (Pi3 != 0)")
        if not self.collapse_families:
            raise ValueError("collapse_families must name at least one family")
        return self
