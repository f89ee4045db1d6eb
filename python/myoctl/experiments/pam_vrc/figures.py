"""Figures of the pam_vrc parts: Fig. 2 (step), Table I and Fig. 4 (study), Fig. 5 (control)."""
from __future__ import annotations

import numpy as np

from ...results import figure_backend, save_figure as _save
from .claims import PAPER_TABLE_MIXED
from .config import DATASETS, SELECTIONS, STATES, PamVrcConfig


def _step(cfg, r, out_dir):
    import matplotlib.pyplot as plt

    tr, m = r["traces"], r["metrics"]
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for key, label, style in (("raw", "raw (encoder)", "k.-"), ("zero_phase", "zero-phase filtered", "C0-"),
                              ("causal", "causal filter (same Butterworth, forwards)", "C1--")):
        ax.plot(tr["t"], np.degrees(tr[key]), style, lw=1, ms=3,
                label=f"{label}: onset t = {m['onset_samples'][key]}")
    ax.axhline(np.degrees(tr["threshold"]), color="0.5", lw=0.8, ls=":", label="substantial (threshold)")
    ax.axvline(0, color="0.3", lw=0.8)
    ax.set_xlim(-5, 10)
    ax.set_xlabel("samples after the pressure step (t)")
    ax.set_ylabel("angle change (deg)")
    ax.set_title(f"Fig. 2: step response ({1e3 * m['sample_s']:.0f} ms samples; paper: onset t = 2 raw, 3 filtered)",
                 fontsize=9)
    ax.legend(fontsize=7)
    return [_save(fig, out_dir, "fig2_step_response.png")]


def _study(cfg, r, out_dir):
    import matplotlib.pyplot as plt

    m = r["metrics"]
    sizes = list(cfg.study.curve_points)
    fig, axes = plt.subplots(3, 2, figsize=(8, 8), sharex=True)
    for i, ds in enumerate(DATASETS):
        for j, kind in enumerate(("filtered", "raw")):
            ax = axes[i, j]
            for sel in SELECTIONS:
                cell = m["curves"][kind][ds][sel]
                mean = [c["mean"] for c in cell]
                sd = [c["sd"] for c in cell]
                ax.errorbar(sizes, mean, yerr=sd, marker="o", ms=3, capsize=2, label=sel)
            ax.set_yscale("log")
            ax.set_xscale("log")
            ax.set_title(f"({'abcdef'[2 * i + j]}) {ds}, {kind} targets", fontsize=9)
            if j == 0:
                ax.set_ylabel("NRMSE")
            if i == 2:
                ax.set_xlabel("training points")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"Fig. 4: NRMSE against training-set size, {cfg.study.curve_state}, "
                 f"{cfg.study.repetitions} repetitions", fontsize=10)
    names = [_save(fig, out_dir, "fig4_nrmse_vs_size.png")]

    # Table I as a heat map, the paper's mixed row printed beside ours.
    fig, axes = plt.subplots(1, 3, figsize=(10, 3.4), sharey=True)
    for k, ds in enumerate(DATASETS):
        vals = np.array([[m["table"][ds][st][sel]["mean"] for sel in SELECTIONS] for st in STATES])
        ax = axes[k]
        im = ax.imshow(np.log10(vals), cmap="viridis_r", aspect="auto")
        for a in range(len(STATES)):
            for b in range(len(SELECTIONS)):
                txt = f"{vals[a, b]:.1e}"
                if ds == "mixed" and (STATES[a], SELECTIONS[b]) in PAPER_TABLE_MIXED:
                    txt += f"\n(paper {PAPER_TABLE_MIXED[(STATES[a], SELECTIONS[b])]:.1e})"
                ax.text(b, a, txt, ha="center", va="center", fontsize=6, color="w")
        ax.set_xticks(range(len(SELECTIONS)), SELECTIONS, fontsize=8)
        ax.set_yticks(range(len(STATES)), STATES)
        ax.set_title(ds, fontsize=9)
        fig.colorbar(im, ax=ax, shrink=0.8, label="log10 NRMSE")
    fig.suptitle(f"Table I: NRMSE, {cfg.study.table_points} training points, filtered targets "
                 f"(mean over {cfg.study.repetitions})", fontsize=10)
    names.append(_save(fig, out_dir, "table1_nrmse.png"))
    return names


