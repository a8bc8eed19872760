"""The speed-commanded task's baselines (flapgym/MonarchCruise-v0, docs/envelope.md "The
speed-commanded task"): held-out speeds and commanded-speed steps.

    flapgym envelope --speeds 0.125 0.375 0.625 0.875 1.125 1.375 1.625 1.875 2.125 \\
        --abdomen undulating --out benchmarks/results/cruise/heldout      # the optimizer there
    python benchmarks/cruise.py                                        # both parts, the three baselines
    python benchmarks/cruise.py --model runs/ars-cruise-s100/best_model.zip   # adds a trained policy's rows
    python benchmarks/cruise.py --write-docs                           # docs/envelope.md's cruise block

**Held-out speeds** (``heldout.json``): every controller flies one episode at each speed of
the held-out sweep (speeds not on the shipped sweep's grid, each optimised by ``flapgym
envelope``) with the command held (``speed_range=(U, U)``, ``command_steps=(0, 0)``) and the
altitude band lifted (``max_position_error=10`` m, so a drifting open loop still flies all
150 wingbeats; its climb rate is reported). Steady J: the mean J of wingbeats 101-150, over
the optimizer's J at that speed (the held-out sweep's, eq 19 at 1001 samples).

**Transitions** (``transitions/<controller>-s<seed>.json``, one file per controller and seed,
so an interrupted run resumes where it stopped): 5 protocol seeds (1000-1004, used for
nothing else) x 64 trials; trial i of seed s is reset with the seed
``SeedSequence([s, i])`` draws (:func:`flapgym.evaluation.robustness` trial seeds), which
fixes its start speed U_a (uniform in [0, 2.5] m/s), its one commanded step (at a boundary L
uniform in 40-60, to U_b uniform on the speeds at least 0.25 m/s from U_a) and nothing else
(no reset noise, no gusts). Per trial: the **settle time**, the wingbeats after the step until
the forward speed error |xbar_x - U_b| stays below 2 % of |U_b - U_a| for every later
wingbeat of the episode (1: at once; never: not settled); the **transition J**, the mean J of
the 40 wingbeats after the step over J*(U_b) (the env's trim J at the new command, the
sweep's optima interpolated); **success**: no termination and settled within 40 wingbeats.
Summaries: the success rate with its 95 % Wilson interval, the median settle time of the
successful trials and the mean transition J of the trials that stayed in the envelope, each
with a 95 % bootstrap interval (2000 resamples of the trials).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results" / "cruise"
DOCS = ROOT / "docs" / "envelope.md"
ID = "flapgym/MonarchCruise-v0"
SEEDS = (1000, 1001, 1002, 1003, 1004)
TRIALS = 64
BAND = 0.02  # of the commanded change
WINDOW = 40  # wingbeats after the step: settle deadline and transition-J window
STEADY = 50  # last wingbeats of a held-out episode averaged
BOOT = 2000
BASELINES = ("lookup", "interpolated", "scheduled-lqr")


def _write(path: Path, data) -> None:
    from flapgym.baselines.files import atomic_write

    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, json.dumps(data, indent=2) + "\n")


def _controller(name: str, env):
    if name in BASELINES:
        from flapgym.baselines.cruise import cruise_controller

        return name, cruise_controller(name, env)
    from flapgym.evaluation.robustness import load_controller

    return name, load_controller(name, env)[1]  # named by its path: runs' best_model.zip files differ by folder


def _tag(name: str) -> str:
    """A controller's file-name tag: its name, or a model's last three path parts."""
    return name if name in BASELINES else "-".join(Path(name).with_suffix("").parts[-3:])


def heldout(controllers, heldout_dir: Path, out: Path, quiet: bool) -> dict:
    import gymnasium as gym

    import flapgym.envs  # noqa: F401
    from flapgym.baselines.envelope import load_envelope

    path = out / "heldout.json"
    done = json.loads(path.read_text()) if path.exists() else {"rows": {}}
    rows = [r for r in load_envelope(heldout_dir).feasible(True)]
    done["optimizer"] = {f"{r['speed']:g}": float(r["J"]) for r in rows}
    for name in controllers:
        if name in done["rows"]:
            continue
        t0 = time.process_time()
        res = {}
        for r in rows:
            U = float(r["speed"])
            env = gym.make(ID, speed_range=(U, U), command_steps=(0, 0), max_position_error=10.0)
            label, c = _controller(name, env)
            obs, _ = env.reset(seed=0)
            J, e, cl = [], [], []
            for _ in range(150):
                a, _ = c.predict(obs, deterministic=True)
                obs, _, term, _, info = env.step(a)
                J.append(info["J"]), e.append(info["speed_error"]), cl.append(info["climb_rate"])
                if term:
                    break
            env.close()
            n = len(J)
            res[f"{U:g}"] = {"steady_J": float(np.mean(J[-STEADY:])) if n == 150 else None,
                             "J_ratio": float(np.mean(J[-STEADY:]) / r["J"]) if n == 150 else None,
                             "speed_error": float(np.mean(e[-STEADY:])), "climb_rate": float(np.mean(cl[-STEADY:])),
                             "wingbeats": n}
        done["rows"][name] = {"label": label, "speeds": res, "cpu_s": time.process_time() - t0}
        _write(path, done)
        if not quiet:
            print(f"heldout {name}: {time.process_time() - t0:.1f} s CPU", file=sys.stderr)
    return done


def transitions_one(name: str, seed: int, trials: int) -> dict:
    import gymnasium as gym

    import flapgym.envs  # noqa: F401
    from flapgym.evaluation.robustness import trial_seeds

    venv = gym.make_vec(ID, num_envs=trials, command_steps=(1, 1))
    try:
        label, c = _controller(name, venv)
        task = venv.unwrapped.task
        obs, _ = venv.reset(seed=trial_seeds(seed, trials))
        U_a, L, U_b = task.command.U.copy(), task.command.step_at[:, 0].copy(), task.command.step_to[:, 0].copy()
        K = 150
        E = np.full((trials, K), np.nan)
        J = np.full((trials, K), np.nan)
        ret = np.zeros(trials)
        alive = np.ones(trials, bool)
        term = np.zeros(trials, bool)
        starts = np.ones(trials, bool)
        for k in range(K):
            a, _ = c.predict(obs, episode_start=starts, deterministic=True)
            starts[:] = False
            obs, rew, te, tr, info = venv.step(a)
            ret[alive] += rew[alive]
            E[alive, k] = info["speed_error"][alive]
            J[alive, k] = info["J"][alive]
            term |= te & alive
            alive &= ~(te | tr)
            if not alive.any():
                break
        J_star = task.J_star(U_b)
    finally:
        venv.close()
    recs = []
    for i in range(trials):
        li = int(L[i])
        settle = settle_wingbeats(E[i], li, BAND * abs(U_b[i] - U_a[i]))
        recs.append({"U_a": float(U_a[i]), "U_b": float(U_b[i]), "step_at": li, "terminated": bool(term[i]),
                     "settle_wingbeats": None if term[i] else settle,
                     "transition_J_ratio": None if term[i] else float(np.mean(J[i, li:li + WINDOW]) / J_star[i]),
                     "success": bool(not term[i] and settle is not None and settle <= WINDOW),
                     "return": float(ret[i])})
    return {"controller": name, "label": label, "seed": seed, "trials": recs}


def settle_wingbeats(err: np.ndarray, step_at: int, band: float) -> int | None:
    """Wingbeats after a command step at boundary ``step_at`` until the speed error ``err``
    (one entry per wingbeat of the episode, NaN after a termination) stays within ``band``
    to the end: 1 when the first wingbeat after the step is already in the band for good,
    None when the last wingbeat is outside it."""
    after = np.abs(np.asarray(err, dtype=float)[step_at:])  # wingbeats step_at + 1, ...
    bad = np.flatnonzero(~(after <= band))  # NaN counts as outside
    n = 1 if bad.size == 0 else int(bad[-1]) + 2
    return n if n <= after.size else None


def transitions(controllers, seeds, trials: int, out: Path, quiet: bool) -> dict:
    d = out / "transitions"
    allres = {}
    for name in controllers:
        tag = _tag(name)
        parts = []
        for s in seeds:
            f = d / f"{tag}-s{s}.json"
            if f.exists():
                parts.append(json.loads(f.read_text()))
                continue
            t0 = time.process_time()
            r = transitions_one(name, s, trials)
            r["cpu_s"] = time.process_time() - t0
            _write(f, r)
            parts.append(r)
            if not quiet:
                print(f"transitions {tag} seed {s}: {r['cpu_s']:.1f} s CPU", file=sys.stderr)
        allres[tag] = summarise(parts)
    _write(out / "transitions.json", allres)
    return allres


def _boot(vals: np.ndarray, stat, rng) -> list[float]:
    if vals.size < 2:
        return [float("nan")] * 2
    b = np.array([stat(vals[rng.integers(0, vals.size, vals.size)]) for _ in range(BOOT)])
    return [float(np.percentile(b, 2.5)), float(np.percentile(b, 97.5))]


def summarise(parts) -> dict:
    from flapgym.evaluation.robustness import wilson_interval

    recs = [t for p in parts for t in p["trials"]]
    n = len(recs)
    succ = np.array([t["success"] for t in recs])
    sw = np.array([t["settle_wingbeats"] for t in recs if t["success"]], dtype=float)
    jr = np.array([t["transition_J_ratio"] for t in recs if t["transition_J_ratio"] is not None], dtype=float)
    rng = np.random.default_rng(0)
    return {"label": parts[0]["label"], "seeds": [p["seed"] for p in parts], "trials": n,
            "success_rate": float(succ.mean()), "success_ci": list(wilson_interval(int(succ.sum()), n)),
            "terminated": int(sum(t["terminated"] for t in recs)),
            "settle_wingbeats_median": float(np.median(sw)) if sw.size else None,
            "settle_wingbeats_ci": _boot(sw, np.median, rng),
            "transition_J_ratio_mean": float(np.mean(jr)) if jr.size else None,
            "transition_J_ratio_ci": _boot(jr, np.mean, rng),
            "cpu_s": float(sum(p.get("cpu_s", 0.0) for p in parts)),
            "returns": [t.get("return") for t in recs]}


def _f(x, fmt="{:.3f}"):
    return "-" if x is None else fmt.format(x)


def _ret(s: dict) -> str:
    r = [x for x in s.get("returns") or [] if x is not None]
    return f"{np.mean(r):.2f}" if r else "-"


def _paired(s: dict, ref: np.ndarray, rng) -> str:
    r = np.array([np.nan if x is None else x for x in s.get("returns") or []], dtype=float)
    if r.size == 0 or r.size != ref.size or s["label"] == "scheduled-lqr":
        return "-"
    d = r - ref
    lo, hi = _boot(d, np.mean, rng)
    return f"{np.mean(d):+.2f} [{lo:+.2f}, {hi:+.2f}]"


def _label(label: str) -> str:
    """A table's name for a controller: a trained model by its run folder (``RL ars-cruise-s100``)."""
    return f"RL {Path(label).parent.name}" if str(label).endswith(".zip") else str(label)


