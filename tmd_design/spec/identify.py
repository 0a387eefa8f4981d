"""The ``identify`` section: measured signals whose dominant growing mode is identified."""

from __future__ import annotations

from ..identify import SignalSource

__all__ = ["SignalSource"]
