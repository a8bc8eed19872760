"""Behaviour goldens: numbers recorded from a known-good tree, compared after a change.

The redesign of the simulator entry and the tasks must not change a number. This script
records, from whatever flapgym is importable, the quantities that pin the behaviour down,
and compares two recordings to a relative tolerance:

- ``envs``: a seeded rollout of every registered id (observations, rewards, flags, J and
  every ``reward_*`` term), single env and batched vector env, plain and with gusts/wind;
- ``simulate``: J, residuals, energy/power, torques and the spring-damper fit of every
  shipped gait, with and without the abdomen and with the paper's known-issue options;
- ``floquet``: multipliers of the four insects' gaits, the monarch orbit search, the
  passive-abdomen orbit;
- ``optimizer`` (slow): the optimizer's gait for the seven paper cases with small settings;
- ``report`` (slow): ``flapgym reproduce --quick``'s report.json.

    python benchmarks/goldens.py record --out tests/goldens            # fast categories
    python benchmarks/goldens.py record --out DIR --slow               # all of them
    python benchmarks/goldens.py compare tests/goldens DIR             # exit 1 on a change

``tests/test_goldens.py`` recomputes the fast categories and compares them with the
recording kept in ``tests/goldens/`` (made before the redesign).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

RTOL = 1e-9
ATOL = 1e-14
#: The goldens were recorded on a CPU with AVX-512 (they match an AMD Zen 4, znver4, at RTOL).
#: On a CPU without it (an AMD Zen 3, znver3, AVX2 only) LLVM compiles the blade-element sums
#: with narrower vectors, so they round differently, and the adaptive step control carries
#: that into every figure: measured 2026-12-21, the same tree (a07f310) differed from the
#: goldens by up to 3.8e-8 relative (the climb's first left-wing torque sample; J 1.6e-9, the
#: batch end states 7.5e-9, the Floquet figures 2.5e-9). That is within the integrator's own
#: tolerance (rtol 2e-7), so such a host compares at this tolerance; a refactoring that moves
#: a figure by more than the integrator's error still fails there, and at RTOL on AVX-512.
CROSS_ISA_RTOL = 1e-7


def host_rtol() -> float:
    """The tolerance for comparing this host's figures with the goldens: :data:`RTOL` on a CPU
    with AVX-512 (the goldens' own instruction set), :data:`CROSS_ISA_RTOL` on one without."""
    try:
        import llvmlite.binding as ll

        features = ll.get_host_cpu_features()
        has512 = bool(features.get("avx512f", False))
    except Exception:  # no feature query: the loose tolerance, never a false failure
        has512 = False
    return RTOL if has512 else CROSS_ISA_RTOL
#: Central-difference Floquet figures ("... fd" entries and the passive orbit, whose Newton
#: Jacobian and monodromy are central differences too): the monodromy is
#: (y_T(v + h) - y_T(v - h)) / 2h with h = 1e-5 m/s from flights at rel 1e-11 to 1e-12, so a
#: last-bit change in the compiled code moves its entries by up to rtol / h ~ 1e-6, and the
#: eigenvalues of that non-normal matrix by more. Last bits change with the CPU: LLVM picks
#: the blade-element loop's vector width (and so its reduction order) for the host, and
#: between the CPU these goldens were recorded on and an AMD Zen 4 (znver4), the same
#: pre-redesign tree gave passive-orbit exponents 7.5e-6 apart, the redesigned tree 1.2e-5,
#: the climb's fd exponents 1.5e-6 (2026-12-20). They are compared at this tolerance,
#: relative or absolute (the translation exponents are 0 up to that noise), and the Newton
#: path (iterations, residual history: where the residual crosses its tolerance) not at
#: all; every other number at RTOL.
FD_RTOL = 1e-4
#: entries computed by central differences besides the " fd" ones
FD_KEYS = {"passive orbit hover"}
#: in an FD entry, the Newton path is not compared (a last-bit change can end it an iteration
#: sooner or later at the same orbit)
FD_IGNORED = {"iterations", "residual_history"}
#: keys that are not behaviour (wall times, version strings) and are not compared
# "closed_loop": the report section added after the goldens were recorded (issue 16's comparison);
# with no --closed-loop file it only says how to include one
IGNORED = {"wall_s", "flapgym_version", "closed_loop"}
FAST = ("envs", "simulate", "floquet")
SLOW = ("optimizer", "report")


def _clean(o: Any) -> Any:
    if isinstance(o, dict):
        return {str(k): _clean(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_clean(v) for v in o]
    if isinstance(o, np.ndarray):
        return _clean(o.tolist())
    if isinstance(o, (np.bool_, bool)):
        return bool(o)
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.floating, float)):
        return float(o)
    if isinstance(o, complex) or isinstance(o, np.complexfloating):
        return [float(o.real), float(o.imag)]
    return o


