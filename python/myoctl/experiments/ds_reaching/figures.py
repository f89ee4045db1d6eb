"""Figures of the ds_reaching experiment (the paper's Figs. 4-8) and its one-line summary."""
from __future__ import annotations

import os

import numpy as np

from ...results import figure_backend
from .config import DsReachingConfig

_AXES = ("x (forward)", "y (left)", "z (up)")
_COLOURS = {"velocity": "tab:blue", "acceleration": "tab:green", "attractor": "tab:gray"}


def _ellipse(ax, mean, cov, color):
    vals, vecs = np.linalg.eigh(cov)
    t = np.linspace(0, 2 * np.pi, 60)
    pts = mean[:, None] + vecs @ (2 * np.sqrt(np.maximum(vals, 0))[:, None] * np.vstack([np.cos(t), np.sin(t)]))
    ax.plot(pts[0], pts[1], color=color, lw=0.8)


def _pick_two(starts: np.ndarray) -> tuple[int, int]:
    """Starts A and B: the leftmost and the rightmost (largest and smallest y)."""
    return int(np.argmax(starts[:, 1])), int(np.argmin(starts[:, 1]))


def figures(cfg: DsReachingConfig, r: dict, out_dir: str) -> list[str]:
    figure_backend()
    import matplotlib.pyplot as plt

    tr, names = r["traces"], []
    starts = np.asarray(tr["starts"])
    a, b = _pick_two(starts)

    # Fig. 4: the velocity model against the demonstrations, per axis.
    fig, axes = plt.subplots(3, 1, figsize=(7, 6), sharex=True)
    for d in tr["demo_velocities"]:
        for i in range(3):
            axes[i].plot(1e3 * np.asarray(d)[:, i], color="0.75", lw=0.6)
    vm = 1e3 * np.asarray(tr["velocity_model"])
    for i in range(3):
        axes[i].plot(vm[:, i], color=_COLOURS["velocity"], lw=2, label="velocity model (GMR)" if i == 0 else None)
        axes[i].axhline(0, color="k", lw=0.5)
        axes[i].set_ylabel(f"{_AXES[i]}\n(mm/step)")
    axes[0].legend(loc="upper right")
    axes[-1].set_xlabel("step of the time-normalised motion")
    fig.suptitle(f"Fig. 4: velocity model, {cfg.task} task (grey: demonstrations)")
    fig.tight_layout()
    names.append(_save(fig, out_dir, "fig4_velocity_model.png"))

    # Fig. 5: the acceleration model's components (2 sigma, positions relative to the target) with the
    # demonstrations and the reproductions from starts A and B.
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for ax, (i, j) in zip(axes, ((0, 2), (1, 2))):
        for d, t in zip(tr["demos"], tr["demo_targets"]):
            rel = np.asarray(d) - np.asarray(t)
            ax.plot(1e3 * rel[:, i], 1e3 * rel[:, j], color="0.8", lw=0.6)
        for m, c in zip(tr["acceleration_means"], tr["acceleration_covariances"]):
            _ellipse(ax, 1e3 * m[[i, j]], 1e6 * c[np.ix_([i, j], [i, j])], "tab:orange")
        for k, label in ((a, "A"), (b, "B")):
            rep = tr["acceleration"][k]
            rel = rep["path"] - rep["targets"]
            ax.plot(1e3 * rel[:, i], 1e3 * rel[:, j], color=_COLOURS["acceleration"], lw=1.8,
                    ls="-" if label == "A" else "--", label=f"start {label} ({'ok' if rep['success'] else 'fails'})")
        ax.plot(0, 0, "k*", ms=10)
        ax.set_xlabel(f"{_AXES[i]} - target (mm)")
        ax.set_ylabel(f"{_AXES[j]} - target (mm)")
        ax.legend(fontsize=8)
    fig.suptitle(f"Fig. 5: acceleration model, {cfg.task} task (orange: components at 2 sigma)")
    fig.tight_layout()
    names.append(_save(fig, out_dir, "fig5_acceleration_model.png"))

    # Fig. 6 / 7: hand height over time from starts A and B for each model (the box's move marked).
    fig, ax = plt.subplots(figsize=(8, 4))
    for kind in ("velocity", "acceleration", "attractor"):
        for k, ls in ((a, "-"), (b, "--")):
            rep = tr[kind][k]
            ax.plot(rep["path"][:, 2], color=_COLOURS[kind], ls=ls,
                    label=f"{kind}, start {'A' if k == a else 'B'} ({'ok' if rep['success'] else 'fails'})")
    if cfg.evaluation.move_box_at_step >= 0:
        ax.axvline(cfg.evaluation.move_box_at_step, color="k", ls=":", label="box moves")
    ax.axhline(0.46, color="tab:red", lw=0.6, label="box rim" if cfg.task == "box" else None)
    ax.set_xlabel("control step")
    ax.set_ylabel("end-effector height (m)")
    ax.legend(fontsize=7, ncol=2)
    title = "Fig. 6: the box moves during the motion" if cfg.evaluation.move_box_at_step >= 0 else \
        "Fig. 7: the models from a left (A) and a right (B) start"
    ax.set_title(f"{title} ({cfg.task} task)")
    fig.tight_layout()
    names.append(_save(fig, out_dir, "fig6_7_height.png"))

    # Fig. 8: success maps over the starts.
    fig, axes = plt.subplots(1, 3, figsize=(12, 4), sharey=True)
    for ax, kind in zip(axes, ("velocity", "acceleration", "attractor")):
        ok = np.array([rep["success"] for rep in tr[kind]])
        ax.scatter(starts[ok, 1], starts[ok, 0], marker="o", color="tab:green", label="success")
        ax.scatter(starts[~ok, 1], starts[~ok, 0], marker="x", color="tab:red", label="failure")
        if cfg.task == "box":
            bx, by = tr["box_xy"]
            ax.add_patch(plt.Rectangle((by - 0.055, bx - 0.055), 0.11, 0.11, fill=False, color="tab:blue"))
        else:
            ax.plot(0.0, 0.26, "k^", ms=9, label="piece")
        ax.set_title(f"{kind}: {ok.sum()}/{len(ok)}")
        ax.set_xlabel("y (m)")
        ax.invert_xaxis()
        ax.set_aspect("equal")
    axes[0].set_ylabel("x (m)")
    axes[0].legend(fontsize=8)
    fig.suptitle(f"Fig. 8: success from each start, {cfg.task} task (seen from above, robot at the bottom)")
    fig.tight_layout()
    names.append(_save(fig, out_dir, "fig8_success_map.png"))
    return names


def _save(fig, out_dir: str, name: str) -> str:
    import matplotlib.pyplot as plt

    fig.savefig(os.path.join(out_dir, name), dpi=110)
    plt.close(fig)
    return name


def summary(cfg: DsReachingConfig, r: dict) -> str:
    m = r["metrics"]
    n = m["starts"]
    return (f"{cfg.task}: velocity {m['velocity_successes']}/{n}, acceleration {m['acceleration_successes']}/{n}, "
            f"attractor alone {m['attractor_successes']}/{n} ({m['demonstrations']} demonstrations, teacher "
            f"failed {m['teacher_failures']})")
