"""The two calibrated 260 Hz brake-moan hosts, defined once for tests, benchmarks and claims.

Both are the 2-DOF friction oscillator (m = 1 kg, coupling spring at 45 deg, normal force from the
y springs) with dominant eigenvalue 12.8 + i 2 pi 260 1/s:

* ``HIGH_EDGE`` (problems/brake_moan_260hz.yaml): the seed's stiffness ratios 11:20:10 scaled by
  one factor (130154.0966), friction free, 1 % modal damping at 260 Hz (d = 2 * 0.01 * m *
  2 pi 260); calibrated by IPOPT, LAPACK residual 7e-14. It sits above the crossing of the two
  natural frequencies, 0.68 % below the upper edge of the unstable k_y window.
* ``LOW_EDGE`` (problems/seed_tmd_variant.yaml, issue 10): fitted so that the seed's TMD map and
  robustness curve hold; below the crossing, d = 26.79 N s/m (about 0.82 % modal damping). Its
  printed digits give a growth rate of 12.7999998 1/s.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

HIGH_EDGE: Mapping[str, float] = MappingProxyType({
    "m_kg": 1.0,
    "kx_N_per_m": 1431695.0631046663,
    "ky_N_per_m": 2603081.9329175754,
    "kc_N_per_m": 1301540.9664587877,
    "alpha_deg": 45.0,
    "dx_N_s_per_m": 32.67256359733385,
    "dy_N_s_per_m": 32.67256359733385,
    "mu": 0.36627965720742856,
})

LOW_EDGE: Mapping[str, float] = MappingProxyType({
    "m_kg": 1.0,
    "kx_N_per_m": 2367975.026,
    "ky_N_per_m": 2215240.636,
    "kc_N_per_m": 753252.8556,
    "alpha_deg": 45.0,
    "dx_N_s_per_m": 26.79150215,
    "dy_N_s_per_m": 26.79150215,
    "mu": 0.1587894052,
})

TARGET_FREQUENCY_HZ = 260.0
TARGET_GROWTH_RATE_PER_S = 12.8
