"""Evaluate a trained agent: per-wingbeat figures, the learned steady gait, its Floquet
multipliers (open loop) and the closed-loop multipliers with the policy in the loop.

    python agents/evaluate.py --run runs/sac-hover --wingbeats 60 --out runs/sac-hover/eval

Writes ``evaluation.json`` (and ``learned_gait.yaml``, a gait file usable by
``flapgym simulate``) into ``--out`` (default: RUN/eval).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from flapgym.rl.evaluation import make_eval_env, rollout, steady_figures  # noqa: F401  (re-exported)


def load_run(run: Path, which: str = "best"):
    """(model, resolved config) of a training run folder; ``which`` is "best" (the final
    model if the run has no best model) or "final"."""
    from flapgym.rl.algos import algo_class

    cfg = yaml.safe_load((run / "config.yml").read_text())
    cls = algo_class(cfg["algo"])
    path = run / ("best_model.zip" if which == "best" and (run / "best_model.zip").exists() else "final_model.zip")
    return cls.load(path, device="cpu"), cfg


def make_env(cfg: dict[str, Any], wingbeats: int, noise: float = 0.0):
    """The run's env with ``wingbeats`` steps and reset noise ``noise`` (default none)."""
    return make_eval_env(cfg["env_id"], cfg.get("env_kwargs"), wingbeats, noise)


def learned_gait(rows: list[dict[str, Any]], insect: str, name: str = "learned", x_f=None):
    """The gait of the last wingbeat with the task's x_f and, as v0, the initial velocity of
    the gait's own periodic orbit (flapgym.find_orbit, Newton shooting started from the
    velocity the wingbeat started from), so that ``flapgym simulate --gait`` on it is
    periodic. Returns (gait, orbit figures); if the shooting does not converge the gait keeps
    the closed-loop start velocity and the orbit figures say so."""
    from flapgym import find_orbit
    from flapgym.model.gait import Gait

    r = rows[-1]
    xf = None if x_f is None or not np.any(np.asarray(x_f)) else tuple(float(v) for v in x_f)
    params = np.asarray(r["gait_params"])[:19]
    notes = "steady gait of a trained policy (agents/evaluate.py)"
    g = Gait.from_params(params, v0=r["v_start"], name=name, x_f=xf, notes=notes)
    orbit = find_orbit(insect, g)
    info = {"converged": bool(orbit.converged), "residual": float(orbit.residual), "message": orbit.message,
            "v_closed_loop": list(r["v_start"]), "v0": orbit.v0.tolist(),
            "v0_shift": float(np.linalg.norm(orbit.v0 - np.asarray(r["v_start"])))}
    if orbit.converged:
        g = Gait.from_params(params, v0=orbit.v0.tolist(), name=name, x_f=xf,
                             notes=notes + "; v0 on its periodic orbit")
    return g, info


