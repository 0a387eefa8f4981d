"""Identify the dominant growing mode (frequency, growth rate) of a measured signal.

Model of the window: x(t) = c0 + sum_k A_k exp(sigma_k t) cos(omega_k t + phi_k) (+ real exponential
terms) + white noise. The constant c0 is a model term, not a removed mean: the mean of a growing
signal is not its offset, and subtracting it would bias every pole.

Method, in order:

1. **Band and decimation.** The strongest spectral peak f_peak sets the analysis band
   f_max = 3 f_peak (or ``max_frequency_hz``); the signal is low-pass filtered by a Kaiser FIR and
   decimated so that f_max sits below the new Nyquist frequency. The filter is applied in "valid"
   mode (only outputs whose whole filter support lies in the data), so each exponential z^n comes out
   as H(z) z^n exactly: the poles are untouched and there is no edge transient.
2. **Matrix pencil** (Hua & Sarkar 1990, SVD-truncated, the shift-invariance form shared with
   ESPRIT) on the Hankel matrix of the decimated samples with pencil parameter L = N/3. The model
   order is the number of singular values above a noise threshold: the squared singular values of a
   Hankel matrix of white noise are close to exponentially distributed (they sample the periodogram),
   so the threshold is median(s^2) / ln 2 * (ln n + 3), about a 5 % chance that any pure-noise
   singular value passes.
3. **Variable-projection least squares** (Golub & Pereyra) refines the poles on the original
   samples of the window (the maximum-likelihood estimate under white noise), with the linear
   amplitudes eliminated; components whose fitted energy is not significantly above the noise are
   dropped first.
4. **Uncertainty**: the asymptotic (Gauss-Newton) covariance s^2 (J^T J)^-1 of the refined poles,
   with s^2 the residual variance, scaled by the ratio of the residual spectral density near the
   identified frequency to its mean (the variance of a narrow-band parameter depends on the noise
   density at that frequency, Whittle), so that coloured noise or a local misfit widen it.
5. **Dominant growing mode**: among oscillatory modes (0 < f < band) with growth rate > 0 and an
   energy at least ``min_energy_fraction`` of the most energetic mode, the one with the largest
   energy in the window. With no growing mode, the least-damped of the energetic ones is returned
   with ``growing = False``.

Amplitudes and the fitted curve are finally computed by linear least squares on the original
(undecimated) samples with the refined poles, together with the data of the figure (envelope of
the dominant part, spectrum). I/O (:func:`load_signal`) and drawing
(:mod:`tmd_design.report.render.identification`) are separate from the computation
(:func:`identify_signal`).
"""

from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass

import numpy as np
from scipy import linalg, optimize
from scipy import signal as sps

from .result import IdentifiedMode, SignalError
from .signal_io import MIN_SAMPLES, SignalSource, _check_finite, load_signal, uniform_sample_interval

MAX_REFINE_SAMPLES = 200_000


def identify_file(
    path: str | pathlib.Path,
    channel: str | int | None = None,
    sample_rate_hz: float | None = None,
    t_start_s: float | None = None,
    t_end_s: float | None = None,
    **kwargs,
) -> IdentifiedMode:
    """Read a CSV/WAV signal (see :func:`load_signal`) and identify its dominant growing mode.

    Extra keyword arguments go to :func:`identify_signal`.
    """
    t, x, name = load_signal(path, channel, sample_rate_hz)
    return identify_signal(t, x, t_start_s=t_start_s, t_end_s=t_end_s, source=str(path), channel=name, **kwargs)


def identify_source(spec: SignalSource, base_dir: pathlib.Path | None = None) -> IdentifiedMode:
    """Identify from a YAML :class:`SignalSource`; a relative path is taken from ``base_dir``."""
    path = pathlib.Path(spec.signal)
    if base_dir is not None and not path.is_absolute():
        path = pathlib.Path(base_dir) / path
    return identify_file(
        path,
        channel=spec.channel,
        sample_rate_hz=spec.sample_rate_hz,
        t_start_s=spec.t_start_s,
        t_end_s=spec.t_end_s,
        max_frequency_hz=spec.max_frequency_hz,
    )


