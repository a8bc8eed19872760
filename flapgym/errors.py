"""flapgym's exception types."""

__all__ = ["FlapgymValueError", "SimulationError"]


class FlapgymValueError(ValueError):
    """Bad input: the message names the field and the allowed range."""


class SimulationError(RuntimeError):
    """A simulation could not finish (non-finite state, step size underflow)."""
