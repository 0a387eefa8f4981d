"""The three hosts the seed's claims are checked on, and the library computations they share.

* the base model (name ``seed_base``): the model section of the problem that holds the ``claims``
  section (problems/seed_study.yaml: the seed's base model m = 1 kg, kx = 11, ky = 20, k = 10 N/m,
  45 deg, undamped, normal force from the y springs), used by the seed's sections up to "Analysis of
  Stiffness Variation";
* the main host: the host of ``claims.main_problem`` (problems/brake_moan_260hz.yaml), calibrated
  by that problem's own calibration section; named after that problem;
* the variant: the host of ``claims.variant_problem`` (problems/seed_tmd_variant.yaml), named after
  that problem.

Every quantity is computed on demand (``cached_property``) so a claim pays only for what it uses
and shared results (TMD maps, drift sweeps, time-domain runs) are computed once.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from ..build import build_host
from ..calibration import CalibrationResult
from ..core import Design
from ..core.design import NO_TMD
from ..floquet import FloquetResult, floquet
from ..models import SymbolicModel, with_tmds
from ..parameters import ParameterSpace
from ..progress import RunOptions
from ..spec.calibration import CalibrationSpec, StructuralDamping
from ..spec.claims import ClaimsSpec
from ..spec.loader import ProblemError
from ..spec.problem import load_problem
from ..spec.studies import MapSpec
from ..studies.map2d import MapResult, run_map
from ..studies.sweep import SweepResult
from ..timedomain import (
    IntegratorOptions,
    RunResult,
    TimeDomainStudy,
    run_designs,
    drift_scenarios,
    reference_tmd_design,
)
from . import runs
from .hosts import LoadedHost, calibrated, load_host
from .mechanics import growth_rate, sweep

BASE = "seed_base"
SEED_MARKER = ("seed 5 %/10 %", 0.05, 0.10)


def reference_tmd_space(host: SymbolicModel, frequency_hz: float) -> ParameterSpace:
    """Host plus the seed's 5 %/10 % TMD on y tuned to ``frequency_hz``; virtual ratio names resolvable."""
    return ParameterSpace.attach(host, reference_tmd_design(host, frequency_hz).tmds)


def host_space(host: SymbolicModel) -> ParameterSpace:
    return ParameterSpace.attach(host, ())


def _problem_file(spec_value: str, base_dir: Path, key: str) -> LoadedHost:
    path = Path(base_dir) / spec_value
    if not path.is_file():
        raise ProblemError(f"claims.{key}: problem file not found: {path}")
    return load_host(path)