def identify_signal(
    t_or_fs: np.ndarray | float,
    x: np.ndarray,
    *,
    t_start_s: float | None = None,
    t_end_s: float | None = None,
    max_frequency_hz: float | None = None,
    model_order: int | None = None,
    max_order: int = 30,
    min_energy_fraction: float = 0.01,
    source: str = "signal",
    channel: str | None = None,
) -> IdentifiedMode:
    """Identify the dominant growing mode of a uniformly sampled signal.

    Parameters
    ----------
    t_or_fs
        Time vector [s] (uniform) or the sample rate [Hz] (time then starts at 0).
    x
        Samples, one channel.
    t_start_s, t_end_s
        Analysis window (inclusive), in the time base of ``t_or_fs``; default the whole record.
        Choose the linear growth phase: saturation to a limit cycle is not an exponential.
    max_frequency_hz
        Upper end of the analysis band; default three times the strongest spectral peak.
    model_order
        Number of complex exponentials in the pencil (2 per oscillatory mode, 1 for the offset);
        default chosen from the singular values, at most ``max_order``.
    min_energy_fraction
        A mode must carry at least this fraction of the largest modal energy to be dominant.
    source, channel
        Names used in messages and in the result.

    Returns
    -------
    IdentifiedMode
    """
    t, x, fs = _window(t_or_fs, x, t_start_s, t_end_s, source)
    # Time from the window start: the amplitudes refer to it.
    fit = _fit(x, t - t[0], fs, max_frequency_hz, model_order, max_order, source)
    return _mode(fit, t, min_energy_fraction, source, channel)


@dataclass(frozen=True)
class _Fit:
    """The refined poles of one window and the samples they were fitted on.

    ``x, tau, fs``: the original window (tau from its start); ``y, tau_y, fs_y``: the decimated one;
    ``cov``: covariance of (sigma, omega) per oscillatory pole; ``on_original``: which samples the
    refinement used.
    """

    x: np.ndarray
    tau: np.ndarray
    fs: float
    y: np.ndarray
    tau_y: np.ndarray
    fs_y: float
    osc: np.ndarray
    real: np.ndarray
    cov: np.ndarray
    order: int
    on_original: bool


def _window(t_or_fs, x, t_start_s: float | None, t_end_s: float | None, source: str):
    """Checked samples of the analysis window: (t [s], x, sample rate [Hz])."""
    x = np.asarray(x, dtype=float)
    if x.ndim != 1:
        raise SignalError(f"{source}: expected one channel (1-D samples), found shape {x.shape}")
    _check_finite(x, source)
    if np.ndim(t_or_fs) == 0:
        fs = float(t_or_fs)
        if not (math.isfinite(fs) and fs > 0):
            raise SignalError(f"{source}: sample rate must be a positive number, found {t_or_fs}")
        t = np.arange(x.size) / fs
    else:
        t = np.asarray(t_or_fs, dtype=float)
        if t.shape != x.shape:
            raise SignalError(f"{source}: time vector has {t.size} samples, signal has {x.size}")
        fs = 1.0 / uniform_sample_interval(t, source)
    lo = t[0] if t_start_s is None else t_start_s
    hi = t[-1] if t_end_s is None else t_end_s
    sel = (t >= lo - 1e-9 / fs) & (t <= hi + 1e-9 / fs)
    if sel.sum() < MIN_SAMPLES:
        raise SignalError(
            f"{source}: window [{lo:.6g}, {hi:.6g}] s holds {int(sel.sum())} samples, at least {MIN_SAMPLES} are needed"
        )
    return t[sel], x[sel], fs


def _fit(x: np.ndarray, tau: np.ndarray, fs: float, max_frequency_hz: float | None, model_order: int | None,
         max_order: int, source: str) -> _Fit:
    """Band, decimation, matrix pencil, significance test and refinement (steps 1 to 4)."""
    f_max = _analysis_band(x, fs, max_frequency_hz, source)
    y, tau_y, fs_y = _decimate_valid(x, tau, fs, f_max)
    if y.size < MIN_SAMPLES:
        raise SignalError(f"{source}: too few samples ({y.size}) after decimation to the {f_max:.4g} Hz band")

    lam, order = _matrix_pencil(y, fs_y, model_order, max_order)
    osc, real = _split_poles(lam, fs_y, f_max, tau_y[-1])
    osc, real = _drop_insignificant(y, tau_y, osc, real)
    if osc.size == 0:
        raise SignalError(f"{source}: no oscillatory mode found above the noise in 0 to {f_max:.4g} Hz")
    # Refine on the original samples: the FIR underweights the last (numtaps - 1) / 2 samples, which
    # for a growing mode carry much of the information (20 % of the energy in the test case), so
    # refining on the decimated samples costs ~20 % in the growth-rate error. Very long records are
    # refined on the decimated samples to bound the cost.
    on_original = x.size <= MAX_REFINE_SAMPLES
    osc, real, cov = _refine(x, tau, osc, real) if on_original else _refine(y, tau_y, osc, real)
    return _Fit(x, tau, fs, y, tau_y, fs_y, osc, real, cov, order, on_original)