def closed_loop_jacobian(model, env, rows: list[dict[str, Any]], eps_v: float = 1e-4, eps_e: float = 1e-5,
                         eps_a: float = 1e-4) -> dict[str, Any]:
    """Jacobian of the wingbeat-to-wingbeat map z_k -> z_{k+1} with the policy in the loop,
    z = (velocity, position error, previous action), by central differences about the
    last wingbeat's state; its eigenvalues are the learned controller's multipliers."""
    eng = env.unwrapped.engine
    r = rows[-1]
    k_last = len(rows) - 1
    v0 = np.asarray(r["v_start"])
    e0 = np.asarray(r["e_start"])
    a_prev = np.asarray(rows[-2]["action"] if len(rows) > 1 else eng.ref_action, float)
    nA = a_prev.size

    def F(z):
        eng.k[0] = k_last
        eng.v[0] = z[:3]
        eng.x[0] = z[3:6] + k_last * eng.x_f
        eng.prev_action[0] = z[6:]
        obs = eng.observe(np.array([0]))[0][0]
        a, _ = model.predict(obs, deterministic=True)
        a = np.clip(np.asarray(a, float), -1, 1)
        out = eng.step(a[None, :], np.array([0]))
        e = eng.x[0] - eng.k[0] * eng.x_f
        return np.concatenate([eng.v[0], e, a]), out

    z0 = np.concatenate([v0, e0, a_prev])
    steps = np.concatenate([np.full(3, eps_v), np.full(3, eps_e), np.full(nA, eps_a)])
    n = z0.size
    Jac = np.empty((n, n))
    for i in range(n):
        zp, zm = z0.copy(), z0.copy()
        zp[i] += steps[i]
        zm[i] -= steps[i]
        Jac[:, i] = (F(zp)[0] - F(zm)[0]) / (2 * steps[i])
    w = np.linalg.eigvals(Jac)
    w = w[np.argsort(-np.abs(w))]
    # the lateral position error has multiplier exactly 1: symmetric wing motion cannot steer
    # sideways (and the policy's lateral inputs are at their symmetric values); set it apart
    i1 = int(np.argmin(np.abs(w - 1.0)))
    rest = np.delete(w, i1) if abs(w[i1] - 1.0) < 1e-6 else w
    return {"state": "velocity (3), position error (3), previous action (%d)" % nA,
            "multipliers": [[float(x.real), float(x.imag)] for x in w],
            "spectral_radius": float(np.max(np.abs(w))),
            "lateral_position_multiplier": [float(w[i1].real), float(w[i1].imag)],
            "spectral_radius_excluding_lateral_position": float(np.max(np.abs(rest))),
            "stable_apart_from_lateral_position": bool(np.max(np.abs(rest)) < 1)}


def open_loop_floquet(insect: str, gait) -> dict[str, Any]:
    from flapgym.stability import floquet

    res = floquet(insect, gait, find_orbit=True, n_samples=0)
    d = res.to_dict()
    return {k: d.get(k) for k in ("status", "message", "velocity_multipliers", "exponents", "slowest_exponent",
                                  "stable", "v0", "orbit_residual")}


def evaluate(run: Path, wingbeats: int = 60, seed: int = 0, out: Path | None = None, floquet: bool = True,
             closed_loop: bool = True) -> dict[str, Any]:
    model, cfg = load_run(run)
    env = make_env(cfg, wingbeats)
    rows = rollout(model, env, seed)
    res: dict[str, Any] = {"run": str(run), "env_id": cfg["env_id"], "algo": cfg["algo"], "seed": cfg["seed"],
                           "steady": steady_figures(rows), "per_wingbeat": rows}
    insect = env.unwrapped.engine.insect.name
    g, orbit = learned_gait(rows, insect, name=f"learned-{cfg['algo']}-{Path(run).name}",
                            x_f=env.unwrapped.engine.x_f)
    res["learned_gait"] = g.to_dict()
    res["learned_gait_orbit"] = orbit
    res["learned_gait_violations"] = g.violations(env.unwrapped.engine.f_n)
    if floquet and not rows[-1]["terminated"]:
        res["open_loop_floquet"] = open_loop_floquet(insect, g)
    if closed_loop and not rows[-1]["terminated"]:
        res["closed_loop"] = closed_loop_jacobian(model, env, rows)
    out = out or run / "eval"
    out.mkdir(parents=True, exist_ok=True)
    (out / "evaluation.json").write_text(json.dumps(res, indent=2))
    (out / "learned_gait.yaml").write_text(yaml.safe_dump(g.to_dict(), sort_keys=False))
    return res


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--run", type=Path, required=True, help="training output folder (agents/train.py --out)")
    p.add_argument("--wingbeats", type=int, default=60)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, default=None)
    p.add_argument("--no-floquet", action="store_true")
    p.add_argument("--no-closed-loop", action="store_true")
    a = p.parse_args(argv)
    if not (a.run / "config.yml").exists():
        raise SystemExit(f"evaluate.py: error: {a.run} is not a training run folder (no config.yml)")
    res = evaluate(a.run, a.wingbeats, a.seed, a.out, not a.no_floquet, not a.no_closed_loop)
    s = res["steady"]
    print(json.dumps({"steady": s, "open_loop": res.get("open_loop_floquet", {}).get("velocity_multipliers"),
                      "closed_loop_spectral_radius": res.get("closed_loop", {}).get("spectral_radius")}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
