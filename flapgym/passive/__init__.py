"""Is the abdomen passive? The paper's gaits flown with the abdomen pitch free under its
fitted spring-damper (:mod:`flapgym.passive.study`)."""

from flapgym.passive.study import (
    DIVERGED, FITTED, PassiveFlight, SpringDamperLaw, fly_until_diverged, passive_orbit, passive_report,
    passive_study, prescribed_abdomen_start, simulate_passive,
)

__all__ = ["SpringDamperLaw", "PassiveFlight", "simulate_passive", "passive_orbit", "passive_study", "FITTED",
           "passive_report", "fly_until_diverged", "prescribed_abdomen_start", "DIVERGED"]
