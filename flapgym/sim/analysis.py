"""Derived results of the paper computed from simulations: the benefit of abdomen undulation.

The paper (section 3.2) compares each undulating Table 1 gait with the same flight
without undulation and quotes reductions of mean total power (6.1% hover, 1.2%
climb) and of mean energy (10.7% hover, 4.1% climb). flapgym reproduces the power
figures. The energy figures cannot be obtained from eq 20 on these trajectories:
evaluated on the sampled cycles, the mean of E(t) (kinetic plus potential with
x(0) = 0) falls by about 6.5% (hover) and 0.5% (climb). Neither the undulating
gait's own fixed-abdomen variant (theta_Am = 0) nor other readings of "mean energy"
(kinetic only, |E|, the w1 term of J) give 10.7% / 4.1%; the paper's figures must
come from a quantity its text does not define. flapgym reports what eq 20 gives,
with the paper's number beside it (docs/model.md, known issues).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from flapgym import paper
from flapgym.sim.simulate import ModelOptions, simulate

__all__ = ["UndulationBenefit", "undulation_benefit"]


@dataclass(frozen=True)
class UndulationBenefit:
    """Mean power and energy with and without undulation, and the reductions (percent)."""

    case: str
    wingbeats: int
    mean_power_undulating: float
    mean_power_fixed: float
    mean_energy_undulating: float
    mean_energy_fixed: float
    power_reduction_pct: float
    energy_reduction_pct: float
    paper_power_reduction_pct: float
    paper_energy_reduction_pct: float

    def to_dict(self) -> dict:
        return asdict(self)


def undulation_benefit(case: str = "hover", wingbeats: int = 3, options: ModelOptions = ModelOptions()) -> UndulationBenefit:
    """The paper's comparison for ``case`` in {"hover", "climb"}.

    The undulating Table 1 gait (``monarch-<case>``) against its fixed-abdomen column
    (``monarch-<case>-fixed-abdomen``) flown with the abdomen held at theta_A0, each
    sampled over ``wingbeats`` cycles (3, as the paper does). Mean power is
    sum_i mean_t |P_i(t)|; mean energy is the time mean of eq 20.
    """
    if case not in paper.REDUCTIONS:
        from flapgym.errors import FlapgymValueError

        raise FlapgymValueError(f"case must be 'hover' or 'climb', got {case!r}")
    u = simulate(None, f"monarch-{case}", periods=wingbeats, options=options)
    f = simulate(None, f"monarch-{case}-fixed-abdomen", periods=wingbeats, abdomen=False, options=options)
    pp, pe = paper.REDUCTIONS[case]
    return UndulationBenefit(
        case=case,
        wingbeats=wingbeats,
        mean_power_undulating=u.mean_power,
        mean_power_fixed=f.mean_power,
        mean_energy_undulating=u.mean_energy,
        mean_energy_fixed=f.mean_energy,
        power_reduction_pct=100 * (1 - u.mean_power / f.mean_power),
        energy_reduction_pct=100 * (1 - u.mean_energy / f.mean_energy),
        paper_power_reduction_pct=pp,
        paper_energy_reduction_pct=pe,
    )
