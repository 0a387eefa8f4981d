"""Mode identification from a signal (issue 3 items 4-5).

Reference values: the synthetic signals are built here from their closed form (a sum of exponential
sinusoids + offset + white noise), so the truth is known exactly. SNR definition used throughout:

    SNR = mean over the analysis window of (modal part)^2 / noise variance,  20 dB = 100,

where the modal part excludes the offset (the harder definition). Tolerances from the issue:
frequency within 0.1 %, growth rate within 5 % at 20 dB. The standard error is checked against
the Cramér-Rao bound computed independently from the Fisher information of the true model.
"""

from __future__ import annotations

import importlib.util
import json
import math
import pathlib
import pickle
import struct

import numpy as np
import pytest
from scipy.io import wavfile

from tmd_design.identify import (
    IdentifiedMode,
    SignalError,
    SignalSource,
    identify_file,
    identify_signal,
    identify_source,
    load_signal,
)
from tmd_design.identify.result import identification_result
from tmd_design.report.figures import Figures
from tmd_design.report.render import identification as render

ROOT = pathlib.Path(__file__).resolve().parents[1]
DATA = ROOT / "problems" / "data"
CSV = DATA / "brake_moan_260hz.csv"
WAV = DATA / "brake_moan_260hz.wav"

F_TRUE, G_TRUE = 260.0, 12.8  # issue 3: target eigenvalue 12.8 + i 2 pi 260
FS, T = 10_000.0, 0.5


