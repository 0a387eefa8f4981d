"""YAML section ``claims``: check the seed study's claims one by one (tmd_design.seed_study).

Example::

    claims:
      enabled: true
      alternatives: true
      main_problem: brake_moan_260hz.yaml
      variant_problem: seed_tmd_variant.yaml

The claims are checked on three hosts: the problem's own model (the seed's base model for the
mechanism sections) and the hosts of two other problem files, loaded as those problems define them
(``main_problem`` calibrated by its own ``calibration`` section). The file names are relative to the
folder of the problem that holds this section.
"""

from __future__ import annotations

from pydantic import field_validator

from .base import Strict


class ClaimsSpec(Strict):
    """Which parts of the claims check to run, and on which problems' hosts."""

    enabled: bool = True
    alternatives: bool = True  # recompute the conclusions under the alternative modelling choices
    # The calibrated brake-moan host the TMD claims are checked on (its calibration section is the
    # one the modal-damping alternatives vary).
    main_problem: str = "brake_moan_260hz.yaml"
    # The low-k_y-edge host the TMD claims are checked on as well.
    variant_problem: str = "seed_tmd_variant.yaml"

    @field_validator("main_problem", "variant_problem")
    @classmethod
    def _yaml_file(cls, value: str) -> str:
        if not value.strip() or not value.endswith((".yaml", ".yml")):
            raise ValueError(f"expected a problem file name ending in .yaml, found {value!r}")
        return value
