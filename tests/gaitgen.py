"""Gait generators shared by the tests (a plain module: conftest names collide across folders)."""

import numpy as np


def random_gaits(n, seed=0, f_n=10.2247, edges=True):
    """In-bounds gaits, every third one pushed to within 0.1% of its bounds."""
    from flapgym.model.gait import PHI_MAX, PSI_MAX, Gait, bounds

    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        d = {}
        for k, (lo, hi) in bounds(f_n).items():
            u = rng.uniform()
            if edges and i % 3 == 0:
                u = rng.choice([0.001, 0.999])
            d[k] = lo + (hi - lo) * u
        d["phi_K"] = min(max(d["phi_K"], 0.01), 0.99)
        d["theta_C"] = max(d["theta_C"], 0.05)
        d["phi_m"] = min(d["phi_m"], PHI_MAX - abs(d["phi_0"]))
        d["psi_m"] = min(d["psi_m"], PSI_MAX - abs(d["psi_0"]))
        d["psi_N"] = 2
        out.append(Gait(**d, v0=tuple(rng.uniform(-1, 1, 3) * [1, 0, 1])))
    return out
