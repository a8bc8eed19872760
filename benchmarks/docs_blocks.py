"""The results blocks of README.md and docs/*.md, generated from the files under benchmarks/results/.

    python benchmarks/docs_blocks.py --write                 # rewrite every block from the results files
    python benchmarks/docs_blocks.py --check                 # exit 1 naming each stale block and figure
    python benchmarks/docs_blocks.py --measure-reproduced    # re-simulate the paper's gaits (results/reproduced.json)

A block is the text between ``<!-- NAME:begin -->`` and ``<!-- NAME:end -->`` in one of
:data:`DOCS`; :data:`BLOCKS` maps each name to the function that writes it from the results
files (``rl-protocol`` is also written by ``benchmarks/rl_protocol.py --write-docs``,
``optimizer-table`` by ``benchmarks/optimizer_table.py``, ``cruise`` by ``benchmarks/cruise.py
--write-docs``: the same text). ``--check`` also reads
every sentence outside the blocks for the reinforcement-learning and closed-loop figures it
quotes (ratios to the optimizer such as ``1.0033 x``, position RMS in cm, settle times in
wingbeats) and names each that no file under benchmarks/results/ holds (to the digits quoted):
a figure in the docs is either generated or a copy of a recorded one.
``tests/test_docs_blocks.py`` runs both checks.
"""

from __future__ import annotations

import argparse
import bisect
import json
import math
import re
import statistics
import sys
from pathlib import Path
from typing import Callable, Iterable

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
# the files whose blocks and figures are checked (README first)
DOCS = ("README.md", "docs/agents.md", "docs/closed_loop.md", "docs/optimizer.md", "docs/envs.md",
        "docs/performance.md", "benchmarks/README.md", "docs/envelope.md")
# the monarch cases the reproduction table shows: (name, gait, abdomen)
REPRODUCED = (("monarch-hover", "monarch-hover", True), ("monarch-hover-fixed-abdomen", "monarch-hover-fixed-abdomen", False),
              ("monarch-climb", "monarch-climb", True), ("monarch-climb-fixed-abdomen", "monarch-climb-fixed-abdomen", False),
              ("hawkmoth-hover", "hawkmoth-hover", True), ("bumblebee-hover", "bumblebee-hover", True),
              ("fruitfly-hover", "fruitfly-hover", True))


def _json(rel: str):
    return json.loads((RESULTS / rel).read_text())


def _md(rel: str) -> str:
    return (RESULTS / rel).read_text().strip()


def quick_runs() -> list[dict]:
    """The per-seed records of ``benchmarks/quick_train.py``, by seed."""
    return sorted((json.loads(p.read_text()) for p in (RESULTS / "quick_train").glob("seed-*.json")),
                  key=lambda d: d["seed"])


def _spread(values: list[float], fmt: str) -> str:
    lo, hi = min(values), max(values)
    return fmt.format(lo) if fmt.format(lo) == fmt.format(hi) else f"{fmt.format(lo)}-{fmt.format(hi)}"


def block_rl_protocol() -> str:
    """The protocol table, as benchmarks/rl_protocol.py wrote it (rl_protocol/protocol.md)."""
    return _md("rl_protocol/protocol.md")


def block_optimizer_table() -> str:
    """The optimizer's seven cases, as benchmarks/optimizer_table.py wrote them."""
    return _md("optimizer_table.md")