def _dominant(energy: np.ndarray, osc: np.ndarray, min_energy_fraction: float) -> tuple[int, bool]:
    """Index of the dominant mode (step 5) and whether it grows."""
    significant = energy >= min_energy_fraction * energy.max()
    growing = significant & (osc.real > 0)
    if growing.any():
        pool = np.flatnonzero(growing)
        return int(pool[np.argmax(energy[pool])]), True
    # The least-damped energetic mode is the one closest to instability.
    pool = np.flatnonzero(significant)
    return int(pool[np.argmax(osc.real[pool])]), False


def _noise_scale(fit: _Fit, resid: np.ndarray, f_d: float) -> float:
    """Coloured noise: the residual density near f_d over its mean, on the samples refined on."""
    if fit.on_original:
        return _local_noise_ratio(resid, fit.fs, f_d)
    By = _basis(fit.tau_y, fit.osc, fit.real)
    return _local_noise_ratio(fit.y - By @ linalg.lstsq(By, fit.y, lapack_driver="gelsy")[0], fit.fs_y, f_d)


def _mode(fit: _Fit, t: np.ndarray, min_energy_fraction: float, source: str, channel: str | None) -> IdentifiedMode:
    """Amplitudes, the fit and the dominant mode with its standard errors, on the original samples."""
    x, osc = fit.x, fit.osc
    B = _basis(fit.tau, osc, fit.real)
    coef, *_ = linalg.lstsq(B, x, lapack_driver="gelsy")
    fitted = B @ coef
    resid = x - fitted
    n_osc = osc.size
    comps = _oscillatory_components(B, coef, n_osc)
    energy = np.array([float(c @ c) for c in comps])
    amp = np.hypot(coef[1 : 1 + 2 * n_osc : 2], coef[2 : 2 + 2 * n_osc : 2])
    d, growing = _dominant(energy, osc, min_energy_fraction)

    f_d = osc[d].imag / (2 * np.pi)
    scale = _noise_scale(fit, resid, f_d)
    var_sigma = fit.cov[2 * d, 2 * d] * scale
    var_omega = fit.cov[2 * d + 1, 2 * d + 1] * scale

    all_modes = tuple(
        (float(osc[k].imag / (2 * np.pi)), float(osc[k].real), float(amp[k])) for k in np.argsort(osc.imag)
    )
    p_sig = float(np.mean((fitted - coef[0]) ** 2))
    p_noise = float(np.mean(resid**2))
    lam_d = osc[d]
    spectrum_hz, spectrum = _spectrum(x, fit.fs, float(coef[0]), all_modes, float(f_d))
    return IdentifiedMode(
        frequency_hz=float(f_d),
        growth_rate_per_s=float(lam_d.real),
        frequency_std_hz=float(math.sqrt(max(var_omega, 0.0)) / (2 * np.pi)),
        growth_rate_std_per_s=float(math.sqrt(max(var_sigma, 0.0))),
        damping_ratio_classical=float(-lam_d.real / abs(lam_d)),
        all_modes=all_modes,
        source=source,
        channel=channel,
        window_s=(float(t[0]), float(t[-1])),
        growing=growing,
        amplitude=float(amp[d]),
        offset=float(coef[0]),
        sample_rate_hz=float(fit.fs),
        analysis_rate_hz=float(fit.fs_y),
        model_order=int(fit.order),
        residual_rms=float(math.sqrt(p_noise)),
        snr_db=float(10 * math.log10(p_sig / p_noise)) if p_noise > 0 else float("inf"),
        t_s=t,
        x=x,
        fitted=fitted,
        dominant_component=comps[d],
        # The dominant mode isolated (offset and the other fitted modes removed), for its envelope.
        dominant_envelope=np.abs(sps.hilbert(x - (fitted - comps[d]))),
        spectrum_hz=spectrum_hz,
        spectrum=spectrum,
    )


def _spectrum(x: np.ndarray, fs: float, offset: float, all_modes, f_d: float) -> tuple[np.ndarray, np.ndarray]:
    """Hann amplitude spectrum of the window without its offset, up to the band the figure shows."""
    n = x.size
    w = np.hanning(n)
    amp = np.abs(np.fft.rfft((x - offset) * w)) * 2 / w.sum()
    f = np.fft.rfftfreq(n, 1 / fs)
    f_top = min(fs / 2, max(2.5 * max(m[0] for m in all_modes), 3 * f_d))
    keep = f <= f_top
    return f[keep], amp[keep]


