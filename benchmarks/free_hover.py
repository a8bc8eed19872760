"""The free hover's classical baselines: open loop (a = 0) vs the free-thorax LQR.

1. The LQR (:func:`flapgym.baselines.lqr.design_lqr`, ``body="free"``, inputs
   :data:`~flapgym.baselines.lqr.FREE_ENV_INPUTS`) on the shipped trim's orbit.
2. Its predicted closed-loop multipliers eig(A - B K) against the measured ones: central
   differences (step ``--step``) of the closed loop flown through ``flapgym/MonarchFreeHover-v0``
   itself (sim_rtol 1e-10; the controller reads the float32 observation and acts through the
   env's action map).
3. ``--trials`` episodes of each controller on the env's default reset (velocity noise
   0.05 v_ref on x and z): the wingbeats each flies before it terminates (100 = the whole episode).

Writes ``benchmarks/results/closed_loop/free_hover_baselines.json`` (or ``--out``)::

    PYTHONPATH=$PWD python benchmarks/free_hover.py [--trials 16] [--out FILE]

``--robustness N``: instead, the robustness protocol (:mod:`flapgym.evaluation.robustness`) on
``flapgym/MonarchFreeHoverGust-v0``, N trials of seed 0 each for open loop and the LQR, written to
``benchmarks/results/closed_loop/free_hover_<controller>.json`` (the summary with the attitude RMS).

``--table``: the controller table of docs/closed_loop.md, both regimes (default
``flapgym/MonarchFreeHoverGust-v0``, hard ``flapgym/MonarchFreeHoverHard-v0``)::

    taskset -c 0 nice -n 5 python benchmarks/free_hover.py --table [--trials 64] [--seeds 5] \
        [--controllers open-loop lqr mpc] [--model PATH.zip --model-env-kwargs '{"residual": "lqr"}'] [--write-docs]

Each row (controller, regime) flies ``--seeds`` protocol seeds x ``--trials`` trials; the protocol
seeds are 10, 11, ... (:data:`TABLE_SEED0`): seed 0 is the development seed of ``--robustness``
and of tuning, so seeds 0-9 are for tuning and the table's are flown by nobody before. ``mpc`` is
flown if :func:`flapgym.evaluation.robustness.load_controller` knows it (skipped with a note
otherwise; ``--mpc-seeds`` flies it on fewer seeds if it is slow). Resumable per (controller,
regime, seed): ``benchmarks/results/closed_loop/free_hover_table/<regime>/<controller>/seed-<S>.json``
(the seed's summary and CPU seconds; its per-trial records next to it as ``.npz``, kept out of
git) are reused, and ``<regime>-<controller>.json`` is the row, the seeds pooled
(:meth:`~flapgym.evaluation.robustness.RobustnessResult.concat`, then ``summary``). ``--write-docs``
writes the table into docs/closed_loop.md (``benchmarks/docs_blocks.py``'s ``free-hover-table``
block) and ships the rows for the report (``flapgym/data/closed_loop/free_hover_table.json``).

``--ablation C``: controller C on the hard id with one part of the hard regime at a time
(:data:`ABLATION_CASES`), 64 trials of protocol seed 9, into
``benchmarks/results/closed_loop/free_hover_hard_ablation.json`` (why a controller fails there).
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import time
from pathlib import Path

import numpy as np

ENV = "flapgym/MonarchFreeHover-v0"
OUT = Path(__file__).resolve().parent / "results" / "closed_loop" / "free_hover_baselines.json"


def measured_multipliers(design, step: float) -> np.ndarray:
    """eig of the closed-loop wingbeat map's Jacobian, central differences through the env."""
    import gymnasium as gym

    from flapgym.sim.free import difference, retract, state_parts

    env = gym.make(ENV, reset_noise_scale=0.0, sim_rtol=1e-10)
    eng = env.unwrapped.engine
    task = eng.task
    ctrl = design.controller(env)
    fr = design.settings["free"]
    n = 12
    cols = []
    for sgn in (1.0, -1.0):
        for j in range(n):
            s = np.zeros(n)
            s[j] = sgn * step
            y = state_parts(retract(fr["y0"], s))
            env.reset(seed=0)
            eng.x[0], eng.v[0], task.R[0], task.W[0] = y["x"], y["v"], y["R"], y["omega"]
            obs, _ = eng.observe(np.array([0]))
            a, _ = ctrl.predict(obs[0])
            env.step(a)
            yT = np.r_[eng.x[0], eng.v[0], task.R[0].ravel(), task.W[0], np.zeros(3)]
            cols.append(difference(fr["y_T"], yT))
    Y = np.array(cols)
    Jm = (Y[:n] - Y[n:]).T / (2.0 * step)
    env.close()
    return np.linalg.eigvals(Jm)


