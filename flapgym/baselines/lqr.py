"""Discrete-time LQR on the wingbeat-to-wingbeat map: a classical feedback baseline.

The insect is flown one wingbeat at a time; between wingbeats the controller may change
the gait. Linearised at the nominal gait's periodic orbit (velocity v*, displacement
x_f per wingbeat), the map from one wingbeat boundary to the next is

    s_{k+1} = A s_k + B u_k,    s = (e, v - v*),  e = x - k x_f  (position error)

with A the 6x6 monodromy of the orbit (paper section 4.1, eqs 22-26: A = [[I, M_xv],
[0, M_vv]], three translation multipliers exactly 1 because no force depends on
position) and B (6 x m) the sensitivity of the wingbeat's end state to m gait parameters
u (central differences through the simulator at rel 1e-12). Position error is
controllable only through the velocity it integrates and the displacement a gait change
makes within the wingbeat.

Which states. The nominal gaits are left-right symmetric, so no gait parameter of
eqs 4-8 makes a lateral force: the y rows of B are exactly zero and the lateral position
(multiplier 1) is not stabilisable. The LQR therefore acts on the longitudinal states
(x, z, xdot, zdot); the lateral velocity is left to the gait's own stable lateral mode
(K has zero y columns). The closed-loop multipliers reported are those of the full
6x6 ``A - B K``.

Gains. K minimises sum s' Q s + u' R u with Bryson's rule: Q = diag(1/position_scale^2
on x, z; 1/velocity_scale^2 on xdot, zdot), R = I / input_scale^2 (defaults
:class:`LQRWeights`: 5 mm, 0.01 m/s, 0.05 rad), P the stabilising solution of the
discrete algebraic Riccati equation (``scipy.linalg.solve_discrete_are``),
K = (R + B' P B)^-1 B' P A.

Saturation. The correction u = -K s is added to the nominal gait's parameters and the
result saturated into the admissible set (paper Table 1 bounds and the two nonlinear
constraints) by the env's action map: bound to an env, the gait's action in that map
(:meth:`flapgym.envs.action.GaitMap.params_to_action`, clipped to [-1, 1], so on the gust
task also to its correction range); unbound, a :class:`~flapgym.envs.action.NominalGaitMap`
over the whole admissible set (``scale=1``) around the nominal gait.

Inputs. By default the stroke-plane angle beta, the flapping amplitude phi_m and the
pitch offset theta_0: the parameters of the monarch optimizer gait that move the end
velocity most and sit inside their bounds (the optimizer gait has f, theta_m, theta_Bm,
theta_B0, theta_Am and the psi constraint at their limits, where a correction could
only go one way).

Every controller exposes ``predict(obs, state=None, episode_start=None,
deterministic=True) -> (action, state)`` as a Stable-Baselines3 model does, so the
robustness protocol (:mod:`flapgym.evaluation.robustness`) takes any of them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.model.gait import PARAM_NAMES, Gait, load_gait

__all__ = ["LQRWeights", "LQRDesign", "LQRController", "design_lqr", "DEFAULT_INPUTS", "LONGITUDINAL",
           "multipliers_json"]

DEFAULT_INPUTS: tuple[str, ...] = ("beta", "phi_m", "theta_0")
#: State indices the LQR acts on: x, z, xdot, zdot of s = (x, y, z, xdot, ydot, zdot).
LONGITUDINAL = np.array([0, 2, 3, 5])
_IDX = {n: i for i, n in enumerate(PARAM_NAMES)}
#: Integrator accuracy of the linearisation and of the measured closed-loop map.
LQR_RTOL = 1e-12
#: Central-difference steps: gait parameters (rad, Hz) and states (m, m/s).
PARAM_STEP = 1e-5
STATE_STEP = 1e-5


@dataclass(frozen=True)
class LQRWeights:
    """Bryson's-rule scales: the error one is willing to accept on each quantity.

    ``position_scale`` (m, default 5 mm: half the 1 cm the robustness protocol asks for),
    ``velocity_scale`` (m/s, default 0.01, 1.6% of the monarch's v_ref = l f_n),
    ``input_scale`` (rad or Hz, default 0.05 rad, about 3 degrees of gait change).
    Q = diag(1/position_scale^2, 1/position_scale^2, 1/velocity_scale^2, 1/velocity_scale^2)
    on (x, z, xdot, zdot); R = I / input_scale^2.
    """

    position_scale: float = 0.005
    velocity_scale: float = 0.01
    input_scale: float = 0.05

    def __post_init__(self) -> None:
        for k in ("position_scale", "velocity_scale", "input_scale"):
            v = getattr(self, k)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v) or v <= 0:
                raise FlapgymValueError(f"LQR weight {k} must be a finite number > 0, got {v!r}")

    def Q(self) -> np.ndarray:
        return np.diag([self.position_scale ** -2] * 2 + [self.velocity_scale ** -2] * 2)

    def R(self, m: int) -> np.ndarray:
        return np.eye(m) * self.input_scale ** -2


def multipliers_json(z: np.ndarray) -> list:
    """Multipliers for JSON: complex entries as [re, im] pairs, real ones as plain numbers,
    ordered by decreasing modulus."""
    z = np.asarray(z, dtype=complex)
    z = z[np.lexsort((-z.imag, -np.abs(z)))]
    return [float(c.real) if abs(c.imag) < 1e-12 else [float(c.real), float(c.imag)] for c in z]


@dataclass(frozen=True, eq=False)
class LQRDesign:
    """The linearisation and the gains.

    ``gait`` the nominal gait with v0 = v* (its periodic orbit), ``inputs`` the m gait
    parameters corrected, ``A`` (6, 6), ``B`` (6, m), ``K`` (m, 6) (zero lateral columns),
    ``P`` (4, 4) the DARE solution on the longitudinal states, ``Q`` (4, 4), ``R`` (m, m).
    """

    insect: Any
    gait: Gait
    inputs: tuple[str, ...]
    weights: LQRWeights
    A: np.ndarray
    B: np.ndarray
    K: np.ndarray
    P: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    orbit_residual: float
    settings: dict[str, Any] = field(default_factory=dict)

    @property
    def v_star(self) -> np.ndarray:
        return np.asarray(self.gait.v0, dtype=float)

    @property
    def x_f(self) -> np.ndarray:
        return self.gait.target

    @property
    def open_loop_multipliers(self) -> np.ndarray:
        return np.linalg.eigvals(self.A)

    @property
    def predicted_multipliers(self) -> np.ndarray:
        """eig(A - B K) of the full 6-state map."""
        return np.linalg.eigvals(self.A - self.B @ self.K)

    def riccati_residual(self) -> float:
        """max |A'PA - P - A'PB (R + B'PB)^-1 B'PA + Q| / max |P| on the longitudinal states."""
        a, b = self.A[np.ix_(LONGITUDINAL, LONGITUDINAL)], self.B[LONGITUDINAL]
        P = self.P
        r = a.T @ P @ a - P - a.T @ P @ b @ np.linalg.solve(self.R + b.T @ P @ b, b.T @ P @ a) + self.Q
        return float(np.max(np.abs(r)) / np.max(np.abs(P)))

    # -- the saturated correction ------------------------------------------------------
    def gait_params(self, s: np.ndarray) -> np.ndarray:
        """Gait parameter rows (N, 19) the controller flies for states s (N, 6):
        nominal + (-K s) on the inputs, saturated into the admissible set."""
        m = self.settings["full_map"]
        return m(m.params_to_action(self.raw_params(s)))[0]

    def raw_params(self, s: np.ndarray) -> np.ndarray:
        """Gait parameter rows (N, 19): nominal + (-K s) on the inputs, not saturated."""
        s = np.atleast_2d(np.asarray(s, dtype=float))
        P = np.tile(self.gait.params(), (s.shape[0], 1))
        cols = [_IDX[n] for n in self.inputs]
        P[:, cols] -= s @ self.K.T
        return P

    def closed_loop_map(self, S: np.ndarray) -> np.ndarray:
        """One closed-loop wingbeat from each state row S (N, 6) -> next states (N, 6),
        through the simulator at rel :data:`LQR_RTOL`."""
        S = np.atleast_2d(np.asarray(S, dtype=float))
        P = self.gait_params(S)
        kins = np.stack([Gait.from_params(p).kin() for p in P])
        r = self.settings["simulator"].run(kins, np.hstack([S[:, :3], S[:, 3:] + self.v_star]), objective=False)
        if not r.ok.all():
            raise FlapgymValueError(f"a closed-loop wingbeat failed to simulate ({r.message(int(np.argmin(r.ok)))}); "
                                    "the state is too far from the orbit")
        return np.hstack([r.x_T - self.x_f, r.v_T - self.v_star])

    def measured_jacobian(self, step: float = STATE_STEP) -> np.ndarray:
        """Central differences of :meth:`closed_loop_map` at s = 0 (6, 6)."""
        E = np.eye(6) * step
        Y = self.closed_loop_map(np.vstack([E, -E]))
        return (Y[:6] - Y[6:]).T / (2.0 * step)

    def measured_multipliers(self, step: float = STATE_STEP) -> np.ndarray:
        return np.linalg.eigvals(self.measured_jacobian(step))

    def to_dict(self, measured: np.ndarray | None = None) -> dict[str, Any]:
        d = {
            "gait": self.settings.get("gait_source", self.gait.name),
            "insect": str(getattr(self.insect, "name", self.insect)),
            "inputs": list(self.inputs),
            "states": ["x", "y", "z", "xdot", "ydot", "zdot"],
            "weights": {"position_scale": self.weights.position_scale,
                        "velocity_scale": self.weights.velocity_scale,
                        "input_scale": self.weights.input_scale},
            "v_star": self.v_star.tolist(),
            "orbit_residual": self.orbit_residual,
            "K": self.K.tolist(),
            "open_loop_multipliers": multipliers_json(self.open_loop_multipliers),
            "predicted_multipliers": multipliers_json(self.predicted_multipliers),
            "riccati_residual": self.riccati_residual(),
        }
        if measured is not None:
            d["measured_multipliers"] = multipliers_json(measured)
            d["max_multiplier_difference"] = _max_match(self.predicted_multipliers, measured)
        return d

    def controller(self, env: Any = None) -> "LQRController":
        """The controller with a ``predict`` in ``env``'s observation and action coordinates."""
        return LQRController(self, env)


def _max_match(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance between two multiplier sets paired greedily (closest first)."""
    a, b = list(np.asarray(a, complex)), list(np.asarray(b, complex))
    worst = 0.0
    while a:
        d = np.abs(np.subtract.outer(np.array(a), np.array(b)))
        i, j = np.unravel_index(np.argmin(d), d.shape)
        worst = max(worst, float(d[i, j]))
        a.pop(i)
        b.pop(j)
    return worst


def design_lqr(insect: Any = "monarch", gait: Any = None, *, inputs: Sequence[str] = DEFAULT_INPUTS,
               weights: LQRWeights = LQRWeights(), task: str = "monarch-hover",
               param_step: float = PARAM_STEP, options: Any = None, allow_out_of_bounds: bool = False) -> LQRDesign:
    """Linearise the wingbeat map at ``gait``'s periodic orbit and solve the LQR.

    ``gait``: a Gait, shipped name or file; None: ``task``'s shipped optimizer gait.
    The orbit velocity v* is found by Newton shooting (:func:`flapgym.find_orbit`), A is
    the variational monodromy (:func:`flapgym.floquet`), B central differences of the
    end state over ``inputs`` with step ``param_step``. The insect-gait pair is validated as
    everywhere (:func:`flapgym.sim.simulate.resolve`: Table 1 bounds for that insect) unless
    ``allow_out_of_bounds``.
    """
    import scipy.linalg

    from flapgym.envs.action import NominalGaitMap
    from flapgym.envs.gust import optimizer_gait
    from flapgym.sim import ModelOptions, Simulator
    from flapgym.stability import find_orbit, floquet

    inputs = tuple(inputs)
    if not inputs:
        raise FlapgymValueError("inputs must name at least one gait parameter")
    for n in inputs:
        if n not in _IDX or n == "psi_N":
            raise FlapgymValueError(f"unknown LQR input {n!r}; allowed: {[p for p in PARAM_NAMES if p != 'psi_N']}")
    if len(set(inputs)) != len(inputs):
        raise FlapgymValueError(f"LQR inputs repeat: {list(inputs)}")
    from flapgym.sim.simulate import resolve

    source = gait
    ins, g = resolve(insect, optimizer_gait(task) if gait is None else load_gait(gait),
                     allow_out_of_bounds=allow_out_of_bounds)
    if source is None:
        source = g.name or task
    opts = options or ModelOptions()
    orb = find_orbit(ins, g, options=opts, allow_out_of_bounds=allow_out_of_bounds)
    if not orb.converged:
        raise FlapgymValueError(f"gait {source!r}: no periodic orbit to linearise at: {orb.message}")
    g = g.replace(v0=tuple(orb.v0))
    fq = floquet(ins, g, options=opts, n_samples=0, allow_out_of_bounds=allow_out_of_bounds)
    if fq.status != 0:
        raise FlapgymValueError(f"gait {source!r}: Floquet analysis failed: {fq.message}")
    A = np.asarray(fq.monodromy, dtype=float)
    # B: central differences of the end state over the inputs
    p0 = g.params()
    rows = []
    for n in inputs:
        for sgn in (1.0, -1.0):
            p = p0.copy()
            p[_IDX[n]] += sgn * param_step
            rows.append(Gait.from_params(p).kin())
    sim = Simulator(ins, opts, rtol=LQR_RTOL)
    r = sim.run(np.stack(rows), np.tile(np.r_[0.0, 0.0, 0.0, orb.v0], (len(rows), 1)), objective=False)
    if not r.ok.all():
        raise FlapgymValueError(f"gait {source!r}: a perturbed wingbeat failed to simulate")
    Y = np.hstack([r.x_T, r.v_T])
    B = (Y[0::2] - Y[1::2]).T / (2.0 * param_step)
    a, b = A[np.ix_(LONGITUDINAL, LONGITUDINAL)], B[LONGITUDINAL]
    Q, R = weights.Q(), weights.R(len(inputs))
    try:
        P = scipy.linalg.solve_discrete_are(a, b, Q, R)
    except (np.linalg.LinAlgError, ValueError) as e:
        raise FlapgymValueError(f"the LQR has no stabilising solution for inputs {list(inputs)}: {e}") from None
    K4 = np.linalg.solve(R + b.T @ P @ b, b.T @ P @ a)
    K = np.zeros((len(inputs), 6))
    K[:, LONGITUDINAL] = K4
    return LQRDesign(insect=ins, gait=g, inputs=inputs, weights=weights, A=A, B=B, K=K, P=P, Q=Q, R=R,
                     orbit_residual=float(orb.residual),
                     settings={"options": opts, "simulator": sim, "gait_source": str(source),
                               "full_map": NominalGaitMap(ins.f_n, inputs, g, scale=1.0),
                               "param_step": param_step})


class LQRController:
    """An :class:`LQRDesign` bound to an env's observation and action coordinates.

    The observation's first six entries are the velocity (units of v_ref) and the position
    error (units of the wing length l), as in every flapgym flight env; the action is the
    gait the saturated correction gives, in the env's action coordinates (corrections
    around the nominal gait for the gust task, absolute Table 1 coordinates otherwise).
    Without an env, ``predict`` takes the state s = (e, v - v*) in SI units and returns
    the gait parameter rows (N, 19).
    """

    def __init__(self, design: LQRDesign, env: Any = None):
        self.design = design
        self.engine = None
        if env is not None:
            eng = getattr(env, "engine", None) or getattr(getattr(env, "unwrapped", None), "engine", None)
            if eng is None:
                raise FlapgymValueError("the LQR controller needs a flapgym flight env (one with an engine)")
            from flapgym.envs.task import FlightTask

            if not isinstance(eng.task, FlightTask):
                raise FlapgymValueError("the LQR controller flies flight envs, not the one-shot gait env")
            self.engine = eng

    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        o = np.asarray(obs, dtype=float)
        single = o.ndim == 1
        o = np.atleast_2d(o)
        d = self.design
        if self.engine is None:
            s = o[:, :6]
            out = d.gait_params(s)
        else:
            eng = self.engine
            s = np.hstack([o[:, 3:6] * eng.l, o[:, 0:3] * eng.v_ref - d.v_star])
            out = eng.map.params_to_action(d.raw_params(s)).astype(np.float32)
        return (out[0] if single else out), state