def block_quick_train() -> str:
    """What the README main command's short training reached (benchmarks/quick_train.py)."""
    runs = quick_runs()
    if not runs:
        return "(not measured yet: `python benchmarks/quick_train.py --out runs/quick_train`)"
    r0 = runs[0]
    seeds = ", ".join(str(r["seed"]) for r in runs)
    ratios = " / ".join(f"{r['J_ratio']:.3f}" for r in runs)
    ok = sum(r["periodic_on_target"] for r in runs)
    mm = _spread([1000 * r["distance_from_start_m"] for r in runs], "{:.0f}")
    wb = _spread([r["timesteps"] / 1000 for r in runs], "{:.0f}")
    p = _json("rl_protocol/protocol.json")["cases"]
    med = [c["J_ratio_median"] for c in p.values()]
    return (f"On this project's 2-core machine the `--budget-min {r0['budget_min']:g}` training "
            f"({r0['algo'].upper()}, the shipped default) reached J {ratios} x the optimizer's on seeds {seeds} "
            f"({wb} k wingbeats each; {ok} of {len(runs)} periodic and within 2 cm of the start, {mm} mm from it; "
            f"one core each, {r0['date'][:10]}, `python benchmarks/quick_train.py`). The machine was shared (load "
            f"average {_spread([r['loadavg_before'] for r in runs], '{:.0f}')} on 2 cores), so each run had "
            f"{_spread([r['cpu_s'] for r in runs], '{:.0f}')} s of CPU in its {60 * r0['budget_min']:.0f} s: the "
            f"budget is wall time, and a quiet core gives a run about "
            f"{60 * r0['budget_min'] / statistics.median([r['cpu_s'] for r in runs]):.0f} times that CPU. Seed {r0['seed']} ended with\n\n"
            f"```\n{r0['last_line']}\n```\n\n"
            f"The 30-minute protocol reaches {_spread(med, '{:.3f}')} x (medians, Results below).")


def block_main_job() -> str:
    """The main command's parts timed from a fresh clone (benchmarks/main_job.sh)."""
    f = RESULTS / "main_job.json"
    if not f.exists():
        return "(not measured yet: `bash benchmarks/main_job.sh WORKDIR`)"
    d = json.loads(f.read_text())
    w = d["wall_s"]
    install = sum(w[k] for k in ("venv", "pip-upgrade", "torch", "install"))
    return (f"From a fresh clone in a fresh venv with an empty compile cache on this project's 2-core machine "
            f"({d['date'][:10]}, load average {d['loadavg']:.0f}, `bash benchmarks/main_job.sh`), wall time: install "
            f"{install:.0f} s (torch {w['torch']:.0f} s, flapgym and the `rl`, `plot` extras with the ahead-of-time "
            f"compile {w['install']:.0f} s), `simulate` {w['simulate']:.0f} s, `reproduce --quick` {w['reproduce']:.0f} s "
            f"(commit {d['commit']}), training {w['train']:.0f} s, which ended with "
            f"`{d['train_last_line']}`; venv {d['venv_size']}B.")


def block_reproduced_rows() -> list[str]:
    d = _json("reproduced.json")
    c = d["cases"]
    jp = [f"{c[k]['J']:.5g} ({c[k]['J_paper']:.4g})" for k in ("monarch-hover", "monarch-hover-fixed-abdomen",
                                                               "monarch-climb", "monarch-climb-fixed-abdomen")]
    rel = max(abs(v["J"] / v["J_paper"] - 1) for v in c.values())
    return [f"| the paper's gaits re-flown: J (paper) | monarch hover {jp[0]}, fixed abdomen {jp[1]}; climb {jp[2]}, "
            f"fixed abdomen {jp[3]}; all seven gaits of Tables 1 and 3 within {100 * rel:.1f} % | "
            f"`flapgym reproduce --quick`, [docs/model.md](docs/model.md) |"]


