"""The three models the seed's claims are checked on, and the library computations they share.

* ``base``: the seed's base model (m = 1 kg, kx = 11, ky = 20, k = 10 N/m, 45 deg, undamped,
  normal force from the y springs), used by the seed's sections up to "Analysis of Stiffness
  Variation".
* ``main``: the calibrated brake-moan model of ``problems/brake_moan_260hz.yaml``: seed ratios
  11:20:10 scaled by one factor, mu free, 1 % modal damping on both DOFs at 260 Hz, calibrated
  here with :func:`tmd_design.calibration.calibrate` to 12.8 + i 2 pi 260.
* ``variant``: the low-k_y-edge model of ``problems/seed_tmd_variant.yaml`` (values below).

Every quantity is computed on demand (``cached_property``) so a claim pays only for what it uses
and shared results (TMD maps, drift sweeps, time-domain runs) are computed once.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..build import attach
from ..calibration import CalibrationResult, calibrate
from ..floquet import FloquetResult, floquet
from ..core import SEED_TMD_RATIOS
from ..models import SymbolicModel, friction_oscillator, with_tmds
from ..parameters import ParameterSpace
from ..progress import RunOptions
from ..spec.calibration import CalibrationSpec
from ..spec.model import TMDSpec
from ..spec.studies import MapSpec, SweepSpec
from ..stability import spectral_abscissa
from ..studies.map2d import MapResult, run_map
from ..studies.sweep import SweepResult, run_sweep
from ..timedomain import Design, IntegratorOptions, TimeDomainStudy, run_designs, seed_baselines
from ..timedomain import seed_robustness_scenarios, seed_tmd_design
from ..seed_study.hosts import shipped_host

TARGET_FREQUENCY_HZ = 260.0
TARGET_GROWTH_RATE = 12.8
SEED_MASS_RATIO, _, SEED_DAMPING_RATIO = SEED_TMD_RATIOS

MODEL_LABELS = {
    "base": "seed base model (m=1, kx=11, ky=20, k=10 N/m, undamped)",
    "main": "main: calibrated brake-moan model (11:20:10 scaled, mu free, 1 % modal damping)",
    "variant": "low-k_y-edge variant (problems/seed_tmd_variant.yaml)",
}

SEED_BASE = {"m_kg": 1.0, "kx_N_per_m": 11.0, "ky_N_per_m": 20.0, "kc_N_per_m": 10.0, "alpha_deg": 45.0}

# problems/seed_tmd_variant.yaml (issue 10): calibrated to the same mode on the low k_y edge.
VARIANT = dict(shipped_host("seed_tmd_variant"))


def calibration_spec(modal_damping_ratio: float = 0.01, multistart: int = 2) -> CalibrationSpec:
    """The calibration section of problems/brake_moan_260hz.yaml with a chosen modal damping."""
    return CalibrationSpec.model_validate({
        "target": {"frequency_hz": TARGET_FREQUENCY_HZ, "growth_rate_per_s": TARGET_GROWTH_RATE},
        "free": [{"parameterisation": "stiffness_scale", "bounds": [1.0e3, 1.0e7]},
                 {"parameter": "mu", "bounds": [0.0, 1.0]}],
        "structural_damping": {"modal_damping_ratio": modal_damping_ratio},
        "multistart": multistart,
    })


def calibrated_main(modal_damping_ratio: float, options: RunOptions) -> tuple[SymbolicModel, CalibrationResult]:
    """The seed-ratio host calibrated to 260 Hz / +12.8 1/s at the given modal damping."""
    host = friction_oscillator({**SEED_BASE, "mu": 0.3})
    cal = calibrate(host, calibration_spec(modal_damping_ratio), options)
    if not cal.ok:
        raise RuntimeError(f"calibration of the main model failed: {cal.status}: {cal.message}")
    return dataclasses.replace(host, nominal=cal.calibrated_nominal), cal


def tmd_spec(mass_ratio: float = SEED_MASS_RATIO, damping_ratio: float = SEED_DAMPING_RATIO,
             tuning_ratio: float = 1.0, frequency_hz: float = TARGET_FREQUENCY_HZ) -> TMDSpec:
    """The seed's TMD on y, ratios referred to ``frequency_hz`` (default the unstable 260 Hz)."""
    return TMDSpec(name="tmd1", dof="y", mass_ratio=mass_ratio, tuning_ratio=tuning_ratio,
                   damping_ratio=damping_ratio, reference_frequency_hz=frequency_hz)


