"""Gymnasium adapters: one step per wingbeat (:class:`FlightEnv`) and the one-shot gait bandit (:class:`GaitEnv`).

Both only adapt :class:`~flapgym.envs.engine.FlightEngine` (the loop; the task object owns
reset, rewards and termination) to ``gymnasium.Env``: they validate the action, enforce
reset after an episode ended and unpack row 0 of the engine's batch.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import gymnasium as gym
from gymnasium import spaces

from flapgym.envs import rewards as R
from flapgym.envs.engine import FlightEngine
from flapgym.envs.options import EnvOptions
from flapgym.envs.task import FlightTask, GaitTask, Task
from flapgym.errors import FlapgymValueError

__all__ = ["FlightEnv", "GaitEnv", "check_action", "RENDER_FPS"]

RENDER_FPS = 4


def check_reset_options(options: Any, allowed: tuple[str, ...]) -> None:
    """Refuse ``reset(options=...)`` keys the env does not read (a typo would be ignored silently)."""
    if options is None:
        return
    if not isinstance(options, dict):
        raise FlapgymValueError(f"reset options must be a dict or None, got {type(options).__name__}")
    unknown = sorted(map(str, set(options) - set(allowed)))
    if unknown:
        raise FlapgymValueError(f"unknown reset option(s) {unknown}; allowed: {list(allowed) or 'none'}")


def check_action(action: Any, shape: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Validate an action (batch): real numbers, exactly ``shape``, finite. Returns (float64
    clipped to [-1, 1], per-row flag whether clipping changed it). Raises
    :class:`~flapgym.errors.FlapgymValueError` (a ValueError) naming the expected shape."""
    want = f"a real-valued array of shape {shape} (the action space's, entries in [-1, 1])"
    try:
        raw = np.asarray(action)
    except (TypeError, ValueError):
        raise FlapgymValueError(f"action must be {want}, got {action!r}") from None
    if raw.dtype.kind not in "fiu":
        raise FlapgymValueError(f"action must be {want}, got dtype {raw.dtype}")
    if raw.shape != shape:
        raise FlapgymValueError(f"action must have shape {shape} (the action space's), got {raw.shape}")
    a = raw.astype(np.float64)
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a)).tolist()
        raise FlapgymValueError(
            f"action must be finite (NaN or inf at index {bad[:4]}{'...' if len(bad) > 4 else ''}); "
            "every entry must lie in [-1, 1] (larger values are clipped)"
        )
    c = np.clip(a, -1.0, 1.0)
    flag = np.any(c != a, axis=-1) if a.ndim > 1 else np.array([bool(np.any(c != a))])
    return c, flag


def _with_reward_table(doc: str) -> str:
    """The class docstring with the reward table and sum generated from :data:`rewards.TERMS`."""
    table = R.markdown_table().replace("\n", "\n    ")
    return doc.replace("@REWARD_SUM@", R.sum_formula()).replace("@REWARD_TABLE@", table)