def survival(controller_of, trials: int, steps: int = 100) -> list[int]:
    """Wingbeats flown before termination (``steps``: never terminated) of ``trials`` episodes,
    trial i reset with seed 1000 + i, all in one batched env."""
    import gymnasium as gym

    venv = gym.make_vec(ENV, num_envs=trials)
    ctrl = controller_of(venv)
    obs, _ = venv.reset(seed=1000)
    flown = np.full(trials, steps)
    alive = np.ones(trials, bool)
    for k in range(steps):
        a, _ = ctrl.predict(obs)
        obs, _, te, tr, _ = venv.step(a)
        newly = alive & te
        flown[newly] = k + 1
        alive &= ~(te | tr)
        if not alive.any():
            break
    venv.close()
    return flown.tolist()


def robustness(trials: int) -> int:
    from flapgym.evaluation.robustness import evaluate

    for name in ("open-loop", "lqr"):
        t0 = time.process_time()
        res = evaluate(name, "flapgym/MonarchFreeHoverGust-v0", trials=trials, seed=0, num_envs=trials)
        out = res.summary()
        out["cpu_s"] = round(time.process_time() - t0, 1)
        path = OUT.parent / f"free_hover_{name.replace('-', '_')}.json"
        path.write_text(json.dumps(out, indent=1) + "\n")
        print(f"{name}: success {out['success_rate']:.3f} {out['success_ci']}, terminated {out['terminated']}/"
              f"{trials}, position RMS {out['position_error_rms'] * 1e3:.2f} mm, attitude RMS "
              f"{out['attitude_error_rms_deg']:.3f} deg, settle median {out['settle_wingbeats_median']} wingbeats, "
              f"J ratio {out['J_ratio']:.4f}; {out['cpu_s']} CPU s -> {path.name}")
    return 0


TABLE_DIR = OUT.parent / "free_hover_table"
#: the table's first protocol seed (seeds 0-9 are for development and tuning)
TABLE_SEED0 = 10
SHIPPED = Path(__file__).resolve().parent.parent / "flapgym" / "data" / "closed_loop" / "free_hover_table.json"


def _slug(name: str) -> str:
    return name.removesuffix(".zip").replace("/", "-").replace(" ", "_")


def save_result(path: Path, r) -> None:
    """A :class:`RobustnessResult`'s records: arrays into ``path`` (.npz), the rest as JSON inside."""
    import dataclasses

    meta = {"env_id": r.env_id, "controller": r.controller, "seed": r.seed, "criterion": dataclasses.asdict(r.criterion),
            "kicks": r.kicks, "J_nominal": r.J_nominal, "env_kwargs": r.env_kwargs, "seeds": r.seeds}
    arrays = {k: getattr(r, k) for k in ("success", "terminated", "settle_wingbeats", "settle_s", "position_error", "dv",
                                         "J", "last_kick", "attitude_error", "rate_error", "rate_settle_wingbeats")
              if getattr(r, k) is not None}
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez_compressed(tmp, meta=np.array(json.dumps(meta)), **arrays)
    tmp.replace(path)


def load_result(path: Path):
    from flapgym.evaluation.robustness import RobustnessResult, SuccessCriterion

    with np.load(path) as z:
        meta = json.loads(str(z["meta"]))
        arrays = {k: z[k] for k in z.files if k != "meta"}
    meta["criterion"] = SuccessCriterion(**meta["criterion"])
    return RobustnessResult(**meta, **arrays)


def mpc_known() -> bool:
    """Whether :func:`~flapgym.evaluation.robustness.load_controller` knows ``"mpc"``."""
    import inspect

    from flapgym.evaluation import robustness

    return '"mpc"' in inspect.getsource(robustness.load_controller)


