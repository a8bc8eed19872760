"""Small fixed-size linear algebra on tuples, compiled with numba.

Vectors are 3-tuples, matrices 9-tuples in row-major order. Tuples live in
registers inside compiled code, so these helpers allocate nothing; that is what
makes the blade-element right-hand side cheap. ``hat(a) b = a x b``.
The NumPy-facing SO(3) helpers (:func:`hat_np`, :func:`expm_so3`) accept leading
batch axes and are used outside the hot loop (tests, experiment pipeline).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = [
    "rot_x", "rot_y", "rot_z", "mm", "mv", "mtv", "mtm", "cross", "dot", "add", "sub",
    "scale", "mirror_y", "hat_np", "vee_np", "expm_so3", "logm_so3",
]

_JIT = dict(cache=True, nogil=True, fastmath=False, inline="always", error_model="numpy")


@njit(**_JIT)
def rot_x(a):
    """exp(a ê1)."""
    c, s = np.cos(a), np.sin(a)
    return (1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)


@njit(**_JIT)
def rot_y(a):
    """exp(a ê2)."""
    c, s = np.cos(a), np.sin(a)
    return (c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)


@njit(**_JIT)
def rot_z(a):
    """exp(a ê3)."""
    c, s = np.cos(a), np.sin(a)
    return (c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)


@njit(**_JIT)
def mm(A, B):
    """A B."""
    return (
        A[0] * B[0] + A[1] * B[3] + A[2] * B[6],
        A[0] * B[1] + A[1] * B[4] + A[2] * B[7],
        A[0] * B[2] + A[1] * B[5] + A[2] * B[8],
        A[3] * B[0] + A[4] * B[3] + A[5] * B[6],
        A[3] * B[1] + A[4] * B[4] + A[5] * B[7],
        A[3] * B[2] + A[4] * B[5] + A[5] * B[8],
        A[6] * B[0] + A[7] * B[3] + A[8] * B[6],
        A[6] * B[1] + A[7] * B[4] + A[8] * B[7],
        A[6] * B[2] + A[7] * B[5] + A[8] * B[8],
    )


@njit(**_JIT)
def mtm(A, B):
    """A^T B."""
    return (
        A[0] * B[0] + A[3] * B[3] + A[6] * B[6],
        A[0] * B[1] + A[3] * B[4] + A[6] * B[7],
        A[0] * B[2] + A[3] * B[5] + A[6] * B[8],
        A[1] * B[0] + A[4] * B[3] + A[7] * B[6],
        A[1] * B[1] + A[4] * B[4] + A[7] * B[7],
        A[1] * B[2] + A[4] * B[5] + A[7] * B[8],
        A[2] * B[0] + A[5] * B[3] + A[8] * B[6],
        A[2] * B[1] + A[5] * B[4] + A[8] * B[7],
        A[2] * B[2] + A[5] * B[5] + A[8] * B[8],
    )


@njit(**_JIT)
def mv(A, x):
    """A x."""
    return (
        A[0] * x[0] + A[1] * x[1] + A[2] * x[2],
        A[3] * x[0] + A[4] * x[1] + A[5] * x[2],
        A[6] * x[0] + A[7] * x[1] + A[8] * x[2],
    )


@njit(**_JIT)
def mtv(A, x):
    """A^T x."""
    return (
        A[0] * x[0] + A[3] * x[1] + A[6] * x[2],
        A[1] * x[0] + A[4] * x[1] + A[7] * x[2],
        A[2] * x[0] + A[5] * x[1] + A[8] * x[2],
    )


@njit(**_JIT)
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit(**_JIT)
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(**_JIT)
def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit(**_JIT)
def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit(**_JIT)
def scale(s, a):
    return (s * a[0], s * a[1], s * a[2])


@njit(**_JIT)
def mirror_y(A):
    """M A M with M = diag(1, -1, 1): the left-wing image of a right-wing attitude."""
    return (A[0], -A[1], A[2], -A[3], A[4], -A[5], A[6], -A[7], A[8])


# -- NumPy-facing helpers (batch axes allowed) ----------------------------------------
def hat_np(a: np.ndarray) -> np.ndarray:
    """(..., 3) -> (..., 3, 3) skew matrices with hat(a) b = a x b."""
    a = np.asarray(a, dtype=float)
    z = np.zeros(a.shape[:-1])
    return np.stack(
        [
            np.stack([z, -a[..., 2], a[..., 1]], -1),
            np.stack([a[..., 2], z, -a[..., 0]], -1),
            np.stack([-a[..., 1], a[..., 0], z], -1),
        ],
        -2,
    )


def vee_np(A: np.ndarray) -> np.ndarray:
    """(..., 3, 3) skew -> (..., 3)."""
    A = np.asarray(A, dtype=float)
    return np.stack([A[..., 2, 1], A[..., 0, 2], A[..., 1, 0]], -1)


def expm_so3(a: np.ndarray) -> np.ndarray:
    """Rodrigues' formula exp(hat(a)), (..., 3) -> (..., 3, 3); series near zero angle."""
    a = np.asarray(a, dtype=float)
    th2 = np.sum(a * a, -1)[..., None, None]
    th = np.sqrt(th2)
    small = th2 < 1e-12
    safe = np.where(small, 1.0, th)
    A = np.where(small, 1 - th2 / 6 + th2**2 / 120, np.sin(safe) / safe)
    B = np.where(small, 0.5 - th2 / 24 + th2**2 / 720, (1 - np.cos(safe)) / np.where(small, 1.0, th2))
    K = hat_np(a)
    return np.eye(3) + A * K + B * (K @ K)


def logm_so3(R: np.ndarray) -> np.ndarray:
    """Inverse of :func:`expm_so3` for rotation angles below pi, (..., 3, 3) -> (..., 3)."""
    R = np.asarray(R, dtype=float)
    c = np.clip((np.trace(R, axis1=-2, axis2=-1) - 1) / 2, -1.0, 1.0)
    th = np.arccos(c)[..., None]
    v = vee_np(R - np.swapaxes(R, -1, -2)) / 2
    s = np.sin(th)
    small = th < 1e-6
    return np.where(small, v * (1 + th**2 / 6), v * th / np.where(small, 1.0, s))
