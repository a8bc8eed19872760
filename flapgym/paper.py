"""The paper's published figures, in one place (K.C., Sridhar, Kang & Lee).

Every module that compares with the paper (the report, the optimizer table, the
stability comparison, the passive-abdomen study, the live-monarch Floquet analysis,
the tests) reads its numbers from here.

>>> from flapgym import paper
>>> paper.J["monarch-hover"], paper.J["monarch-hover-fixed-abdomen"]
(0.0298, 0.0313)
"""

from __future__ import annotations

from types import MappingProxyType

__all__ = [
    "J", "SPRING_DAMPER", "REDUCTIONS", "EXPONENTS", "LIVE_MULTIPLIERS", "LIVE_BETA_DEG", "LIVE_F_HZ", "LIVE_YAW_OFFSET_DEG",
    "report_figures",
]

#: Objective J of eq 19 of the optimal gaits: Table 1 (monarch) and Table 3 (other insects).
J = MappingProxyType({
    "monarch-hover": 0.0298,
    "monarch-hover-fixed-abdomen": 0.0313,
    "monarch-climb": 0.5870,
    "monarch-climb-fixed-abdomen": 0.5899,
    "hawkmoth-hover": 0.1282,
    "bumblebee-hover": 9.436e-4,
    "fruitfly-hover": 1.018e-6,
})

#: Section 3.2 (paper): least-squares torsional spring-damper fit of the abdomen pitch torque,
#: tau_A2 = -k theta_A - c theta_A' + tau_0, as (k N m/rad, c N m s/rad, tau_0 N m).
SPRING_DAMPER = MappingProxyType({
    "hover": (7.5026e-5, 1.3595e-7, 5.1370e-5),
    "climb": (7.9354e-5, -5.2353e-7, 4.7894e-5),
})

#: Reductions (percent) by abdomen undulation, as (mean power, mean energy).
REDUCTIONS = MappingProxyType({"hover": (6.1, 10.7), "climb": (1.2, 4.1)})

#: Eqs 27-31: Floquet exponents mu (1/s) of the velocity modes, ordered as flapgym orders
#: them (longitudinal by decreasing multiplier modulus, then lateral).
EXPONENTS = MappingProxyType({
    "monarch-hover": (-8.4355, -12.8449, -2.7314),
    "monarch-hover-fixed-abdomen": (-8.1835, -12.9912, -2.7176),
    "monarch-climb": (-7.2374, -18.1747, -10.7911),
    "monarch-climb-fixed-abdomen": (-6.6876, -19.1890, -11.1126),
    "live-monarch": (-15.8731, -19.9474, -12.3416),
})

#: Eq 31: the live monarch's non-trivial Floquet multipliers (longitudinal pair, then lateral).
LIVE_MULTIPLIERS = (0.2117, 0.1421, 0.2991)
#: The live monarch's measured stroke-plane angle (deg) and flapping frequency (Hz).
LIVE_BETA_DEG = 25.42
LIVE_F_HZ = 10.2
#: The yaw rotation (deg) that makes the live monarch's measured wing motions symmetric.
LIVE_YAW_OFFSET_DEG = 7.77


def report_figures() -> dict:
    """The figures as the JSON object ``flapgym reproduce`` writes under ``"paper"``."""
    return {
        "J": dict(J),
        "spring_damper": {case: dict(zip(("k", "c", "tau_0"), v)) for case, v in SPRING_DAMPER.items()},
        "power_reduction_pct": {case: v[0] for case, v in REDUCTIONS.items()},
        "energy_reduction_pct": {case: v[1] for case, v in REDUCTIONS.items()},
        "live_multipliers": list(LIVE_MULTIPLIERS),
        "live_beta_deg": LIVE_BETA_DEG,
        "live_f_hz": LIVE_F_HZ,
    }