def block_results() -> str:
    """The README's one results table: reproduction, optimizer, RL vs optimizer, closed loop."""
    opt = {r["case"]: r for r in _json("optimizer_table.json")["rows"]}
    p = _json("rl_protocol/protocol.json")["cases"]
    rob = _json("closed_loop/robustness_default_320.json")["results"]
    rl = [s for k, s in rob.items() if k not in ("open-loop", "lqr")]
    ol, lqr = rob["open-loop"], rob["lqr"]
    below = sum(r["J"] < r["J_paper"] for r in opt.values())
    rows = ["| result | figures | source |", "|---|---|---|", *block_reproduced_rows(),
            f"| optimizer from scratch vs the paper's optima | J {opt['monarch-hover']['J']:.5g} vs "
            f"{opt['monarch-hover']['J_paper']:.4g} (hover), {opt['monarch-climb']['J']:.5g} vs "
            f"{opt['monarch-climb']['J_paper']:.4g} (climb); {below} of {len(opt)} cases below the paper, "
            f"{_spread([r['wall_s'] for r in opt.values()], '{:.0f}')} s each | [docs/optimizer.md](docs/optimizer.md) |",
            f"| RL (ARS, 30 min) vs the optimizer, J ratio, median of seeds 100-102 | hover "
            f"{p['hover']['J_ratio_median']:.4f} x, hover with the abdomen fixed {p['hover-noab']['J_ratio_median']:.4f}"
            f" x, climb {p['climb']['J_ratio_median']:.4f} x | [docs/agents.md](docs/agents.md) |"]
    runs = quick_runs()
    if runs:
        ratios = " / ".join(f"{r['J_ratio']:.3f}" for r in runs)
        rows.append(f"| RL (ARS), the main command's {runs[0]['budget_min']:g} minutes, seeds "
                    f"{', '.join(str(r['seed']) for r in runs)} | hover {ratios} x the optimizer's J | "
                    f"[benchmarks/results/quick_train/](benchmarks/results/quick_train/) |")
    rows.append(
        f"| gust recovery, {ol['trials']} trials: open loop / LQR / RL (ARS) | success {100 * ol['success_rate']:.1f} %"
        f" / {100 * lqr['success_rate']:.3g} % / {_spread([100 * s['success_rate'] for s in rl], '{:.3g}')} %; "
        f"position RMS {100 * ol['position_error_rms']:.3g} / {100 * lqr['position_error_rms']:.3g} / "
        f"{_spread([100 * s['position_error_rms'] for s in rl], '{:.3g}')} cm; settle "
        f"{ol['settle_wingbeats_median']:.0f} / {lqr['settle_wingbeats_median']:.0f} / "
        f"{_spread([s['settle_wingbeats_median'] for s in rl], '{:.0f}')} wingbeats (median) "
        f"| [docs/closed_loop.md](docs/closed_loop.md) |")
    return "\n".join(rows)


def block_rl_runs() -> str:
    """Per seed of the protocol: J / optimizer and where SLSQP from the learned gait stops (summary.md)."""
    names = {"hover": "flapgym/MonarchHover-v0, abdomen undulating", "hover-noab": "flapgym/MonarchHover-v0, abdomen fixed",
             "climb": "flapgym/MonarchClimb-v0, abdomen undulating"}
    summary = _md("rl_protocol/summary.md")
    p = _json("rl_protocol/protocol.json")["cases"]
    out = ["| case | seed 100 | seed 101 | seed 102 | SLSQP from the learned gaits |", "|---|---|---|---|---|"]
    for case, title in names.items():
        sec = summary.split(f"## {title}", 1)[1].split("\n## ", 1)[0]
        table = [ln for ln in sec.splitlines() if re.match(r"\| \d", ln)]
        local = [ln.strip("| ").split(" | ")[-1] for ln in table]
        ratios = " | ".join(f"{r['J_ratio']:.4f}" for r in p[case]["runs"])
        out.append(f"| {case} | {ratios} | {', '.join(x.removesuffix(' x') for x in local)} x |")
    return "\n".join(out)


def _robustness_rows(rob: dict, residual: bool = False) -> str:
    """The protocol's table rows (flapgym robustness --json results), RL rows named by seed."""
    label = {"open-loop": "open loop (optimizer gait)", "lqr": "LQR (beta, phi_m, theta_0)"}
    rows = ["| controller | success rate | settle (wingbeats / s, median) | position error RMS (cm) | "
            "position error mean (cm) | J / J_nominal |", "|---|---|---|---|---|---|"]

    def ci(v, scale=100.0, fmt="{:.3g}"):
        return "[" + ", ".join(fmt.format(x * scale) for x in v) + "]"

    kind = "residual ARS (LQR + linear correction)" if residual else "ARS linear"
    for k, s in rob.items():
        seed = re.search(r"-s(\d+)", k)
        name = label.get(k) or (f"{kind}, seed {seed.group(1)}" if seed else k)
        sr = 100 * s["success_rate"]
        rows.append(f"| {name} | {sr:.3g} % {ci(s['success_ci'], 100, '{:.1f}')} | "
                    f"{s['settle_wingbeats_median']:.0f} / {s['settle_s_median']:.2f} | "
                    f"{100 * s['position_error_rms']:.3g} {ci(s['position_error_rms_ci'])} | "
                    f"{100 * s['position_error_mean']:.3g} {ci(s['position_error_mean_ci'])} | "
                    f"{s['J_ratio']:.4f} {ci(s['J_ratio_ci'], 1, '{:.4f}')} |")
    return "\n".join(rows)