def _info_numbers(info: dict) -> dict:
    keep = {}
    for k, v in info.items():
        if k.startswith("_") or k in ("episode", "final_info", "final_obs", "final_observation"):
            continue
        if isinstance(v, (int, float, bool, np.number, np.bool_)) or (
                isinstance(v, np.ndarray) and v.dtype.kind in "fiub"):
            keep[k] = v
    return keep


def _actions(env, rng, n):
    """Half the steps near the task's reference gait (long episodes), half random."""
    u = env.unwrapped
    space = env.action_space
    a_ref = u.gait_to_action(u.engine.ref_gait) if hasattr(u, "gait_to_action") else None
    out = []
    for t in range(n):
        if a_ref is not None and t % 2 == 0:
            a = np.clip(a_ref + 0.02 * rng.standard_normal(a_ref.shape), -1, 1)
        else:
            a = rng.uniform(-1, 1, space.shape)
        out.append(a.astype(space.dtype))
    return out


def record_envs() -> dict:
    import gymnasium as gym

    import flapgym  # noqa: F401  (registers the ids)
    from flapgym.envs import ENV_IDS

    out: dict[str, Any] = {}
    cases = [(i, {}) for i in ENV_IDS]
    cases += [("flapgym/MonarchHover-v0", {"gust_std": 0.2}),
              ("flapgym/MonarchClimb-v0", {"gust_std": 0.1, "wind": (0.3, 0.0, -0.1)}),
              ("flapgym/BumblebeeHover-v0", {"abdomen": False})]
    for env_id, kw in cases:
        env = gym.make(env_id, **kw)
        rng = np.random.default_rng(7)
        obs, info = env.reset(seed=123)
        rec = {"obs": [obs], "reset_info": [_info_numbers(info)], "reward": [], "terminated": [],
               "truncated": [], "info": []}
        for a in _actions(env, rng, 30):
            obs, r, term, trunc, info = env.step(a)
            rec["obs"].append(obs)
            rec["reward"].append(r)
            rec["terminated"].append(term)
            rec["truncated"].append(trunc)
            rec["info"].append(_info_numbers(info))
            if term or trunc:
                obs, info = env.reset()
                rec["obs"].append(obs)
                rec["reset_info"].append(_info_numbers(info))
        out[f"single {env_id} {sorted(kw.items())}"] = rec
        env.close()
    for env_id, kw in [("flapgym/MonarchHover-v0", {}), ("flapgym/MonarchClimb-v0", {"gust_std": 0.1}),
                       ("flapgym/MonarchHoverGait-v0", {}), ("flapgym/FruitflyHover-v0", {})]:
        venv = gym.make_vec(env_id, num_envs=4, **kw)
        single = gym.make(env_id, **kw)
        rng = np.random.default_rng(3)
        obs, info = venv.reset(seed=11)
        rec = {"obs": [obs], "reward": [], "terminated": [], "truncated": [], "info": []}
        for t in range(20):
            a = np.stack([_actions(single, rng, 2)[t % 2] for _ in range(4)])
            obs, r, term, trunc, info = venv.step(a)
            rec["obs"].append(obs)
            rec["reward"].append(r)
            rec["terminated"].append(term)
            rec["truncated"].append(trunc)
            rec["info"].append(_info_numbers(info))
        out[f"vector {env_id} {sorted(kw.items())}"] = rec
        venv.close()
    return out