def _analysis_band(x: np.ndarray, fs: float, max_frequency_hz: float | None, source: str) -> float:
    """Upper band edge [Hz]: three times the strongest spectral peak, below Nyquist."""
    nyq = fs / 2
    if max_frequency_hz is not None:
        if max_frequency_hz <= 0:
            raise SignalError(f"{source}: max_frequency_hz must be > 0")
        return float(min(max_frequency_hz, 0.8 * nyq))
    n = x.size
    # Mean removal is for locating the peak only; the model keeps the offset as a term.
    spec = np.abs(np.fft.rfft((x - x.mean()) * np.hanning(n))) ** 2
    f = np.fft.rfftfreq(n, 1 / fs)
    spec[f < 4 * fs / n] = 0.0  # ignore drift / the first resolution cells
    if not np.any(spec > 0):
        raise SignalError(f"{source}: no oscillation to identify (spectrum is zero above the lowest bins)")
    f_peak = f[int(np.argmax(spec))]
    return float(min(max(3.0 * f_peak, 20 * fs / n), 0.8 * nyq))


def _decimate_valid(x: np.ndarray, tau: np.ndarray, fs: float, f_max: float):
    """Low-pass (Kaiser FIR, 60 dB) and decimate so f_max < 0.8 of the new Nyquist frequency.

    Only outputs whose whole filter support is inside the data are kept, so a sum of exponentials
    stays a sum of exponentials with the same poles.
    """
    q = int(max(1, math.floor(fs / (2.5 * f_max))))
    if q == 1:
        return x, tau, fs
    cutoff = 0.8 / q  # fraction of the original Nyquist frequency
    width = 0.2 / q
    numtaps, beta = sps.kaiserord(60.0, width)
    numtaps |= 1
    h = sps.firwin(numtaps, cutoff, window=("kaiser", beta))
    full = np.convolve(x, h, mode="full")
    # full[i] = sum_k h[k] x[i - k]; complete support for numtaps-1 <= i <= N-1.
    first = numtaps - 1
    first += (-first) % q
    idx = np.arange(first, x.size, q)
    return full[idx], tau[idx], fs / q


