"""The tracking figures and the one-line summary."""
from __future__ import annotations

import os

import numpy as np

from ...results import figure_backend
from .claims import PAPER_RESERVOIR_CORRELATION
from .config import TrackingConfig
from .scoring import _closest_approaches


def figures(cfg: TrackingConfig, r: dict, out_dir: str) -> list[str]:
    figure_backend()
    import matplotlib.pyplot as plt

    tr, m = r["traces"], r["metrics"]
    n = tr["points_per_lap"]
    hand, target, traj = tr["hand"], tr["target"], tr["trajectory"]
    label = cfg.plant.model if cfg.variant == "full" else f"{cfg.plant.model} ({cfg.variant})"
    names = []
    # Fig. 3: the last ten tracked laps against the target.
    fig, ax = plt.subplots(figsize=(5.5, 5))
    k = min(10, len(hand) // n)
    ax.plot(np.append(traj[:, 0], traj[0, 0]), np.append(traj[:, 1], traj[0, 1]), "k--", lw=2, label="target")
    for lap in range(k):
        seg = hand[len(hand) - (k - lap) * n: len(hand) - (k - lap - 1) * n]
        ax.plot(seg[:, 0], seg[:, 1], lw=0.8, alpha=0.7)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{label}: last {k} laps; RMSE ({m['protocol']} protocol) {1e3 * m['rmse_m']:.1f} mm "
                 f"({m['rmse_relative']:.3f} rel.)", fontsize=9)
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "tracking_laps.png"), dpi=120)
    plt.close(fig)
    names.append("tracking_laps.png")
    # Fig. 5: each coordinate over time.
    t = np.arange(len(hand)) * cfg.plant.control_dt
    dims = hand.shape[1]
    fig, axes = plt.subplots(dims, 1, figsize=(8, 2.25 * dims), sharex=True)
    for i, (ax, lab) in enumerate(zip(axes, "xyz")):
        ax.plot(t, target[:, i], "k--", lw=1.2, label="target")
        ax.plot(t, hand[:, i], lw=0.9, label="hand")
        ax.set_ylabel(f"{lab} (m)")
    axes[0].legend(loc="upper right")
    axes[-1].set_xlabel("tracking time (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "tracking_xy.png"), dpi=120)
    plt.close(fig)
    names.append("tracking_xy.png")
    # Learning curve: how close the hand gets to each babbling goal, and RMSE per tracking lap.
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    ends, closest = _closest_approaches(tr["goal_dist"], tr["goal_start"])
    if len(closest):
        w = max(1, len(closest) // 40)
        smooth = np.convolve(np.nan_to_num(closest, nan=np.nanmean(closest)), np.ones(w) / w, mode="valid")
        axes[0].plot(ends, 1e3 * closest, ".", ms=2, alpha=0.3, color="tab:gray")
        axes[0].plot(ends[w - 1:], 1e3 * smooth, color="tab:blue", label=f"running mean of {w} goals")
        axes[0].legend(loc="upper right")
    axes[0].set_xlabel("babbling step")
    axes[0].set_ylabel("closest approach to the goal (mm)")
    axes[0].set_title("goal babbling")
    axes[1].plot(np.arange(1, len(m["lap_rmse_m"]) + 1), 1e3 * np.asarray(m["lap_rmse_m"]), "o-", label="learner")
    axes[1].axhline(1e3 * m["reference_one_step_late_m"], color="tab:green", ls="--", lw=1,
                    label="hand on the path, one step late")
    axes[1].axhline(1e3 * m["reference_still_centre_m"], color="tab:red", ls=":", lw=1,
                    label="hand still at the centre")
    axes[1].set_yscale("log")
    axes[1].legend(fontsize=7, loc="upper right")
    axes[1].set_xlabel("tracking lap")
    axes[1].set_ylabel("RMSE (mm)")
    axes[1].set_title("tracking, learning online")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "learning_curve.png"), dpi=120)
    plt.close(fig)
    names.append("learning_curve.png")
    rc = m.get("reservoir_correlation") or {}
    if rc:
        fig, ax = plt.subplots(figsize=(5, 3.4))
        keys = list(rc)
        ax.bar(np.arange(len(keys)) - 0.2, [rc[k] for k in keys], width=0.4, label="ours (held-out half)")
        ax.bar(np.arange(len(keys)) + 0.2, [PAPER_RESERVOIR_CORRELATION[k] for k in keys], width=0.4,
               color="0.7", label="paper (approx.)")
        ax.set_xticks(range(len(keys)))
        ax.set_xticklabels([f"joint {k}" for k in keys])
        ax.set_ylabel("correlation ρ")
        ax.set_ylim(0, 1.05)
        ax.set_title("what the reservoir holds of the arm's state", fontsize=10)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, "reservoir_correlation.png"), dpi=120)
        plt.close(fig)
        names.append("reservoir_correlation.png")
    return names


def summary(cfg: TrackingConfig, r: dict) -> str:
    m, t = r["metrics"], r["timing"]
    laps = cfg.evaluation.laps if m["protocol"] == "paper" else cfg.evaluation.eval_laps
    return (f"{cfg.plant.model} ({cfg.variant}, {m['protocol']} protocol): tracking RMSE "
            f"{1e3 * m['rmse_m']:.1f} mm over {laps} laps = {m['rmse_relative']:.3f} of the semi-major axis; "
            f"still hand {m['reference_still_centre_relative']:.3f}, one step late "
            f"{m['reference_one_step_late_relative']:.3f}; "
            f"{t['control_step_ms']['mean']:.2f} ms per control step (max {t['control_step_ms']['max']:.1f}; "
            f"{t['control_step_ms'].get('max_without_rebuild_wait', t['control_step_ms']['max']):.1f} without "
            f"waiting for a rebuild) of {1e3 * cfg.plant.control_dt:.0f} ms")