def tmd_space(host: SymbolicModel, tmd: TMDSpec | None = None) -> ParameterSpace:
    """Host plus the seed's TMD (or ``tmd``), virtual ratio names resolvable; drift on ky."""
    return attach(host, [tmd or tmd_spec()], "ky_N_per_m")


def host_space(host: SymbolicModel) -> ParameterSpace:
    return ParameterSpace(host, (), "ky_N_per_m")


def growth_rate(space: ParameterSpace, overrides: dict | None = None) -> float:
    """Spectral abscissa [1/s] at the nominal point of ``space`` with ``overrides``."""
    return float(spectral_abscissa(space.state_matrices(None, overrides or {})[0]))


def sweep(space: ParameterSpace, name: str, parameter: str, lo: float, hi: float, points: int,
          overrides: dict | None = None) -> SweepResult:
    spec = SweepSpec.model_validate({"kind": "sweep", "name": name, "parameter": parameter, "range": [lo, hi],
                                     "points": points, "set": overrides or {}})
    return run_sweep(space, spec)


def stable_from(result: SweepResult) -> float:
    """Smallest swept value above which the rest of the range is stable (nan if never; lo if always)."""
    ivs = result.unstable_intervals
    hi = float(result.grid[-1])
    if not ivs:
        return float(result.grid[0])
    last = ivs[-1]
    return float("nan") if last[1] >= hi else float(last[1])


