"""Model-predictive control of the free hover: the authors' wingbeat-by-wingbeat expert.

At every wingbeat boundary :class:`MPCController` chooses that wingbeat's gait corrections by
optimising them through the simulator over a two-wingbeat horizon, and flies the first; at the
next boundary it plans again, warm-started from the previous plan shifted by one wingbeat. It
flies the free hover envs (``flapgym/MonarchFreeHover-v0``, ``...FreeHoverGust-v0``,
``...FreeHoverHard-v0``, :mod:`flapgym.envs.free_hover`) behind the Stable-Baselines3 ``predict`` the robustness protocol
takes (:mod:`flapgym.evaluation.robustness`, ``"mpc"``).

Design (docs/closed_loop.md, Free hover), with the reasons:

- **State.** The 12 tangent coordinates s of the free thorax (:mod:`flapgym.sim.free`: position
  error, attitude log(R0^T R) in the thorax frame, v - v*, W - omega0) against the trim's orbit,
  read from the observation as the LQR reads them (:meth:`LQRController.free_states`), and the
  full simulator state rebuilt from them (:func:`flapgym.sim.free.retract` of the orbit's start).
  The MPC sees only what the env observes (float32, so sensor noise of a noisy regime reaches it
  too), is built on the nominal insect and knows no disturbance (no wind in its predictions).
- **Decision variables.** The corrections u_0, u_1 of the two wingbeats on the LQR's inputs
  (:data:`flapgym.baselines.lqr.FREE_ENV_INPUTS`: beta, phi_m, theta_0, dphi_m, dtheta_0), in the
  env's action coordinates and bounded as its action space ([-1, 1]); every other action entry is 0
  (the trim's value). Why not all 22: 11 of the 18 symmetric parameters of the trim sit on a bound
  of the action space (f, phi_K, phi_0, theta_m, psi_m and the thorax's and the abdomen's three),
  where a correction moves one way only and the map has no derivative, and each input costs one
  more simulated wingbeat per env row and horizon wingbeat: the five the LQR stabilises the
  12-state map with (``flapgym lqr --body free``) take 12 rows per env row and iteration, all 22
  would take 46.
- **Cost** of a plan, with s_1, s_2 the predicted states at the two boundaries::

      s_1' Q s_1 + s_2' P s_2 + u_0' R_a u_0 + u_1' R_a u_1 + energy_weight (J_1 + J_2) / J_trim

  Q the LQR's state weights (Bryson's rule, :class:`~flapgym.baselines.lqr.LQRWeights`), P its
  Riccati solution as the terminal weight (the infinite-horizon cost-to-go of the linear map, so
  without the energy term, bounds and nonlinearity the plan's first wingbeat is the LQR's action
  exactly), R_a the LQR's input weight in action units, J_k eq 19's J of wingbeat k and J_trim the
  trim's (flown from its orbit). The energy weight is small by default (0.01: 1 % more J in one
  wingbeat costs as much as 0.05 mm of position error at the first boundary): the trim is
  J-optimal among the periodic gaits, so near it the energy term can only pull the plan off the
  trim (from the orbit by 5e-5 action units at 0.01, 5e-3 at 1).
- **Solver.** Gauss-Newton SQP in multiple-shooting form, :data:`DEFAULT_ITERATIONS` iterations
  per wingbeat. Each iteration flies ONE batched :meth:`flapgym.sim.Simulator.run` (model
  "free", the env's tolerance; rows independent): for every env row, the first wingbeat from the
  observed state with u_0 and u_0 + h e_j, and the second from the current guess of s_1 with
  u_1 and u_1 + h e_j (forward differences, h = :data:`FD_STEP`): 2 (1 + m) rows per env row.
  The second wingbeat's dependence on s_1 is the orbit's wingbeat map A (the LQR's linearisation),
  so d s_2 / d u_0 = A B_0; the energy's dependence on s_1 is neglected. The quadratic model is
  minimised under the action bounds and a trust region of +-``trust`` per iteration (bounded
  least squares, ``scipy.optimize.lsq_linear``), the guess of s_1 moved to the model's prediction.
- **Warm start.** On an episode's first wingbeat (``episode_start``, or the first call) u_0 is
  the LQR's action and u_1 the LQR's action at the linearly predicted s_1; afterwards u_0 is the
  previous plan's u_1, s_1 the previous plan's s_2 corrected by the innovation (A times the
  observed minus the predicted state) and u_1 the LQR's action there (the tail the terminal P
  assumes).

:meth:`MPCController.plan_cost` flies a plan's two wingbeats one after the other through the
simulator and returns its cost: the optimisation's identity, that the MPC's plan costs no more
than the LQR's action flown over the same two wingbeats (:meth:`MPCController.lqr_plan`), is
checked with it (tests/closedloop/test_mpc.py).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.model.gait import kin_rows

__all__ = ["MPCController", "DEFAULT_ITERATIONS", "FD_STEP", "ENERGY_WEIGHT", "TRUST"]

#: Gauss-Newton iterations per wingbeat (each one batched simulator call; a second one moves the
#: plan's cost by less than 1e-5 of it: benchmarks/free_mpc.py --timing)
DEFAULT_ITERATIONS = 1
#: forward-difference step of the inputs (action units: 1e-2 is 1e-3 of a parameter's interval)
FD_STEP = 1e-2
#: weight of (J_1 + J_2) / J_trim in the plan's cost
ENERGY_WEIGHT = 0.01
#: largest change of an input per iteration (action units)
TRUST = 0.5


def _number(name: str, v: Any, lo: float, hi: float, *, integer: bool = False, lo_open: bool = False) -> float:
    ok = isinstance(v, (int, np.integer) if integer else (int, float, np.integer, np.floating)) \
        and not isinstance(v, bool) and math.isfinite(v) and (v > lo if lo_open else v >= lo) and v <= hi
    if not ok:
        kind = "an integer" if integer else "a finite number"
        raise FlapgymValueError(f"{name} must be {kind} in {'(' if lo_open else '['}{lo:g}, {hi:g}], got {v!r}")
    return v


class MPCController:
    """The two-wingbeat MPC expert on a free hover env (module docstring).

    ``env``: a free hover env (single or batched; its engine gives the trim, the action map and
    the insect). ``design``: the free-thorax LQR (:func:`flapgym.baselines.lqr.design_lqr`,
    ``body="free"``) whose Q, P, R, A and warm start it uses (None: designed here on the env's
    trim with :data:`~flapgym.baselines.lqr.FREE_ENV_INPUTS`). ``iterations`` (1-10),
    ``energy_weight`` (>= 0), ``fd_step`` (action units, (0, 0.1]), ``trust`` (action units,
    (0, 2]).

    ``predict(obs (N, obs_dim), state, episode_start (N,), deterministic)`` -> (actions (N, 22)
    float32 in the env's action coordinates, state); rows are independent, and a row whose
    ``episode_start`` is true drops its warm start. The last plan of every row is kept in
    :attr:`last_plan` ((u_0, u_1), each (N, m) action units on :attr:`inputs`).
    """

    def __init__(self, env: Any, design: Any = None, *, iterations: int = DEFAULT_ITERATIONS,
                 energy_weight: float = ENERGY_WEIGHT, fd_step: float = FD_STEP, trust: float = TRUST):
        from flapgym.baselines.lqr import FREE_ENV_INPUTS, LQRController, design_lqr
        from flapgym.sim import Simulator

        eng = getattr(env, "engine", None) or getattr(getattr(env, "unwrapped", None), "engine", None)
        if eng is None or not hasattr(eng.task, "R0"):
            raise FlapgymValueError("the MPC controller flies the free hover envs (flapgym/MonarchFreeHover-v0, "
                                    "flapgym/MonarchFreeHoverGust-v0, flapgym/MonarchFreeHoverHard-v0)")
        self.iterations = int(_number("iterations", iterations, 1, 10, integer=True))
        self.energy_weight = float(_number("energy_weight", energy_weight, 0.0, 1e6))
        self.fd_step = float(_number("fd_step", fd_step, 0.0, 0.1, lo_open=True))
        self.trust = float(_number("trust", trust, 0.0, 2.0, lo_open=True))
        if design is None:
            design = design_lqr(eng.insect, eng.ref_gait, inputs=FREE_ENV_INPUTS, body="free")
        if getattr(design, "body", None) != "free":
            raise FlapgymValueError("the MPC controller needs a free-thorax LQR design (design_lqr(..., body='free'))")
        self.design = design
        self.lqr = LQRController(design, env)  # checks the env and reads the observation
        self.engine = eng
        self.map = eng.map
        names = list(self.map.names)
        missing = [n for n in design.inputs if n not in names]
        if missing:
            raise FlapgymValueError(f"the env's actions {names} do not include the LQR inputs {missing}")
        #: the decision inputs (the LQR's) and their action columns
        self.inputs = tuple(design.inputs)
        self.cols = np.array([names.index(n) for n in self.inputs], dtype=np.intp)
        m = self.cols.size
        # d(parameter)/d(action) of each input at a = 0 (the map is linear there: w (hi - lo))
        from flapgym.baselines.lqr import _COL

        a = np.zeros((2 * m, self.map.dim))
        a[np.arange(m), self.cols] = 1e-3
        a[m + np.arange(m), self.cols] = -1e-3
        P, _ = self.map(a)
        pc = [_COL[n] for n in self.inputs]
        self.slope = np.array([(P[j, pc[j]] - P[m + j, pc[j]]) / 2e-3 for j in range(m)])
        self.A = np.asarray(design.A, dtype=float)
        self.B = np.asarray(design.B, dtype=float) * self.slope  # per action unit
        self.Q = np.asarray(design.Q, dtype=float)
        self.P = np.asarray(design.P, dtype=float)
        self.R = np.asarray(design.R, dtype=float) * np.outer(self.slope, self.slope)
        fr = design.settings["free"]
        self.y0 = np.asarray(fr["y0"], dtype=float)  # the orbit's start: x = 0, so retract(y0, s) has x = e
        self.R0 = self.y0[6:15].reshape(3, 3).copy()
        self.v_star = self.y0[3:6].copy()
        self.W0 = self.y0[15:18].copy()
        # the nominal insect at the env's model and tolerance (a per-episode insect does not reach it)
        self.sim = Simulator(eng.insect, eng.options, n_samples=eng.n_samples)
        self.target = np.asarray(eng.task.target_step, dtype=float)
        self.J_trim = float(eng.task.J_trim(eng))
        self.last_plan: tuple[np.ndarray, np.ndarray] | None = None
        self._warm: dict[str, np.ndarray] | None = None

    # -- pieces --------------------------------------------------------------------------
    def states(self, obs: np.ndarray) -> np.ndarray:
        """The 12 tangent states (N, 12) the observations (N, obs_dim) give (the LQR's reading)."""
        return self.lqr.free_states(np.atleast_2d(np.asarray(obs, dtype=float)))

    def actions(self, u: np.ndarray) -> np.ndarray:
        """Full env actions (N, 22) of input values u (N, m): the other entries 0 (the trim)."""
        u = np.atleast_2d(u)
        a = np.zeros((u.shape[0], self.map.dim))
        a[:, self.cols] = u
        return a

    def lqr_inputs(self, s: np.ndarray) -> np.ndarray:
        """The LQR's action on the inputs (N, m) at tangent states s (N, 12) (saturated and
        clipped by the env's map, as :class:`LQRController` flies it)."""
        return self.map.params_to_action(self.design.raw_params(s))[:, self.cols]

    def fly(self, s: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One wingbeat from tangent states s (N, 12) with inputs u (N, m), no wind: (end tangent
        states (N, 12) against the target, J (N,), ok (N,)). One :meth:`Simulator.run` call."""
        from flapgym.sim.free import difference, retract

        P, _ = self.map(self.actions(u))
        res = self.sim.run(kin_rows(P[:, :19], P[:, 19:]), retract(self.y0, s))
        ref = self.y0.copy()
        ref[:3] = self.target
        with np.errstate(invalid="ignore", over="ignore"):
            out = difference(ref, res.y_T)
        ok = res.ok & np.all(np.isfinite(out), axis=1)
        return np.where(ok[:, None], out, np.nan), np.where(ok, res.J, np.nan), ok

    def stage_cost(self, s1: np.ndarray, s2: np.ndarray, u0: np.ndarray, u1: np.ndarray, J1: np.ndarray,
                   J2: np.ndarray) -> np.ndarray:
        """The plan's cost (module docstring) per row."""
        def quad(x, M):
            return np.einsum("ni,ij,nj->n", x, M, x)

        return (quad(s1, self.Q) + quad(s2, self.P) + quad(u0, self.R) + quad(u1, self.R)
                + self.energy_weight * (J1 + J2) / self.J_trim)

    def plan_cost(self, obs: np.ndarray, u0: np.ndarray, u1: np.ndarray) -> np.ndarray:
        """The cost (N,) of plans (u0, u1) (N, m) from observations (N, obs_dim), both wingbeats
        flown through the simulator one after the other (inf where a wingbeat fails)."""
        s0 = self.states(obs)
        s1, J1, ok1 = self.fly(s0, u0)
        s2, J2, ok2 = self.fly(np.where(ok1[:, None], s1, 0.0), u1)
        c = self.stage_cost(s1, s2, np.atleast_2d(u0), np.atleast_2d(u1), J1, J2)
        return np.where(ok1 & ok2 & np.isfinite(c), c, np.inf)

    def lqr_plan(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The LQR flown over the two wingbeats: its action at the observed state and at the state
        the simulator reaches with it (u0, u1), each (N, m)."""
        s0 = self.states(obs)
        u0 = self.lqr_inputs(s0)
        s1, _, ok = self.fly(s0, u0)
        return u0, self.lqr_inputs(np.where(ok[:, None], s1, 0.0))

    # -- the controller ------------------------------------------------------------------
    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        o = np.asarray(obs, dtype=float)
        single = o.ndim == 1
        o = np.atleast_2d(o)
        n = o.shape[0]
        s0 = self.states(o)
        warm = self._warm
        fresh = np.ones(n, bool) if warm is None or warm["u1"].shape[0] != n else (
            np.zeros(n, bool) if episode_start is None else np.asarray(episode_start, bool).reshape(n).copy())
        u0 = np.empty((n, self.cols.size))
        s1 = np.empty((n, 12))
        if fresh.any():
            f = np.flatnonzero(fresh)
            u0[f] = self.lqr_inputs(s0[f])
            s1[f] = s0[f] @ self.A.T + u0[f] @ self.B.T
        if not fresh.all():
            k = np.flatnonzero(~fresh)
            u0[k] = warm["u1"][k]
            s1[k] = warm["s2"][k] + (s0[k] - warm["s1"][k]) @ self.A.T
        u1 = self.lqr_inputs(s1)
        for _ in range(self.iterations):
            u0, u1, s1, s2 = self._iterate(s0, u0, u1, s1)
        self._warm = {"u1": u1, "s1": s1, "s2": s2}
        self.last_plan = (u0.copy(), u1.copy())
        act = self.actions(u0).astype(np.float32)
        return (act[0] if single else act), state

    def _iterate(self, s0: np.ndarray, u0: np.ndarray, u1: np.ndarray, s1g: np.ndarray):
        """One Gauss-Newton step of every row (module docstring): one batched simulator call,
        then each row's bounded quadratic model. Returns the new (u0, u1, s1, s2) predictions."""
        from scipy.optimize import lsq_linear

        n, m = u0.shape
        h = self.fd_step
        # forward steps, backward where the input sits at its upper bound
        step0 = np.where(u0 + h <= 1.0, h, -h)
        step1 = np.where(u1 + h <= 1.0, h, -h)
        U0 = np.repeat(u0[:, None, :], m + 1, axis=1)
        U1 = np.repeat(u1[:, None, :], m + 1, axis=1)
        U0[:, 1:, :] += step0[:, :, None] * np.eye(m)
        U1[:, 1:, :] += step1[:, :, None] * np.eye(m)
        S = np.concatenate([np.repeat(s0[:, None, :], m + 1, axis=1), np.repeat(s1g[:, None, :], m + 1, axis=1)], 1)
        U = np.concatenate([U0, U1], axis=1)
        out, J, ok = self.fly(S.reshape(-1, 12), U.reshape(-1, m))
        out = out.reshape(n, 2, m + 1, 12)
        J = J.reshape(n, 2, m + 1)
        good = ok.reshape(n, -1).all(axis=1)
        f0, f1 = out[:, 0, 0], out[:, 1, 0]
        B0 = np.swapaxes(out[:, 0, 1:] - f0[:, None], 1, 2) / step0[:, None, :]  # (n, 12, m)
        B1 = np.swapaxes(out[:, 1, 1:] - f1[:, None], 1, 2) / step1[:, None, :]
        j0 = (J[:, 0, 1:] - J[:, 0, :1]) / step0
        j1 = (J[:, 1, 1:] - J[:, 1, :1]) / step1
        A, R = self.A, self.R
        wJ = self.energy_weight / self.J_trim
        new0, new1 = u0.copy(), u1.copy()
        s1n, s2n = s1g.copy(), s1g @ A.T + u1 @ self.B.T
        Z = np.zeros((12, m))
        for i in np.flatnonzero(good):
            AB0 = A @ B0[i]
            c2 = f1[i] + A @ (f0[i] - s1g[i])  # s_2 = c2 + A B0 d0 + B1 d1
            # the cost's quadratic terms as (weight, d residual / d (d0, d1), residual at d = 0)
            terms = [(self.Q, np.hstack([B0[i], Z]), f0[i]), (self.P, np.hstack([AB0, B1[i]]), c2)]
            u = np.r_[u0[i], u1[i]]
            H = np.kron(np.eye(2), R)
            g = H @ u + 0.5 * wJ * np.r_[j0[i], j1[i]]
            for M, G, r in terms:
                MG = M @ G
                H += G.T @ MG
                g += MG.T @ r
            lo = np.maximum(-1.0 - u, -self.trust)
            hi = np.minimum(1.0 - u, self.trust)
            L = np.linalg.cholesky(H)
            d = lsq_linear(L.T, -np.linalg.solve(L, g), bounds=(lo, hi), method="bvls").x
            new0[i], new1[i] = u0[i] + d[:m], u1[i] + d[m:]
            s1n[i] = f0[i] + B0[i] @ d[:m]
            s2n[i] = c2 + AB0 @ d[:m] + B1[i] @ d[m:]
        return new0, new1, s1n, s2n
