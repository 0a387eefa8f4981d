"""Reading recorded signals (CSV with a time column or a sample rate; WAV) strictly."""

from __future__ import annotations

import csv
import difflib
import pathlib

import numpy as np

from ..spec.signal import SignalSource
from .result import SignalError

TIME_COLUMN_NAMES = ("time_s", "t", "time", "t_s")
MIN_SAMPLES = 64

__all__ = ["SignalSource", "load_signal", "uniform_sample_interval"]


def load_signal(
    path: str | pathlib.Path, channel: str | int | None = None, sample_rate_hz: float | None = None
) -> tuple[np.ndarray, np.ndarray, str]:
    """Read one channel of a CSV or WAV file.

    CSV: a header row of column names (lines starting with ``#`` before it are skipped); time from a
    column named one of ``time_s, t, time, t_s`` or from ``sample_rate_hz``. WAV: the sample rate
    comes from the file; integer samples are scaled to a full scale of 1; channels are named
    ``"0", "1", ...``. Returns (t_s, x, channel_name).

    Raises
    ------
    SignalError
        Missing or unreadable file, unknown channel (with a suggestion), non-uniform or missing
        time base, non-finite values, too few samples.
    """
    path = pathlib.Path(path)
    if not path.is_file():
        raise SignalError(f"{path}: signal file not found")
    suffix = path.suffix.lower()
    readers = {".wav": _load_wav, ".csv": _load_csv, ".txt": _load_csv}
    if suffix not in readers:
        raise SignalError(f"{path}: unsupported signal format {suffix!r} (use .csv or .wav)")
    try:
        t, x, name = readers[suffix](path, channel, sample_rate_hz)
    except SignalError:
        raise
    except Exception as exc:  # noqa: BLE001 - a malformed file in any other way: say what, not its content
        kind = "WAV" if suffix == ".wav" else "CSV"
        raise SignalError(f"{path}: not a readable {kind} signal ({type(exc).__name__}); check that the file "
                          f"is complete and {'has at least one channel' if kind == 'WAV' else 'has equal-length numeric rows'}") from None
    if x.size < MIN_SAMPLES:
        raise SignalError(f"{path}: only {x.size} samples, at least {MIN_SAMPLES} are needed")
    return t, x, name


def _pick_channel(path: pathlib.Path, names: list[str], channel: str | int | None) -> int:
    if channel is None:
        if len(names) == 1:
            return 0
        raise SignalError(f"{path}: several channels {names}; choose one with channel=...")
    key = str(channel)
    if key in names:
        return names.index(key)
    lowered = [n.lower() for n in names]
    if key.lower() in lowered:
        return lowered.index(key.lower())
    close = difflib.get_close_matches(key, names, n=1, cutoff=0.5)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise SignalError(f"{path}: unknown channel {key!r} (available: {', '.join(names)}){hint}")