def table_row(spec: str, regime: str, seeds: list[int], trials: int, env_kwargs: dict, name: str | None = None) -> dict:
    """One (controller, regime) row: each seed flown (or read back from its files), pooled and
    summarised; written to ``TABLE_DIR/<regime>-<name>.json``."""
    from flapgym.baselines.files import atomic_write
    from flapgym.evaluation.robustness import RobustnessResult, evaluate
    from flapgym.report.closed_loop import REGIMES

    env_id = REGIMES[regime][0]
    name = name or _slug(spec)
    folder = TABLE_DIR / regime / name
    folder.mkdir(parents=True, exist_ok=True)
    parts, cpu = [], {}
    for seed in seeds:
        rec, summ = folder / f"seed-{seed}.npz", folder / f"seed-{seed}.json"
        if rec.exists() and summ.exists():
            r = load_result(rec)
            if r.trials == trials and r.env_kwargs == env_kwargs:
                parts.append(r)
                cpu[seed] = json.loads(summ.read_text())["cpu_s"]
                continue
        t0 = time.process_time()
        r = evaluate(spec, env_id, trials=trials, seed=seed, num_envs=trials, env_kwargs=env_kwargs)
        cpu[seed] = round(time.process_time() - t0, 1)
        save_result(rec, r)
        out = r.summary()
        out["cpu_s"] = cpu[seed]
        atomic_write(summ, json.dumps(out, indent=1) + "\n")
        parts.append(r)
        print(f"  {regime} {name} seed {seed}: success {out['success_rate']:.3f}, terminated {out['terminated']}/"
              f"{trials}; {cpu[seed]} CPU s", flush=True)
    pooled = RobustnessResult.concat(parts)
    row = pooled.summary()
    row["failures"] = failures(pooled)
    row.update(regime=regime, name=name, cpu_s=round(sum(cpu.values()), 1), cpu_s_per_seed=[cpu[s] for s in seeds],
               cpu=f"process CPU seconds; this run's cores: {sorted(os.sched_getaffinity(0))}")
    atomic_write(TABLE_DIR / f"{regime}-{name}.json", json.dumps(row, indent=1) + "\n")
    return row


def failures(r) -> dict:
    """Why the trials of ``r`` failed: terminated, never settled, settled later than the deadline,
    or settled in time but the attitude left its band afterwards (disjoint, in that order)."""
    sw = r.settle_wingbeats
    late = ~r.terminated & np.isfinite(sw) & (sw > r.criterion.settle_within)
    return {"terminated": int(r.terminated.sum()), "never_settled": int((~r.terminated & np.isnan(sw)).sum()),
            "settled_late": int(late.sum()),
            "attitude_left_band": int((~r.terminated & (sw <= r.criterion.settle_within) & ~r.success).sum())}


def table_rows() -> list[dict]:
    """Every row measured so far (``TABLE_DIR/<regime>-<controller>.json``)."""
    return [json.loads(p.read_text()) for p in sorted(TABLE_DIR.glob("*-*.json"))]


def write_docs() -> None:
    """The table into docs/closed_loop.md (the ``free-hover-table`` block) and the rows shipped for the report."""
    from flapgym._files import replace_marked_block
    from flapgym.baselines.files import atomic_write
    from flapgym.report.closed_loop import TABLE_KEYS

    spec = importlib.util.spec_from_file_location("flapgym_docs_blocks", Path(__file__).resolve().parent / "docs_blocks.py")
    blocks = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(blocks)
    replace_marked_block(blocks.ROOT / "docs" / "closed_loop.md", *blocks.markers("free-hover-table"),
                         blocks.block_free_hover_table())
    rows = [{"regime": r["regime"], **{k: r.get(k) for k in TABLE_KEYS}, "cpu_s": r["cpu_s"]} for r in table_rows()]
    SHIPPED.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(SHIPPED, json.dumps({"source": "benchmarks/free_hover.py --table (benchmarks/results/closed_loop/"
                                                "free_hover_table/)", "rows": rows,
                                      "notes": blocks.free_hover_table_notes()}, indent=1) + "\n")
    print(f"wrote docs/closed_loop.md (free-hover-table) and {SHIPPED.relative_to(blocks.ROOT)}")


ABLATION = OUT.parent / "free_hover_hard_ablation.json"
#: the protocol seed of the ablation (a tuning seed: the table's are 10 and up)
ABLATION_SEED = 9
_QUIET = {"position_noise": 0.0, "velocity_noise": 0.0, "attitude_noise": 0.0, "rate_noise": 0.0,
          "insect_variation": 0.0}
_GUST_KICKS = {"kick_speed": (0.02, 0.1), "rate_kick_speed": (0.2, 1.0)}
#: the hard regime's parts, each alone (the rest as the default regime)
ABLATION_CASES = {
    "hard (all parts)": {},
    "kicks doubled only": _QUIET,
    "sensor noise only": {"insect_variation": 0.0, **_GUST_KICKS},
    "position and velocity noise only": {**_QUIET, **_GUST_KICKS, "position_noise": 1e-3, "velocity_noise": 0.01},
    "attitude and rate noise only": {**_QUIET, **_GUST_KICKS, "attitude_noise": float(np.radians(1.0)),
                                     "rate_noise": 0.5},
    "insect variation only (+-10 %)": {**_QUIET, **_GUST_KICKS, "insect_variation": 0.1},
    "insect variation only (+-3 %)": {**_QUIET, **_GUST_KICKS, "insect_variation": 0.03},
    "none (the default regime)": {**_QUIET, **_GUST_KICKS},
}


