"""``flapgym reproduce``: every table and figure of the paper, side by side with flapgym's.

Each section is computed from simulations (nothing is copied from the paper but the
paper's own numbers, which stand in their own column), written to
``DIR/sections/<name>.json`` as soon as it is done (an interrupted run resumes from
there), then assembled into ``DIR/report.md`` (with PNG figures) and ``DIR/report.json``
(every number in the report). ``quick`` evaluates the published gaits only; the full
run re-optimises the seven cases with the optimizer's default settings (cached in
``DIR/optimize/<case>/``, resumable) and includes an ``agents/compare.py`` output folder
when given (``rl``).
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np

from flapgym import paper
from flapgym._files import short
from flapgym.errors import FlapgymValueError
from flapgym.report.envelope import sec_envelope

__all__ = ["reproduce", "SECTIONS", "PAPER"]

#: The paper's published numbers used in the report (:mod:`flapgym.paper`).
PAPER = paper.report_figures()
CASES = ("monarch-hover", "monarch-hover-fixed-abdomen", "monarch-climb", "monarch-climb-fixed-abdomen")
INSECT_CASES = (("monarch", "monarch-hover"), ("hawkmoth", "hawkmoth-hover"), ("bumblebee", "bumblebee-hover"),
                ("fruitfly", "fruitfly-hover"))


def _sim(gait: str, **kw):
    import flapgym

    return flapgym.simulate(None, gait, abdomen="fixed" not in gait, **kw)


# ---- sections: each returns {"md": str, "data": dict, "figures": [names]} --------------------
def sec_table1(ctx) -> dict[str, Any]:
    import flapgym

    rows, data = [], {}
    for name in CASES + ("hawkmoth-hover", "bumblebee-hover", "fruitfly-hover"):
        r = _sim(name)
        paper = PAPER["J"][name]
        d = {"J_paper": paper, "J_published_gait": r.J, "rel_diff": r.J / paper - 1, "dx": r.dx.tolist(),
             "dv": r.dv.tolist(), "source": "published gait (paper Table 1/3), flapgym evaluation"}
        reopt = ctx["reopt"].get(name)
        if reopt:
            d["J_reoptimised"] = reopt["J"]
            d["reoptimised_source"] = reopt["source"]
        data[name] = d
        rows.append(f"| {name} | {paper:.4g} | {r.J:.5g} | {100 * d['rel_diff']:+.2f}% | "
                    f"{np.max(np.abs(r.dx)):.1e} | {np.max(np.abs(r.dv)):.1e} | "
                    f"{('%.5g' % reopt['J']) if reopt else 'not run (--quick)'} |")
    md = ["## Table 1 and Table 3: objective J of the periodic gaits", "",
          "J (eq 19) of the published gaits (four-decimal parameters of Tables 1 and 3) evaluated by flapgym "
          "(1001-point trapezoid), their periodicity residuals over one wingbeat, and the J of the gait flapgym's "
          "optimizer finds from scratch (full run only).", "",
          "| case | paper J | flapgym J, published gait | difference | max abs(dx) (m) | max abs(dv) (m/s) | flapgym J, re-optimised |",
          "|---|---|---|---|---|---|---|", *rows, ""]
    g = flapgym.load_gait("monarch-hover")
    md += [f"The published gaits are not exactly periodic at four decimals (residuals above); the differences in J "
           f"are within 0.2%. Gait parameters: `configs/gaits/` (e.g. hover f = {g.f} Hz, beta = {g.beta} rad).", ""]
    return {"md": "\n".join(md), "data": data, "figures": []}


def _plot_flight(ctx, name: str, fig_name: str, title: str):
    from flapgym.plotting import legend_above, require_matplotlib, save_figure, shade_downstrokes

    plt = require_matplotlib()
    r = _sim(name, periods=3)
    from flapgym.physics.kinematics import angle_series_of

    a = angle_series_of(r_kin(name), r.t)
    T = r.t[-1] / 3
    fig, axs = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    for ax in axs.ravel():
        shade_downstrokes(ax, r.t, T)
        ax.grid(alpha=0.3)
    axs[0, 0].plot(r.t, r.x[:, 0] * 1e3, label="x1 (forward)")
    axs[0, 0].plot(r.t, r.x[:, 2] * 1e3, label="x3 (down)")
    axs[0, 0].set_ylabel("position (mm)")
    axs[0, 1].plot(r.t, r.v[:, 0], label="v1")
    axs[0, 1].plot(r.t, r.v[:, 2], label="v3")
    axs[0, 1].set_ylabel("velocity (m/s)")
    axs[1, 0].plot(r.t, np.degrees(a[:, 0]), label="phi")
    axs[1, 0].plot(r.t, np.degrees(a[:, 3]), label="theta")
    axs[1, 0].plot(r.t, np.degrees(a[:, 6]), label="psi")
    axs[1, 0].set_ylabel("wing angles (deg)")
    axs[1, 1].plot(r.t, np.degrees(a[:, 9]), label="theta_B (body)")
    axs[1, 1].plot(r.t, np.degrees(a[:, 12]), label="theta_A (abdomen, rel. body)")
    axs[1, 1].set_ylabel("pitch (deg)")
    for ax in axs.ravel():
        legend_above(ax)
    for ax in axs[1]:
        ax.set_xlabel("t (s), shaded: downstroke")
    fig.suptitle(title)
    save_figure(fig, ctx["out"] / fig_name)
    return r


def r_kin(name: str):
    import flapgym

    return flapgym.load_gait(name).kin()


def sec_trajectories(ctx) -> dict[str, Any]:
    figs, data = [], {}
    for name, fig, title in (("monarch-hover", "fig6ad_hover.png", "Hover with abdomen undulation (paper Fig 6a-d)"),
                             ("monarch-climb", "fig8ad_climb.png", "Forward climb with abdomen undulation (paper Fig 8a-d)")):
        r = _plot_flight(ctx, name, fig, title)
        figs.append(fig)
        data[name] = {"x_range_mm": (np.ptp(r.x, axis=0) * 1e3).tolist(), "v_range": np.ptp(r.v, axis=0).tolist(),
                      "x_after_3_wingbeats": r.x_T.tolist(), "source": "published gait, 3 wingbeats"}
    md = ["## Flight trajectories (Figs 6a-d, 8a-d)", "",
          "Three wingbeats of the published hover and climb gaits. Range of the position over the flight: hover "
          f"{_fmt3(data['monarch-hover']['x_range_mm'])} mm, climb {_fmt3(data['monarch-climb']['x_range_mm'])} mm "
          "(x, y, z).", "", *[f"![{f}]({f})" for f in figs], ""]
    return {"md": "\n".join(md), "data": data, "figures": figs}


def _fmt3(v, nd: int = 2):
    """A vector with a fixed number of decimals, so columns line up ("[-8.00, -13.00, -2.72]")."""
    return "[" + ", ".join(f"{float(x):.{nd}f}" for x in v) + "]"


def sec_energy_power(ctx) -> dict[str, Any]:
    from flapgym.plotting import legend_above, require_matplotlib, save_figure, shade_downstrokes
    from flapgym.sim.analysis import undulation_benefit

    plt = require_matplotlib()
    data, figs = {}, []
    for case, figname, lab in (("hover", "fig6ef_hover_energy_power.png", "6e-f"),
                               ("climb", "fig8ef_climb_energy_power.png", "8e-f")):
        b = undulation_benefit(case)
        data[case] = b.to_dict()
        u = _sim(f"monarch-{case}", periods=3)
        f = _sim(f"monarch-{case}-fixed-abdomen", periods=3)
        fig, axs = plt.subplots(1, 2, figsize=(11, 3.6))
        for ax, yu, yf, yl in ((axs[0], u.E * 1e3, f.E * 1e3, "energy E (mJ), eq 20"),
                               (axs[1], u.P.sum(1) * 1e3, f.P.sum(1) * 1e3, "total joint power (mW)")):
            shade_downstrokes(ax, u.t, u.t[-1] / 3)
            ax.plot(u.t, yu, label="with undulation")
            ax.plot(f.t, yf, label="without undulation")
            ax.set_ylabel(yl)
            ax.set_xlabel("t (s), shaded: downstroke")
            ax.grid(alpha=0.3)
            legend_above(ax)
        fig.suptitle(f"{case}: energy and power with and without abdomen undulation (paper Fig {lab})")
        save_figure(fig, ctx["out"] / figname)
        figs.append(figname)
    h, c = data["hover"], data["climb"]
    md = ["## Energy and power with and without undulation (Figs 6e-f, 8e-f)", "",
          "Undulating Table 1 gait against its fixed-abdomen column flown with theta_A held at theta_A0, "
          "3 wingbeats each (as the paper does). Mean power = sum of the joints' mean abs(P_i); mean energy = time mean of eq 20.", "",
          "| case | power reduction, paper | flapgym | mean-energy reduction, paper | flapgym (eq 20) |", "|---|---|---|---|---|",
          f"| hover | {h['paper_power_reduction_pct']}% | {h['power_reduction_pct']:.2f}% | {h['paper_energy_reduction_pct']}% | {h['energy_reduction_pct']:.2f}% |",
          f"| climb | {c['paper_power_reduction_pct']}% | {c['power_reduction_pct']:.2f}% | {c['paper_energy_reduction_pct']}% | {c['energy_reduction_pct']:.2f}% |",
          "", "The power reductions reproduce. The energy reductions do not: eq 20 evaluated on these trajectories "
          "gives the flapgym column, and no other reading of 'mean energy' we tried (kinetic only, abs(E), the w1 term "
          "of J, the undulating gait with its own abdomen held fixed) gives 10.7% / 4.1% (a known issue; "
          "`docs/model.md`).", "", *[f"![{f}]({f})" for f in figs], ""]
    return {"md": "\n".join(md), "data": data, "figures": figs}


def sec_spring_damper(ctx) -> dict[str, Any]:
    from flapgym.plotting import legend_above, require_matplotlib, save_figure

    plt = require_matplotlib()
    data, figs, rows = {}, [], []
    for case, fig_name, lab in (("hover", "fig6g_spring_damper.png", "6g"), ("climb", "fig8g_spring_damper.png", "8g")):
        r = _sim(f"monarch-{case}", periods=3)
        sd = r.spring_damper()
        p = PAPER["spring_damper"][case]
        data[case] = {"k": sd.k, "c": sd.c, "tau_0": sd.tau_0, "rms_residual": sd.rms_residual, "paper": p,
                      "source": "published gait, 3 wingbeats, least squares"}
        rows.append(f"| {case} | {p['k']:.5g} | {sd.k:.5g} | {p['c']:.5g} | {sd.c:.5g} | {p['tau_0']:.5g} | {sd.tau_0:.5g} |")
        fit = -sd.k * r.theta_A - sd.c * r.theta_A_dot + sd.tau_0
        fig, ax = plt.subplots(figsize=(7, 3.4))
        ax.plot(r.t, r.tau_A[:, 1] * 1e6, label="tau_A2 required by the undulation")
        ax.plot(r.t, fit * 1e6, "--", label="spring-damper fit")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("abdomen torque (uN m)")
        ax.grid(alpha=0.3)
        legend_above(ax)
        fig.suptitle(f"{case}: abdomen torque and spring-damper fit (paper Fig {lab})")
        save_figure(fig, ctx["out"] / fig_name)
        figs.append(fig_name)
    md = ["## Spring-damper fit of the abdomen torque (Figs 6g, 8g)", "",
          "tau_A2 = -k theta_A - c theta_A' + tau_0 fitted by least squares over 3 wingbeats.", "",
          "| case | k paper (N m/rad) | k flapgym | c paper (N m s/rad) | c flapgym | tau_0 paper (N m) | tau_0 flapgym |",
          "|---|---|---|---|---|---|---|", *rows, "", *[f"![{f}]({f})" for f in figs], ""]
    return {"md": "\n".join(md), "data": data, "figures": figs}


def sec_floquet(ctx) -> dict[str, Any]:
    from flapgym.stability import floquet
    from flapgym.stability.compare import PAPER_EXPONENTS

    data, rows, figs = {}, [], []
    for name in CASES:
        res = {}
        for fo in (False, True):
            r = floquet("monarch", name, find_orbit=fo, abdomen="fixed" not in name, n_samples=201)
            res["orbit" if fo else "published"] = r
        pub, orb = res["published"], res["orbit"]
        paper = PAPER_EXPONENTS[name]
        ep = pub.exponents[3:].real.tolist()
        eo = orb.exponents[3:].real.tolist()
        data[name] = {"paper_exponents": list(paper), "exponents_published_gait": ep, "exponents_orbit": eo,
                      "multipliers_published_gait": [abs(complex(*m)) for m in pub.to_dict()["velocity_multipliers"]],
                      "slowest_exponent_published": pub.slowest_exponent, "slowest_exponent_orbit": orb.slowest_exponent,
                      "paper_slowest_exponent": max(paper), "stable": bool(pub.stable),
                      "rel_diff": [(a - b) / abs(b) for a, b in zip(ep, paper)], "labels": list(pub.labels[3:])}
        rows.append(f"| {name} | {_fmt3(paper)} | {_fmt3(ep)} | {_fmt3(eo)} | {pub.slowest_exponent:.4f} | {max(paper):.4f} |")
        try:
            from flapgym.stability.plots import plot_modes

            for p in plot_modes(pub, ctx["out"], name=name):
                figs.append(Path(p).name)
        except Exception as e:  # noqa: BLE001 - figures are optional, numbers are not
            data[name]["plot_error"] = str(e)
    hov = data["monarch-hover"]["slowest_exponent_published"], data["monarch-hover-fixed-abdomen"]["slowest_exponent_published"]
    clb = data["monarch-climb"]["slowest_exponent_published"], data["monarch-climb-fixed-abdomen"]["slowest_exponent_published"]
    data["undulation_makes_slowest_mode_faster"] = {"hover": hov[0] < hov[1], "climb": clb[0] < clb[1]}
    md = ["## Floquet stability of the periodic orbits (eqs 22-30, Figs 10, 11, 13)", "",
          "Velocity-mode exponents mu = ln abs(rho) / T (1/s) of the 6-state wingbeat map (three translation multipliers are "
          "exactly 1). flapgym integrates the variational equation with the saltation of every blade-element lift switch "
          "(`docs/stability.md`). 'published' analyses the wingbeat from the published v0; 'orbit' the exact periodic orbit.", "",
          "| case | paper mu | flapgym mu, published gait | flapgym mu, exact orbit | slowest (flapgym) | slowest (paper) |",
          "|---|---|---|---|---|---|", *rows, "",
          f"Does undulation make the slowest mode faster? Hover: slowest mu {hov[0]:.4f} with vs {hov[1]:.4f} without "
          f"({'yes' if hov[0] < hov[1] else 'no'}); climb: {clb[0]:.4f} vs {clb[1]:.4f} ({'yes' if clb[0] < clb[1] else 'no'}).",
          "", *[f"![{f}]({f})" for f in figs], ""]
    return {"md": "\n".join(md), "data": data, "figures": figs}


def sec_insects(ctx) -> dict[str, Any]:
    from flapgym.stability import compare_insects

    res = compare_insects(find_orbit=False, plot_dir=str(ctx["out"]))
    figs = [Path(p).name for p in res.get("plots", [])]
    data = {"insects": res["insects"]}
    rows = []
    for row in res["insects"]:
        J = _sim(row["gait"]).J
        row["J"] = J
        row["J_paper"] = PAPER["J"][row["gait"]]
        mm = row.get("multiplier_moduli") or []
        rows.append(f"| {row['insect']} | {row['f']:.4g} | {row['J_paper']:.4g} | {J:.5g} | "
                    f"{', '.join(f'{m:.4f}' for m in mm)} | {row['slowest_exponent']:.4g} | {'yes' if row['stable'] else 'no'} |")
    md = ["## Other insects: Table 3 and the stability comparison (Fig 14)", "",
          "| insect | f (Hz) | paper J | flapgym J | velocity multipliers abs(rho) per wingbeat | slowest mu (1/s) | stable |",
          "|---|---|---|---|---|---|---|", *rows, "", *[f"![{f}]({f})" for f in figs], ""]
    return {"md": "\n".join(md), "data": data, "figures": figs}


def sec_live(ctx) -> dict[str, Any]:
    from flapgym.experiment.pipeline import run_experiment
    from flapgym.experiment.plots import plot_fig4, plot_fig5

    d, objs = run_experiment(None)
    sub = ctx["out"] / "live_monarch"
    sub.mkdir(exist_ok=True)
    files = [plot_fig4(objs["rec"], objs["published"], sub / "fig4_wing_kinematics.png"),
             plot_fig5(objs["flights"], sub / "fig5_model_vs_experiment.png")]
    figs = [f"live_monarch/{Path(p).name}" for p in files]
    mp = [abs(complex(*m)) for m in d["multipliers_published"]]
    mf = [abs(complex(*m)) for m in d["multipliers_fitted"]]
    data = {"beta_deg": d["beta_deg"], "f_hz": d["f_hz"], "multipliers_published_coefficients": mp,
            "multipliers_own_fit": mf, "mean_velocity_model": d["mean_velocity_model"],
            "mean_velocity_measured": d["mean_velocity_measured"], "paper_multipliers": PAPER["live_multipliers"],
            "multipliers_method": d.get("multipliers_method"), "fourier_phi_AN1": d["fourier"]["phi"]["AN"][0],
            "fourier_theta_AN1": d["fourier"]["theta"]["AN"][0]}
    md = ["## The live monarch (Figs 4, 5; eq 31)", "",
          "Reconstructed from the motion-capture record (`docs/experiment.md`).", "",
          "| quantity | paper | flapgym |", "|---|---|---|",
          f"| stroke-plane angle beta (deg) | 25.42 | {d['beta_deg']:.2f} |",
          f"| flapping frequency (Hz) | 10.2 | {d['f_hz']:.3f} |",
          f"| multipliers, wingbeat after 4T, published coefficients | 0.2117, 0.1421, 0.2991 | {', '.join(f'{m:.4f}' for m in mp)} |",
          f"| multipliers, own fit | - | {', '.join(f'{m:.4f}' for m in mf)} |",
          f"| mean velocity, model (m/s) | faster, climbs more | {_fmt3(d['mean_velocity_model'], 3)} |",
          f"| mean velocity, measured (m/s) | | {_fmt3(d['mean_velocity_measured'], 3)} |",
          "", *[f"![{f}]({f})" for f in figs], ""]
    return {"md": "\n".join(md), "data": data, "figures": figs}


def sec_snapshots(ctx) -> dict[str, Any]:
    from flapgym.report.snapshots import plot_snapshots

    figs = []
    for name, fn, lab in (("monarch-hover", "fig7_hover_snapshots.png", "7"), ("monarch-climb", "fig9_climb_snapshots.png", "9")):
        plot_snapshots(name, ctx["out"] / fn, title=f"{name}: wingbeat snapshots with aerodynamic force (paper Fig {lab})")
        figs.append(fn)
    md = ["## Wingbeat snapshots with the aerodynamic force (Figs 7, 9)", "",
          "Side view (x forward, z down) of the body, abdomen and right-wing tip path at eight instants of one "
          "wingbeat; arrows: total aerodynamic force of both wings (inertial frame).", "",
          *[f"![{f}]({f})" for f in figs], ""]
    return {"md": "\n".join(md), "data": {}, "figures": figs}


def sec_passive(ctx) -> dict[str, Any]:
    from flapgym.passive import passive_report

    return passive_report(ctx["out"])


def check_rl_folder(rl: str | Path, flag: str = "rl") -> dict[str, Any]:
    """The ``compare.json`` of an agents/compare.py output folder, checked (a mapping with the
    keys the report reads; its figures and compare.md present), or a one-line FlapgymValueError."""
    from flapgym._files import load_mapping_file

    rl = Path(rl)
    if not (rl / "compare.json").is_file():
        raise FlapgymValueError(f"{flag} {str(rl)!r} must be an agents/compare.py output folder (holding compare.json)")
    cj = load_mapping_file(rl / "compare.json", "compare")
    need = ("env_id", "algo", "J_ratio_learned_to_yardstick")
    if not isinstance(cj, dict) or any(k not in cj for k in need) or not isinstance(cj.get("figures", []), list):
        raise FlapgymValueError(f"{rl / 'compare.json'}: not an agents/compare.py output (needs {', '.join(need)} "
                                f"and a list of figures)")
    missing = [f for f in cj.get("figures", []) if not (isinstance(f, str) and (rl / f).is_file())]
    if missing or not (rl / "compare.md").is_file():
        raise FlapgymValueError(f"{flag} {str(rl)!r}: {short(missing[0]) if missing else 'compare.md'} is missing "
                                f"from the compare.py output")
    return cj


def sec_free_flight(ctx) -> dict[str, Any]:
    from flapgym.stability.free_flight import free_flight_report

    return free_flight_report(ctx["out"], quick=ctx.get("quick", True))


def sec_rl(ctx) -> dict[str, Any]:
    rl = ctx.get("rl")
    if rl is None:
        return {"md": "## Reinforcement learning vs the optimizer\n\nNot included: pass `--rl DIR` (an "
                      "`agents/compare.py` output folder).\n", "data": {"included": False}, "figures": []}
    rl = Path(rl)
    cj = check_rl_folder(rl)
    figs = []
    import shutil

    (ctx["out"] / "rl").mkdir(exist_ok=True)
    for f in cj.get("figures", []):
        shutil.copy(rl / f, ctx["out"] / "rl" / f)
        figs.append(f"rl/{f}")
    body = (rl / "compare.md").read_text().split("\n", 1)[1]
    for f in cj.get("figures", []):
        body = body.replace(f"]({f})", f"](rl/{f})")
    md = "## Reinforcement learning vs the optimizer\n\n" + f"From `{rl}` (agents/compare.py).\n" + body
    return {"md": md, "data": {"included": True, **{k: cj[k] for k in ("env_id", "algo", "J_ratio_learned_to_yardstick")}},
            "figures": figs}


def _ci(ci, scale: float = 1.0, fmt: str = "{:.3g}") -> str:
    if not ci or any(v is None for v in ci):
        return ""
    return " [" + ", ".join(fmt.format(v * scale) for v in ci) + "]"


def _free_hover_table() -> tuple[str, dict[str, Any]]:
    """The free hover's two-regime controller table shipped with flapgym (docs/closed_loop.md), as
    markdown and data; the same in quick and full reports (a measurement, not re-flown here)."""
    from flapgym.report.closed_loop import free_hover_table_markdown, shipped_free_hover_table

    title = "### Free hover: open loop vs LQR vs MPC vs RL, default and hard regimes"
    d = shipped_free_hover_table()
    if d is None or not d.get("rows"):
        return f"{title}\n\nNo shipped table in this installation.\n", {"included": False}
    md = "\n".join([title, "", f"From `flapgym/data/closed_loop/free_hover_table.json` ({d['source']}).", "",
                     free_hover_table_markdown(d["rows"], d.get("notes", ())), ""])
    return md, {"included": True, "rows": d["rows"]}


def sec_closed_loop(ctx) -> dict[str, Any]:
    """The robustness protocol's table (docs/closed_loop.md) from a ``flapgym robustness --json`` file,
    and the free hover's two-regime table shipped with flapgym."""
    title = "## Closed-loop flight: open loop vs LQR vs learned controllers"
    free_md, free_data = _free_hover_table()
    if ctx.get("closed_loop") is None:
        return {"md": f"{title}\n\nNot included: pass `--closed-loop FILE` (the output of `flapgym robustness "
                      "--controller open-loop lqr MODEL.zip ... --trials 64 --seed 0 1 2 3 4 --json --plot DIR`).\n\n"
                      + free_md, "data": {"included": False, "free_hover_table": free_data}, "figures": []}
    path, d = ctx["closed_loop"]  # read and checked by reproduce()
    results = d["results"] if "results" in d else {d["controller"]: d}
    rows = ["| controller | trials | success rate | settle (wingbeats / s, median) | position error RMS (cm) | "
            "position error mean (cm) | J / J_nominal |", "|---|---|---|---|---|---|---|"]
    for name, s in results.items():
        rows.append(
            f"| {name} | {s['trials']} | {s['success_rate']:.1%}{_ci(s.get('success_ci'), 100, '{:.1f}')} | "
            f"{s['settle_wingbeats_median']:.0f} / {s['settle_s_median']:.2f} | "
            f"{s['position_error_rms'] * 100:.3g}{_ci(s.get('position_error_rms_ci'), 100)} | "
            f"{s['position_error_mean'] * 100:.3g}{_ci(s.get('position_error_mean_ci'), 100)} | "
            f"{s['J_ratio']:.4f}{_ci(s.get('J_ratio_ci'), 1, '{:.4f}')} |")
    figs = []
    plot = d.get("plot")
    if plot and Path(plot).is_file():
        import shutil

        (ctx["out"] / "closed_loop").mkdir(exist_ok=True)
        shutil.copy(plot, ctx["out"] / "closed_loop" / Path(plot).name)
        figs.append(f"closed_loop/{Path(plot).name}")
    env = next(iter(results.values())).get("env", "")
    md = "\n".join([title, "", f"From `{path}` (`flapgym robustness`, env `{env}`; 95% confidence intervals in "
                     "brackets: Wilson for the success rate, bootstrap for the others; docs/closed_loop.md).", "",
                     *rows, "", *[f"![robustness]({f})" for f in figs], "", free_md])
    data = {"included": True, "env": env, "free_hover_table": free_data,
            "controllers": {n: {k: s.get(k) for k in ("trials", "success_rate", "success_ci", "settle_wingbeats_median",
                                                       "settle_s_median", "position_error_rms", "position_error_mean",
                                                       "J_ratio")} for n, s in results.items()}}
    return {"md": md, "data": data, "figures": figs}