def _matrix_pencil(y: np.ndarray, fs: float, model_order: int | None, max_order: int):
    """Continuous-time poles lambda = fs ln z of the SVD-truncated matrix pencil, and the order."""
    n = y.size
    # L = N/3 is the most efficient pencil; capped because the refinement, not the pencil, sets
    # the final accuracy and the SVD cost grows as N L^2.
    L = max(4, min(n // 3, 160))
    H = linalg.hankel(y[: n - L], y[n - L - 1 :])
    # Right singular vectors and squared singular values from the (L+1)^2 Gram matrix: its eigh is
    # several times cheaper than the SVD of the tall Hankel matrix and far less sensitive to BLAS
    # thread contention; squaring the conditioning only matters for components below
    # 1e-7 of the largest, which are under any realistic noise floor (the refinement, not the
    # pencil, sets the final accuracy).
    s2, W = linalg.eigh(H.T @ H)
    s2, W = np.clip(s2[::-1], 0.0, None), W[:, ::-1]
    if model_order is None:
        thresh = np.median(s2) / math.log(2) * (math.log(s2.size) + 3.0)
        order = int(np.count_nonzero(s2 > thresh))
        order = max(1, min(order, max_order))
    else:
        order = int(min(model_order, s2.size - 1))
    V = W[:, :order]  # (L+1, order), spans the row space: vectors (1, z, ..., z^L)
    Phi, *_ = linalg.lstsq(V[:-1], V[1:])
    z = linalg.eigvals(Phi)
    z = z[np.abs(z) > 1e-12]
    return fs * np.log(z.astype(complex)), order


def _split_poles(lam: np.ndarray, fs: float, f_max: float, duration: float):
    """Oscillatory poles (upper half, 0 < f < band edge) and real non-offset poles."""
    f = lam.imag / (2 * np.pi)
    df = 1.0 / max(duration, 1e-12)
    # A component growing by more than e^40 over the window is not identifiable (and overflows the
    # basis); one decaying by more than e^-1/2 per sample is a spike, not a mode.
    keep = (lam.real * duration < 40.0) & (lam.real > -0.5 * fs)
    osc = lam[keep & (f > 0.25 * df) & (f < min(f_max * 1.25, 0.95 * fs / 2))]
    real = lam[keep & (np.abs(f) < 1e-9 * fs)].real
    # The pole nearest z = 1 is the offset, which the refinement models as an exact constant.
    if real.size:
        real = np.delete(real, int(np.argmin(np.abs(real))))
    return osc, real


def _basis(tau: np.ndarray, osc: np.ndarray, real: np.ndarray) -> np.ndarray:
    cols = [np.ones_like(tau)]
    for lam in osc:
        e = np.exp(lam.real * tau)
        cols += [e * np.cos(lam.imag * tau), e * np.sin(lam.imag * tau)]
    for r in real:
        cols.append(np.exp(r * tau))
    return np.column_stack(cols)


def _oscillatory_components(B: np.ndarray, coef: np.ndarray, n_osc: int) -> list[np.ndarray]:
    """Fitted time series of each oscillatory component (basis columns 1 + 2k, 2 + 2k)."""
    return [B[:, 1 + 2 * k : 3 + 2 * k] @ coef[1 + 2 * k : 3 + 2 * k] for k in range(n_osc)]


def _drop_insignificant(y: np.ndarray, tau: np.ndarray, osc: np.ndarray, real: np.ndarray):
    """Drop components whose fitted energy is not 20x the noise energy of two free amplitudes."""
    B = _basis(tau, osc, real)
    coef, *_ = linalg.lstsq(B, y, lapack_driver="gelsy")
    r = y - B @ coef
    s2 = float(r @ r) / max(y.size - B.shape[1], 1)
    keep = [float(c @ c) > 20.0 * 2.0 * s2 for c in _oscillatory_components(B, coef, osc.size)]
    keep_r = []
    for j in range(real.size):
        c = B[:, 1 + 2 * osc.size + j] * coef[1 + 2 * osc.size + j]
        keep_r.append(float(c @ c) > 20.0 * s2)
    return osc[np.array(keep, dtype=bool)], real[np.array(keep_r, dtype=bool)]


def _refine(y: np.ndarray, tau: np.ndarray, osc: np.ndarray, real: np.ndarray):
    """Variable-projection least squares on the poles; covariance s^2 (J^T J)^-1 of (sigma, omega)."""
    n_o, n_r = osc.size, real.size
    theta0 = np.concatenate([np.column_stack([osc.real, osc.imag]).ravel(), real])

    def unpack(th):
        pairs = th[: 2 * n_o].reshape(n_o, 2)
        return pairs[:, 0] + 1j * pairs[:, 1], th[2 * n_o :]

    def resid(th):
        o, r = unpack(th)
        B = _basis(tau, o, r)
        coef, *_ = linalg.lstsq(B, y, lapack_driver="gelsy")
        return y - B @ coef

    dur = max(tau[-1], 1e-12)
    # Scale: a pole moves by about 1/duration per resolution cell in both sigma and omega.
    x_scale = np.full(theta0.size, 1.0 / dur)
    sol = optimize.least_squares(resid, theta0, method="lm", x_scale=x_scale, xtol=1e-10, ftol=1e-12)
    theta = sol.x
    o, r = unpack(theta)
    ok = sol.success and np.all(o.imag > 0) and np.all(np.abs(o.real) * dur < 40)
    if not ok:
        theta = theta0
        o, r = osc, real
    J = _jac(resid, theta, dur)
    res = resid(theta)
    p = theta.size + 1 + 2 * n_o + n_r
    s2 = float(res @ res) / max(y.size - p, 1)
    cov = s2 * linalg.pinv(J.T @ J)
    return o, r, cov


def _jac(fun, theta: np.ndarray, dur: float) -> np.ndarray:
    """Central-difference Jacobian of the projected residual."""
    h = 1e-4 / dur
    cols = []
    for i in range(theta.size):
        e = np.zeros_like(theta)
        e[i] = h
        cols.append((fun(theta + e) - fun(theta - e)) / (2 * h))
    return np.column_stack(cols)


def _local_noise_ratio(r: np.ndarray, fs: float, f0: float) -> float:
    """Residual spectral density within +-10 % of f0 (at least two Welch bins) over its mean.

    Welch segments of 256 samples trade resolution for a stable estimate: the ratio multiplies a
    variance, and its own scatter would otherwise widen the spread of the reported errors.
    """
    nper = int(min(r.size, 256))
    f, P = sps.welch(r, fs=fs, nperseg=nper)
    band = np.abs(f - f0) <= max(0.1 * f0, 2.0 * fs / nper)
    if not band.any() or P.mean() <= 0:
        return 1.0
    return float(max(P[band].mean() / P.mean(), 1e-3))