def ablation(controller: str, trials: int) -> int:
    """The hard regime's parts one at a time for ``controller`` (``ABLATION_SEED``, resumable per case)."""
    from flapgym.baselines.files import atomic_write
    from flapgym.evaluation.robustness import evaluate

    d = json.loads(ABLATION.read_text()) if ABLATION.exists() else {}
    d.setdefault("what", f"{controller} on flapgym/MonarchFreeHoverHard-v0 with one part of the hard regime at a time, "
                         f"{trials} trials of protocol seed {ABLATION_SEED} (a tuning seed)")
    cases = d.setdefault(controller, {})
    for name, kw in ABLATION_CASES.items():
        if name in cases and cases[name]["trials"] == trials:
            continue
        t0 = time.process_time()
        r = evaluate(controller, "flapgym/MonarchFreeHoverHard-v0", trials=trials, seed=ABLATION_SEED, num_envs=trials,
                     env_kwargs=kw)
        s = r.summary()
        flown = np.sum(np.isfinite(r.position_error), axis=1)
        cases[name] = {k: s[k] for k in ("trials", "success_rate", "success_ci", "terminated", "position_error_rms",
                                         "attitude_error_rms_deg", "J_ratio", "env_kwargs")}
        cases[name].update(wingbeats_flown_median=float(np.median(flown)), cpu_s=round(time.process_time() - t0, 1),
                           settled=int(np.isfinite(r.settle_wingbeats).sum()))
        atomic_write(ABLATION, json.dumps(d, indent=1) + "\n")
        c = cases[name]
        print(f"{name}: success {100 * c['success_rate']:.1f} %, terminated {c['terminated']}/{trials} (median "
              f"{c['wingbeats_flown_median']:.0f} wingbeats flown), position RMS {1e3 * c['position_error_rms']:.3g} mm, "
              f"attitude RMS {c['attitude_error_rms_deg']:.3g} deg; {c['cpu_s']} CPU s", flush=True)
    return 0


