"""The free thorax's state on the group, from Python: build, read, retract and difference.

The compiled state of ``Simulator.run(..., model="free")`` is 21 numbers (layout in
:mod:`flapgym.physics.free`): x (m, inertial NED), xdot (m/s, inertial), R (thorax to
inertial, row-major), W (rad/s, thorax frame), and the integrator's chart coordinate theta,
zero in every state handed in or out. Shooting, Floquet and LQR work in the 12 tangent
coordinates instead (position 3, attitude 3 in the Lie algebra, velocity 3, angular
velocity 3), through the pair :func:`retract` / :func:`difference`, with the attitude
perturbed on the right (in the thorax frame): ``R exp(hat(delta_R))``. With the passive abdomen
(``model="free-passive"``) the state has 23 numbers, theta_A and theta_A' appended, and the
tangent coordinates 14, dtheta_A and dtheta_A' appended: every function here takes either, by
its size (:func:`tangent_size`).

>>> import numpy as np
>>> y = free_state(R=np.eye(3), omega=(0, 1, 0))
>>> d = np.arange(12) * 1e-3
>>> bool(np.allclose(difference(y, retract(y, d)), d))
True
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.physics.free import FREE_R, FREE_SIZE, FREE_TH, FREE_V, FREE_W, FREE_X
from flapgym.physics.free_passive import FREE_PASSIVE_SIZE
from flapgym.physics.so3 import expm_so3, logm_so3

__all__ = ["TANGENT_SIZE", "tangent_size", "free_state", "initial_free_state", "state_parts", "retract", "difference",
           "check_attitude"]

#: tangent coordinates of the free thorax: dx (3), dR (3, thorax frame), dv (3), dW (3)
TANGENT_SIZE = 12
_ORTHO_TOL = 1e-9
#: state size -> tangent size: the free thorax, and with the passive abdomen (theta_A, theta_A')
_TANGENT = {FREE_SIZE: TANGENT_SIZE, FREE_PASSIVE_SIZE: TANGENT_SIZE + FREE_PASSIVE_SIZE - FREE_SIZE}


def tangent_size(y: Any) -> int:
    """The number of tangent coordinates of free states ``y`` (..., 21) or (..., 23): 12, or 14
    with the passive abdomen (dtheta_A, dtheta_A' after the thorax's 12)."""
    n = np.shape(y)[-1]
    if n not in _TANGENT:
        raise FlapgymValueError(f"a free state has {FREE_SIZE} numbers ({FREE_PASSIVE_SIZE} with the passive abdomen), got {n}")
    return _TANGENT[n]


def _vec3(name: str, a: Any, unit: str) -> np.ndarray:
    try:
        v = np.asarray(a, dtype=float)
    except (TypeError, ValueError):
        raise FlapgymValueError(f"{name} must be 3 finite numbers ({unit}), got {a!r}") from None
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise FlapgymValueError(f"{name} must be 3 finite numbers ({unit}), got {a!r}")
    return v


def check_attitude(name: str, R: Any) -> np.ndarray:
    """``R`` as a (3, 3) rotation matrix, or a FlapgymValueError naming ``name``: finite,
    ``|R^T R - I| <= 1e-9`` (largest entry) and det R = +1."""
    try:
        M = np.asarray(R, dtype=float)
    except (TypeError, ValueError):
        raise FlapgymValueError(f"{name} must be a 3x3 rotation matrix (rows), got {R!r}") from None
    if M.shape == (9,):
        M = M.reshape(3, 3)
    if M.shape != (3, 3) or not np.all(np.isfinite(M)):
        raise FlapgymValueError(f"{name} must be a 3x3 rotation matrix of finite numbers (rows), got shape {M.shape}")
    err = float(np.abs(M.T @ M - np.eye(3)).max())
    if err > _ORTHO_TOL or np.linalg.det(M) < 0:
        raise FlapgymValueError(f"{name} must be a rotation matrix (|R^T R - I| <= {_ORTHO_TOL:g}, det R = +1), "
                                f"got |R^T R - I| = {err:.3g}, det R = {np.linalg.det(M):.6g}")
    return M


def free_state(x: Sequence[float] = (0.0, 0.0, 0.0), R: Any = None, v: Sequence[float] = (0.0, 0.0, 0.0),
               omega: Sequence[float] = (0.0, 0.0, 0.0), abdomen: Sequence[float] | None = None) -> np.ndarray:
    """The 21-number free-thorax state from x (m), R (3x3, thorax to inertial; identity when
    None), v = xdot (m/s, inertial) and omega = W (rad/s, thorax frame); checked. ``abdomen``
    (theta_A rad, theta_A' rad/s) appends the passive abdomen's pitch: 23 numbers."""
    y = np.zeros(FREE_SIZE if abdomen is None else FREE_PASSIVE_SIZE)
    if abdomen is not None:
        a = np.asarray(abdomen, dtype=float)
        if a.shape != (2,) or not np.all(np.isfinite(a)):
            raise FlapgymValueError(f"the abdomen's initial (theta_A, theta_A') must be 2 finite numbers (rad, rad/s), got {abdomen!r}")
        y[FREE_SIZE:] = a
    y[FREE_X:FREE_X + 3] = _vec3("x0", x, "m")
    y[FREE_V:FREE_V + 3] = _vec3("v0", v, "m/s")
    y[FREE_R:FREE_R + 9] = (np.eye(3) if R is None else check_attitude("R0", R)).ravel()
    y[FREE_W:FREE_W + 3] = _vec3("omega0", omega, "rad/s")
    return y


def initial_free_state(kin: np.ndarray, x0: Sequence[float] = (0.0, 0.0, 0.0), v0: Sequence[float] = (0.0, 0.0, 0.0),
                       R0: Any = None, omega0: Sequence[float] | None = None, *, passive: bool = False,
                       abdomen0: Sequence[float] | None = None) -> np.ndarray:
    """The free thorax's initial state for kinematics ``kin``: by default the gait's thorax law
    at t = 0, ``R(0) = exp(theta_B(0) e2^)``, ``W(0) = theta_B'(0) e2`` (the only thing that law
    sets in free flight); ``R0`` (3x3) and ``omega0`` (rad/s, thorax frame) override it.
    ``passive``: the 23-number state of the passive abdomen, its (theta_A, theta_A') from the
    gait's abdomen law at t = 0 (eq 8) unless ``abdomen0`` gives them."""
    from flapgym.physics.kinematics import angles_of

    a = angles_of(kin, 0.0)
    thB, thB1 = float(a[9]), float(a[10])
    if R0 is None:
        c, s = math.cos(thB), math.sin(thB)
        R0 = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    if omega0 is None:
        omega0 = (0.0, thB1, 0.0)
    if passive and abdomen0 is None:
        abdomen0 = (float(a[12]), float(a[13]))
    return free_state(x0, R0, v0, omega0, abdomen0 if passive else None)


def state_parts(y: Any) -> dict[str, np.ndarray]:
    """``x`` (3,), ``R`` (3, 3), ``v`` (3,), ``omega`` (3,) of free states ``y`` (..., 21) (leading
    axes kept); of 23-number states also ``theta_A`` (rad) and ``theta_A_dot`` (rad/s)."""
    y = np.asarray(y, dtype=float)
    R = y[..., FREE_R:FREE_R + 9].reshape(y.shape[:-1] + (3, 3))
    th = y[..., FREE_TH:FREE_TH + 3]
    if np.any(th != 0.0):
        R = R @ expm_so3(th)
    d = {"x": y[..., FREE_X:FREE_X + 3], "R": R, "v": y[..., FREE_V:FREE_V + 3], "omega": y[..., FREE_W:FREE_W + 3]}
    if y.shape[-1] == FREE_PASSIVE_SIZE:
        d["theta_A"], d["theta_A_dot"] = y[..., FREE_SIZE], y[..., FREE_SIZE + 1]
    return d


def retract(y: Any, delta: Any) -> np.ndarray:
    """The state ``y`` (21,) moved by tangent coordinates ``delta`` (12,): x + dx,
    ``R exp(hat(dR))`` (dR in the thorax frame), v + dv, W + dW; with the passive abdomen
    ``y`` (23,) and ``delta`` (14,), theta_A + dtheta_A and theta_A' + dtheta_A' too. Leading
    axes broadcast (``y`` (..., 21) and ``delta`` (..., 12) -> (..., 21)), row by row the same
    numbers."""
    y = np.asarray(y, dtype=float)
    nt = tangent_size(y)
    p = state_parts(y)
    d = np.asarray(delta, dtype=float)
    if d.ndim < 1 or d.shape[-1] != nt:
        raise FlapgymValueError(f"delta must have shape ({nt},) (or (..., {nt})), got {d.shape}")
    out = np.zeros(np.broadcast_shapes(y.shape[:-1], d.shape[:-1]) + (y.shape[-1],))
    out[..., FREE_X:FREE_X + 3] = p["x"] + d[..., 0:3]
    out[..., FREE_R:FREE_R + 9] = (p["R"] @ expm_so3(d[..., 3:6])).reshape(out.shape[:-1] + (9,))
    out[..., FREE_V:FREE_V + 3] = p["v"] + d[..., 6:9]
    out[..., FREE_W:FREE_W + 3] = p["omega"] + d[..., 9:12]
    out[..., FREE_SIZE:] = y[..., FREE_SIZE:] + d[..., TANGENT_SIZE:]
    return out


def difference(y0: Any, y1: Any) -> np.ndarray:
    """Tangent coordinates (12,; 14 with the passive abdomen) from ``y0`` to ``y1``:
    ``retract(y0, difference(y0, y1)) == y1``; the attitude part is ``log(R0^T R1)`` (thorax frame
    of y0; rotations below pi). Leading axes broadcast, as :func:`retract`'s."""
    y0 = np.asarray(y0, dtype=float)
    y1 = np.asarray(y1, dtype=float)
    if tangent_size(y0) != tangent_size(y1):
        raise FlapgymValueError(f"difference of free states of different sizes: {y0.shape[-1]} and {y1.shape[-1]}")
    a = state_parts(y0)
    b = state_parts(y1)
    parts = (b["x"] - a["x"], logm_so3(np.swapaxes(a["R"], -1, -2) @ b["R"]), b["v"] - a["v"],
             b["omega"] - a["omega"], y1[..., FREE_SIZE:] - y0[..., FREE_SIZE:])
    lead = np.broadcast_shapes(*(q.shape[:-1] for q in parts))
    return np.concatenate([np.broadcast_to(q, lead + q.shape[-1:]) for q in parts], axis=-1)