def _rl_spread(h: dict, names: list[str]) -> list[str]:
    """The held-out line over the trained models: per-seed medians and worsts, their spread."""
    med, worst = [], []
    for n in names:
        if not str(n).endswith(".zip"):
            continue
        v = [r["J_ratio"] for r in h["rows"][n]["speeds"].values() if r["J_ratio"] is not None]
        if v:
            med.append(float(np.median(v)))
            worst.append(float(max(v)))
    if len(med) < 2:
        return []
    return [f"- RL over its {len(med)} training seeds: median of the per-seed medians {np.median(med):.3f} "
            f"(seeds {min(med):.3f}-{max(med):.3f}; goal <= 1.02), worst {np.median(worst):.3f} median over "
            f"seeds (seeds {min(worst):.3f}-{max(worst):.3f}; goal <= 1.05)."]


def markdown(out: Path) -> str:
    h = json.loads((out / "heldout.json").read_text()) if (out / "heldout.json").exists() else {"rows": {}, "optimizer": {}}
    tr = json.loads((out / "transitions.json").read_text()) if (out / "transitions.json").exists() else {}
    names = list(h["rows"])
    speeds = list(h["optimizer"])
    lines = ["Source: benchmarks/results/cruise/ (`python benchmarks/cruise.py`; the optimizer at the held-out "
             "speeds: `flapgym envelope --speeds 0.125 0.375 ... 2.125 --abdomen undulating --out "
             "benchmarks/results/cruise/heldout`).", "",
             "Held-out commanded speeds (not on the sweep's grid; abdomen undulating): steady J (mean of wingbeats "
             "101-150, command held, altitude band lifted) over the optimizer's J at exactly that speed; in brackets "
             "the mean forward speed error and climb rate (m/s) over the same wingbeats.", "",
             "| U (m/s) | optimizer J | " + " | ".join(_label(h["rows"][n]["label"]) for n in names) + " |",
             "|---|---|" + "---|" * len(names)]
    for U in speeds:
        cells = []
        for n in names:
            r = h["rows"][n]["speeds"].get(U)
            cells.append("-" if r is None or r["J_ratio"] is None else
                         f"{r['J_ratio']:.3f} ({r['speed_error']:+.3f}, {r['climb_rate']:+.3f})")
        lines.append(f"| {U} | {h['optimizer'][U]:.5g} | " + " | ".join(cells) + " |")
    for n in names:
        v = [r["J_ratio"] for r in h["rows"][n]["speeds"].values() if r["J_ratio"] is not None]
        if v:
            lines.append(f"- {_label(h['rows'][n]['label'])}: steady J / optimizer's median {np.median(v):.3f}, worst "
                         f"{max(v):.3f}; worst forward speed error "
                         f"{max(abs(r['speed_error']) for r in h['rows'][n]['speeds'].values()):.3f} m/s.")
    lines += _rl_spread(h, names)
    if not tr:
        return "\n".join(lines)
    k = next(iter(tr.values()))
    lines += ["", f"Commanded-speed steps: {k['trials']} trials per controller (seeds {k['seeds'][0]}-{k['seeds'][-1]} "
              f"x {k['trials'] // len(k['seeds'])}; one step per trial at wingbeat 40-60, start and new speed uniform in "
              "[0, 2.5] m/s at least 0.25 m/s apart). Settle: wingbeats after the step until the forward speed error "
              "stays below 2 % of the change; transition J: mean J of the 40 wingbeats after the step over the trim's "
              "J at the new speed; success: in the envelope and settled within 40 wingbeats. 95 % intervals: Wilson "
              "(success), bootstrap (the others).", "",
              "Return: the episode's summed reward, the task's own objective (a = 0 scores 0.75 per wingbeat while it "
              "tracks the command at the optimizer's gait), paired trial by trial against the scheduled LQR on the "
              "same 320 resets (mean difference, 95 % bootstrap interval).", "",
              "| controller | success | settle (wingbeats, median of successes) | transition J / trim J (mean) | "
              "left the envelope | return (mean) | return - scheduled-lqr's | CPU s |", "|---|---|---|---|---|---|---|---|"]
    ref = np.array(tr.get("scheduled-lqr", {}).get("returns") or [], dtype=float)
    rng = np.random.default_rng(0)
    for tag, s in tr.items():
        lines.append(f"| {_label(s['label'])} | {s['success_rate']:.3f} [{s['success_ci'][0]:.3f}, {s['success_ci'][1]:.3f}] | "
                     f"{_f(s['settle_wingbeats_median'], '{:g}')} [{_f(s['settle_wingbeats_ci'][0], '{:g}')}, "
                     f"{_f(s['settle_wingbeats_ci'][1], '{:g}')}] | {_f(s['transition_J_ratio_mean'])} "
                     f"[{_f(s['transition_J_ratio_ci'][0])}, {_f(s['transition_J_ratio_ci'][1])}] | "
                     f"{s['terminated']} | {_ret(s)} | {_paired(s, ref, rng)} | {s['cpu_s']:.0f} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", action="append", default=[], metavar="PATH",
                   help="a trained SB3 / ARS model zip to add (repeatable)")
    p.add_argument("--part", choices=("both", "heldout", "transitions"), default="both")
    p.add_argument("--heldout", type=Path, default=OUT / "heldout", help="the held-out sweep folder")
    p.add_argument("--trials", type=int, default=TRIALS, help="trials per seed (default 64)")
    p.add_argument("--out", type=Path, default=OUT)
    p.add_argument("--write-docs", action="store_true", help="only rewrite docs/envelope.md's cruise block")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args(argv)
    if a.trials < 1:
        p.error("--trials must be >= 1")
    for m in a.model:
        if not Path(m).is_file():
            print(f"cruise.py: error: --model {m}: no such file", file=sys.stderr)
            return 2
    if a.write_docs:
        from flapgym._files import replace_marked_block

        replace_marked_block(DOCS, "<!-- cruise:begin -->", "<!-- cruise:end -->", markdown(a.out))
        return 0
    ctrls = list(BASELINES) + [str(Path(m)) for m in a.model]
    if a.part in ("both", "heldout"):
        heldout(ctrls, a.heldout, a.out, a.quiet)
    if a.part in ("both", "transitions"):
        transitions(ctrls, SEEDS, a.trials, a.out, a.quiet)
    md = markdown(a.out)
    (a.out / "cruise.md").write_text(md + "\n")
    print(md)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