def _control(cfg, r, out_dir):
    import matplotlib.pyplot as plt

    tr, m = r["traces"], r["metrics"]
    t = np.arange(len(tr["q_ref"])) * tr["dt"]
    band = cfg.control.reference.band_deg
    ref = np.degrees(tr["q_ref"])
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    ax = axes[0]
    ax.fill_between(t, ref - band, ref + band, color="0.85", label=f"reference ± {band:g}°")
    ax.plot(t, ref, "k-", lw=0.8)
    for key, label in (("pid", "PID"), ("vrc", "VRC")):
        ax.plot(t, np.degrees(tr[f"{key}_q"]), lw=1,
                label=f"{label}: {100 * m[key]['inside_band']:.0f} % inside, RMSE {m[key]['rmse_deg']:.2f}°")
    ax.set_ylabel("angle (deg)")
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title("Fig. 5: PID (co-contraction) and VRC on a reference with sharp changes of direction", fontsize=9)
    ax = axes[1]
    for key, label in (("pid", "PID"), ("vrc", "VRC"), ("vrc_mean_only", "VRC, c = 0")):
        ax.plot(t[1:], np.degrees(tr[f"{key}_q"][1:] - tr["q_ref"][1:]), lw=0.8, label=label)
    late = m["reference_one_step_late"]["rmse_deg"]
    ax.axhspan(-band, band, color="0.85")
    ax.axhline(late, color="0.4", ls=":", lw=0.8, label=f"one sample late (RMSE {late:.2f}°)")
    ax.axhline(-late, color="0.4", ls=":", lw=0.8)
    for c in tr["corners"]:
        ax.axvline(t[c], color="0.7", lw=0.5)
    ax.set_ylim(-6 * band, 6 * band)
    ax.set_ylabel("error (deg)")
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=7, loc="upper right")
    names = [_save(fig, out_dir, "fig5_tracking.png")]

    sf = tr["surface"]
    fig, axes = plt.subplots(1, 2, figsize=(9.5, 3.8))
    im = axes[0].contourf(sf["pa_bar"], sf["pb_bar"], np.log10(sf["objective"]), 30, cmap="viridis")
    fig.colorbar(im, ax=axes[0], label="log10 E[e²]")
    axes[0].set_xlabel("desired pressure a (bar)")
    axes[0].set_ylabel("desired pressure b (bar)")
    axes[0].set_title("Eq. 17 surface of one step", fontsize=9)
    sol, times = m["solvers"], r["timing"]["solvers"]
    names_ = list(sol)
    axes[1].barh(names_, [times[k]["median_ms"] for k in names_], color="C0")
    for i, k in enumerate(names_):
        axes[1].text(times[k]["median_ms"], i, f" {100 * sol[k]['within_1pct']:.0f} % within 1 % of best",
                     va="center", fontsize=7)
    axes[1].set_xlabel("median solve per step (ms)")
    axes[1].set_title("NLopt algorithms on the states VRC met", fontsize=9)
    names.append(_save(fig, out_dir, "solver_study.png"))
    return names


def _tune(cfg, r, out_dir):
    import matplotlib.pyplot as plt

    m = r["metrics"]
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.4))
    pid = sorted(m["pid_grid"], key=lambda x: -x["inside_band"])
    vrc = sorted(m["vrc_grid"], key=lambda x: -x["inside_band"])
    axes[0].plot([100 * x["inside_band"] for x in pid], "o-", ms=2, label=f"PID ({len(pid)} trials)")
    axes[0].plot([100 * x["inside_band"] for x in vrc], "o-", ms=2, label=f"VRC ({len(vrc)} trials)")
    axes[0].set_xlabel("trial, best first")
    axes[0].set_ylabel("time inside the band (%)")
    axes[0].legend(fontsize=8)
    sc = axes[1].scatter([x["kp"] for x in pid], [x["ki"] for x in pid], c=[100 * x["inside_band"] for x in pid],
                         s=10, cmap="viridis")
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    axes[1].set_xlabel("kp (bar/rad)")
    axes[1].set_ylabel("ki (bar/(rad s))")
    axes[1].set_title("PID trials", fontsize=9)
    fig.colorbar(sc, ax=axes[1], label="% inside")
    for h in sorted({x["horizon"] for x in vrc}):
        rows = [x for x in vrc if x["horizon"] == h]
        axes[2].scatter([max(x["variance_weight"], 1e-4) for x in rows], [100 * x["inside_band"] for x in rows],
                        s=10, label=f"horizon {h}")
    axes[2].set_xscale("log")
    axes[2].set_xlabel("variance weight c (0 drawn at 1e-4)")
    axes[2].set_ylabel("time inside the band (%)")
    axes[2].set_title("VRC trials", fontsize=9)
    axes[2].legend(fontsize=7)
    fig.suptitle(f"Tuning by random search on seeds {m['tuning_seeds']}", fontsize=10)
    return [_save(fig, out_dir, "tuning.png")]


