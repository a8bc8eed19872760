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

Free thorax (``body="free"``, docs/closed_loop.md). The thorax's attitude and rate join the
state: s is the 12 tangent coordinates of :mod:`flapgym.sim.free` (position 3, attitude 3 in
the thorax frame, velocity 3, angular velocity 3) of the state against the nominal free orbit
(:func:`flapgym.stability.free_floquet.free_orbit`: periodic in attitude, velocity and rate, its
position drifting by a constant step per wingbeat), A (12, 12) the orbit's wingbeat map
(:func:`~flapgym.stability.free_floquet.free_monodromy`), B (12, m) central differences of the end
state over the inputs: by default today's symmetric ones plus the four left-right wing
differences (:data:`FREE_INPUTS`). A symmetric input cannot move the lateral states (the mirror
symmetry keeps them exactly zero), so with symmetric inputs alone the 12-state map has rank 6
at most; :func:`controllability` gives the rank and names the uncontrollable directions (PBH
test). The LQR acts on all 12 states when the inputs make the map stabilisable,
Q = diag(position_scale^-2 (3), attitude_scale^-2 (3), velocity_scale^-2 (3), rate_scale^-2 (3)).
Unbound, its corrections are not saturated (the gains are checked on the closed-loop map at 1e-5
perturbations, where the bounds are not reached); bound to the free hover env
(``flapgym/MonarchFreeHover-v0``, :mod:`flapgym.envs.free_hover`) the controller reads the 12
tangent states from the observation (velocity, position error, R's first two columns
orthonormalised, angular velocity) and flies the correction in the env's action map (each wing
saturated into the bounds, the action clipped to the correction range). For the env's trim
(phi_0 at its upper bound, psi_0 + psi_m at the psi constraint) the inputs must avoid the
parameters a correction could move only one way: :data:`FREE_ENV_INPUTS`.

Every controller exposes ``predict(obs, state=None, episode_start=None,
deterministic=True) -> (action, state)`` as a Stable-Baselines3 model does, so the
robustness protocol (:mod:`flapgym.evaluation.robustness`) takes any of them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.model.gait import DIFF_NAMES, PARAM_NAMES, Gait, kin_rows, load_gait

__all__ = ["LQRWeights", "LQRDesign", "LQRController", "design_lqr", "DEFAULT_INPUTS", "LONGITUDINAL",
           "multipliers_json", "FREE_INPUTS", "FREE_ENV_INPUTS", "FREE_STATES", "FREE_GAIT", "controllability", "BODIES"]

