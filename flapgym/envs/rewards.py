"""Reward terms: small pure functions and the one table that names them.

Every term is a function of one wingbeat's :class:`StepData` (arrays over the batch) that
returns its already weighted value. :data:`TERMS` lists them in the order they are summed;
that table builds the ``reward_*`` keys of ``info`` (:func:`evaluate`), the reward
(:func:`total`) and the reward table of the env docstring (:func:`markdown_table`). A task
flies the terms of its ``reward_terms`` (default: all of :data:`TERMS`); adding a term is a
function and a row (docs/extending.md, "Add a reward term").

With s(c) = c / (1 + c) every cost saturates in [0, 1): with the default weights each
wingbeat's reward lies in [0, 1] (:class:`~flapgym.envs.options.RewardConfig`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterable, Sequence

import numpy as np

from flapgym.envs.options import RewardConfig

__all__ = ["StepData", "Term", "TERMS", "REWARD_TERMS", "CRUISE_TERMS", "evaluate", "total", "markdown_table", "sat"]

#: the weights of eq 19's two terms (J = W1 |int E dt| + W2 |int norm(tau) dt|)
W_ENERGY, W_TORQUE = 1e4, 1e3


@dataclass
class StepData:
    """What a task measured over one wingbeat of n rows (every array has a leading n axis).

    ``ok``: the simulation succeeded (finite); ``ended``: it failed or left the envelope;
    ``energy_integral_reward`` the energy integral the energy term charges (detrended),
    ``torque_integral``, ``dv`` = xdot(T) - xdot(0) (m/s, (n, 3); ``dv_norm`` its norm),
    ``position_error`` (norm, m) at the wingbeat's end, ``position_error_start`` at its start,
    ``continuity_jump`` (the boundary discontinuity), and the scales of the task
    (``J_scale``, ``velocity_scale``, ``position_scale``, ``position_far_scale``).
    ``extra`` holds anything a task adds for its own terms.
    """

    cfg: RewardConfig
    ok: np.ndarray
    ended: np.ndarray
    energy_integral_reward: np.ndarray
    torque_integral: np.ndarray
    dv: np.ndarray
    dv_norm: np.ndarray
    position_error: np.ndarray
    continuity_jump: np.ndarray
    J_scale: float
    velocity_scale: float
    position_scale: float
    position_far_scale: float
    extra: dict | None = None
    position_error_start: np.ndarray | None = None

    @property
    def n(self) -> int:
        return self.ok.shape[0]


@dataclass(frozen=True)
class Term:
    """One reward term: its ``info`` key, the :class:`RewardConfig` field holding its weight
    (None if the function carries its own), the formula the docstring table prints, the pure
    function ``fn(StepData) -> (n,) array`` and whether a failed simulation zeroes it
    (``gated``: every physical term; not the termination penalty)."""

    name: str
    weight: str | None
    formula: str
    fn: Callable[[StepData], np.ndarray]
    gated: bool = True

    def default_weight(self) -> str:
        if self.weight is None:
            return "-"
        return f"{RewardConfig.__dataclass_fields__[self.weight].default:g}"


def sat(c: np.ndarray) -> np.ndarray:
    """The saturation s(c) = c / (1 + c) in [0, 1) for c >= 0."""
    return c / (1.0 + c)


def alive(d: StepData) -> np.ndarray:
    return np.full(d.n, d.cfg.alive_bonus)


def energy(d: StepData) -> np.ndarray:
    return -d.cfg.energy_weight * sat(W_ENERGY * np.abs(d.energy_integral_reward) / d.J_scale)


def torque(d: StepData) -> np.ndarray:
    return -d.cfg.torque_weight * sat(W_TORQUE * np.abs(d.torque_integral) / d.J_scale)


def velocity(d: StepData) -> np.ndarray:
    return -d.cfg.velocity_weight * sat(d.dv_norm / d.velocity_scale)


def _position_cost(d: StepData, e: np.ndarray) -> np.ndarray:
    # two scales: the near one rewards holding the target precisely, the far one keeps a
    # gradient back to it from anywhere in the flight envelope (docs/envs.md, Reward design)
    return 0.5 * d.cfg.position_weight * (sat(e / d.position_scale) + sat(e / d.position_far_scale))


def position(d: StepData) -> np.ndarray:
    if d.cfg.position_shaping == "potential":
        # potential-based shaping (Ng, Harada & Russell 1999, gamma = 1): the change of the
        # cost over the wingbeat, so the terms of an episode telescope to its last distance's
        # cost minus its first's and holding the target every wingbeat earns nothing extra
        return _position_cost(d, d.position_error_start) - _position_cost(d, d.position_error)
    return -_position_cost(d, d.position_error)


def continuity(d: StepData) -> np.ndarray:
    return -d.cfg.continuity_weight * sat(d.continuity_jump)


def termination(d: StepData) -> np.ndarray:
    return np.where(d.ended, -d.cfg.termination_penalty, 0.0)


#: The reward terms, in the order they are summed.
TERMS: tuple[Term, ...] = (
    Term("reward_alive", "alive_bonus", "alive_bonus", alive),
    Term("reward_energy", "energy_weight", "-energy_weight s(1e4 abs(int E dt + m g dz T / 2) / J_ref)", energy),
    Term("reward_torque", "torque_weight", "-torque_weight s(1e3 abs(int norm(tau) dt) / J_ref)", torque),
    Term("reward_velocity", "velocity_weight", "-velocity_weight s(norm(xdot(T) - xdot(0)) / velocity_scale)",
         velocity),
    Term("reward_position", "position_weight",
         "-position_weight (s(e / position_scale) + s(e / position_far_scale)) / 2, e = norm(position error)"
         " (position_shaping='potential': minus its change over the wingbeat)",
         position),
    Term("reward_continuity", "continuity_weight", "-continuity_weight s(jump)", continuity),
    Term("reward_termination", "termination_penalty", "-termination_penalty when the episode terminates",
         termination, gated=False),
)
#: info keys of the shipped terms, in summation order.
REWARD_TERMS: tuple[str, ...] = tuple(t.name for t in TERMS)


def cruise_J(d: StepData) -> np.ndarray:
    """The speed-commanded task's J cost: ``d.extra["J_ratio"]`` = J / J*(U_cmd) (flapgym.envs.cruise)."""
    return -d.extra["J_weight"] * sat(d.extra["J_ratio"])