def _arm(cfg, r, out_dir):
    import matplotlib.pyplot as plt

    tr, m = r["traces"], r["metrics"]
    t = np.arange(len(tr["q_ref"])) * tr["dt"]
    names = tr["joint_names"]
    fig, axes = plt.subplots(len(names), 1, figsize=(8, 1.8 * len(names)), sharex=True)
    band = cfg.control.reference.band_deg
    for j, (ax, name) in enumerate(zip(axes, names)):
        ref = np.degrees(tr["q_ref"][:, j])
        ax.fill_between(t, ref - band, ref + band, color="0.85")
        ax.plot(t, ref, "k-", lw=0.7)
        for key, label in (("pid", "PID"), ("vrc", "VRC")):
            s = m[key]["joints"][name]
            ax.plot(t, np.degrees(tr[f"{key}_q"][:, j]), lw=0.9,
                    label=f"{label}: {100 * s['inside_band']:.0f} % inside, RMSE {s['rmse_deg']:.1f}°")
        ax.set_ylabel(f"{name} (deg)", fontsize=8)
        ax.legend(fontsize=6, loc="upper right")
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title(f"{cfg.arm.model}: per-joint VRC and PID (an extension beyond the paper)", fontsize=9)
    return [_save(fig, out_dir, "arm_tracking.png")]


def figures(cfg: PamVrcConfig, r: dict, out_dir: str) -> list[str]:
    figure_backend()
    return {"step": _step, "study": _study, "control": _control, "tune": _tune, "tune_arm": _tune,
            "arm": _arm}[cfg.part](cfg, r, out_dir)


def summary(cfg: PamVrcConfig, r: dict) -> str:
    m = r["metrics"]
    if cfg.part == "step":
        o = m["onset_samples"]
        scan = ", ".join(f"{k} Hz: {v}" for k, v in m["causal_onset_by_cutoff_hz"].items())
        return (f"step response: onset t = {o['raw']} raw, {o['zero_phase']} zero-phase filtered, "
                f"{o['causal']} causal filter at {cfg.signal.cutoff_hz:g} Hz (paper: 2 raw, 3 filtered); "
                f"causal onset by cutoff: {scan}")
    if cfg.part == "study":
        b = m["table"]["mixed"]["s4"]["kmeans"]
        rd = m["reading"]
        return (f"mixed, s4, k-means: NRMSE {b['mean']:.2e} ± {b['sd']:.1e} (paper 9.9e-5 ± 2.7e-5); "
                f"best cell on mixed: {m['findings']['mixed_best_cell']}, on slow: {m['findings']['slow_best_cell']}; "
                f"the paper's s(3) row (against s(4)) is closer to our "
                f"{'s(2) + pressures (the caption)' if rd['closer'] == 'caption' else 'derivative state (§IV-B)'} "
                f"reading ({rd['caption']:.2f} vs {rd['section_iv_b']:.2f}, mean |log ratio| difference)")
    if cfg.part == "control":
        return (f"inside ±{cfg.control.reference.band_deg:g}°: VRC {100 * m['vrc']['inside_band']:.0f} %, "
                f"PID {100 * m['pid']['inside_band']:.0f} %; RMSE VRC {m['vrc']['rmse_deg']:.2f}°, "
                f"PID {m['pid']['rmse_deg']:.2f}°; VRC solve median {r['timing']['vrc_solve_ms']['median']:.3f} ms")
    if cfg.part == "arm":
        return (f"{cfg.arm.model}, mean over joints: inside ±{cfg.control.reference.band_deg:g}° VRC "
                f"{100 * m['vrc']['inside_band']:.0f} %, PID {100 * m['pid']['inside_band']:.0f} %; RMSE VRC "
                f"{m['vrc']['rmse_deg']:.2f}°, PID {m['pid']['rmse_deg']:.2f}° (an extension beyond the paper)")
    return (f"tuned: PID {m['pid']['inside_band']:.2f} inside, VRC {m['vrc']['inside_band']:.2f} inside "
            f"({m['pid_trials']} and {m['vrc_trials']} trials)")