def block_robustness_rl() -> str:
    """Open loop, LQR and the three ARS gust controllers on the same 320 trials."""
    return _robustness_rows(_json("closed_loop/robustness_default_320.json")["results"])


def block_robustness_residual() -> str:
    """The LQR and the three residual ARS gust controllers (LQR + learned correction), 320 trials."""
    f = RESULTS / "closed_loop" / "robustness_residual_320.json"
    if not f.exists():
        return "(not measured yet: see the commands above)"
    return _robustness_rows(json.loads(f.read_text())["results"], residual=True)


def block_cruise() -> str:
    """docs/envelope.md's speed-commanded task tables (benchmarks/cruise.py's markdown)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("flapgym_cruise_bench", ROOT / "benchmarks" / "cruise.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.markdown(RESULTS / "cruise")


def block_free_hover() -> str:
    """The free hover's baselines (benchmarks/free_hover.py): survival, multipliers, the protocol's first run."""
    b = _json("closed_loop/free_hover_baselines.json")
    n = b["trials"]
    ol, lq = (b["wingbeats_to_termination"][k] for k in ("open_loop", "lqr"))
    lines = [f"- {n} episodes of the default reset, {b['episode_wingbeats']} wingbeats: open loop (a = 0) terminates "
             f"in {b['terminated']['open_loop']} (median after {statistics.median(ol):g} wingbeats; the trim's "
             f"largest multiplier is {b['open_loop_max_modulus']:.2f}), the free LQR "
             f"({', '.join(b['inputs'])}) in {b['terminated']['lqr']}.",
             f"- The LQR's closed-loop multipliers measured through the env (central differences, step "
             f"{b['fd_step']:g}) match eig(A - B K) to {b['max_multiplier_difference']:.1e} (largest modulus "
             f"{b['predicted_max_modulus']:.3f}).", "",
             "| `flapgym/MonarchFreeHoverGust-v0`, seed 0 | trials | success rate | terminated | position error RMS "
             "(mm) | attitude error RMS (deg) | settle (wingbeats, median) | J / J_trim |", "|---|---|---|---|---|---|---|---|"]
    for name, f in (("open loop", "free_hover_open_loop.json"), ("LQR", "free_hover_lqr.json")):
        r = _json("closed_loop/" + f)
        ci = r["success_ci"]
        st = r["settle_wingbeats_median"]
        lines.append(f"| {name} | {r['trials']} | {100 * r['success_rate']:.3g} % [{100 * ci[0]:.1f}, {100 * ci[1]:.1f}] | "
                     f"{r['terminated']} | {1e3 * r['position_error_rms']:.3g} | {r['attitude_error_rms_deg']:.3g} | "
                     f"{'-' if st != st else f'{st:.0f}'} | {r['J_ratio']:.4f} |")
    return "\n".join(lines)


def free_hover_table_rows() -> list[dict]:
    """The free hover table's rows (benchmarks/free_hover.py --table), one file per (regime, controller)."""
    return [json.loads(p.read_text()) for p in sorted((RESULTS / "closed_loop" / "free_hover_table").glob("*-*.json"))]


def free_hover_table_notes(rows: list[dict] | None = None) -> list[str]:
    """What the free hover table's rows do not show: controllers not measured, and each row's CPU time."""
    rows = free_hover_table_rows() if rows is None else rows
    names = {r["controller"] for r in rows}
    notes = []
    if "mpc" not in names:
        notes.append("MPC: not in the table yet (`load_controller` knew no `mpc` when it was run; "
                     "`python benchmarks/free_hover.py --table --controllers mpc --write-docs` adds its rows).")
    if not names - {"open-loop", "lqr", "mpc"}:
        notes.append("RL: not in the table yet (`--model PATH.zip [--model-env-kwargs JSON]` adds a trained policy's rows).")
    full = max((r["trials"] for r in rows), default=0)  # a row on fewer trials (the MPC's) says so
    cpu = ", ".join(f"{r['regime']} {r['controller']} {r['cpu_s']:.0f} s"
                    + ("" if r["trials"] == full else f" ({r['trials']} trials)") for r in rows)
    if rows:
        notes.append(f"CPU seconds per row ({full} trials unless marked, one core, process time): {cpu}.")
    return notes


