"""Evaluate a trained agent: per-wingbeat figures, the learned steady gait, its Floquet
multipliers (open loop) and the closed-loop multipliers with the policy in the loop.

    python agents/evaluate.py --run runs/sac-hover --wingbeats 60 --out runs/sac-hover/eval

Writes ``evaluation.json`` (and ``learned_gait.yaml``, a gait file usable by
``flapgym simulate``) into ``--out`` (default: RUN/eval). The run's ``best_model.zip`` is
evaluated; a run without one (cut short) falls back to ``final_model.zip``, says so and
records it (``model_file``, ``model_note`` in the JSON). Bad arguments exit 2 with one line.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from flapgym.errors import FlapgymValueError
from flapgym.rl.evaluation import make_eval_env, rollout, steady_figures  # noqa: F401  (re-exported)

#: --wingbeats range (the closed-loop Jacobian needs two wingbeats)
MIN_WINGBEATS, MAX_WINGBEATS = 2, 10000
#: --seed range
MAX_SEED = 2**32 - 1


def run_config(run: Path, flag: str = "--run") -> dict[str, Any]:
    """The resolved config of a training run folder (``config.yml``), checked: a one-line
    FlapgymValueError for a missing folder, a folder that is not a run, a corrupt config."""
    from flapgym._files import load_mapping_file

    run = Path(run)
    if not run.exists():
        raise FlapgymValueError(f"{flag} {str(run)!r}: no such folder")
    if not run.is_dir():
        raise FlapgymValueError(f"{flag} {str(run)!r} is a file; give a training run folder (agents/train.py --out)")
    if not (run / "config.yml").is_file():
        raise FlapgymValueError(f"{flag} {str(run)!r} is not a training run folder (no config.yml)")
    cfg = load_mapping_file(run / "config.yml", "training run config", allow_aliases=True)
    from train import ALGOS

    if not isinstance(cfg, dict) or not isinstance(cfg.get("env_id"), str) or cfg.get("algo") not in ALGOS:
        raise FlapgymValueError(f"{run / 'config.yml'}: not a training run config (needs env_id and algo, one of "
                                f"{', '.join(ALGOS)})")
    return cfg


def model_path(run: Path, which: str = "best") -> tuple[Path, str | None]:
    """The model file a ``which`` ("best" or "final") evaluation reads, and a note when it is
    not the one asked for (no best model: the final one)."""
    run = Path(run)
    best, final = run / "best_model.zip", run / "final_model.zip"
    if which == "best" and best.exists():
        return best, None
    if not final.exists():
        raise FlapgymValueError(f"{str(run)!r} holds no model (neither best_model.zip nor final_model.zip): "
                                f"the training did not finish; resume it (agents/train.py --resume)")
    note = None if which == "final" else "best_model.zip is missing: final_model.zip evaluated instead"
    return final, note


def load_run(run: Path, which: str = "best", notes: list[str] | None = None):
    """(model, resolved config) of a training run folder; ``which`` is "best" (the final
    model if the run has no best model, said on stderr and appended to ``notes``) or "final"."""
    from flapgym.rl.algos import algo_class

    cfg = run_config(run)
    cls = algo_class(cfg["algo"])
    path, note = model_path(run, which)
    if note:
        print(f"note: {note}", file=sys.stderr)
        if notes is not None:
            notes.append(note)
    try:
        model = cls.load(path, device="cpu")
    except Exception as e:  # noqa: BLE001  (a truncated zip or pickle raises many kinds)
        raise FlapgymValueError(f"model {str(path)!r} cannot be read ({type(e).__name__}): truncated, or not "
                                f"a {cfg['algo']} model zip") from None  # what check_model_file did not see
    return model, cfg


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
    orbit = find_orbit(insect, g, allow_out_of_bounds=True)  # a learned gait: its violations are recorded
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

    res = floquet(insect, gait, find_orbit=True, n_samples=0, allow_out_of_bounds=True)
    d = res.to_dict()
    return {k: d.get(k) for k in ("status", "message", "velocity_multipliers", "exponents", "slowest_exponent",
                                  "stable", "v0", "orbit_residual")}


def evaluate(run: Path, wingbeats: int = 60, seed: int = 0, out: Path | None = None, floquet: bool = True,
             closed_loop: bool = True) -> dict[str, Any]:
    notes: list[str] = []
    model, cfg = load_run(run, notes=notes)
    env = make_env(cfg, wingbeats)
    rows = rollout(model, env, seed)
    res: dict[str, Any] = {"run": str(run), "env_id": cfg["env_id"], "algo": cfg["algo"], "seed": cfg.get("seed"),
                           "model_file": model_path(run)[0].name, "model_note": notes[0] if notes else None,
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
    from flapgym.cli import run_guarded, script_parser

    p = script_parser("evaluate.py", __doc__.split("\n\n")[0])
    p.add_argument("--run", type=Path, required=True, help="training output folder (agents/train.py --out)")
    p.add_argument("--wingbeats", type=int, default=60,
                   help=f"wingbeats of the rollout, {MIN_WINGBEATS} to {MAX_WINGBEATS} (default 60)")
    p.add_argument("--seed", type=int, default=0, help=f"seed of the rollout, 0 to {MAX_SEED} (default 0)")
    p.add_argument("--out", type=Path, default=None, help="output folder (default RUN/eval)")
    p.add_argument("--no-floquet", action="store_true")
    p.add_argument("--no-closed-loop", action="store_true")
    a = p.parse_args(argv)
    return run_guarded("evaluate.py", _main, a)


def check_common(run: Path, out: Path | None, wingbeats: int, seed: int | None = None, run_flag: str = "--run") -> None:
    """The checks evaluate.py and compare.py make before any work."""
    from flapgym.cli._checks import check_int, check_out_dir

    check_int("--wingbeats", wingbeats, MIN_WINGBEATS, MAX_WINGBEATS)
    check_int("--seed", seed, 0, MAX_SEED)
    cfg = run_config(run, run_flag)
    check_model_file(model_path(run)[0], cfg["algo"])
    check_out_dir("--out", out)


def check_model_file(path: Path, algo: str) -> None:
    """A model zip that is truncated (a kill during a save) or not a zip: refused now, cheaply."""
    import zipfile

    try:
        with zipfile.ZipFile(path) as z:
            bad = z.testzip()
    except (zipfile.BadZipFile, OSError) as e:
        bad = type(e).__name__
    if bad is not None:
        raise FlapgymValueError(f"model {str(path)!r} cannot be read ({bad}): truncated, or not a {algo} model zip")


def _main(a) -> int:
    check_common(a.run, a.out, a.wingbeats, a.seed)
    res = evaluate(a.run, a.wingbeats, a.seed, a.out, not a.no_floquet, not a.no_closed_loop)
    s = res["steady"]
    print(json.dumps({"steady": s, "open_loop": res.get("open_loop_floquet", {}).get("velocity_multipliers"),
                      "closed_loop_spectral_radius": res.get("closed_loop", {}).get("spectral_radius")}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