def moan(seed: int, snr_db: float = 20.0, offset: float = 1.5, second: bool = True):
    """260 Hz at +12.8 1/s (0.1 m/s^2 at t=0), 410 Hz at -30 1/s (20 m/s^2), offset, white noise."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(FS * T)) / FS
    modal = 0.1 * np.exp(G_TRUE * t) * np.cos(2 * np.pi * F_TRUE * t + rng.uniform(0, 2 * np.pi))
    if second:
        modal += 20.0 * np.exp(-30.0 * t) * np.cos(2 * np.pi * 410.0 * t + rng.uniform(0, 2 * np.pi))
    noise_std = math.sqrt(np.mean(modal**2) / 10 ** (snr_db / 10))
    return t, modal + offset + noise_std * rng.standard_normal(t.size), noise_std


# --------------------------------------------------------------------------------------------------
# Truth recovery


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4, 5])
def test_recovers_growing_mode_at_20db_with_second_mode_and_offset(seed):
    t, x, _ = moan(seed)
    m = identify_signal(t, x)
    assert m.growing
    assert abs(m.frequency_hz - F_TRUE) < 1e-3 * F_TRUE  # issue: 0.1 %
    assert abs(m.growth_rate_per_s - G_TRUE) < 0.05 * G_TRUE  # issue: 5 %
    # The standard error covers the error (4 sigma: fails with probability ~1e-4 per seed if honest).
    assert abs(m.frequency_hz - F_TRUE) < 4 * m.frequency_std_hz
    assert abs(m.growth_rate_per_s - G_TRUE) < 4 * m.growth_rate_std_per_s
    # The second (decaying) mode and the offset are in the model, not absorbed by the dominant one.
    f_all = [f for f, _, _ in m.all_modes]
    k = int(np.argmin(np.abs(np.array(f_all) - 410.0)))
    assert abs(f_all[k] - 410.0) < 1.0 and abs(m.all_modes[k][1] + 30.0) < 3.0
    assert abs(m.offset - 1.5) < 0.1


def test_standard_error_matches_cramer_rao_bound():
    """Residual-based std vs the CRB sigma_n^2 (J^T J)^-1 of the true 9-parameter model (independent)."""
    t, x, noise_std = moan(7)
    m = identify_signal(t, x)
    rng = np.random.default_rng(7)
    ph1, ph2 = rng.uniform(0, 2 * np.pi), rng.uniform(0, 2 * np.pi)
    theta = np.array([G_TRUE, 2 * np.pi * F_TRUE, 0.1 * math.cos(ph1), -0.1 * math.sin(ph1),
                      -30.0, 2 * np.pi * 410.0, 20 * math.cos(ph2), -20 * math.sin(ph2), 1.5])

    def model(th):
        s1, w1, a1, b1, s2, w2, a2, b2, c = th
        return (c + np.exp(s1 * t) * (a1 * np.cos(w1 * t) + b1 * np.sin(w1 * t))
                + np.exp(s2 * t) * (a2 * np.cos(w2 * t) + b2 * np.sin(w2 * t)))

    h = 1e-6 * np.maximum(np.abs(theta), 1.0)
    J = np.column_stack([(model(theta + e) - model(theta - e)) / (2 * e[i]) for i, e in enumerate(np.diag(h))])
    crb = noise_std**2 * np.linalg.inv(J.T @ J)
    crb_sigma, crb_f = math.sqrt(crb[0, 0]), math.sqrt(crb[1, 1]) / (2 * np.pi)
    # Measured on this machine: CRB 0.037 1/s and 0.0059 Hz; reported within ~10 %.
    assert 0.7 < m.growth_rate_std_per_s / crb_sigma < 1.4
    assert 0.7 < m.frequency_std_hz / crb_f < 1.4


def test_noise_free_signal_poles_exact_through_decimation():
    """The FIR is applied in 'valid' mode, so a noise-free sum of exponentials keeps its poles."""
    t, x, _ = moan(3, snr_db=300.0)
    m = identify_signal(t, x)
    assert m.analysis_rate_hz < FS  # decimation did happen
    assert abs(m.frequency_hz - F_TRUE) < 1e-7 * F_TRUE
    assert abs(m.growth_rate_per_s - G_TRUE) < 1e-6 * G_TRUE
    assert m.growth_rate_std_per_s < 1e-6


def test_no_growing_mode_reports_least_damped():
    t = np.arange(5000) / FS
    rng = np.random.default_rng(11)
    modal = np.exp(-5.0 * t) * np.cos(2 * np.pi * 260 * t) + 5 * np.exp(-30 * t) * np.cos(2 * np.pi * 410 * t)
    x = modal + 0.3 + math.sqrt(np.mean(modal**2) / 100) * rng.standard_normal(t.size)
    m = identify_signal(FS, x)
    assert not m.growing
    assert abs(m.frequency_hz - 260.0) < 0.26 and abs(m.growth_rate_per_s + 5.0) < 0.25
    assert m.damping_ratio_classical > 0


def test_window_restricts_samples():
    t, x, _ = moan(2)
    m = identify_signal(t, x, t_start_s=0.2, t_end_s=0.45)
    assert m.window_s[0] == pytest.approx(0.2, abs=1e-4) and m.window_s[1] == pytest.approx(0.45, abs=1e-4)
    assert abs(m.growth_rate_per_s - G_TRUE) < 0.05 * G_TRUE


# --------------------------------------------------------------------------------------------------
# The shipped measurement and the file readers


def _load_script():
    spec = importlib.util.spec_from_file_location("make_synthetic_moan", DATA / "make_synthetic_moan.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_shipped_csv_is_what_the_script_makes():
    t, a = _load_script().make_signal()
    data = np.loadtxt(CSV, delimiter=",", skiprows=1)
    assert data.shape == (5000, 2)
    np.testing.assert_allclose(data[:, 0], t, atol=1e-9)
    np.testing.assert_allclose(data[:, 1], a, rtol=1e-6, atol=1e-5)  # %.7g printing
    fs, w = wavfile.read(WAV)
    assert fs == 10_000 and w.dtype == np.float32
    np.testing.assert_allclose(w, a, rtol=1e-6, atol=1e-5)


@pytest.mark.parametrize("path", [CSV, WAV], ids=["csv", "wav"])
def test_shipped_file_identifies_260hz_12p8(path):
    m = identify_file(path)
    assert abs(m.frequency_hz - F_TRUE) < 1e-3 * F_TRUE
    assert abs(m.growth_rate_per_s - G_TRUE) < 0.05 * G_TRUE
    assert abs(m.growth_rate_per_s - G_TRUE) < 4 * m.growth_rate_std_per_s
    assert m.source == str(path)


def test_yaml_source_relative_to_base_dir():
    spec = SignalSource(signal="brake_moan_260hz.csv", channel="accel_m_per_s2")
    m = identify_source(spec, base_dir=DATA)
    assert m.channel == "accel_m_per_s2" and abs(m.frequency_hz - F_TRUE) < 0.26
    with pytest.raises(ValueError):
        SignalSource(signal="x.csv", sample_rate=10)  # extra keys forbidden


def test_csv_with_sample_rate_and_several_channels(tmp_path):
    t, x, _ = moan(4)
    p = tmp_path / "two.csv"
    np.savetxt(p, np.column_stack([x, -x]), delimiter=",", header="left_g,right_g", comments="")
    with pytest.raises(SignalError, match="no time column"):
        load_signal(p, "left_g")
    with pytest.raises(SignalError, match="several channels"):
        load_signal(p, None, 10_000.0)
    tt, xx, name = load_signal(p, "RIGHT_G", 10_000.0)  # case-insensitive match
    assert name == "right_g" and tt[1] == pytest.approx(1e-4) and xx[5] == pytest.approx(-x[5], rel=1e-6)
    m = identify_file(p, channel="left_g", sample_rate_hz=10_000.0)
    assert abs(m.frequency_hz - F_TRUE) < 0.26


def test_int16_stereo_wav(tmp_path):
    t, x, _ = moan(5)
    scale = 0.9 * 32767 / np.abs(x).max()
    pcm = np.column_stack([np.zeros_like(x), x * scale]).round().astype(np.int16)
    p = tmp_path / "stereo.wav"
    wavfile.write(p, 10_000, pcm)
    m = identify_file(p, channel=1)
    assert m.channel == "1"
    assert abs(m.frequency_hz - F_TRUE) < 1e-3 * F_TRUE and abs(m.growth_rate_per_s - G_TRUE) < 0.05 * G_TRUE


# --------------------------------------------------------------------------------------------------
# Bad input: one-line SignalError naming the file


def test_missing_file(tmp_path):
    p = tmp_path / "nope.csv"
    with pytest.raises(SignalError, match=r"nope\.csv: signal file not found"):
        identify_file(p)


def test_unknown_channel_suggests(tmp_path):
    with pytest.raises(SignalError) as exc:
        load_signal(CSV, "accel_m_per_s")
    msg = str(exc.value)
    assert "brake_moan_260hz.csv" in msg and "did you mean 'accel_m_per_s2'" in msg and "\n" not in msg
    assert isinstance(exc.value, ValueError)


def test_non_uniform_time_column(tmp_path):
    t, x, _ = moan(0)
    t = t.copy()
    t[100:] += 0.5e-4  # one step of 1.5 dt
    p = tmp_path / "jitter.csv"
    np.savetxt(p, np.column_stack([t, x]), delimiter=",", header="t,x", comments="", fmt="%.8g")
    with pytest.raises(SignalError, match=r"jitter\.csv: non-uniform time column"):
        load_signal(p, None)


def test_too_short_and_bad_windows(tmp_path):
    p = tmp_path / "short.csv"
    p.write_text("time_s,x\n" + "".join(f"{i / 1000},{math.sin(i)}\n" for i in range(20)))
    with pytest.raises(SignalError, match=r"short\.csv: only 20 samples"):
        load_signal(p, None)
    t, x, _ = moan(0)
    with pytest.raises(SignalError, match="holds"):
        identify_signal(t, x, t_start_s=0.1, t_end_s=0.101, source="rec")
    with pytest.raises(SignalError, match="no oscillation"):
        identify_signal(FS, np.full(1000, 3.0))


def test_non_numeric_and_wrong_format(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("time_s,x\n0,1\n0.001,abc\n")
    with pytest.raises(SignalError, match=r"bad\.csv: non-numeric value in data row 3"):
        load_signal(p, None)
    q = tmp_path / "sig.mat"
    q.write_bytes(struct.pack("4f", 1, 2, 3, 4))
    with pytest.raises(SignalError, match="unsupported signal format"):
        load_signal(q, None)


# --------------------------------------------------------------------------------------------------
# Results output


def test_summary_and_report(tmp_path):
    m = identify_file(CSV)
    assert isinstance(m, IdentifiedMode)
    s = json.loads(json.dumps(render.summary(m), allow_nan=False))
    assert s["frequency_hz"] == pytest.approx(m.frequency_hz) and s["growing"] is True
    assert len(s["all_modes"]) == len(m.all_modes) == 2
    md = render.markdown(m, Figures(tmp_path / "fig", "fig"))
    assert "fig/identification.png" in md
    assert (tmp_path / "fig" / "identification.png").stat().st_size > 10_000


def test_results_pickle_and_stage_result_renders(tmp_path):
    m = identify_file(CSV)
    m2 = pickle.loads(pickle.dumps(m))
    assert m2 == m and np.array_equal(m2.x, m.x) and np.array_equal(m2.spectrum, m.spectrum)
    # The figure data are computed by the identification, not by the renderer.
    assert m.dominant_envelope.shape == m.t_s.shape and m.spectrum_hz.shape == m.spectrum.shape
    assert m.spectrum_hz[-1] <= m.sample_rate_hz / 2
    # Two signals, compared with an explicit target: one figure per signal, one comparison per mode.
    r = identification_result((m, identify_file(WAV)), F_TRUE, G_TRUE)
    r2 = pickle.loads(pickle.dumps(r))
    assert r2 == r and r.kind == "identification"
    s = json.loads(json.dumps(render.summary(r), allow_nan=False))
    assert [c["source"] for c in s["target_comparison"]] == [str(CSV), str(WAV)]
    c = s["target_comparison"][0]
    assert c["growth_rate_difference_per_s"] == pytest.approx(m.growth_rate_per_s - G_TRUE, rel=1e-12)
    assert c["growth_rate_difference_in_std"] == pytest.approx(abs(m.growth_rate_per_s - G_TRUE) / m.growth_rate_std_per_s)
    assert c["consistent"] is True
    md = render.markdown(r, Figures(tmp_path / "fig"))
    assert "## " not in md.replace("### ", "")  # the heading is the pipeline's
    assert "### Signal `brake_moan_260hz.csv`" in md and "figures/identification_1.png" in md
    assert "consistent with the calibration target" in md
    for stem in ("identification", "identification_1"):
        assert (tmp_path / "fig" / f"{stem}.png").stat().st_size > 10_000
    # No target: no comparison.
    assert render.summary(identification_result((m,)))["target_comparison"] == []


def test_draw_functions_use_given_axes():
    from tmd_design.report.figures import figure

    m = identify_file(CSV)
    fig, axes = figure(2, 2)
    assert render.draw_identification(m, axes) is fig
    for draw in (render.draw_signal, render.draw_envelope, render.draw_spectrum, render.draw_poles):
        assert draw(m).axes  # a new figure when no axes are given


def test_identify_command_writes_report(tmp_path):
    from tmd_design.identify_cli import main_identify

    out = tmp_path / "out"
    assert main_identify([str(CSV), "--out", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["identification"]["growth_rate_per_s"] == pytest.approx(identify_file(CSV).growth_rate_per_s, rel=1e-12)
    md = (out / "report.md").read_text()
    assert md.startswith("# Identification: brake_moan_260hz.csv\n\n## Mode identified from the signal")
    assert "(./identification.png)" in md and (out / "identification.png").stat().st_size > 10_000
