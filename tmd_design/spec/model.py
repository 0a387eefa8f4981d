"""The ``model`` section: which model family, its SI parameters, and any TMDs."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from .base import Finite, NonNegative, Positive, Strict


class FrictionParameters(Strict):
    """SI parameters of the 2-DOF friction oscillator (see tmd_design.models.friction_2dof)."""

    m_kg: Positive
    kx_N_per_m: NonNegative
    ky_N_per_m: NonNegative
    kc_N_per_m: NonNegative
    alpha_deg: Finite = 45.0
    dx_N_s_per_m: NonNegative = 0.0
    dy_N_s_per_m: NonNegative = 0.0
    mu: NonNegative = 0.0
    kn_N_per_m: NonNegative | None = None


class TMDSpec(Strict):
    """One TMD on a host DOF, in SI or as ratios (mass to host mass, frequency to reference)."""

    name: Annotated[str, Field(pattern=r"^[A-Za-z][A-Za-z0-9]*$")] = "tmd1"
    dof: str = "y"
    m_kg: Positive | None = None
    k_N_per_m: Positive | None = None
    d_N_s_per_m: NonNegative | None = None
    mass_ratio: Positive | None = None
    tuning_ratio: Positive | None = None
    damping_ratio: NonNegative | None = None
    reference_frequency_hz: Positive | None = None

    @model_validator(mode="after")
    def _one_parameterisation(self) -> "TMDSpec":
        si = [self.m_kg, self.k_N_per_m, self.d_N_s_per_m]
        ratios = [self.mass_ratio, self.tuning_ratio, self.damping_ratio]
        if all(v is not None for v in si) and all(v is None for v in ratios):
            return self
        if all(v is not None for v in ratios) and all(v is None for v in si):
            if self.reference_frequency_hz is None:
                raise ValueError("ratios need reference_frequency_hz (the frequency tuning_ratio refers to)")
            return self
        raise ValueError(
            "give either all of m_kg, k_N_per_m, d_N_s_per_m or all of mass_ratio, tuning_ratio, "
            "damping_ratio (+ reference_frequency_hz), not a mix"
        )


class FrictionModelSpec(Strict):
    family: Literal["friction_2dof"]
    normal_force: Literal["springs", "contact"] = "springs"
    parameters: FrictionParameters
    tmds: list[TMDSpec] = []

    @model_validator(mode="after")
    def _contact_needs_kn(self) -> "FrictionModelSpec":
        kn = self.parameters.kn_N_per_m
        if self.normal_force == "contact" and kn is None:
            raise ValueError("normal_force 'contact' needs parameters.kn_N_per_m (contact stiffness)")
        if self.normal_force == "springs" and kn is not None:
            raise ValueError("parameters.kn_N_per_m is only used with normal_force: contact")
        return self


Matrix = list[list[float]] | str


class MatrixModelSpec(Strict):
    """General linear model: matrices inline (lists of rows) or file names (.npy/.csv)."""

    family: Literal["matrix"]
    M: Matrix
    D: Matrix
    K_s: Matrix
    K_f: Matrix
    mu: NonNegative = 0.0
    dof_names: list[str] | None = None
    tmds: list[TMDSpec] = []


class FEFiles(Strict):
    """Matrix files of an FE model (paths relative to the problem file)."""

    M: str
    K_s: str
    K_f: str
    D: str | None = None
    D_f: str | None = None  # friction damping per unit mu (mu-dependent damping), if any


class FEDamping(Strict):
    """Damping added to the file's D: Rayleigh alpha M + beta K_s, structural (hysteretic) damping
    as the equivalent viscous eta / omega_ref K_s at the reference frequency, and modal damping: a
    ratio zeta on every kept real mode, D += M Phi diag(2 zeta omega) Phi^T M (a low-rank term, as a
    CEA code applies modal damping in the modal subspace)."""

    rayleigh_alpha_per_s: NonNegative = 0.0
    rayleigh_beta_s: NonNegative = 0.0
    structural_loss_factor: NonNegative = 0.0
    modal_damping_ratio: Annotated[float, Field(ge=0.0, le=1.0)] = 0.0


class FEReduction(Strict):
    """Real modes of (K_s, M) up to ``max_frequency_hz`` (at most ``max_modes``) span the reduced model."""

    max_frequency_hz: Positive
    max_modes: Annotated[int, Field(ge=2, le=2000)] = 200
    # static responses to the modes' friction forces added to the basis (0: modes only)
    friction_vectors: Annotated[int, Field(ge=0, le=100)] = 5
    # the full model's own complex shapes (real and imaginary parts) of up to this many unstable
    # modes added to the basis, so the reduced model has those eigenvalues exactly (0: none)
    unstable_mode_vectors: Annotated[int, Field(ge=0, le=20)] = 4
    # real modes the designer's reduced model keeps (default: every mode of the CEA). A lower
    # cutoff makes each design iteration cheaper; the unstable shapes above keep the nominal
    # unstable eigenvalues exact and the full-model verification checks every design.
    design_max_frequency_hz: Positive | None = None


class FEPlacement(Strict):
    """Candidate TMD DOFs: ranked by the target mode's participation, the best ``design_top`` also
    by the designed worst case (a design per candidate on its own reduced model)."""

    candidates: list[str] | Literal["auto"] = "auto"
    top: Annotated[int, Field(ge=1, le=50)] = 8
    design_top: Annotated[int, Field(ge=0, le=10)] = 3


class FEModelSpec(Strict):
    """A finite-element host from matrix files (Matrix Market, scipy .npz, Abaqus coordinate text,
    Nastran OP4, .npy/.csv), analysed as a CEA run does and reduced on its real modes."""

    family: Literal["fe"]
    files: FEFiles
    format: Literal["auto", "matrix_market", "npz", "abaqus", "op4", "npy", "csv"] = "auto"
    dof_names: str | None = None
    coordinates: str | None = None
    mu: NonNegative = 0.0
    reference_frequency_hz: Positive
    damping: FEDamping = FEDamping()
    reduction: FEReduction
    placement: FEPlacement | None = None
    tmds: list[TMDSpec] = []


ModelSpec = Annotated[FrictionModelSpec | MatrixModelSpec | FEModelSpec, Field(discriminator="family")]