def table(a) -> int:
    from flapgym.errors import FlapgymValueError

    if a.trials < 1 or a.seeds < 1 or a.mpc_seeds < 0:
        raise FlapgymValueError(f"--trials and --seeds must be >= 1 and --mpc-seeds >= 0, got {a.trials}, {a.seeds}, "
                                f"{a.mpc_seeds}")
    try:
        mkw = json.loads(a.model_env_kwargs) if a.model_env_kwargs else {}
    except json.JSONDecodeError as e:
        raise FlapgymValueError(f"--model-env-kwargs must be a JSON object, got {a.model_env_kwargs!r} ({e})") from None
    if not isinstance(mkw, dict):
        raise FlapgymValueError(f"--model-env-kwargs must be a JSON object, got {a.model_env_kwargs!r}")
    seeds = list(range(TABLE_SEED0, TABLE_SEED0 + a.seeds))
    jobs = []
    for c in a.controllers:
        if c == "mpc" and not mpc_known():
            print("mpc: skipped (flapgym.evaluation.robustness.load_controller does not know 'mpc' in this tree)")
            continue
        jobs.append((c, seeds[:a.mpc_seeds or a.seeds] if c == "mpc" else seeds, {}, None))
    for m in a.model or ():
        if not Path(m).is_file():
            raise FlapgymValueError(f"--model {m!r}: no such file")
        jobs.append((m, seeds, mkw, _slug(f"{Path(m).parent.name}/{Path(m).name}")))
    for spec, sd, kw, name in jobs:
        for regime in a.regimes:
            row = table_row(spec, regime, sd, a.trials, kw, name)
            print(f"{regime} {row['name']}: {row['trials']} trials, success {100 * row['success_rate']:.1f} % "
                  f"{[round(100 * x, 1) for x in row['success_ci']]}, terminated {row['terminated']}, position RMS "
                  f"{1e3 * row['position_error_rms']:.3g} mm, attitude RMS {row['attitude_error_rms_deg']:.3g} deg, "
                  f"rate settle {row['rate_settle_wingbeats_median']} wingbeats, J ratio {row['J_ratio']:.4f}; "
                  f"{row['cpu_s']} CPU s", flush=True)
    if a.write_docs:
        write_docs()
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=None, help="episodes (default 16; --table: 64 per seed)")
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--robustness", type=int, default=0, metavar="N")
    ap.add_argument("--table", action="store_true", help="the two-regime controller table (module docstring)")
    ap.add_argument("--seeds", type=int, default=5, help="--table: protocol seeds per row (10, 11, ...)")
    ap.add_argument("--controllers", nargs="+", default=["open-loop", "lqr", "mpc"], metavar="C",
                    help="--table: open-loop, lqr, mpc (mpc skipped if unknown)")
    ap.add_argument("--mpc-seeds", type=int, default=0, help="--table: seeds for mpc (0: --seeds)")
    ap.add_argument("--regimes", nargs="+", default=["default", "hard"], choices=["default", "hard"])
    ap.add_argument("--model", nargs="+", default=None, metavar="PATH", help="--table: SB3 model zips to add")
    ap.add_argument("--model-env-kwargs", default=None, metavar="JSON",
                    help="--table: env keywords for the models, e.g. '{\"residual\": \"lqr\"}'")
    ap.add_argument("--ablation", default=None, metavar="C",
                    help="the hard regime's parts one at a time for controller C (e.g. lqr), 64 trials of seed 9")
    ap.add_argument("--write-docs", action="store_true", help="write docs/closed_loop.md's table and the shipped rows")
    a = ap.parse_args(argv)
    if a.robustness:
        return robustness(a.robustness)
    if a.table:
        a.trials = a.trials or 64
        return table(a)
    if a.ablation:
        return ablation(a.ablation, a.trials or 64)
    if a.write_docs:
        write_docs()
        return 0
    a.trials = a.trials or 16
    import flapgym.envs  # noqa: F401
    from flapgym.baselines.lqr import FREE_ENV_INPUTS, _max_match, design_lqr, multipliers_json
    from flapgym.envs.free_hover import FREE_TRIM_TASK
    from flapgym.envs.gust import optimizer_gait
    from flapgym.evaluation.robustness import OpenLoopController

    t0 = time.process_time()
    d = design_lqr("monarch", optimizer_gait(FREE_TRIM_TASK), inputs=FREE_ENV_INPUTS, body="free")
    t_design = time.process_time() - t0
    t0 = time.process_time()
    meas = measured_multipliers(d, a.step)
    t_meas = time.process_time() - t0
    pred = d.predicted_multipliers
    t0 = time.process_time()
    ol = survival(OpenLoopController, a.trials)
    t_ol = time.process_time() - t0
    t0 = time.process_time()
    lq = survival(d.controller, a.trials)
    t_lq = time.process_time() - t0
    out = {
        "env": ENV, "gait": f"{FREE_TRIM_TASK}-optimized", "inputs": list(FREE_ENV_INPUTS),
        "open_loop_multipliers": multipliers_json(d.open_loop_multipliers),
        "open_loop_max_modulus": float(np.abs(d.open_loop_multipliers).max()),
        "predicted_multipliers": multipliers_json(pred), "measured_multipliers": multipliers_json(meas),
        "predicted_max_modulus": float(np.abs(pred).max()), "measured_max_modulus": float(np.abs(meas).max()),
        "max_multiplier_difference": _max_match(pred, meas), "fd_step": a.step,
        "trials": a.trials, "episode_wingbeats": 100, "reset": "env default (velocity noise 0.05 v_ref on x, z)",
        "wingbeats_to_termination": {"open_loop": ol, "lqr": lq},
        "terminated": {"open_loop": int(sum(x < 100 for x in ol)), "lqr": int(sum(x < 100 for x in lq))},
        "cpu_s": {"design": round(t_design, 1), "measured_multipliers": round(t_meas, 1),
                  "open_loop_episodes": round(t_ol, 1), "lqr_episodes": round(t_lq, 1)},
    }
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(out, indent=1) + "\n")
    print(f"max |pred - measured| multiplier {out['max_multiplier_difference']:.2e} (max modulus pred "
          f"{out['predicted_max_modulus']:.4f}, measured {out['measured_max_modulus']:.4f}, open loop "
          f"{out['open_loop_max_modulus']:.4f})")
    print(f"terminated of {a.trials}: open loop {out['terminated']['open_loop']} (median wingbeat "
          f"{int(np.median(ol))}), LQR {out['terminated']['lqr']}; CPU s {out['cpu_s']}")
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
