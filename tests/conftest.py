import matplotlib
import pytest

matplotlib.use("Agg")

from tmd_design.models import friction_oscillator  # noqa: E402
from tmd_design.parameters import ParameterSpace  # noqa: E402


@pytest.fixture
def seed_space() -> ParameterSpace:
    """The seed's base model: m = 1 kg, kx = 11, ky = 20, k = 10 N/m, 45 deg, undamped."""
    return ParameterSpace(friction_oscillator())


def krenk_problem(w0: float, mu: float, solver: dict | None = None):
    """(host, spec) of an undamped 1-DOF host (omega0 = w0 rad/s, 1 kg) with a TMD of mass ratio
    mu, no drift and no tolerances: its min-max optimum is the exceptional point, where the two
    pairs coalesce (Krenk, J. Appl. Mech. 72 (2005) 936)."""
    import numpy as np

    from tmd_design.models import matrix_model
    from tmd_design.spec.design import DesignSpec

    host = matrix_model(np.eye(1), np.zeros((1, 1)), np.array([[w0**2]]), np.zeros((1, 1)), dof_names=["q"])
    spec = DesignSpec(reference_frequency_hz=w0 / (2 * np.pi), uncertain=[], baselines={"enabled": False},
                      tmds=[{"name": "t", "dof": "q", "mass_ratio": mu, "tuning_ratio": (0.8, 1.2),
                             "damping_ratio": (0.05, 0.5)}],
                      tolerances={"as_scenarios": False, "tuning_ratio": 0.0, "damping_ratio": 0.0},
                      **({"solver": solver} if solver else {}))
    return host, spec
