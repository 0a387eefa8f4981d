import matplotlib
import pytest

matplotlib.use("Agg")

from tmd_design.models import friction_oscillator  # noqa: E402
from tmd_design.parameters import ParameterSpace  # noqa: E402


@pytest.fixture
def seed_space() -> ParameterSpace:
    """The seed's base model: m = 1 kg, kx = 11, ky = 20, k = 10 N/m, 45 deg, undamped."""
    return ParameterSpace(friction_oscillator())
