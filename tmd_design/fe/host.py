"""An FE host: the full sparse model, its real modes, the CEA of the host and the reduced model the
designer and every other stage work on."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from ..models import SymbolicModel
from .cea import ComplexMode, RealModes, complex_modes, full_eigenpair, real_modes
from .io import MatrixFileError, read_coordinates, read_matrix, read_names
from .model import FEModel, aligned, check
from .reduce import Reduction, modal_mass, reduce, reduced_host


@dataclass(frozen=True)
class FEHost:
    """The full model and what the pipeline derives from it once."""

    model: FEModel
    modes: RealModes = field(repr=False)
    host_modes: tuple[ComplexMode, ...] = field(repr=False)
    target: ComplexMode = field(repr=False)
    reduction: Reduction = field(repr=False)
    host: SymbolicModel = field(repr=False)
    files: dict = field(default_factory=dict)
    read_time_s: float = 0.0
    modes_time_s: float = 0.0
    friction_vectors: int = 0
    mode_vectors: tuple[np.ndarray, ...] = field(default=(), repr=False)
    basis_modes: RealModes | None = field(default=None, repr=False)  # the designer's real modes

    def __post_init__(self) -> None:
        if self.basis_modes is None:
            object.__setattr__(self, "basis_modes", self.modes)

    def reduced_for(self, dofs: Sequence[str]) -> SymbolicModel:
        """A reduced host with static attachment modes at ``dofs`` (placement candidates)."""
        red = reduce(self.model, self.basis_modes, list(dofs), True, self.friction_vectors, self.mode_vectors)
        return reduced_host(self.model, red, {d: modal_mass(self.model, self.target.shape, d) for d in dofs})


def load_model(spec, base_dir: Path) -> tuple[FEModel, dict]:
    """Read and check the matrix files of an ``fe`` model section (MatrixFileError on any defect)."""
    files_spec = spec.files.model_dump(exclude_none=True)
    paths = {k: str(Path(base_dir) / v) for k, v in files_spec.items()}
    read = {k: read_matrix(p, spec.format) for k, p in paths.items()}
    names = None
    if spec.dof_names is not None:
        names = read_names(Path(base_dir) / spec.dof_names, next(iter(read.values())).matrix.shape[0])
    mats, dofs = aligned(read, names)
    n = len(dofs)
    zero = sp.csr_matrix((n, n))
    M = mats["M"]
    D = mats.get("D", zero)
    d = spec.damping
    if d.rayleigh_alpha_per_s or d.rayleigh_beta_s:
        D = D + d.rayleigh_alpha_per_s * M + d.rayleigh_beta_s * mats["K_s"]
    if d.structural_loss_factor:
        # Hysteretic damping i*eta*K_s replaced by the viscous eta/omega_ref K_s that dissipates the
        # same energy per cycle at the reference frequency (the usual CEA approximation).
        D = D + d.structural_loss_factor / (2 * np.pi * spec.reference_frequency_hz) * mats["K_s"]
    coords = read_coordinates(Path(base_dir) / spec.coordinates, dofs) if spec.coordinates else None
    model = FEModel(M.tocsr(), sp.csr_matrix(D), mats["K_s"], mats["K_f"], spec.mu, dofs, mats.get("D_f"), coords)
    check(model, paths)
    return model, paths


def build_fe_host(spec, base_dir: Path, attachment_dofs: Sequence[str]) -> FEHost:
    """Read, check, find the real modes and the host's complex modes, reduce with the attachments."""
    import time

    t0 = time.perf_counter()
    model, paths = load_model(spec, base_dir)
    for d in attachment_dofs:
        try:
            model.index(d)
        except KeyError as exc:
            raise MatrixFileError(exc.args[0]) from None
    t1 = time.perf_counter()
    r = spec.reduction
    modes = real_modes(model, r.max_frequency_hz, r.max_modes)
    if modes.frequencies_hz.size < 2:
        raise MatrixFileError(f"only {modes.frequencies_hz.size} real mode(s) below {r.max_frequency_hz:g} Hz; "
                              "raise reduction.max_frequency_hz")
    model = with_modal_damping(model, modes, spec.damping.modal_damping_ratio)
    host_modes = tuple(complex_modes(model, modes))
    target = _target(host_modes, spec.reference_frequency_hz)
    dofs = list(dict.fromkeys(attachment_dofs))
    vectors = unstable_mode_vectors(model, host_modes, r.unstable_mode_vectors)
    basis = design_modes(modes, r.design_max_frequency_hz)
    red = reduce(model, basis, dofs, True, r.friction_vectors, vectors)
    masses = {d: modal_mass(model, target.shape, d) for d in dofs}
    host = reduced_host(model, red, masses)
    return FEHost(model, modes, host_modes, target, red, host, paths, t1 - t0, time.perf_counter() - t1,
                  r.friction_vectors, vectors, basis)


def design_modes(modes: RealModes, max_frequency_hz: float | None) -> RealModes:
    """The CEA's real modes up to ``max_frequency_hz`` (at least two; all when None)."""
    if max_frequency_hz is None or max_frequency_hz >= modes.cutoff_hz:
        return modes
    keep = max(2, int(np.sum(modes.frequencies_hz <= max_frequency_hz)))
    return RealModes(modes.frequencies_hz[:keep], modes.shapes[:, :keep], float(max_frequency_hz), True)


def with_modal_damping(model: FEModel, modes: RealModes, zeta: float) -> FEModel:
    """The model with modal damping ``zeta`` on every kept elastic mode: D += M Phi diag(2 zeta
    omega) Phi^T M for mass-normalised Phi, kept as a low-rank term (rigid-body modes get none)."""
    if zeta <= 0:
        return model
    w = 2 * np.pi * modes.frequencies_hz
    keep = w > 0
    U = model.M @ modes.shapes[:, keep]
    return dataclasses.replace(model, damping_low_rank=(np.asarray(U), 2 * zeta * w[keep]))


def unstable_mode_vectors(model: FEModel, modes: Sequence[ComplexMode], count: int) -> tuple[np.ndarray, ...]:
    """The full model's complex shapes of the ``count`` least stable unstable projected modes (one
    sparse shift-invert solve each, shifted at the projected eigenvalue); a failed solve adds none."""
    unstable = sorted((m for m in modes if m.unstable), key=lambda m: -m.growth_rate_per_s)[:count]
    K, D = model.stiffness(), model.damping()
    out = []
    for m in unstable:
        _, x, _, msg = full_eigenpair(model.M, D, K, m.eigenvalue, vectors=True, low_rank=model.damping_low_rank)
        if x is not None and not msg:
            out.append(x)
    return tuple(out)


def _target(modes: Sequence[ComplexMode], f_ref_hz: float) -> ComplexMode:
    """The unstable mode nearest the reference frequency (else the least stable mode)."""
    unstable = [m for m in modes if m.unstable]
    if unstable:
        return min(unstable, key=lambda m: abs(m.frequency_hz - f_ref_hz))
    return max(modes, key=lambda m: m.growth_rate_per_s)