def cruise_speed(d: StepData) -> np.ndarray:
    """The speed-commanded task's speed cost: the wingbeat's mean-velocity error (m/s) over ``speed_scale``."""
    return -d.extra["speed_weight"] * sat(d.extra["speed_error_norm"] / d.extra["speed_scale"])


#: The reward of the speed-commanded task (:mod:`flapgym.envs.cruise`), in summation order.
CRUISE_TERMS: tuple[Term, ...] = (
    TERMS[0],
    Term("reward_J", None, "-J_weight s(J / J*(U_cmd)), J of eq 19 over the wingbeat", cruise_J),
    Term("reward_speed", None, "-speed_weight s(norm(xbar - U_cmd e_x) / speed_scale), xbar = (x(T) - x(0)) f",
         cruise_speed),
    TERMS[-1],
)


def evaluate(terms: Sequence[Term], d: StepData) -> dict[str, np.ndarray]:
    """Every term's value (n,), keyed by its name; a failed row's gated terms are 0."""
    all_ok = bool(d.ok.all())
    out = {}
    for t in terms:
        v = t.fn(d)
        out[t.name] = v if (all_ok or not t.gated) else np.where(d.ok, v, 0.0)
    return out


def total(values: dict[str, np.ndarray], terms: Iterable[Term]) -> np.ndarray:
    """The reward: the terms summed in table order."""
    it = iter(terms)
    first = next(it)
    r = np.zeros_like(values[first.name]) + values[first.name]
    for t in it:
        r = r + values[t.name]
    return r


def markdown_table(terms: Sequence[Term] = TERMS) -> str:
    """The docstring's reward table: one row per term."""
    rows = ["| term | value | default weight |", "|------|-------|----------------|"]
    rows += [f"| {t.name} | {t.formula} | {t.default_weight()} |" for t in terms]
    return "\n".join(rows)


def sum_formula(terms: Sequence[Term] = TERMS) -> str:
    return "reward = " + " + ".join(t.name for t in terms)
