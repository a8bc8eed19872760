"""Print the measured figures quoted in docs/stability.md (issue 4, must show 1-4).

    python benchmarks/floquet_figures.py

Takes about a minute. Sections: (1) variational vs finite-difference multipliers, also at the
simulator's default tolerance and without saltation; (2) the Table 1 exponents beside
eqs 27-30, on the published gaits and their exact orbits, and the plain variational
equation's; (3) the undulation comparison; (4) Newton iterations from v0 +- 0.1 m/s;
(5) Fig 14; (6) the live monarch after 4T.
"""

from __future__ import annotations

import warnings

import numpy as np

import flapgym
from flapgym.experiment.kinematics import ExperimentalKinematics
from flapgym.sim import Simulator
from flapgym.stability import PAPER_EXPONENTS, analyse_monodromy, compare_insects, find_orbit, floquet
from flapgym.stability.monodromy import variational_monodromy

SHIPPED = [("monarch", "monarch-hover"), ("monarch", "monarch-hover-fixed-abdomen"), ("monarch", "monarch-climb"),
           ("monarch", "monarch-climb-fixed-abdomen"), ("hawkmoth", "hawkmoth-hover"),
           ("bumblebee", "bumblebee-hover"), ("fruitfly", "fruitfly-hover")]
TABLE1 = [g for _, g in SHIPPED[:4]]


def sv(z):
    return np.sort_complex(np.asarray(z))


def plain(insect, gait, rtol=1e-11):
    g = flapgym.load_gait(gait)
    sim = Simulator(insect, rtol=rtol)
    M = variational_monodromy(sim, g.kin(), np.r_[0.0, 0.0, 0.0, g.v0], saltation=False).M
    return analyse_monodromy(M, 1.0 / g.f)


def main() -> None:
    warnings.simplefilter("ignore", RuntimeWarning)
    print("(1) max |velocity multiplier difference| from fd (rel 1e-12, step 1e-5)")
    print("| gait | fd multipliers | variational rel 1e-11 | rel 2e-7 | plain, rel 1e-11 |")
    for insect, gait in SHIPPED:
        f = floquet(insect, gait, method="fd", n_samples=0)
        d = [np.max(np.abs(sv(floquet(insect, gait, n_samples=0, **kw).velocity_multipliers) - sv(f.velocity_multipliers)))
             for kw in ({}, {"rtol": 2e-7})]
        dp = np.max(np.abs(sv(plain(insect, gait)[0][3:]) - sv(f.velocity_multipliers)))
        print(f"| {gait} | {' / '.join(f'{abs(x):.6f}' for x in f.velocity_multipliers)} | {d[0]:.1e} | {d[1]:.1e} | {dp:.1e} |")
    print("\n(2) velocity exponents (1/s): paper | published gait | exact orbit | plain variational")
    for gait in TABLE1:
        a = floquet("monarch", gait, n_samples=0)
        b = floquet("monarch", gait, find_orbit=True, n_samples=0)
        p = plain("monarch", gait)[1][3:].real
        for i, pe in enumerate(PAPER_EXPONENTS[gait]):
            ma, mb = a.exponents[3 + i].real, b.exponents[3 + i].real
            print(f"  {gait:28s} mode {4 + i}: {pe:9.4f} | {ma:9.4f} ({(ma - pe) / abs(pe):+.1%}) | "
                  f"{mb:9.4f} ({(mb - pe) / abs(pe):+.1%}) | {p[i]:9.4f} ({(p[i] - pe) / abs(pe):+.1%})")
        print(f"  {gait:28s} |v(T)-v(0)| published {a.wingbeat_residual:.1e} m/s; orbit v0 {np.round(b.v0, 6).tolist()}, "
              f"x(T)-x(0) {np.round(b.orbit.x_drift, 5).tolist()}")
    print("\n(3) slowest exponent, undulating vs abdomen fixed")
    for flight in ("hover", "climb"):
        for fo in (False, True):
            u = floquet("monarch", f"monarch-{flight}", find_orbit=fo, n_samples=0).slowest_exponent
            x = floquet("monarch", f"monarch-{flight}-fixed-abdomen", find_orbit=fo, n_samples=0).slowest_exponent
            s = floquet("monarch", f"monarch-{flight}", find_orbit=fo, abdomen=False, n_samples=0)
            print(f"  {flight} {'orbit' if fo else 'published'}: undulating {u:.4f}, Table 1 fixed-abdomen gait {x:.4f}, "
                  f"same gait with theta_Am = 0 {s.slowest_exponent:.4f} (|v(T)-v(0)| {s.wingbeat_residual:.1e})")
    print("\n(4) Newton iterations from v0 + 0.1 m/s along +x, -x, +y, +z, -z")
    for gait in TABLE1:
        g = flapgym.load_gait(gait)
        os_ = [find_orbit("monarch", gait, v0=np.array(g.v0) + d) for d in
               ([0.1, 0, 0], [-0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1], [0, 0, -0.1])]
        print(f"  {gait:28s} iterations {[o.iterations for o in os_]}, max residual {max(o.residual for o in os_):.1e} m/s")
    print("\n(5) Fig 14")
    for fo in (False, True):
        for r in compare_insects(find_orbit=fo)["insects"]:
            print(f"  {'orbit' if fo else 'published'} {r['insect']:10s} f {r['f']:8.3f} |rho| "
                  f"{np.round(r['multiplier_moduli'], 4).tolist()} mu {np.round(r['exponents'], 3).tolist()} "
                  f"slowest {r['slowest_exponent']:.4f}")
    print("\n(6) live monarch, wingbeat after 4T")
    k = ExperimentalKinematics.published()
    r = floquet("monarch", k, start_periods=4, n_samples=0)
    f = floquet("monarch", k, start_periods=4, method="fd", n_samples=0)
    o = floquet("monarch", k, start_periods=4, find_orbit=True, n_samples=0)
    print(f"  |rho| {np.round(np.abs(r.velocity_multipliers), 4).tolist()} mu {np.round(r.exponents[3:].real, 3).tolist()} "
          f"|v(5T)-v(4T)| {r.wingbeat_residual:.1e}; vs fd {np.max(np.abs(sv(r.velocity_multipliers) - sv(f.velocity_multipliers))):.1e}; "
          f"orbit |rho| {np.round(np.abs(o.velocity_multipliers), 4).tolist()} ({o.orbit.iterations} iterations)")


if __name__ == "__main__":
    main()