class FlightEnv(gym.Env):
    """
    ## Description
    A flapping-wing insect (the monarch butterfly of Pohly et al., or the hawkmoth,
    bumblebee and fruit fly scaled from it) flies one **wingbeat per step**. The agent
    chooses the wingbeat's gait: the parameters of the paper's eqs 4-8 (flapping,
    pitch and deviation of the wings, stroke-plane angle, body and abdomen pitch).
    The simulator integrates the blade-element, four-body dynamics over that wingbeat;
    the insect's position and velocity at its end start the next one, while the
    kinematic phase restarts at 0. Tasks: hover (stay at the start position) and
    forward climbing (advance x_f = [0.1654, 0, -0.0626] m per wingbeat, monarch).

    ## Action Space
    `Box(-1, 1, (k,), float32)`, k = 18 (16 with `abdomen=False`). Entry a maps
    to u = (a + 1)/2 in [0, 1] and onto the paper's Table 1 interval of one parameter
    (no nominal-gait offset: a = 0 is the middle of every interval). The map yields
    only admissible gaits: phi_K in [0.01, 0.99] and theta_C in [0.01, 3] (open ends
    excluded by a margin of 0.01), phi_m = u min(pi/2, 5pi/12 - |phi_0|) and
    psi_m = u min(pi/36, pi/36 - |psi_0|) so the two nonlinear constraints hold.
    psi_N = 2. With `abdomen=False` theta_Am = 0 and theta_Aa is dropped.

    | Num | Parameter | Unit | Range (a = -1 .. 1) |
    |-----|-----------|------|---------------------|
    | 0  | f (flapping frequency) | Hz | 0.85 f_n .. 1.15 f_n |
    | 1  | beta (stroke-plane angle) | rad | -pi/8 .. pi/5 |
    | 2  | phi_m (flapping amplitude) | rad | 0 .. min(pi/2, 5pi/12 - abs(phi_0)) |
    | 3  | phi_K (flapping shape) | 1 | 0.01 .. 0.99 |
    | 4  | phi_0 (flapping offset) | rad | -pi/3 .. pi/36 |
    | 5  | theta_m (pitch amplitude) | rad | 0 .. 4pi/18 |
    | 6  | theta_C (pitch shape) | 1 | 0.01 .. 3 |
    | 7  | theta_0 (pitch offset) | rad | -pi/6 .. pi/6 |
    | 8  | theta_a (pitch phase) | rad | -pi/2 .. pi/2 |
    | 9  | psi_m (deviation amplitude) | rad | 0 .. pi/36 - abs(psi_0) |
    | 10 | psi_a (deviation phase) | rad | -pi .. pi |
    | 11 | psi_0 (deviation offset) | rad | -pi/36 .. pi/36 |
    | 12 | theta_Bm (body pitch amplitude) | rad | 0 .. pi/12 |
    | 13 | theta_B0 (body pitch offset) | rad | pi/12 .. pi/3 |
    | 14 | theta_Ba (body pitch phase) | rad | -pi/2 .. -5pi/12 |
    | 15 | theta_Am (abdomen amplitude; dropped if `abdomen=False`) | rad | 0 .. pi/12 |
    | 16 | theta_A0 (abdomen offset) | rad | -pi/12 .. pi/4 |
    | 17 | theta_Aa (abdomen phase; dropped if `abdomen=False`) | rad | -7pi/6 .. -pi |

    f_n: monarch 10.2247, hawkmoth 26.3, bumblebee 116, fruit fly 254 Hz. Actions
    outside [-1, 1] are clipped (`info["action_clipped"]`); NaN or inf raise
    `ValueError`.

    ## Observation Space
    `Box(float32)` with finite bounds, 6 + k entries, at the wingbeat boundary
    (phase 0). Units: v_ref = l f_n (wing length times natural frequency; monarch
    0.6237 m/s), l = wing length (monarch 0.0610 m).

    | Num | Observation | Unit | Bounds |
    |-----|-------------|------|--------|
    | 0-2 | body velocity xdot (x forward, y right, z down; NED) | v_ref | +-2 max_speed / v_ref (12) |
    | 3-5 | position error x - x(0) - n x_f after n wingbeats | l | +-2 max_position_error / l (10) |
    | 6.. | previous action (the gait flown in the last wingbeat; at reset the task's reference gait) | 1 | [-1, 1] |

    Values beyond the bounds (possible only on the terminating step) are clipped
    (`info["obs_clipped"]`). Observations come from a finite simulation; a failed
    simulation ends the episode with the last finite state.

    ## Rewards
    Per wingbeat, with s(c) = c / (1 + c) in [0, 1):

    `@REWARD_SUM@`

    @REWARD_TABLE@

    Energy and torque are the two terms of the paper's objective J (eq 19) over the
    wingbeat, E from eq 20 with positions measured from the wingbeat's start, except
    that the energy term takes out the linear trend of the potential energy over a
    wingbeat that misses the task's vertical displacement: dz = z(T) - z(0) - x_f,z
    (NED, so dz > 0 is sinking), m the insect's mass. For a periodic gait dz = 0 and the
    term is eq 19's exactly (`detrend_energy=False` charges the plain eq-20 integral;
    `info["energy_integral_reward"]` is the integral the term charges). J_ref
    is the paper's J of the task's gait (monarch hover 0.0298, fixed abdomen 0.0313,
    climb 0.5870 / 0.5899, hawkmoth 0.1282, bumblebee 9.436e-4, fruit fly 1.018e-6), so
    the paper's gait costs 1 in total. velocity_scale = 0.05 v_ref (monarch 0.031 m/s),
    position_scale = 0.25 l (0.015 m) and position_far_scale = 2.5 l (0.15 m) are
    arguments. `jump` measures the discontinuity a change of gait makes at the wingbeat
    boundary:
    sqrt(sum(dangle^2) / angle_scale^2 + sum(drate^2) / (2 pi f_n angle_scale)^2) over the
    angles (beta, phi, theta, psi, theta_B, theta_A) and rates (phi', theta', psi',
    theta_B', theta_A') at the end of the previous wingbeat and the start of this one
    (angle_scale = 0.05 rad; the first wingbeat compares with the reference gait).
    With the default weights every reward lies in [0, 1], positive near a good
    periodic gait; a terminated episode earns nothing more, so ending an episode
    never pays better than flying on. Why the terms and weights are what they are:
    docs/envs.md (Reward design). Every term, and the raw quantities (`J`,
    `energy_integral`, `energy_integral_reward`, `torque_integral`, `dx`, `dv`,
    `position_error`, `speed`, `mean_power`, `gait_params` (the 19 parameters applied,
    `flapgym.model.gait.PARAM_NAMES` order), `v0`, `angle_jump`, `rate_jump`,
    `continuity_jump`, `wind`, `sim_status`), are in `info`.

    `info["is_success"]`: this wingbeat is periodic and on target, i.e. it was simulated,
    ended inside the envelope, |xdot(T) - xdot(0)| <= `success_velocity_tol` (default
    1.6e-3 v_ref, monarch 1.0 mm/s) and the position error <= `success_position_tol`
    (default l / 6, monarch 1.0 cm). On an episode's last step it says whether the episode
    ended in periodic flight at the target (what SB3 logs as the success rate). The
    registry's `reward_threshold` is the return of the task's Table 1 / Table 3 gait flown
    open loop from its v0 over a full episode, rounded down (docs/envs.md).

    ## Starting State
    x = 0 and xdot = v0 of the task's reference gait (paper Table 1 / Table 3) plus
    `reset_noise_scale` v_ref U(-1, 1) on the x and z components (default 0.05; the
    lateral velocity stays 0).

    ## Episode End
    - Termination: the wingbeat ends with speed above `max_speed` (default 6 v_ref,
      3.74 m/s for the monarch) or a position error above `max_position_error`
      (default 5 l, 0.305 m for the monarch), or the simulation fails
      (`info["sim_failed"]`; reward 0 then).
    - Truncation: `max_episode_steps` wingbeats (registry; 100 for every id), by
      Gymnasium's `TimeLimit` wrapper.
    - After termination `step()` raises `RuntimeError` until `reset()`. (Truncation is the
      wrapper's, so the unwrapped env does not know of it.)
    - Actions must have the action space's shape exactly and real dtype; others raise
      `ValueError` naming the expected shape.

    ## Arguments
    `gymnasium.make("flapgym/MonarchHover-v0", **kwargs)` (every keyword is a field of
    `flapgym.envs.options.EnvOptions`; `options=EnvOptions(...)` passes them whole):
    `abdomen` (True), `action_params` (names of the parameters the agent sets; others
    from the reference gait), `nominal_gait` (None; a gait name or file: the action becomes
    a correction of at most `nominal_scale` (0.1) of each interval around it, a = 0 its
    gait, every action admissible), the reward weights and scales of the table above
    (`alive_bonus`, `energy_weight`, `torque_weight`, `velocity_weight`,
    `position_weight`, `continuity_weight`, `termination_penalty`, `velocity_scale`,
    `position_scale`, `position_far_scale`, `angle_scale`, `detrend_energy`), `max_speed`,
    `max_position_error`, `success_velocity_tol`, `success_position_tol`,
    `reset_noise_scale` (0.05), `body_rate_frame` ("paper" or "consistent", docs/model.md),
    `wing_centroid` ("paper" or "physical"), `wind` (constant wind velocity added to
    the air velocity, m/s NED, default (0, 0, 0)), `gust_std` (m/s; gusts as a
    per-wingbeat AR(1) process on the x and z components, default 0) and
    `gust_correlation` (0.9 per wingbeat), `sim_rtol` (1e-6) and `n_samples` (101;
    J within 0.1% of the paper's 1001-sample reference), `render_mode`
    ("rgb_array" or "human"). `task`: a task object (`flapgym.envs.task.Task`) or task
    data (a shipped name or a task YAML file).

    ## Version History
    - v0: initial release (the reward's far position scale, weights and energy detrending
      were settled before it; docs/envs.md, Reward design).
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": RENDER_FPS}
    #: the task class built from task data
    task_class: type[Task] = FlightTask

    def __init__(self, task: Task | Any = None, *, render_mode: str | None = None,
                 options: EnvOptions | None = None, **kwargs: Any):
        super().__init__()
        self.engine = FlightEngine(task, 1, options=options, kind=self.task_class, **kwargs)
        # one frame per wingbeat in real time: the reference gait's wingbeat frequency
        self.metadata = dict(self.metadata, render_fps=max(1, int(round(float(self.engine.task.ref_gait.f)))))
        self.action_space = spaces.Box(-1.0, 1.0, (self.engine.action_dim,), np.float32)
        lo, hi = self.engine.obs_bounds()
        self.observation_space = spaces.Box(lo, hi, dtype=np.float32)
        if self.engine.options.body == "free":  # the renderer draws the prescribed thorax: no render modes
            self.metadata = dict(self.metadata, render_modes=[])
        if render_mode is not None and self.engine.options.body == "free":
            raise FlapgymValueError("render_mode must be None for a free-thorax env (the renderer draws the thorax's "
                                    "prescribed law, not the free attitude)")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise FlapgymValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.render_mode = render_mode
        self._renderer = None
        self._needs_reset = True

    @property
    def task(self) -> Task:
        """The task object (its data: ``task.spec``)."""
        return self.engine.task

    @property
    def action_names(self) -> tuple[str, ...]:
        """The gait parameter each action entry sets."""
        return self.engine.map.names

    def gait_to_action(self, gait: Any) -> np.ndarray:
        """The action (float64) that applies ``gait`` (a :class:`~flapgym.model.gait.Gait` or shipped name)."""
        from flapgym.model.gait import load_gait

        return self.engine.map.to_action(load_gait(gait))

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        check_reset_options(options, ())
        super().reset(seed=seed)
        obs = self.engine.reset_rows([0], [self.np_random])
        self._needs_reset = False
        if self.render_mode == "human":
            self.render()
        return obs[0], {"v0": self.engine.v[0].copy(), "wind": self.engine.wind([0])[0]}

    def step(self, action: Any):
        if self._needs_reset:
            raise RuntimeError("call reset() before step(): the episode has not started or has terminated")
        a, clipped = check_action(action, self.action_space.shape)
        out = self.engine.step(a[None, :], None, [self.np_random])
        # row 0 of freshly computed arrays: numpy scalars, python bools (flags) and (views of)
        # small vectors
        info = {k: v[0] for k, v in out["info"].items()}
        for k in self._flag_keys(out["info"]):
            info[k] = bool(info[k])
        info["action_clipped"] = bool(clipped[0])
        terminated = bool(out["terminated"][0])
        self._needs_reset = terminated
        if self.render_mode == "human":
            self.render()
        return out["obs"][0], float(out["reward"][0]), terminated, False, info

    def _flag_keys(self, info: dict[str, np.ndarray]) -> tuple[str, ...]:
        keys = getattr(self, "_flags", None)
        if keys is None or len(keys[0]) != len(info):
            keys = self._flags = (tuple(info), tuple(k for k, v in info.items() if v.dtype == np.bool_))
        return keys[1]

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' to gymnasium.make")
            return None
        from flapgym.envs.render import Renderer

        if self._renderer is None:
            self._renderer = Renderer(self.engine, human=self.render_mode == "human")
        return self._renderer.draw(0)

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


FlightEnv.__doc__ = _with_reward_table(FlightEnv.__doc__)


class GaitEnv(FlightEnv):
    """
    ## Description
    The optimizer's problem as a one-step bandit: the single action is the full gait
    of one wingbeat **including its initial velocity v0**; the episode is that
    wingbeat. A periodic gait (x(T) - x(0) = x_f, xdot(T) = xdot(0)) of low J earns
    the most. Same physics, reward terms and arguments as
    :class:`FlightEnv` (no continuity term: there is no previous wingbeat).

    ## Action Space
    `Box(-1, 1, (k + 3,), float32)`: the k gait parameters of `FlightEnv` (same table
    and map) followed by v0_x, v0_y, v0_z, each onto [-2, 2] m/s.

    ## Observation Space
    `Box(0, 1, (1,), float32)`, always 0 (the problem has no state).

    ## Rewards
    As `FlightEnv`, `@REWARD_SUM@`:

    @REWARD_TABLE@

    with the position error x(T) - x(0) - x_f and the velocity change xdot(T) - v0 of the
    wingbeat; reward_continuity is 0 (no previous wingbeat). In [0, 1] with the defaults.
    `info["is_success"]`: the gait is periodic to `success_velocity_tol` and
    `success_position_tol` (as `FlightEnv`).

    ## Episode End
    After the one step (terminated = True, never truncated; no `max_episode_steps`); a
    further step raises until `reset()`.

    ## Arguments
    As `FlightEnv` (reset noise and gusts have no effect on v0, which the action sets).

    ## Version History
    - v0: initial release.
    """

    task_class = GaitTask


GaitEnv.__doc__ = _with_reward_table(GaitEnv.__doc__)
