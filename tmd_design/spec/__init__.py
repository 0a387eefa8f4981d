"""Strict, immutable problem specifications (pydantic): unknown keys are errors, units in names."""