@dataclass(frozen=True)
class ClaimContext:
    """The hosts and their shared computations; see the module docstring.

    Build it with :meth:`load` (a claims section, the base model and the folder the problem files
    are relative to) or :meth:`from_problem` (a problem file with a claims section).
    """

    base: SymbolicModel
    main_host: LoadedHost
    variant_host: LoadedHost
    options: RunOptions = RunOptions(quiet=True)
    anchor_distance_m: float = 1.0

    @classmethod
    def load(cls, spec: ClaimsSpec, base: SymbolicModel, base_dir: Path | str,
             options: RunOptions = RunOptions(quiet=True)) -> ClaimContext:
        main = _problem_file(spec.main_problem, Path(base_dir), "main_problem")
        variant = _problem_file(spec.variant_problem, Path(base_dir), "variant_problem")
        if main.calibration is None:
            raise ProblemError(f"claims.main_problem: {main.path} has no calibration section (the main host is "
                               "the calibrated one, and its calibration is what the damping alternatives vary)")
        if len({BASE, main.name, variant.name}) != 3:
            raise ProblemError(f"claims: the hosts need distinct names, found {BASE}, {main.name}, {variant.name}")
        return cls(base, main, variant, options)

    @classmethod
    def from_problem(cls, path: Path | str, options: RunOptions = RunOptions(quiet=True)) -> ClaimContext:
        """The context of a problem file with a ``claims`` section (e.g. problems/seed_study.yaml)."""
        problem, located = load_problem(path)
        base = build_host(problem.model, located.source_dir)
        return cls.load(problem.claims or ClaimsSpec(), base, located.source_dir, options)

    # ---- hosts --------------------------------------------------------------------------------
    @property
    def main_name(self) -> str:
        return self.main_host.name

    @property
    def variant_name(self) -> str:
        return self.variant_host.name

    @property
    def tmd_hosts(self) -> tuple[str, str]:
        """The names of the hosts the TMD claims are checked on."""
        return (self.main_name, self.variant_name)

    @property
    def main(self) -> SymbolicModel:
        return self.main_host.model

    @property
    def main_calibration(self) -> CalibrationResult:
        return self.main_host.calibration

    @property
    def variant(self) -> SymbolicModel:
        return self.variant_host.model

    def host(self, name: str) -> SymbolicModel:
        hosts = {BASE: self.base, self.main_name: self.main, self.variant_name: self.variant}
        if name not in hosts:
            raise KeyError(f"no host {name!r}; hosts: {', '.join(hosts)}")
        return hosts[name]

    @property
    def calibration_spec(self) -> CalibrationSpec:
        """The main problem's calibration section."""
        return self.main_host.problem.calibration

    @property
    def target_frequency_hz(self) -> float:
        """The measured mode's frequency (the main problem's calibration target): the TMD's tuning."""
        return float(self.calibration_spec.target.frequency_hz)

    @property
    def target_growth_rate_per_s(self) -> float:
        return float(self.calibration_spec.target.growth_rate_per_s)

    @property
    def modal_damping_ratio(self) -> float | None:
        """The main problem's modal damping ratio (None if its damping is not given as modal)."""
        return self.calibration_spec.structural_damping.modal_damping_ratio

    def recalibrated_main(self, modal_damping_ratio: float) -> tuple[SymbolicModel, CalibrationResult]:
        """The main host calibrated by its problem's calibration section with another modal damping."""
        if modal_damping_ratio == self.modal_damping_ratio:
            return self.main, self.main_calibration
        spec = self.calibration_spec.model_copy(
            update={"structural_damping": StructuralDamping(modal_damping_ratio=modal_damping_ratio)})
        return calibrated(self.main_host.shape, spec, f"{self.main_name} at {100 * modal_damping_ratio:g} % damping")

    def seed_design(self, name: str) -> Design:
        """The seed's 5 %/10 % TMD on host ``name``, tuned to the target frequency."""
        return reference_tmd_design(self.host(name), self.target_frequency_hz)

    def tmd_space(self, host: SymbolicModel) -> ParameterSpace:
        return reference_tmd_space(host, self.target_frequency_hz)

    # ---- base model ---------------------------------------------------------------------------
    @cached_property
    def mu_sweep(self) -> SweepResult:
        """The seed's discretisation: mu in [0, 0.6], 100 steps, undamped."""
        return sweep(host_space(self.base), "mu_undamped", "mu", 0.0, 0.6, 100)

    def stiffness_sweep(self, parameter: str) -> SweepResult:
        return self._stiffness_sweeps[parameter]

    @cached_property
    def _stiffness_sweeps(self) -> dict[str, SweepResult]:
        return {p: sweep(host_space(self.base), f"{p}_mu_0p5", p, 0.0, 30.0, 301, {"mu": 0.5})
                for p in ("kx_N_per_m", "ky_N_per_m", "kc_N_per_m")}

    def damped_mu_sweep(self, dx: float, dy: float) -> SweepResult:
        return sweep(host_space(self.base), "mu_damped", "mu", 0.0, 0.6, 100,
                     {"dx_N_s_per_m": dx, "dy_N_s_per_m": dy})

    @cached_property
    def baselines(self) -> TimeDomainStudy:
        """The seed's own time-domain runs (regimes, geometric nonlinearity): :mod:`.runs`."""
        return runs.seed_time_domain(self.base, self.options, anchor_distance_m=self.anchor_distance_m)

    @cached_property
    def ky_oscillation_floquet(self) -> FloquetResult:
        """k_y(t) = 25 + 5 sin(2 pi t) N/m at mu = 0.5 on the base model."""
        return runs.ky_oscillation_floquet(self.base)

    @cached_property
    def ky_oscillation_run(self) -> RunResult:
        return runs.ky_oscillation_run(self.base, self.options)

    # ---- TMD hosts (main, variant) ------------------------------------------------------------
    def tmd_map(self, name: str) -> MapResult:
        return self._tmd_maps[name]

    @cached_property
    def _tmd_maps(self) -> dict[str, MapResult]:
        spec = MapSpec.model_validate({
            "kind": "map", "name": "tmd_map_tuning_1",
            "x": {"parameter": "tmd1_mass_ratio", "range": [0.01, 0.15], "points": 71},
            "y": {"parameter": "tmd1_damping_ratio", "range": [0.01, 0.30], "points": 59},
            "description": f"TMD on y tuned to {self.target_frequency_hz:g} Hz (tuning ratio 1), the seed's map "
                           "ranges."})
        out = {}
        for k in self.tmd_hosts:
            m = run_map(self.tmd_space(self.host(k)), spec, self.options)
            out[k] = dataclasses.replace(m, name=f"claims_{k}_tmd", markers=(SEED_MARKER,))
        return out

    def mass_ratio_sweep(self, name: str, damping_ratio: float) -> SweepResult:
        """Growth rate over the TMD mass ratio in [0.001, 0.15] at a fixed TMD damping ratio (computed
        once per (host, damping ratio): several claims read the same sweeps)."""
        k = (name, float(damping_ratio))
        if k not in self._mass_sweeps:
            self._mass_sweeps[k] = sweep(self.tmd_space(self.host(name)), "mass_ratio", "tmd1_mass_ratio", 0.001,
                                         0.15, 150, {"tmd1_damping_ratio": damping_ratio})
        return self._mass_sweeps[k]

    @cached_property
    def _mass_sweeps(self) -> dict[tuple[str, float], SweepResult]:
        return {}

    def tmd_growth_rate(self, name: str, mass_ratio: float, damping_ratio: float) -> float:
        return growth_rate(self.tmd_space(self.host(name)),
                           {"tmd1_mass_ratio": mass_ratio, "tmd1_damping_ratio": damping_ratio})

    def drift_sweep(self, name: str, with_tmd: bool) -> SweepResult:
        return self._drift[(name, with_tmd)]

    @cached_property
    def _drift(self) -> dict[tuple[str, bool], SweepResult]:
        out = {}
        for k in self.tmd_hosts:
            for t in (False, True):
                space = self.tmd_space(self.host(k)) if t else host_space(self.host(k))
                out[(k, t)] = sweep(space, "drift", "ky_drift", 0.7, 1.3, 601)
        return out

    def robustness(self, name: str) -> TimeDomainStudy:
        """The seed's three drift presets (factor on the drift target, 1 Hz, 4 s), no TMD and seed TMD."""
        return self._robustness[name]

    @cached_property
    def _robustness(self) -> dict[str, TimeDomainStudy]:
        return {k: run_designs(self.host(k), [Design(NO_TMD), self.seed_design(k)], drift_scenarios(),
                               self.options, IntegratorOptions(samples_per_period=12), name=f"robustness_{k}")
                for k in self.tmd_hosts}

    def drift_floquet(self, name: str, with_tmd: bool) -> FloquetResult:
        """Floquet exponent of r = 1 + 0.3 sin(2 pi t) on ky (the constant-sinusoidal preset)."""
        return self._floquet[(name, with_tmd)]

    @cached_property
    def _floquet(self) -> dict[tuple[str, bool], FloquetResult]:
        out = {}
        for k in self.tmd_hosts:
            h = self.host(k)
            for t in (False, True):
                model = with_tmds(h, list(self.seed_design(k).tmds)) if t else h
                out[(k, t)] = floquet(model, "ky_N_per_m", 1.0, 0.30, 1.0, "factor", rtol=1e-9)
        return out