def _load_csv(
    path: pathlib.Path, channel: str | int | None, sample_rate_hz: float | None
) -> tuple[np.ndarray, np.ndarray, str]:
    try:
        with path.open(newline="") as fh:
            lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    except (OSError, UnicodeDecodeError) as exc:
        raise SignalError(f"{path}: cannot read ({exc})") from None
    if len(lines) < 2:
        raise SignalError(f"{path}: no data rows after the header")
    rows = list(csv.reader(lines))
    header = [h.strip() for h in rows[0]]
    ragged = next((i for i, r in enumerate(rows[1:], start=2) if len(r) != len(header)), None)
    if ragged is not None:
        raise SignalError(f"{path}: data row {ragged} has {len(rows[ragged - 1])} values, the header has "
                          f"{len(header)} columns")
    try:
        data = np.array([[float(v) for v in r] for r in rows[1:]], dtype=float)
    except ValueError:
        bad = next(i for i, r in enumerate(rows[1:], start=2) if not _all_float(r))
        raise SignalError(f"{path}: non-numeric value in data row {bad} (header must be the only text row)") from None
    if data.ndim != 2 or data.shape[1] != len(header):
        raise SignalError(f"{path}: rows do not all have the {len(header)} columns of the header")
    lowered = [h.lower() for h in header]
    time_idx = next((lowered.index(n) for n in TIME_COLUMN_NAMES if n in lowered), None)
    names = [h for i, h in enumerate(header) if i != time_idx]
    if not names:
        raise SignalError(f"{path}: no signal column besides the time column")
    col = _pick_channel(path, names, channel)
    name = names[col]
    x = data[:, header.index(name)]
    if time_idx is not None:
        t = data[:, time_idx]
        fs = 1.0 / uniform_sample_interval(t, str(path))
        if sample_rate_hz is not None and abs(fs - sample_rate_hz) > 1e-3 * sample_rate_hz:
            raise SignalError(
                f"{path}: time column gives {fs:.6g} Hz but sample_rate_hz = {sample_rate_hz:.6g}"
            )
    elif sample_rate_hz is not None:
        t = np.arange(x.size) / float(sample_rate_hz)
    else:
        raise SignalError(
            f"{path}: no time column (one of {', '.join(TIME_COLUMN_NAMES)}) and no sample_rate_hz given"
        )
    _check_finite(x, str(path))
    return t, x, name


def _all_float(row: list[str]) -> bool:
    try:
        [float(v) for v in row]
    except ValueError:
        return False
    return True


def _load_wav(
    path: pathlib.Path, channel: str | int | None, sample_rate_hz: float | None
) -> tuple[np.ndarray, np.ndarray, str]:
    from scipy.io import wavfile

    try:
        fs, data = wavfile.read(path)
    except (ValueError, OSError) as exc:
        raise SignalError(f"{path}: cannot read WAV ({exc})") from None
    if sample_rate_hz is not None and abs(fs - sample_rate_hz) > 1e-3 * sample_rate_hz:
        raise SignalError(f"{path}: WAV sample rate is {fs} Hz but sample_rate_hz = {sample_rate_hz:.6g}")
    data = np.asarray(data)
    if np.issubdtype(data.dtype, np.integer):
        info = np.iinfo(data.dtype)
        # Scale to a full scale of 1; unsigned (8-bit) WAV is offset binary around mid-scale.
        half = (int(info.max) + 1) // 2 if info.min == 0 else int(info.max) + 1
        data = (data.astype(float) - (half if info.min == 0 else 0)) / half
    data = data.astype(float).reshape(data.shape[0], -1)
    names = [str(i) for i in range(data.shape[1])]
    col = _pick_channel(path, names, channel)
    x = data[:, col]
    _check_finite(x, str(path))
    return np.arange(x.size) / float(fs), x, names[col]


def _check_finite(x: np.ndarray, source: str) -> None:
    bad = np.flatnonzero(~np.isfinite(x))
    if bad.size:
        raise SignalError(f"{source}: non-finite sample at index {int(bad[0])}")


def uniform_sample_interval(t: np.ndarray, source: str = "signal") -> float:
    """The sample interval of a uniform, increasing time vector; SignalError otherwise.

    Steps may deviate from the mean step by 1 % (rounding of printed time stamps), not more.
    """
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise SignalError(f"{source}: time vector needs at least two samples")
    _check_finite(t, source)
    dt = (t[-1] - t[0]) / (t.size - 1)
    steps = np.diff(t)
    if dt <= 0 or np.any(steps <= 0):
        raise SignalError(f"{source}: time column is not strictly increasing")
    worst = int(np.argmax(np.abs(steps - dt)))
    if abs(steps[worst] - dt) > 1e-2 * dt:
        raise SignalError(
            f"{source}: non-uniform time column (step {steps[worst]:.6g} s after sample {worst} vs mean "
            f"{dt:.6g} s); resample to a uniform grid first"
        )
    return float(dt)
