"""Make the synthetic brake-moan "measurement" used by the identify -> calibrate chain.

Run from anywhere: ``python problems/data/make_synthetic_moan.py``; it (re)writes, next to itself,

* ``brake_moan_260hz.csv``: header ``time_s,accel_m_per_s2``, 5000 rows;
* ``brake_moan_260hz.wav``: the same samples, mono, 32-bit float, 10 kHz, in m/s^2.

The signal (deterministic, ``SEED``) is an accelerometer record of the onset of brake moan,
0.5 s at 10 kHz::

    a(t) = A1 exp(+12.8 t) cos(2 pi 260 t + phi1)     the unstable (growing) mode
         + A2 exp(-30 t)   cos(2 pi 410 t + phi2)     a decaying structural mode (brake application)
         + C                                          sensor offset
         + n(t)                                       white Gaussian noise

with A1 = 0.1 m/s^2 (60 m/s^2 at the end of the record), A2 = 20 m/s^2, C = 1.5 m/s^2 and the
noise standard deviation set for an SNR of 20 dB, defined as

    SNR = mean over the record of (a(t) - C - n(t))^2  /  noise variance  = 100,

i.e. the power of the modal (oscillatory) part only; the offset is not counted as signal, which
makes the definition the harder one. The growing mode is below the noise for the first ~0.2 s.
The true dominant eigenvalue is lambda = 12.8 + i 2 pi 260 1/s, the calibration target of issue 3.
"""

from __future__ import annotations

import pathlib

import numpy as np

SEED = 20260
SAMPLE_RATE_HZ = 10_000.0
DURATION_S = 0.5
SNR_DB = 20.0
OFFSET_M_PER_S2 = 1.5
# (frequency_hz, growth_rate 1/s, amplitude m/s^2 at t = 0, phase rad)
MODES = ((260.0, 12.8, 0.1, 0.3), (410.0, -30.0, 20.0, 1.1))

HERE = pathlib.Path(__file__).resolve().parent
CSV_PATH = HERE / "brake_moan_260hz.csv"
WAV_PATH = HERE / "brake_moan_260hz.wav"


def make_signal(seed: int = SEED) -> tuple[np.ndarray, np.ndarray]:
    """Time [s] and acceleration [m/s^2] of the synthetic record (see the module docstring)."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(round(DURATION_S * SAMPLE_RATE_HZ))) / SAMPLE_RATE_HZ
    modal = np.zeros_like(t)
    for f, sigma, amp, phase in MODES:
        modal += amp * np.exp(sigma * t) * np.cos(2 * np.pi * f * t + phase)
    noise_std = np.sqrt(np.mean(modal**2) / 10 ** (SNR_DB / 10))
    return t, modal + OFFSET_M_PER_S2 + noise_std * rng.standard_normal(t.size)


def main() -> None:
    from scipy.io import wavfile

    t, a = make_signal()
    # 4 decimals represent the 0.1 ms grid exactly; 7 significant digits keep rounding ~1e-7 relative.
    np.savetxt(CSV_PATH, np.column_stack([t, a]), delimiter=",", header="time_s,accel_m_per_s2",
               comments="", fmt=("%.4f", "%.7g"))
    wavfile.write(WAV_PATH, int(SAMPLE_RATE_HZ), a.astype(np.float32))
    print(f"wrote {CSV_PATH.name} and {WAV_PATH.name}: {t.size} samples at {SAMPLE_RATE_HZ:g} Hz")


if __name__ == "__main__":
    main()
