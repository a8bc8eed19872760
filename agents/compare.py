"""Compare a learned gait with the optimizer's (or the paper's published) gait.

    python agents/compare.py --rl runs/sac-hover --optimizer out/opt/best_gait.yaml --out runs/compare-hover

For each gait, on its exact periodic orbit: J (eq 19, 1001 samples), mean power, mean
energy, periodicity residuals, Floquet multipliers and slowest exponent; for the agent
also its steady closed-loop figures and the closed-loop multipliers with the policy in
the loop; and a disturbance scenario (a velocity kick) in which the closed-loop agent and
the open-loop gait recover; and the optimizer's local search started from the learned
gait (how far it is from a local optimum). The run's final model's steady figures are reported
beside the best model's. Writes ``compare.md``, ``compare.json``, ``learned_gait.yaml`` (the
learned gait with the v0 of its own periodic orbit: ``flapgym simulate --gait`` on it is
periodic) and PNG figures into ``--out`` (only there). Without ``--optimizer`` the task's published gait (paper Table 1)
is the yardstick, and the report says so. Every input (the run, its model, the
``--optimizer`` gait) and ``--out`` are checked before any work: bad ones exit 2 with one line.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
from evaluate import check_common, evaluate, load_run, make_env

from flapgym.rl.evaluation import rollout, steady_figures

KICK = np.array([0.1, 0.0, -0.05])  # m/s, the disturbance of the recovery scenario


def orbit_figures(insect: str, gait, label: str) -> dict[str, Any]:
    import flapgym
    from flapgym.stability import floquet

    fl = floquet(insect, gait, find_orbit=True, n_samples=0, allow_out_of_bounds=True).to_dict()
    v0 = fl.get("v0") or list(gait.v0)
    r = flapgym.simulate(insect, gait, v0=v0, periods=3, check_bounds=False)
    r1 = flapgym.simulate(insect, gait, v0=v0, check_bounds=False)
    return {
        "label": label, "gait": gait.to_dict(), "v0_orbit": list(v0), "J": r1.J, "mean_power": r.mean_power,
        "mean_energy": r.mean_energy, "dx": r1.dx.tolist(), "dv": r1.dv.tolist(),
        "velocity_multipliers": fl.get("velocity_multipliers"), "slowest_exponent": fl.get("slowest_exponent"),
        "floquet_status": fl.get("status"), "floquet_message": fl.get("message"),
    }


def polish(insect: str, x_f, abdomen: bool, learned, maxiter: int = 150) -> dict[str, Any]:
    """The optimizer's local search (flapgym.baselines, SLSQP) started from the learned gait:
    how far the learned gait is from a local optimum, and what RL is worth as a warm start."""
    import time

    from flapgym.baselines.optimizer import ProblemSpec, run_start
    from flapgym.baselines.problem import TASKS

    task = next((k for k, v in TASKS.items() if np.allclose(v, x_f, atol=1e-12)), None)
    if task is None:
        return {"status": "skipped", "reason": f"no optimizer task with x_f = {list(x_f)}"}
    spec = ProblemSpec(insect, task, bool(abdomen), 201)
    u0 = np.clip(spec.build().u_of(learned), 1e-3, 1 - 1e-3)
    t0 = time.time()
    rec = run_start(spec, 0, u0, maxiter=maxiter)
    return {"status": rec.get("status"), "feasible": rec.get("feasible"), "J": rec.get("J"),
            "iterations": rec.get("nit"), "wall_s": time.time() - t0, "gait": rec.get("gait"),
            "reason": rec.get("reason")}


def recovery(model, cfg, learned, learned_orbit_v0, opt_gait, opt_v0, insect: str, wingbeats: int = 20):
    """|v(kT) - v*| after a kick: the agent in closed loop vs the gait in open loop."""
    from flapgym.sim import Simulator

    env = make_env(cfg, wingbeats)
    obs, _ = env.reset(seed=0)
    eng = env.unwrapped.engine
    eng.v[0] = np.asarray(learned_orbit_v0) + KICK
    eng.prev_action[0] = eng.map.to_action(learned)
    obs = eng.observe(np.array([0]))[0][0]
    rl = [float(np.linalg.norm(eng.v[0] - learned_orbit_v0))]
    for _ in range(wingbeats):
        a, _ = model.predict(obs, deterministic=True)
        out = eng.step(np.clip(np.asarray(a, float), -1, 1)[None, :], np.array([0]))
        obs = out["obs"][0]
        rl.append(float(np.linalg.norm(eng.v[0] - learned_orbit_v0)))
        if out["terminated"][0]:
            break
    sim = Simulator(insect)
    y = np.r_[0, 0, 0, np.asarray(opt_v0) + KICK]
    ol = [float(np.linalg.norm(y[3:] - opt_v0))]
    for _ in range(wingbeats):
        y = sim.wingbeat(opt_gait.kin(), y, outputs=False)["y_T"]
        ol.append(float(np.linalg.norm(y[3:] - opt_v0)))
    return {"kick_m_per_s": KICK.tolist(), "closed_loop_agent": rl, "open_loop_gait": ol}


def plots(out: Path, insect: str, gaits: list[tuple[str, Any, list]], rows, rec) -> list[str]:
    from flapgym.physics.kinematics import angle_series
    from flapgym.plotting import require_matplotlib, save_figure, shade_downstrokes

    import flapgym

    plt = require_matplotlib()
    files = []
    # gait waveforms
    fig, axs = plt.subplots(1, 5, figsize=(16, 3.2))
    names = ["phi", "theta", "psi", "theta_B", "theta_A"]
    for label, g, _ in gaits:
        t = np.linspace(0, 1 / g.f, 301)
        a = angle_series(g.kin(), t)
        for j, ax in enumerate(axs):
            ax.plot(t / t[-1], np.degrees(a[:, 3 * j]), label=label)
    for j, ax in enumerate(axs):
        ax.set_title(names[j])
        ax.set_xlabel("t / T")
        ax.set_ylabel("deg")
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=8)
    p = out / "gait_waveforms.png"
    save_figure(fig, p)
    files.append(p.name)
    # energy and power over the wingbeat
    fig, axs = plt.subplots(1, 2, figsize=(11, 3.5))
    for label, g, v0 in gaits:
        r = flapgym.simulate(insect, g, v0=v0, check_bounds=False)
        T = 1 / g.f
        axs[0].plot(r.t / T, r.E * 1e3, label=label)
        axs[1].plot(r.t / T, r.P.sum(1) * 1e3, label=label)
    for ax, yl in zip(axs, ["energy E (mJ)", "total joint power (mW)"]):
        shade_downstrokes(ax, np.array([0, 1.0]), 1.0)
        ax.set_xlabel("t / T (shaded: downstroke)")
        ax.set_ylabel(yl)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    p = out / "energy_power.png"
    save_figure(fig, p)
    files.append(p.name)
    # closed-loop trajectory (per wingbeat)
    fig, axs = plt.subplots(1, 3, figsize=(14, 3.5))
    k = np.arange(1, len(rows) + 1)
    axs[0].plot(k, [r["J"] for r in rows])
    axs[0].set_ylabel("J per wingbeat")
    axs[1].semilogy(k, [max(np.linalg.norm(r["dv"]), 1e-12) for r in rows])
    axs[1].set_ylabel("|v(T) - v(0)| (m/s)")
    axs[2].plot(k, [np.linalg.norm(r["position_error"]) * 1e3 for r in rows])
    axs[2].set_ylabel("position error (mm)")
    for ax in axs:
        ax.set_xlabel("wingbeat")
        ax.grid(alpha=0.3)
    fig.suptitle("agent, deterministic rollout")
    p = out / "rollout.png"
    save_figure(fig, p)
    files.append(p.name)
    # recovery
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.semilogy(rec["closed_loop_agent"], "o-", label="agent (closed loop)")
    ax.semilogy(rec["open_loop_gait"], "s-", label="yardstick gait (open loop)")
    ax.set_xlabel("wingbeat after the kick")
    ax.set_ylabel("|v - v*| (m/s)")
    ax.grid(alpha=0.3)
    ax.legend()
    p = out / "recovery.png"
    save_figure(fig, p)
    files.append(p.name)
    return files


def _fmt(x, f="{:.4g}"):
    if x is None:
        return "n/a"
    if isinstance(x, (list, tuple)):
        return "[" + ", ".join(_fmt(v, f) for v in x) + "]"
    return f.format(x)


def _mult(ms):
    if not ms:
        return "n/a"
    return ", ".join(f"{abs(complex(a, b)):.4f}" for a, b in ms)


def compare(rl: Path, out: Path, optimizer: Path | None = None, wingbeats: int = 60,
            polish_maxiter: int = 150) -> dict[str, Any]:
    import flapgym
    from flapgym.model.gait import load_gait

    opt_gait = load_gait(optimizer) if optimizer is not None else None  # a bad file: before any work
    out.mkdir(parents=True, exist_ok=True)
    ev = evaluate(rl, wingbeats, out=out / "evaluation")
    model, cfg = load_run(rl)
    env = make_env(cfg, wingbeats)
    eng = env.unwrapped.engine
    insect = eng.insect.name
    learned = load_gait(out / "evaluation" / "learned_gait.yaml")
    (out / "learned_gait.yaml").write_text((out / "evaluation" / "learned_gait.yaml").read_text())
    final_steady = None
    if (Path(rl) / "final_model.zip").exists():
        final_model, _ = load_run(rl, which="final")
        final_steady = steady_figures(rollout(final_model, make_env(cfg, wingbeats), seed=0))
    if opt_gait is not None:
        opt = opt_gait
        opt_label = f"optimizer ({optimizer.name})"
    else:
        opt = eng.ref_gait
        opt_label = f"published gait ({opt.name}, paper Table 1/3)"
    L = orbit_figures(insect, learned, "learned")
    O = orbit_figures(insect, opt, opt_label)
    rec = recovery(model, cfg, learned, L["v0_orbit"], opt, O["v0_orbit"], insect)
    pol = (polish(insect, eng.x_f, eng.abdomen, learned, polish_maxiter) if polish_maxiter > 0
           else {"status": "skipped", "reason": "--polish-maxiter 0"})
    files = plots(out, insect, [("learned", learned, L["v0_orbit"]), (opt_label, opt, O["v0_orbit"])],
                  ev["per_wingbeat"], rec)
    summary_file = Path(rl) / "train_summary.json"
    res = {"env_id": cfg["env_id"], "algo": cfg["algo"], "seed": cfg.get("seed"), "abdomen": bool(eng.abdomen),
           "model_file": ev["model_file"], "model_note": ev["model_note"],
           "env_kwargs": cfg.get("env_kwargs") or {}, "run": str(rl),
           "train_summary": json.loads(summary_file.read_text()) if summary_file.exists() else None,
           "learned": L, "yardstick": O, "steady": ev["steady"], "steady_final_model": final_steady,
           "learned_gait_orbit": ev.get("learned_gait_orbit"),
           "closed_loop": ev.get("closed_loop"), "recovery": rec, "polish_from_learned": pol, "figures": files,
           "J_ratio_learned_to_yardstick": L["J"] / O["J"], "flapgym_version": flapgym.__version__}
    (out / "compare.json").write_text(json.dumps(res, indent=2))
    s = ev["steady"]
    md = [
        f"# Learned gait vs {opt_label}: {cfg['env_id']} ({cfg['algo'].upper()}, seed {cfg['seed']})",
        "",
        "Figures on each gait's exact periodic orbit (Newton shooting) unless marked closed loop.",
        "",
        "| quantity | learned (agent) | " + opt_label + " |",
        "|---|---|---|",
        f"| J (eq 19, 1001 samples) | {L['J']:.5g} | {O['J']:.5g} |",
        f"| J ratio learned / yardstick | {L['J'] / O['J']:.4f} | 1 |",
        f"| mean power (W, 3 wingbeats) | {L['mean_power']:.5g} | {O['mean_power']:.5g} |",
        f"| mean energy (J, eq 20) | {L['mean_energy']:.5g} | {O['mean_energy']:.5g} |",
        f"| orbit residual dx (m) | {_fmt(L['dx'], '{:.2e}')} | {_fmt(O['dx'], '{:.2e}')} |",
        f"| orbit residual dv (m/s) | {_fmt(L['dv'], '{:.2e}')} | {_fmt(O['dv'], '{:.2e}')} |",
        f"| open-loop velocity multipliers abs(rho) | {_mult(L['velocity_multipliers'])} | {_mult(O['velocity_multipliers'])} |",
        f"| slowest exponent (1/s) | {_fmt(L['slowest_exponent'])} | {_fmt(O['slowest_exponent'])} |",
        f"| closed loop: J per wingbeat (last 10) | {s['J_mean']:.5g} | - |",
        f"| closed loop: max abs(dv) per wingbeat (last 10, m/s) | {s['dv_max']:.2e} | - |",
        f"| closed loop: max position drift per wingbeat (m) | {s['position_drift_per_wingbeat_max']:.2e} | - |",
        f"| closed loop: final position error (m) | {s['position_error_final']:.3g} | - |",
        *([f"| final model (not the best): closed-loop J per wingbeat, max abs(dv) (m/s), position error (m) | "
           f"{final_steady['J_mean']:.5g}, {final_steady['dv_max']:.2e}, {final_steady['position_error_final']:.3g}"
           f" | - |"] if final_steady else []),
        f"| closed-loop multipliers: spectral radius apart from the lateral position (exactly 1) | "
        f"{_fmt((ev.get('closed_loop') or {}).get('spectral_radius_excluding_lateral_position'))} | - |",
        f"| abdomen undulation amplitude theta_Am (deg) | {np.degrees(L['gait']['theta_Am']):.2f} | {np.degrees(O['gait']['theta_Am']):.2f} |",
        "",
        "The optimizer's local search (SLSQP, flapgym.baselines) started from the learned gait: "
        + (f"J {pol['J']:.5g} ({pol['J'] / O['J']:.4f} x the yardstick), feasible {pol['feasible']}, "
           f"{pol['iterations']} iterations, {pol['wall_s']:.1f} s."
           if pol.get("J") else f"{pol.get('status')}: {pol.get('reason')}"),
        "",
        f"Recovery from a velocity kick of {KICK.tolist()} m/s, |v - v*| (m/s) per wingbeat:",
        "",
        "| wingbeat | agent (closed loop) | yardstick gait (open loop) |",
        "|---|---|---|",
    ]
    for k in range(0, min(len(rec["closed_loop_agent"]), len(rec["open_loop_gait"])), 2):
        md.append(f"| {k} | {rec['closed_loop_agent'][k]:.2e} | {rec['open_loop_gait'][k]:.2e} |")
    md += ["", *[f"![{f}]({f})" for f in files], ""]
    (out / "compare.md").write_text("\n".join(md))
    return res


MAX_POLISH = 10000


def main(argv=None) -> int:
    from evaluate import MAX_WINGBEATS, MIN_WINGBEATS

    from flapgym.cli import run_guarded, script_parser

    p = script_parser("compare.py", __doc__.split("\n\n")[0])
    p.add_argument("--rl", type=Path, required=True, help="training run folder")
    p.add_argument("--optimizer", type=Path, default=None, help="gait YAML from flapgym optimize (default: published gait)")
    p.add_argument("--out", type=Path, required=True, help="output folder (everything is written inside it)")
    p.add_argument("--wingbeats", type=int, default=60,
                   help=f"wingbeats of the rollout, {MIN_WINGBEATS} to {MAX_WINGBEATS} (default 60)")
    p.add_argument("--polish-maxiter", type=int, default=150,
                   help=f"SLSQP iterations of the optimizer's local search from the learned gait, 0 (skip) to "
                        f"{MAX_POLISH} (default 150)")
    a = p.parse_args(argv)
    return run_guarded("compare.py", _main, a)


def _main(a) -> int:
    from flapgym.cli._checks import check_int
    from flapgym.model.gait import load_gait

    check_int("--polish-maxiter", a.polish_maxiter, 0, MAX_POLISH)
    check_common(a.rl, a.out, a.wingbeats, run_flag="--rl")
    if a.optimizer is not None:
        load_gait(a.optimizer)
    res = compare(a.rl, a.out, a.optimizer, a.wingbeats, a.polish_maxiter)
    print(f"wrote {a.out / 'compare.md'}; J learned/yardstick = {res['J_ratio_learned_to_yardstick']:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
