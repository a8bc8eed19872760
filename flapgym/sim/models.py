"""Right-hand sides the integrator knows, selected by an integer model code.

``MODEL_PRESCRIBED`` (0): 6 states (x, xdot), all attitudes prescribed (paper eq 18).
Further models (variational equations, passive abdomen) add a code here and a branch
in :func:`rhs`; the integrator itself does not change.
"""

from __future__ import annotations

from numba import njit

from flapgym.physics.dynamics import rhs_prescribed

__all__ = ["rhs", "MODEL_PRESCRIBED", "MODEL_STATE_SIZE"]

MODEL_PRESCRIBED = 0
MODEL_STATE_SIZE = {MODEL_PRESCRIBED: 6}


@njit(cache=True, nogil=True)
def rhs(model, t, y, kin, ins, dy):
    """dy/dt for ``model`` at (t, y); writes ``dy``."""
    if model == MODEL_PRESCRIBED:
        rhs_prescribed(t, y, kin, ins, dy)
    else:
        raise ValueError("unknown model code")