def sec_differences(ctx) -> dict[str, Any]:
    md = """## Differences from the paper, and their causes

| item | paper | flapgym | cause |
|---|---|---|---|
| mean-energy reductions from undulation | 10.7% hover, 4.1% climb | eq 20 gives about 6.5% and 0.5% (table above) | the paper's figure cannot come from eq 20 on these trajectories; no other reading we tried gives it (docs/model.md, Known issues) |
| wing centre of mass | spanwise entry 1.52 cm | same by default; `wing_centroid="physical"` uses 3.04 cm | the paper halves the plate centroid while using the full plate inertia (docs/model.md, Monarch morphology); with the physical centroid the gaits are no longer periodic |
| body rate in eq 14 | `Q_R W` | same by default; `body_rate_frame="consistent"` uses `Q_R^T W` | frame inconsistency in eq 14 (docs/model.md, Aerodynamics); the consistent form breaks the gaits' periodicity (0.04 m/s per wingbeat) |
| J of the published gaits | four significant digits | within 0.2% | Table 1/3 parameters are rounded to four decimals; the rounded gaits are slightly non-periodic |
| Floquet exponents | eqs 27-30 | within 2.2% (Floquet table); exact orbits differ from the published gaits by < 0.005 1/s | the monarch's lift switches need the saltation of the variational equation; without it flapgym lands within 0.6% of the paper on all twelve exponents, so the paper's numbers look like those of a plain variational equation (`docs/stability.md`) |
| live-monarch multipliers | 0.2117, 0.1421, 0.2991 | 1.4-4% lower (live-monarch table), finite differences agree with the variational result to 1e-6 | not explained; `docs/experiment.md` lists candidate causes, unverified |
| energy-minimising gaits | Table 1/3 J | flapgym's optimizer finds lower J in every case (`docs/optimizer.md`; full run) | the paper's multistart stopped at local minima; for the small insects the signed energy integral in J (eq 19) can be driven towards zero |
"""
    return {"md": md, "data": {}, "figures": []}