def block_free_hover_table() -> str:
    """The free hover's controller table, two regimes (flapgym.report.closed_loop renders it)."""
    from flapgym.report.closed_loop import free_hover_table_markdown

    rows = free_hover_table_rows()
    if not rows:
        return "(not measured yet: `python benchmarks/free_hover.py --table --write-docs`)"
    return free_hover_table_markdown(rows, free_hover_table_notes(rows))


def block_free_hover_ablation() -> str:
    """The hard regime's parts one at a time (benchmarks/free_hover.py --ablation)."""
    f = RESULTS / "closed_loop" / "free_hover_hard_ablation.json"
    if not f.exists():
        return "(not measured yet: `python benchmarks/free_hover.py --ablation lqr`)"
    d = json.loads(f.read_text())
    out = [d["what"] + ".", "", "| controller | case | success rate | terminated | wingbeats flown (median) | "
           "position error RMS (mm) | attitude error RMS (deg) | J / J_trim |", "|---|---|---|---|---|---|---|---|"]
    for ctrl, cases in d.items():
        if not isinstance(cases, dict):
            continue
        for name, c in cases.items():
            lo, hi = c["success_ci"]
            out.append(f"| {ctrl} | {name} | {100 * c['success_rate']:.3g} % [{100 * lo:.1f}, {100 * hi:.1f}] | "
                       f"{c['terminated']} / {c['trials']} | {c['wingbeats_flown_median']:.0f} | "
                       f"{1e3 * c['position_error_rms']:.3g} | {c['attitude_error_rms_deg']:.3g} | {c['J_ratio']:.4f} |")
    return "\n".join(out)


def _pct(p: list, digits: int = 2) -> str:
    """The 50 and 99 percentiles of a [50, 90, 99, ...] list in m/s, as "a / b" in mm/s."""
    return f"{1e3 * p[0]:.{digits}f} / {1e3 * p[2]:.{digits}f}"


