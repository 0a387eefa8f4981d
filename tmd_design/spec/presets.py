"""The seed's three drift presets as expression text (pure strings, validated by the schema).

Drift factor r(t) on the stiffness ky, 1 Hz, 4 s; the seed text gives the progressive range
[0.95, 1.05] -> [0.7, 1.3] over 4 s, i.e. amplitude 0.05 -> 0.30, and says the
progressive-regressive disturbance "subsides after t = 3 s"; the other numbers are ours:

* ``constant_sinusoidal``: r = 1 + a sin(2 pi f t), a = 0.30;
* ``progressive``: a(t) = a0 + (a1 - a0) min(t / T_ramp, 1), a0 = 0.05, a1 = 0.30, T_ramp = 4 s;
* ``progressive_regressive``: a(t) rises linearly a0 -> a_peak until t_peak = 2 s and falls back to
  a0 at t_end = 4 s (triangle), then stays a0.
"""

from __future__ import annotations

import inspect


def _f(x: float) -> str:
    return repr(float(x))


def constant_sinusoidal(amplitude: float = 0.30, frequency_hz: float = 1.0) -> str:
    """r(t) = 1 + a sin(2 pi f t)."""
    return f"1 + {_f(amplitude)}*sin(2*pi*{_f(frequency_hz)}*t)"


def progressive(
    amplitude_start: float = 0.05, amplitude_end: float = 0.30, ramp_s: float = 4.0, frequency_hz: float = 1.0
) -> str:
    """r(t) = 1 + a(t) sin(2 pi f t), a growing linearly from a0 to a1 over ``ramp_s``."""
    a = f"({_f(amplitude_start)} + {_f(amplitude_end - amplitude_start)}*min(t/{_f(ramp_s)}, 1))"
    return f"1 + {a}*sin(2*pi*{_f(frequency_hz)}*t)"


def progressive_regressive(
    amplitude_start: float = 0.05,
    amplitude_peak: float = 0.30,
    peak_s: float = 2.0,
    end_s: float = 4.0,
    frequency_hz: float = 1.0,
) -> str:
    """r(t) = 1 + a(t) sin(2 pi f t), a rising a0 -> a_peak until ``peak_s``, back to a0 at ``end_s``."""
    if not 0 < peak_s < end_s:
        raise ValueError(f"need 0 < peak_s < end_s, got {peak_s}, {end_s}")
    tri = f"max(0, min(t/{_f(peak_s)}, ({_f(end_s)} - t)/{_f(end_s - peak_s)}))"
    a = f"({_f(amplitude_start)} + {_f(amplitude_peak - amplitude_start)}*{tri})"
    return f"1 + {a}*sin(2*pi*{_f(frequency_hz)}*t)"


PRESETS = {
    "constant_sinusoidal": constant_sinusoidal,
    "progressive": progressive,
    "progressive_regressive": progressive_regressive,
}
PRESET_DURATION_S = 4.0


def preset_expression(name: str, **options: float) -> str:
    """Expression string of a named preset; unknown names or options raise with the valid ones."""
    if name not in PRESETS:
        raise KeyError(f"unknown preset {name!r}; known: {', '.join(PRESETS)}")
    fn = PRESETS[name]
    allowed = set(inspect.signature(fn).parameters)
    bad = set(options) - allowed
    if bad:
        raise KeyError(f"preset {name!r} has no option(s) {sorted(bad)}; options: {sorted(allowed)}")
    return fn(**{k: float(v) for k, v in options.items()})


def preset_options(name: str) -> dict[str, float]:
    """The documented default options of a preset."""
    return {k: p.default for k, p in inspect.signature(PRESETS[name]).parameters.items()}