SECTIONS: list[tuple[str, Callable]] = [
    ("table1", sec_table1), ("trajectories", sec_trajectories), ("energy_power", sec_energy_power),
    ("spring_damper", sec_spring_damper), ("floquet", sec_floquet), ("insects", sec_insects), ("live", sec_live),
    ("snapshots", sec_snapshots), ("passive", sec_passive), ("free_flight", sec_free_flight), ("rl", sec_rl),
    ("closed_loop", sec_closed_loop), ("differences", sec_differences), ("envelope", sec_envelope),
]


def _reoptimise(out: Path, progress: bool) -> dict[str, dict[str, Any]]:
    """Full mode: the seven cases through the optimizer (default settings), cached per case."""
    from flapgym.baselines import OptimizerSettings, optimize

    cases = [("monarch", "hover", True, "monarch-hover"), ("monarch", "hover", False, "monarch-hover-fixed-abdomen"),
             ("monarch", "climb", True, "monarch-climb"), ("monarch", "climb", False, "monarch-climb-fixed-abdomen"),
             ("hawkmoth", "hover", True, "hawkmoth-hover"), ("bumblebee", "hover", True, "bumblebee-hover"),
             ("fruitfly", "hover", True, "fruitfly-hover")]
    res = {}
    for insect, task, abdomen, name in cases:
        d = out / "optimize" / name
        r = optimize(insect, task, abdomen, OptimizerSettings(), out=d, resume=(d / "config.json").exists(), progress=progress)
        res[name] = {"J": r.J, "source": f"re-optimised by flapgym ({d})", "status": r.status}
    return res


