"""The algorithms agents/train.py offers, by name: SB3's PPO, SAC, TD3 and, when
sb3-contrib is installed, its TQC and CrossQ."""

from __future__ import annotations

__all__ = ["ALGOS", "algo_class"]

ALGOS = ("ppo", "sac", "td3", "tqc", "crossq")


def algo_class(name: str):
    """The algorithm class called ``name`` (one of :data:`ALGOS`)."""
    if name in ("ppo", "sac", "td3"):
        import stable_baselines3 as sb3

        return {"ppo": sb3.PPO, "sac": sb3.SAC, "td3": sb3.TD3}[name]
    if name in ("tqc", "crossq"):
        try:
            import sb3_contrib
        except ImportError:
            raise ImportError(f"algorithm {name!r} needs sb3-contrib (pip install sb3-contrib)") from None
        return {"tqc": sb3_contrib.TQC, "crossq": sb3_contrib.CrossQ}[name]
    raise ValueError(f"algorithm must be one of {', '.join(ALGOS)}, got {name!r}")