@dataclass(frozen=True)
class ClaimContext:
    """Models and shared computations; see the module docstring."""

    options: RunOptions = RunOptions(quiet=True)
    anchor_distance_m: float = 1.0

    # ---- models -------------------------------------------------------------------------------
    @cached_property
    def base(self) -> SymbolicModel:
        return friction_oscillator(SEED_BASE)

    @cached_property
    def _main(self) -> tuple[SymbolicModel, CalibrationResult]:
        return calibrated_main(0.01, self.options)

    @property
    def main(self) -> SymbolicModel:
        return self._main[0]

    @property
    def main_calibration(self) -> CalibrationResult:
        return self._main[1]

    @cached_property
    def variant(self) -> SymbolicModel:
        return friction_oscillator(VARIANT)

    def host(self, key: str) -> SymbolicModel:
        return {"base": self.base, "main": self.main, "variant": self.variant}[key]

    # ---- seed base model ----------------------------------------------------------------------
    @cached_property
    def mu_sweep(self) -> SweepResult:
        """The seed's discretisation: mu in [0, 0.6], 100 steps, undamped."""
        return sweep(host_space(self.base), "mu_undamped", "mu", 0.0, 0.6, 100)

    def stiffness_sweep(self, parameter: str) -> SweepResult:
        return sweep(host_space(self.base), f"{parameter}_mu_0p5", parameter, 0.0, 30.0, 301, {"mu": 0.5})

    def damped_mu_sweep(self, dx: float, dy: float) -> SweepResult:
        return sweep(host_space(self.base), "mu_damped", "mu", 0.0, 0.6, 100,
                     {"dx_N_s_per_m": dx, "dy_N_s_per_m": dy})

    @cached_property
    def baselines(self) -> TimeDomainStudy:
        """The seed's own time-domain runs (regimes, geometric nonlinearity), shortened."""
        return seed_baselines(self.options, regime_duration_s=20.0, critical_duration_s=100.0,
                              nonlinear_duration_s=40.0, anchor_distance_m=self.anchor_distance_m)

    @cached_property
    def ky_oscillation_floquet(self) -> FloquetResult:
        """k_y(t) = 25 + 5 sin(2 pi t) N/m at mu = 0.5 on the base model."""
        return floquet(self.base, "ky_N_per_m", 25.0, 5.0, 1.0, "absolute", {"mu": 0.5})

    @cached_property
    def ky_oscillation_run(self) -> TimeDomainStudy:
        from ..timedomain import ParameterVariation, Scenario

        sc = Scenario("ky_oscillating", 30.0, (ParameterVariation("ky_N_per_m", "25 + 5*sin(2*pi*t)", "absolute"),),
                      {"mu": 0.5}, {"x": 0.001})
        return run_designs(self.base, [Design("no_tmd")], [sc], self.options, name="ky_oscillating")

    # ---- TMD models (main, variant) -----------------------------------------------------------
    def tmd_map(self, key: str) -> MapResult:
        return self._tmd_maps[key]

    @cached_property
    def _tmd_maps(self) -> dict[str, MapResult]:
        spec = MapSpec.model_validate({
            "kind": "map", "name": "tmd_map_tuning_1",
            "x": {"parameter": "tmd1_mass_ratio", "range": [0.01, 0.15], "points": 71},
            "y": {"parameter": "tmd1_damping_ratio", "range": [0.01, 0.30], "points": 59},
            "description": "TMD on y tuned to 260 Hz (tuning ratio 1), the seed's map ranges."})
        return {k: run_map(tmd_space(self.host(k)), spec, self.options) for k in ("main", "variant")}

    def mass_ratio_sweep(self, key: str, damping_ratio: float) -> SweepResult:
        """Growth rate over the TMD mass ratio in [0.001, 0.15] at a fixed TMD damping ratio (computed
        once per (model, damping ratio): several claims read the same sweeps)."""
        k = (key, float(damping_ratio))
        if k not in self._mass_sweeps:
            self._mass_sweeps[k] = sweep(tmd_space(self.host(key)), "mass_ratio", "tmd1_mass_ratio", 0.001, 0.15,
                                         150, {"tmd1_damping_ratio": damping_ratio})
        return self._mass_sweeps[k]

    @cached_property
    def _mass_sweeps(self) -> dict[tuple[str, float], SweepResult]:
        return {}

    def tmd_growth_rate(self, key: str, mass_ratio: float, damping_ratio: float) -> float:
        return growth_rate(tmd_space(self.host(key)),
                           {"tmd1_mass_ratio": mass_ratio, "tmd1_damping_ratio": damping_ratio})

    def drift_sweep(self, key: str, with_tmd: bool) -> SweepResult:
        return self._drift[(key, with_tmd)]

    @cached_property
    def _drift(self) -> dict[tuple[str, bool], SweepResult]:
        out = {}
        for k in ("main", "variant"):
            for t in (False, True):
                space = tmd_space(self.host(k)) if t else host_space(self.host(k))
                out[(k, t)] = sweep(space, "drift", "ky_drift", 0.7, 1.3, 601)
        return out

    def robustness(self, key: str) -> TimeDomainStudy:
        return self._robustness[key]

    @cached_property
    def _robustness(self) -> dict[str, TimeDomainStudy]:
        out = {}
        for k in ("main", "variant"):
            h = self.host(k)
            out[k] = run_designs(h, [Design("no_tmd"), seed_tmd_design(h)], seed_robustness_scenarios(),
                                 self.options, IntegratorOptions(samples_per_period=12), name=f"robustness_{k}")
        return out

    def drift_floquet(self, key: str, with_tmd: bool) -> FloquetResult:
        """Floquet exponent of r = 1 + 0.3 sin(2 pi t) on ky (the constant-sinusoidal preset)."""
        return self._floquet[(key, with_tmd)]

    @cached_property
    def _floquet(self) -> dict[tuple[str, bool], FloquetResult]:
        out = {}
        for k in ("main", "variant"):
            h = self.host(k)
            for t in (False, True):
                model = with_tmds(h, list(seed_tmd_design(h).tmds)) if t else h
                out[(k, t)] = floquet(model, "ky_N_per_m", 1.0, 0.30, 1.0, "factor", rtol=1e-9)
        return out

    def nominal_eigenvalue(self, key: str) -> complex:
        """Dominant eigenvalue of a host at its nominal point."""
        h = self.host(key)
        lam = np.linalg.eigvals(np.array(h.state_function(h.parameter_vector())))
        return complex(max(lam, key=lambda e: (e.real, e.imag)))


def divergence_time_at_constant_rate(sigma: float, factor: float = 1e6) -> float:
    """Time [s] for an amplitude to grow by ``factor`` at constant growth rate ``sigma``."""
    return math.log(factor) / sigma if sigma > 0 else float("inf")