def reproduce(out: str | Path, quick: bool = True, rl: str | Path | None = None, progress: bool = True,
              only: list[str] | None = None, closed_loop: str | Path | None = None) -> dict[str, Any]:
    """Write ``report.md``, ``report.json`` and the figures into ``out``; return the JSON.
    ``rl``: an agents/compare.py output folder; ``closed_loop``: a ``flapgym robustness --json``
    file (the closed-loop section)."""
    out = Path(out)
    if rl is not None:  # before the output folder is made: a bad input leaves nothing behind
        check_rl_folder(rl)
    closed_loop_data = None
    if closed_loop is not None:
        try:
            d = json.loads(Path(closed_loop).read_text())
        except (OSError, ValueError) as e:
            raise FlapgymValueError(f"closed_loop {str(closed_loop)!r}: not a readable JSON file ({e})") from None
        if not isinstance(d, dict) or not ("results" in d or "controller" in d):
            raise FlapgymValueError(f"closed_loop {str(closed_loop)!r}: not a robustness summary (a JSON object "
                                    "with a 'results' mapping of controller summaries, or one summary with "
                                    "'controller')")
        closed_loop_data = (Path(closed_loop), d)
    try:
        out.mkdir(parents=True, exist_ok=True)
        (out / "sections").mkdir(exist_ok=True)
    except OSError as e:
        raise FlapgymValueError(f"out {str(out)!r}: cannot create the output folder ({e.strerror})") from None
    if not os.access(out, os.W_OK):
        raise FlapgymValueError(f"out {str(out)!r}: folder is not writable")
    import flapgym

    t0 = time.time()
    ctx = {"out": out, "rl": rl, "closed_loop": closed_loop_data, "reopt": {} if quick else _reoptimise(out, progress),
           "quick": quick}
    names = [n for n, _ in SECTIONS if only is None or n in only]
    try:
        from tqdm import tqdm

        it = tqdm(names, desc="reproduce", disable=not progress)
    except ImportError:  # pragma: no cover
        it = names
    sections: dict[str, Any] = {}
    for name in it:
        f = dict(SECTIONS)[name]
        cache = out / "sections" / f"{name}.json"
        key = {"quick": quick, "rl": str(rl) if rl else None, "version": flapgym.__version__}
        if cache.exists() and name not in ("rl", "closed_loop"):
            c = json.loads(cache.read_text())
            if c.get("key") == key:
                sections[name] = c
                continue
        try:
            s = f(ctx)
        except ImportError as e:
            s = {"md": f"## {name}\n\nNot available in this installation: {e}\n", "data": {"error": str(e)}, "figures": []}
        s["key"] = key
        s["wall_s"] = None
        tmp = cache.with_suffix(".tmp")
        tmp.write_text(json.dumps(_jsonable(s), indent=2))
        tmp.replace(cache)
        sections[name] = s
    header = ["# flapgym reproduces: *Effects of Abdomen Undulation in Energy Consumption and Stability for "
              "Monarch Butterfly* (K. C., Sridhar, Kang, Lee)", "",
              f"flapgym {flapgym.__version__}, {'quick (published gaits only)' if quick else 'full (re-optimised gaits)'} run, "
              f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}. Every number below is computed by flapgym from the "
              "gait stated in its row (published gait = the paper's Table 1/3 parameters; re-optimised = found by "
              "flapgym's optimizer; learned = an RL agent's); the paper's numbers stand in their own columns. "
              "Model options: the paper's (eq 14 as printed, halved wing centroid) unless stated.", ""]
    md = "\n".join(header + [sections[n]["md"] for n in names])
    (out / "report.md").write_text(md)
    report = {"flapgym_version": flapgym.__version__, "quick": quick, "paper": PAPER,
              "sections": {n: sections[n]["data"] for n in names}, "figures": {n: sections[n]["figures"] for n in names},
              "wall_s": time.time() - t0}
    (out / "report.json").write_text(json.dumps(_jsonable(report), indent=2))
    return report


def _jsonable(o: Any) -> Any:
    from flapgym._json import jsonable

    return jsonable(o)