def block_free_mpc() -> str:
    """The free hover's MPC expert against the LQR and open loop (benchmarks/free_mpc.py)."""
    b = _json("closed_loop/free_mpc.json")
    t, pr = b["timing"], b["protocol"]
    c = pr["controllers"]
    lines = [f"| `{b['env']}`, seed {pr['seed']} | trials | success rate | terminated | position error RMS (mm) | "
             "attitude error RMS (deg) | settle (wingbeats, median) | J / J_trim | trials failing on a late dv |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name, key in (("open loop", "open-loop"), ("LQR", "lqr"), ("MPC", "mpc")):
        r = c[key]
        ci = r["success_ci"]
        st = r["settle_wingbeats_median"]
        lines.append(f"| {name} | {pr['trials']} | {100 * r['success_rate']:.3g} % [{100 * ci[0]:.1f}, {100 * ci[1]:.1f}] | "
                     f"{r['terminated']} | {1e3 * r['position_error_rms']:.3g} | {r['attitude_error_rms_deg']:.3g} | "
                     f"{'-' if st is None or st != st else f'{st:.0f}'} | {r['J_ratio']:.4f} | "
                     f"{r['failures']['trials_with_a_late_dv_exceedance']} |")
    if "paired_lqr_mpc" in c:
        pa = c["paired_lqr_mpc"]
        lines += ["", f"Paired on the same {pr['trials']} trials: both succeed in {pa['both']}, only the LQR in "
                  f"{pa['lqr_only']}, only the MPC in {pa['mpc_only']}, neither in {pa['neither']}."]
    lq, mp = t["lqr"], t["mpc"]
    cv = t["plan_cost_by_iterations"]
    gain = max(1.0 - m / l for m, l in zip(cv["mpc_1"], cv["lqr"]))
    w = b["why"]["dv_m_per_s_percentiles_50_90_99_99.9"]
    lines += ["", f"- CPU per wingbeat per trial (core {', '.join(map(str, t['cpus']))}, {t['trials']} trials flown "
              f"together, {t['wingbeats']} wingbeats, with the env's step): LQR {1e3 * lq['with_env_step_cpu_s_per_wingbeat_per_trial']:.2f} ms, "
              f"MPC {1e3 * mp['with_env_step_cpu_s_per_wingbeat_per_trial']:.1f} ms ({t['ratio_with_env_step']:.1f} times; "
              f"{t['mpc_iterations']} iteration, {t['sim_rows_per_trial_per_wingbeat']} simulated wingbeats per trial "
              f"and wingbeat).",
              f"- Off the orbit (a 0.047 m/s velocity kick, a 0.71 rad/s rate kick, a 5.4 mm position error) the MPC's "
              f"two-wingbeat plan costs at most {100 * gain:.2g} % less than the LQR's flown over the same two wingbeats; "
              + ("it costs no more in each (the optimisation's identity)." if all(m <= l for m, l in zip(cv["mpc_1"], cv["lqr"]))
                 else "it costs MORE in some: the optimisation's identity fails."),
              "- |dv| per wingbeat after the settle deadline, 50 / 99 percentiles (mm/s): the protocol's LQR "
              + _pct(c["lqr"]["failures"]["late_dv_m_per_s_percentiles_50_90_99_max"])
              + ", MPC " + _pct(c["mpc"]["failures"]["late_dv_m_per_s_percentiles_50_90_99_max"])
              + "; the LQR's linear closed loop under the same gusts " + _pct(w["lqr_linear"])
              + ", the linear MPC told this wingbeat's wind " + _pct(w["mpc_linear_knowing_this_wingbeats_wind"], 3)
              + ", told the previous wingbeat's " + _pct(w["mpc_linear_knowing_the_previous_wingbeats_wind"])
              + "; the gust's unforeseeable part (its push that no controller seeing only past wingbeats can cancel) "
              + _pct(w["unforeseeable_floor"]) + f", {1e3 * w['unforeseeable_floor'][3]:.2f} at 99.9 %."]
    return "\n".join(lines)


def block_rl_signal() -> str:
    """What one ARS step can see at the base controller (benchmarks/ars_signal.py), per task."""
    files = sorted((RESULTS / "rl_signal").glob("*.json"))
    if not files:
        return "(not measured yet: `python benchmarks/ars_signal.py --env ID`)"
    out = ["| task (residual base) | policy | sigma | start return (spread over episodes) | |mean R+ - R-| (median) | "
           "one-episode SNR (median) | episodes per candidate for SNR 1 | curvature (R+ + R-)/2 - R0 | CPU s |",
           "|---|---|---|---|---|---|---|---|---|"]
    for f in files:
        d = json.loads(f.read_text())
        out.append(f"| `{d['env']}` ({d['residual'] or 'none'}) | {d['policy']} | {d['delta_std']:g} | "
                   f"{d['start_return_mean']:.4g} ({d['start_return_spread']:.3g}) | {d['abs_mean_difference_median']:.3g} | "
                   f"{d['snr_one_episode_median']:.3g} | {d['episodes_for_snr_1_median']:.3g} | {d['curvature_mean']:.3g} | "
                   f"{d['cpu_s']:.0f} |")
    d = json.loads(files[0].read_text())
    out += ["", f"{d['directions']} random directions, {d['episodes']} episodes each (trial seeds of protocol seed "
            f"{d['seed']}), sigma the `ars.yml` entry's starting `delta_std`; one core, process time "
            f"(`benchmarks/results/rl_signal/`)."]
    return "\n".join(out)


BLOCKS: dict[str, Callable[[], str]] = {
    "rl-signal": block_rl_signal,
    "free-hover": block_free_hover, "free-hover-table": block_free_hover_table,
    "free-hover-ablation": block_free_hover_ablation, "free-mpc": block_free_mpc,
    "rl-protocol": block_rl_protocol, "optimizer-table": block_optimizer_table, "quick-train": block_quick_train,
    "main-job": block_main_job,
    "results": block_results, "rl-runs": block_rl_runs, "robustness-rl": block_robustness_rl,
    "robustness-residual": block_robustness_residual,
    "cruise": block_cruise,
}


def markers(name: str) -> tuple[str, str]:
    return f"<!-- {name}:begin -->", f"<!-- {name}:end -->"


def blocks_in(text: str) -> list[tuple[str, str]]:
    """(name, current content) of every generated block in ``text``."""
    return [(m.group(1), m.group(2).strip("\n")) for m in
            re.finditer(r"<!-- ([a-z0-9-]+):begin -->\n?(.*?)<!-- \1:end -->", text, re.S) if m.group(1) in BLOCKS]


def replace_block(text: str, name: str, body: str) -> str:
    from flapgym._files import replace_marked_text

    return replace_marked_text(text, *markers(name), body)


def outside_blocks(text: str) -> str:
    return re.sub(r"<!-- ([a-z0-9-]+):begin -->.*?<!-- \1:end -->", "", text, flags=re.S)


# --- figures quoted in prose -------------------------------------------------------------------

_NUM = r"\d+(?:\.\d+)?"
# (what, pattern): ratios to a yardstick ("1.0033 x", "1.03x", "1.0070-1.0143 x"), position RMS
# in cm ("RMS 0.116 cm", "RMS 0.23-0.25 cm"), settle times ("settle 16-21 wingbeats") and
# success rates ("recovers 25.3 %", "succeeds in 99.7-100 % of the trials")
FIGURES = (
    ("ratio", re.compile(rf"(?<![\w.])(\d\.\d{{2,}}(?:\s?-\s?\d\.\d{{2,}})?)\s?x\b")),
    ("RMS", re.compile(rf"RMS[^.;()\d]{{0,40}}?({_NUM}(?:\s?-\s?{_NUM})?)\s?cm")),
    ("settle", re.compile(rf"settle[^.;()\d]{{0,30}}?({_NUM}(?:\s?-\s?{_NUM})?)\s?wingbeats")),
    ("success", re.compile(rf"(?:success|recover)[^.;()\d]{{0,40}}?({_NUM}(?:\s?-\s?{_NUM})?)\s?%")),
)


# per-trial or per-step arrays (kick magnitudes, evaluation rewards) are data, not figures a
# sentence quotes: lists longer than this are not read (else nearly any short figure is "held")
MAX_LIST = 12


def _numbers(obj, only: str | None = None, inside: bool = False) -> Iterable[float]:
    """The numbers of a JSON value; with ``only``, those under a key containing it."""
    if isinstance(obj, bool):
        return
    if isinstance(obj, (int, float)):
        if only is None or inside:
            yield float(obj)
    elif isinstance(obj, dict):
        for k, v in obj.items():
            yield from _numbers(v, only, inside or (only is not None and only in str(k)))
    elif isinstance(obj, list):
        if len(obj) <= MAX_LIST:
            for v in obj:
                yield from _numbers(v, only, inside)
    elif isinstance(obj, str) and (only is None or inside):
        yield from _text_numbers(obj)


def _text_numbers(text: str) -> Iterable[float]:
    for m in re.finditer(r"(?<![\w.])-?\d[\d,]*(?:\.\d+)?(?:e-?\d+)?", text):
        try:
            yield float(m.group(0).replace(",", ""))
        except ValueError:
            pass


def recorded_numbers(results: Path = RESULTS, only: str | None = None) -> list[float]:
    """Every number in the results files (JSON values, each also x100: fractions quoted as
    percent, metres as cm; numbers in Markdown and text files), sorted. With ``only`` (e.g.
    "settle"), just the JSON values under keys containing it and the numbers of text lines
    containing it: small integers are held by some file almost always, so a settle time is
    looked up among settle times."""
    vals: set[float] = set()
    text: set[float] = set()
    for p in results.rglob("*"):
        if p.suffix == ".json":
            vals.update(_numbers(json.loads(p.read_text()), only))
        elif p.suffix == ".jsonl":
            for line in p.read_text().splitlines():
                if line.strip():
                    vals.update(_numbers(json.loads(line), only))
        elif p.suffix in (".md", ".txt"):
            for line in p.read_text().splitlines():
                if only is None or only in line:
                    text.update(_text_numbers(line))
    found = vals | {100 * v for v in vals} | text
    return sorted(v for v in found if math.isfinite(v))  # a NaN (e.g. a settle never reached) would break the bisection


def held(quoted: str, values: list[float]) -> bool:
    """Whether a recorded value rounds to ``quoted`` at the digits it is quoted with."""
    q = float(quoted)
    dec = len(quoted.split(".")[1]) if "." in quoted else 0
    tol = 0.5 * 10 ** -dec * (1 + 1e-9)
    i = bisect.bisect_left(values, q - tol)
    return i < len(values) and values[i] <= q + tol


def unheld_figures(text: str, values: dict[str, list[float]]) -> list[str]:
    """The figures of :data:`FIGURES` quoted outside the blocks of ``text`` that no results file
    holds (``values``: :func:`recorded_numbers` per kind of figure, ``None`` for all)."""
    bad = []
    prose = outside_blocks(text)
    for what, pat in FIGURES:
        vals = values.get(what, values[None])
        for m in pat.finditer(prose):
            parts = [s.strip() for s in re.split(r"\s?-\s?", m.group(1))]
            missing = [s for s in parts if not held(s, vals)]
            if missing:
                line = prose[:m.start()].count("\n") + 1
                bad.append(f"{what} {m.group(0)!r} (near line {line} outside the blocks): {', '.join(missing)} "
                           "is in no file under benchmarks/results/")
    return bad


def problems(root: Path = ROOT, results: Path = RESULTS) -> list[str]:
    """Every stale block and unheld figure of :data:`DOCS` under ``root``."""
    out = []
    values = {None: recorded_numbers(results), "settle": recorded_numbers(results, "settle"),
              "success": recorded_numbers(results, "success")}
    for rel in DOCS:
        f = root / rel
        if not f.exists():
            continue
        text = f.read_text()
        for name, body in blocks_in(text):
            if body != BLOCKS[name]().strip("\n"):
                out.append(f"{rel}: block {name} differs from what `python benchmarks/docs_blocks.py --write` writes")
        out += [f"{rel}: {b}" for b in unheld_figures(text, values)]
    return out


def write(root: Path = ROOT) -> list[str]:
    done = []
    for rel in DOCS:
        f = root / rel
        if not f.exists():
            continue
        text = new = f.read_text()
        for name, _ in blocks_in(text):
            new = replace_block(new, name, BLOCKS[name]())
            done.append(f"{rel}: {name}")
        if new != text:
            f.write_text(new)
    return done


def measure_reproduced() -> None:
    """Re-fly the paper's published gaits (one wingbeat, the 1001-sample reference) into reproduced.json."""
    import flapgym
    from flapgym import paper

    cases = {}
    for name, gait, abdomen in REPRODUCED:
        r = flapgym.simulate(None, gait, abdomen=abdomen)
        cases[name] = {"gait": gait, "abdomen": abdomen, "J": float(r.J), "J_paper": paper.J[name],
                       "dv": float(max(abs(x) for x in r.dv))}
    (RESULTS / "reproduced.json").write_text(json.dumps(
        {"command": "python benchmarks/docs_blocks.py --measure-reproduced",
         "what": "J (eq 19) of the paper's Table 1 / Table 3 gaits, one wingbeat from their v0, 1001 samples",
         "cases": cases}, indent=2) + "\n")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", action="store_true", help="rewrite every block from the results files")
    g.add_argument("--check", action="store_true", help="name every stale block and unheld figure; exit 1 if any")
    g.add_argument("--measure-reproduced", action="store_true", help="re-fly the paper's gaits into reproduced.json")
    a = p.parse_args(argv)
    if a.measure_reproduced:
        measure_reproduced()
        return 0
    if a.write:
        for d in write():
            print("wrote", d)
        return 0
    bad = problems()
    for b in bad:
        print(b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