DEFAULT_INPUTS: tuple[str, ...] = ("beta", "phi_m", "theta_0")
#: the free thorax's default inputs: the symmetric ones and the four left-right wing differences
FREE_INPUTS: tuple[str, ...] = DEFAULT_INPUTS + DIFF_NAMES
#: the free hover env's LQR inputs: the symmetric ones and the differences of phi_m and theta_0
#: (the trim's phi_0 and psi_0 sit on their bounds, where a difference moves one wing out)
FREE_ENV_INPUTS: tuple[str, ...] = DEFAULT_INPUTS + ("dphi_m", "dtheta_0")
#: the free thorax's 12 tangent states (:mod:`flapgym.sim.free`)
FREE_STATES: tuple[str, ...] = ("x", "y", "z", "dR1", "dR2", "dR3", "v1", "v2", "v3", "W1", "W2", "W3")
#: the free thorax's default gait: the published hover wing motion, whose shooting orbit exists
#: (docs/free_flight.md, section 3)
FREE_GAIT = "monarch-hover"
BODIES = ("prescribed", "free")
#: State indices the LQR acts on: x, z, xdot, zdot of s = (x, y, z, xdot, ydot, zdot).
LONGITUDINAL = np.array([0, 2, 3, 5])
_IDX = {n: i for i, n in enumerate(PARAM_NAMES)}
#: column of an input in the free body's rows (the 19 parameters, then the wing differences)
_COL = {**_IDX, **{n: len(PARAM_NAMES) + i for i, n in enumerate(DIFF_NAMES)}}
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
    #: free thorax only: attitude (rad, about 3 deg) and angular velocity (rad/s) scales
    attitude_scale: float = 0.05
    rate_scale: float = 0.5

    def __post_init__(self) -> None:
        for k in ("position_scale", "velocity_scale", "input_scale", "attitude_scale", "rate_scale"):
            v = getattr(self, k)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v) or v <= 0:
                raise FlapgymValueError(f"LQR weight {k} must be a finite number > 0, got {v!r}")

    def Q(self) -> np.ndarray:
        return np.diag([self.position_scale ** -2] * 2 + [self.velocity_scale ** -2] * 2)

    def Q_free(self) -> np.ndarray:
        """Q (12, 12) on the free thorax's tangent states (:data:`FREE_STATES`)."""
        return np.diag(np.repeat([self.position_scale, self.attitude_scale, self.velocity_scale, self.rate_scale], 3)
                       ** -2.0)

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
    ``body="free"``: A (12, 12), B (12, m), K (m, 12), P and Q (12, 12) on the tangent states
    :data:`FREE_STATES`; ``settings["free"]`` holds the orbit (``y0``, ``y_T`` (21,), the kin)
    and ``settings["controllability"]`` the :func:`controllability` of the inputs, symmetric
    alone and all.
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
    body: str = "prescribed"

    @property
    def v_star(self) -> np.ndarray:
        if self.body == "free":
            return np.asarray(self.settings["free"]["y0"][3:6], dtype=float)
        return np.asarray(self.gait.v0, dtype=float)

    @property
    def acts_on(self) -> np.ndarray:
        """State indices the gains act on (the DARE's states)."""
        return LONGITUDINAL if self.body != "free" else np.arange(len(FREE_STATES))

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
        a, b = self.A[np.ix_(self.acts_on, self.acts_on)], self.B[self.acts_on]
        P = self.P
        r = a.T @ P @ a - P - a.T @ P @ b @ np.linalg.solve(self.R + b.T @ P @ b, b.T @ P @ a) + self.Q
        return float(np.max(np.abs(r)) / np.max(np.abs(P)))

    # -- the saturated correction ------------------------------------------------------
    def gait_params(self, s: np.ndarray) -> np.ndarray:
        """Gait parameter rows (N, 19) the controller flies for states s (N, 6):
        nominal + (-K s) on the inputs, saturated into the admissible set (the free body:
        :meth:`raw_params`, not saturated; module docstring)."""
        if self.body == "free":
            return self.raw_params(s)
        m = self.settings["full_map"]
        return m(m.params_to_action(self.raw_params(s)))[0]

    def raw_params(self, s: np.ndarray) -> np.ndarray:
        """Gait parameter rows (N, 19): nominal + (-K s) on the inputs, not saturated
        (the free body: (N, 23), the 19 and the wing differences of :data:`DIFF_NAMES`)."""
        s = np.atleast_2d(np.asarray(s, dtype=float))
        P = np.tile(np.r_[self.gait.params(), self.gait.diffs()] if self.body == "free" else self.gait.params(),
                    (s.shape[0], 1))
        cols = [_COL[n] for n in self.inputs]
        P[:, cols] -= s @ self.K.T
        return P

    def closed_loop_map(self, S: np.ndarray) -> np.ndarray:
        """One closed-loop wingbeat from each state row S (N, 6) -> next states (N, 6),
        through the simulator at rel :data:`LQR_RTOL` (the free body: tangent states (N, 12)
        against the orbit, the corrections not saturated)."""
        S = np.atleast_2d(np.asarray(S, dtype=float))
        if self.body == "free":
            from flapgym.sim.free import difference, retract

            fr = self.settings["free"]
            sim, T = self.settings["simulator"], 1.0 / self.gait.f
            P = self.raw_params(S)
            out = np.empty_like(S)
            for i, (s, p) in enumerate(zip(S, P)):
                st, yT, _, _ = sim.flow(kin_rows(p[:19], p[19:]), retract(fr["y0"], s), 0.0, T, model="free")
                if st != 0:
                    raise FlapgymValueError("a closed-loop free wingbeat failed to simulate; the state is too far "
                                            "from the orbit")
                out[i] = difference(fr["y_T"], yT)
            return out
        P = self.gait_params(S)
        kins = np.stack([Gait.from_params(p).kin() for p in P])
        r = self.settings["simulator"].run(kins, np.hstack([S[:, :3], S[:, 3:] + self.v_star]), objective=False)
        if not r.ok.all():
            raise FlapgymValueError(f"a closed-loop wingbeat failed to simulate ({r.message(int(np.argmin(r.ok)))}); "
                                    "the state is too far from the orbit")
        return np.hstack([r.x_T - self.x_f, r.v_T - self.v_star])

    def measured_jacobian(self, step: float = STATE_STEP) -> np.ndarray:
        """Central differences of :meth:`closed_loop_map` at s = 0 (6, 6; the free body 12, 12)."""
        n = self.A.shape[0]
        E = np.eye(n) * step
        Y = self.closed_loop_map(np.vstack([E, -E]))
        return (Y[:n] - Y[n:]).T / (2.0 * step)

    def measured_multipliers(self, step: float = STATE_STEP) -> np.ndarray:
        return np.linalg.eigvals(self.measured_jacobian(step))

    def to_dict(self, measured: np.ndarray | None = None) -> dict[str, Any]:
        d = {
            "gait": self.settings.get("gait_source", self.gait.name),
            "insect": str(getattr(self.insect, "name", self.insect)),
            "body": self.body,
            "inputs": list(self.inputs),
            "states": list(FREE_STATES) if self.body == "free" else ["x", "y", "z", "xdot", "ydot", "zdot"],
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
        if self.body == "free":
            d["weights"].update(attitude_scale=self.weights.attitude_scale, rate_scale=self.weights.rate_scale)
            d["controllability"] = self.settings["controllability"]
            d["orbit"] = {k: self.settings["free"][k] for k in ("R0", "omega0", "drift_per_wingbeat",
                                                                 "body_rate_frame", "thorax_row")}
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


def controllability(A: np.ndarray, B: np.ndarray, scales: np.ndarray | None = None, *,
                    names: Sequence[str] = FREE_STATES, tol: float = 1e-8) -> dict[str, Any]:
    """Controllability of the map s' = A s + B u (n states, m inputs), in scaled states
    ``scales * s`` (default 1).

    ``rank``: rank r of the Kalman matrix C = [B, A B, ..., A^(n-1) B] (singular values above
    ``tol`` times the largest). Its first r left singular vectors U1 span the reachable
    subspace (A-invariant), the others U2 its orthogonal complement; in the basis [U1, U2] the
    map is block triangular. ``uncontrollable``: the n - r multipliers of U2' A U2 (the modes
    no input reaches, by decreasing modulus), each ``{"multiplier", "modulus"}``;
    ``unreachable``: the states (``names``) lying mostly outside the reachable subspace
    (diag(U2 U2') > 1/2: the directions the inputs cannot move), with ``unreachable_share``
    that diagonal per state; ``stabilisable``: every uncontrollable multiplier inside the unit
    circle (|rho| < 1 - 1e-9)."""
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n = A.shape[0]
    d = np.ones(n) if scales is None else np.asarray(scales, dtype=float)
    As = (d[:, None] * A) / d[None, :]
    Bs = d[:, None] * B
    blocks, Ak = [], Bs
    for _ in range(n):
        blocks.append(Ak)
        Ak = As @ Ak
    U, sv, _ = np.linalg.svd(np.hstack(blocks))
    rank = int(np.sum(sv > tol * sv[0])) if sv.size and sv[0] > 0 else 0
    U2 = U[:, rank:]
    rho = np.linalg.eigvals(U2.T @ As @ U2) if rank < n else np.zeros(0)
    rho = rho[np.argsort(-np.abs(rho), kind="stable")]
    share = np.sum(U2 ** 2, axis=1)
    return {"rank": rank, "n": n,
            "uncontrollable": [{"multiplier": multipliers_json(np.array([z]))[0], "modulus": float(abs(z))} for z in rho],
            "unreachable": [names[i] for i in range(n) if share[i] > 0.5],
            "unreachable_share": {names[i]: float(share[i]) for i in range(n)},
            "stabilisable": bool(np.all(np.abs(rho) < 1.0 - 1e-9))}


def design_lqr(insect: Any = "monarch", gait: Any = None, *, inputs: Sequence[str] | None = None,
               weights: LQRWeights = LQRWeights(), task: str = "monarch-hover",
               param_step: float = PARAM_STEP, options: Any = None, allow_out_of_bounds: bool = False,
               body: str = "prescribed") -> LQRDesign:
    """Linearise the wingbeat map at ``gait``'s periodic orbit and solve the LQR.

    ``gait``: a Gait, shipped name or file; None: ``task``'s shipped optimizer gait.
    The orbit velocity v* is found by Newton shooting (:func:`flapgym.find_orbit`), A is
    the variational monodromy (:func:`flapgym.floquet`), B central differences of the
    end state over ``inputs`` (default :data:`DEFAULT_INPUTS`) with step ``param_step``.
    The insect-gait pair is validated as everywhere (:func:`flapgym.sim.simulate.resolve`:
    Table 1 bounds for that insect) unless ``allow_out_of_bounds``.

    ``body="free"``: the free thorax's 12-state map about the gait's free orbit (module
    docstring; ``gait`` None: :data:`FREE_GAIT`; ``inputs`` default :data:`FREE_INPUTS`, the
    wing differences allowed among them); a FlapgymValueError when the inputs leave the
    map unstabilisable (the message names the uncontrollable directions).
    """
    from flapgym.envs.action import NominalGaitMap
    from flapgym.envs.gust import optimizer_gait
    from flapgym.sim import ModelOptions, Simulator
    from flapgym.stability import find_orbit, floquet

    if body not in BODIES:
        raise FlapgymValueError(f"body must be one of {', '.join(BODIES)}, got {body!r}")
    free = body == "free"
    inputs = tuple((FREE_INPUTS if free else DEFAULT_INPUTS) if inputs is None else inputs)
    if not inputs:
        raise FlapgymValueError("inputs must name at least one gait parameter")
    allowed = [p for p in PARAM_NAMES if p != "psi_N"] + (list(DIFF_NAMES) if free else [])
    for n in inputs:
        if n in DIFF_NAMES and not free:
            raise FlapgymValueError(f"LQR input {n!r} is a wing difference, an input of the free thorax only "
                                    "(--body free, body='free')")
        if n not in allowed:
            raise FlapgymValueError(f"unknown LQR input {n!r}; allowed: {allowed}")
    if len(set(inputs)) != len(inputs):
        raise FlapgymValueError(f"LQR inputs repeat: {list(inputs)}")
    from flapgym.sim.simulate import resolve

    if free:
        if gait is None and task != "monarch-hover":
            raise FlapgymValueError(f"body='free' (--body free) has a default gait for the hover only ({FREE_GAIT}); "
                                    f"for task {task!r} give the gait (--gait) whose free orbit to linearise at")
        return _design_free(insect, gait, inputs, weights, param_step, options, allow_out_of_bounds)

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
    P = _riccati(a, b, Q, R, inputs)
    K4 = _gains(a, b, P, R)
    K = np.zeros((len(inputs), 6))
    K[:, LONGITUDINAL] = K4
    return LQRDesign(insect=ins, gait=g, inputs=inputs, weights=weights, A=A, B=B, K=K, P=P, Q=Q, R=R,
                     orbit_residual=float(orb.residual),
                     settings={"options": opts, "simulator": sim, "gait_source": str(source),
                               "full_map": NominalGaitMap(ins.f_n, inputs, g, scale=1.0),
                               "param_step": param_step})


def _riccati(a: np.ndarray, b: np.ndarray, Q: np.ndarray, R: np.ndarray, inputs: Sequence[str]) -> np.ndarray:
    """The stabilising solution P of the discrete algebraic Riccati equation."""
    import scipy.linalg

    try:
        return scipy.linalg.solve_discrete_are(a, b, Q, R)
    except (np.linalg.LinAlgError, ValueError) as e:
        raise FlapgymValueError(f"the LQR has no stabilising solution for inputs {list(inputs)}: {e}") from None


def _gains(a: np.ndarray, b: np.ndarray, P: np.ndarray, R: np.ndarray) -> np.ndarray:
    """K = (R + B' P B)^-1 B' P A."""
    return np.linalg.solve(R + b.T @ P @ b, b.T @ P @ a)


def _design_free(insect: Any, gait: Any, inputs: tuple[str, ...], weights: LQRWeights, param_step: float,
                 options: Any, allow_out_of_bounds: bool) -> LQRDesign:
    """:func:`design_lqr` of the free thorax (module docstring)."""
    import dataclasses

    from flapgym.sim import ModelOptions, Simulator
    from flapgym.sim.free import difference, initial_free_state
    from flapgym.sim.simulate import resolve
    from flapgym.stability.free_floquet import FD_RTOL, _scales, free_monodromy, free_orbit

    source = FREE_GAIT if gait is None else gait
    ins, g = resolve(insect, load_gait(source), allow_out_of_bounds=allow_out_of_bounds)
    opts = dataclasses.replace(options or ModelOptions(), body="free")
    orb = free_orbit(ins, g, options=opts)
    if not orb["converged"]:
        raise FlapgymValueError(f"gait {str(source)!r}: no periodic free orbit to linearise at (shooting residual "
                                f"{orb['residual']:.2g} after {orb['iterations']} iterations)")
    kin = g.kin()
    y0 = initial_free_state(kin, (0.0, 0.0, 0.0), orb["v0"], orb["R0"], orb["omega0"])
    g = g.replace(v0=tuple(orb["v0"]))
    sim = Simulator(ins, dataclasses.replace(opts, rtol=FD_RTOL))
    A, yT, st, _ = free_monodromy(sim, kin, y0, 0.0)
    if st != 0:
        raise FlapgymValueError(f"gait {str(source)!r}: the free orbit's wingbeat failed to simulate")
    T = 1.0 / g.f
    p0 = np.r_[g.params(), g.diffs()]
    cols = []
    for n in inputs:
        ends = []
        for sgn in (1.0, -1.0):
            p = p0.copy()
            p[_COL[n]] += sgn * param_step
            st, y1, _, _ = sim.flow(kin_rows(p[:19], p[19:]), y0, 0.0, T, model="free")
            if st != 0:
                raise FlapgymValueError(f"gait {str(source)!r}: a perturbed free wingbeat failed to simulate")
            ends.append(difference(yT, y1))
        cols.append((ends[0] - ends[1]) / (2.0 * param_step))
    B = np.column_stack(cols)
    scales = _scales(ins.l, g.f)
    sym = [i for i, n in enumerate(inputs) if n not in DIFF_NAMES]
    ctrl = {"symmetric_inputs": [inputs[i] for i in sym],
            "symmetric": controllability(A, B[:, sym], scales) if sym else None,
            "all_inputs": list(inputs), "all": controllability(A, B, scales)}
    if not ctrl["all"]["stabilisable"]:
        c = ctrl["all"]
        bad = ", ".join(f"{u['modulus']:.3g}" for u in c["uncontrollable"] if u["modulus"] >= 1.0 - 1e-9)
        raise FlapgymValueError(f"the free wingbeat map is not stabilisable with inputs {list(inputs)}: rank "
                                f"{c['rank']}/12, the inputs cannot move {', '.join(c['unreachable']) or 'a combination'}"
                                f" and leave multipliers of modulus {bad}")
    Q, R = weights.Q_free(), weights.R(len(inputs))
    P = _riccati(A, B, Q, R, inputs)
    K = _gains(A, B, P, R)
    return LQRDesign(insect=ins, gait=g, inputs=inputs, weights=weights, A=A, B=B, K=K, P=P, Q=Q, R=R,
                     orbit_residual=float(orb["residual"]), body="free",
                     settings={"options": opts, "simulator": sim, "gait_source": str(source),
                               "param_step": param_step, "controllability": ctrl,
                               "free": {"y0": y0, "y_T": yT, "kin": kin, **orb}})


class LQRController:
    """An :class:`LQRDesign` bound to an env's observation and action coordinates.

    The observation's first six entries are the velocity (units of v_ref) and the position
    error (units of the wing length l), as in every flapgym flight env; the action is the
    gait the saturated correction gives, in the env's action coordinates (corrections
    around the nominal gait for the gust task, absolute Table 1 coordinates otherwise).
    Without an env, ``predict`` takes the state s = (e, v - v*) in SI units and returns
    the gait parameter rows (N, 19) (the free body: the 12 tangent states and rows (N, 23)
    of :meth:`LQRDesign.raw_params`).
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
            free_env = hasattr(eng.task, "R0")
            if free_env != (design.body == "free"):
                raise FlapgymValueError(f"a body={design.body!r} LQR cannot fly "
                                        f"{'a free-thorax' if free_env else 'a prescribed-thorax'} env; design it with "
                                        f"body={'free' if free_env else 'prescribed'!r}")
            self.engine = eng

    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        o = np.asarray(obs, dtype=float)
        single = o.ndim == 1
        o = np.atleast_2d(o)
        d = self.design
        if self.engine is None:
            s = o[:, :d.A.shape[0]]
            out = d.gait_params(s)
        else:
            eng = self.engine
            s = self.free_states(o) if d.body == "free" else np.hstack([o[:, 3:6] * eng.l,
                                                                        o[:, 0:3] * eng.v_ref - d.v_star])
            out = eng.map.params_to_action(d.raw_params(s)).astype(np.float32)
        return (out[0] if single else out), state

    def free_states(self, o: np.ndarray) -> np.ndarray:
        """The 12 tangent states (N, 12) against the design's orbit from free hover observations
        (N, obs_dim): position error, log(R0^T R) (R from its observed first two columns,
        orthonormalised), v - v*, W - omega0."""
        from flapgym.physics.so3 import logm_so3

        eng, fr = self.engine, self.design.settings["free"]
        c1 = o[:, 6:9] / np.linalg.norm(o[:, 6:9], axis=1, keepdims=True)
        c2 = o[:, 9:12] - np.sum(c1 * o[:, 9:12], axis=1, keepdims=True) * c1
        c2 /= np.linalg.norm(c2, axis=1, keepdims=True)
        Rm = np.stack([c1, c2, np.cross(c1, c2)], axis=2)
        R0 = np.asarray(fr["R0"], dtype=float)
        dR = logm_so3(np.einsum("ji,njk->nik", R0, Rm))
        W = o[:, 12:15] * eng.task.rate_unit - np.asarray(fr["omega0"], dtype=float)
        return np.hstack([o[:, 3:6] * eng.l, dR, o[:, 0:3] * eng.v_ref - self.design.v_star, W])
