"""A measured signal to identify a mode from (YAML ``identify`` entries and signal targets)."""

from __future__ import annotations

from .base import Positive, Strict


class SignalSource(Strict):
    """YAML ``{signal: ..., channel: ...}``: a measured signal to identify the mode from."""

    signal: str
    channel: str | None = None
    sample_rate_hz: Positive | None = None
    t_start_s: float | None = None
    t_end_s: float | None = None
    max_frequency_hz: Positive | None = None