def _summary(r) -> dict:
    d = {"J": r.J, "dx": r.dx, "dv": r.dv, "x_end": r.x[-1], "v_end": r.v[-1]}
    for name in ("tau_R", "tau_L", "tau_A", "E", "P", "F_R", "M_R"):
        a = np.asarray(getattr(r, name))
        d[name] = {"mean": a.mean(axis=0), "absmax": np.abs(a).max(axis=0), "first": a[0], "mid": a[len(a) // 2]}
    for name in ("nfev", "status"):
        if hasattr(r, name):
            d[name] = getattr(r, name)
    return d


def record_simulate() -> dict:
    import flapgym
    from flapgym.model.gait import gait_names

    out: dict[str, Any] = {}
    for g in gait_names():
        out[g] = _summary(flapgym.simulate(None, g, abdomen="fixed" not in g))
        out[g + " abdomen=False"] = _summary(flapgym.simulate(None, g, abdomen=False))
    for case in ("hover", "climb"):
        r3 = flapgym.simulate(None, f"monarch-{case}", periods=3)
        sd = r3.spring_damper()
        out[f"monarch-{case} periods=3"] = dict(_summary(r3), k=sd.k, c=sd.c, tau_0=sd.tau_0)
    for kw in ({"wing_centroid": "physical"}, {"body_rate_frame": "consistent"}):
        out[f"monarch-hover {kw}"] = _summary(flapgym.simulate(None, "monarch-hover",
                                                               options=flapgym.ModelOptions(**kw)))
    for n in (101, 201):
        out[f"monarch-climb n_samples={n}"] = _summary(flapgym.simulate(None, "monarch-climb", n_samples=n))
    gs = [flapgym.load_gait("monarch-hover"), flapgym.load_gait("monarch-climb")]
    batch = flapgym.simulate_batch("monarch", np.stack([g.kin() for g in gs]), np.stack([g.v0 for g in gs]))
    out["batch"] = {k: getattr(batch, k) for k in ("x_T", "v_T", "J", "energy_integral", "torque_integral",
                                                   "mean_power", "mean_energy", "status", "nfev")}
    nb = flapgym.simulate_batch("monarch", np.stack([g.kin() for g in gs]), np.stack([g.v0 for g in gs]),
                                objective=False, periods=2)
    out["batch trajectories"] = {"x_T": nb.x_T, "v_T": nb.v_T, "nfev": nb.nfev}
    from flapgym.sim.analysis import undulation_benefit
    for case in ("hover", "climb"):
        b = undulation_benefit(case)
        out[f"benefit {case}"] = {"power": b.power_reduction_pct, "energy": b.energy_reduction_pct}
    return out


def _floquet(res) -> dict:
    d = {"multipliers": np.asarray(res.multipliers), "v0": res.v0, "status": res.status}
    for k in ("velocity_multipliers", "exponents", "slowest_exponent", "stable", "monodromy",
              "orbit_residual", "wingbeat_residual"):
        if hasattr(res, k):
            d[k] = getattr(res, k)
    return d


def record_floquet() -> dict:
    import flapgym

    out: dict[str, Any] = {}
    for insect, gait in (("monarch", "monarch-hover"), ("hawkmoth", "hawkmoth-hover"),
                         ("bumblebee", "bumblebee-hover"), ("fruitfly", "fruitfly-hover")):
        out[gait] = _floquet(flapgym.floquet(insect, gait))
    out["monarch-hover find_orbit"] = _floquet(flapgym.floquet("monarch", "monarch-hover", find_orbit=True))
    out["monarch-climb fd"] = _floquet(flapgym.floquet("monarch", "monarch-climb", method="fd"))
    orb = flapgym.find_orbit("monarch", "monarch-climb")
    out["orbit monarch-climb"] = {"v0": orb.v0, "iterations": getattr(orb, "iterations", None)}
    from flapgym import passive as P
    law = P.SpringDamperLaw(*P.FITTED["hover"])
    pf = P.simulate_passive("monarch", "monarch-hover", law, periods=4)
    out["passive hover"] = {"J": pf.J, "mean_power": pf.mean_power, "mean_energy": pf.mean_energy,
                            "boundaries": pf.boundaries(), "nfev": pf.nfev, "status": pf.status}
    orb = P.passive_orbit("monarch", "monarch-hover", law)
    out["passive orbit hover"] = {k: v for k, v in orb.items() if isinstance(v, (float, int, np.ndarray, list, np.floating))}
    return out


def record_optimizer() -> dict:
    from flapgym.baselines import optimize
    from flapgym.baselines.optimizer import OptimizerSettings

    cases = [("monarch", "hover", True), ("monarch", "hover", False), ("monarch", "climb", True),
             ("monarch", "climb", False), ("hawkmoth", "hover", True), ("bumblebee", "hover", True),
             ("fruitfly", "hover", True)]
    out = {}
    for insect, task, ab in cases:
        with tempfile.TemporaryDirectory() as d:
            s = OptimizerSettings(starts=2, n_design=8, n_samples=101, maxiter=25, seed=0, workers=1)
            res = optimize(insect, task, ab, settings=s, out=d, progress=False)
            g = res.gait
            out[f"{insect}-{task}-{ab}"] = {"J": res.J, "params": g.params(), "v0": g.v0}
    return out


def record_report() -> dict:
    from flapgym.report.reproduce import reproduce

    with tempfile.TemporaryDirectory() as d:
        reproduce(d, quick=True, progress=False)
        return json.loads((Path(d) / "report.json").read_text())


RECORDERS = {"envs": record_envs, "simulate": record_simulate, "floquet": record_floquet,
             "optimizer": record_optimizer, "report": record_report}


def record(category: str) -> Any:
    return _clean(RECORDERS[category]())


def diff(a: Any, b: Any, path: str = "", rtol: float = RTOL, atol: float = ATOL, out: list | None = None,
         in_fd: bool = False) -> list:
    """Every place where ``b`` differs from ``a`` beyond rtol (relative) / atol (``in_fd``:
    inside a central-difference entry, see :data:`FD_RTOL`)."""
    out = [] if out is None else out
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in IGNORED or (in_fd and k in FD_IGNORED):
                continue
            if k not in a or k not in b:
                out.append(f"{path}/{k}: only in {'new' if k not in a else 'old'}")
            else:
                fd = in_fd or k.endswith(" fd") or k in FD_KEYS
                diff(a[k], b[k], f"{path}/{k}", max(rtol, FD_RTOL) if fd else rtol,
                     max(atol, FD_RTOL) if fd else atol, out, fd)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: length {len(a)} -> {len(b)}")
        else:
            for i, (x, y) in enumerate(zip(a, b)):
                diff(x, y, f"{path}[{i}]", rtol, atol, out, in_fd)
    elif isinstance(a, bool) or isinstance(b, bool) or not isinstance(a, (int, float)) or not isinstance(b, (int, float)):
        if a != b and not (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)):
            out.append(f"{path}: {a!r} -> {b!r}")
    else:
        x, y = float(a), float(b)
        if not (math.isnan(x) and math.isnan(y)) and abs(x - y) > rtol * max(abs(x), abs(y)) + atol:
            out.append(f"{path}: {x!r} -> {y!r} (rel {abs(x - y) / max(abs(x), abs(y), 1e-300):.2e})")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record")
    r.add_argument("--out", required=True)
    r.add_argument("--slow", action="store_true", help="also the optimizer and report categories")
    r.add_argument("--only", nargs="*", choices=list(RECORDERS))
    c = sub.add_parser("compare")
    c.add_argument("old")
    c.add_argument("new")
    c.add_argument("--rtol", type=float, default=RTOL)
    args = ap.parse_args(argv)
    if args.cmd == "record":
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        cats = args.only or (FAST + SLOW if args.slow else FAST)
        for cat in cats:
            data = record(cat)
            (out / f"{cat}.json").write_text(json.dumps(data, indent=0, sort_keys=True))
            print(f"recorded {cat} -> {out / (cat + '.json')}")
        return 0
    bad = 0
    for f in sorted(Path(args.old).glob("*.json")):
        g = Path(args.new) / f.name
        if not g.exists():
            print(f"{f.stem}: missing in {args.new}")
            continue
        d = diff(json.loads(f.read_text()), json.loads(g.read_text()), rtol=args.rtol)
        print(f"{f.stem}: {'unchanged' if not d else f'{len(d)} differences'}")
        for line in d[:20]:
            print("   ", line)
        bad += bool(d)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
