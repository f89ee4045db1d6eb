"""Figures of the body_scheme experiment: Fig. 7 (error against samples) and the
failure scenario (Figs. 5-6: the end effector's error over time and the local
model in use for the last link)."""
from __future__ import annotations

import os

import numpy as np

from ...results import figure_backend
from .config import BodySchemeExperimentConfig


def figures(cfg: BodySchemeExperimentConfig, r: dict, out_dir: str) -> list[str]:
    figure_backend()
    import matplotlib.pyplot as plt

    tr = r["traces"]
    if cfg.scenario.kind == "fig7":
        n = np.arange(1, len(tr["prediction"]) + 1)
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot(n, 1e3 * np.asarray(tr["prediction"]), "o-", label="prediction error")
        ax.plot(n, 1e3 * np.asarray(tr["control"]), "s-", label="control error")
        ax.axhline(1e3 * tr["perception"], color="k", ls="--", label="marker (perception) noise")
        ax.set_xlabel("training samples")
        ax.set_ylabel("end-effector error (mm)")
        ax.set_yscale("log")
        ax.set_title(f"{cfg.robot.model}, {cfg.vision.noise} noise")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, "fig7_error.png"), dpi=120)
        plt.close(fig)
        return ["fig7_error.png"]
    err = 1e3 * np.asarray(tr["error_m"], float)
    t = np.arange(len(err))
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    a1.plot(t, err, lw=0.8, label="end effector, predicted vs observed")
    a1.axhline(1e3 * tr["theta_t"], color="k", ls="--", lw=0.8, label="threshold")
    for e in tr["events"]:
        a1.axvline(e, color="r", lw=0.8)
        a2.axvline(e, color="r", lw=0.8)
    a1.set_yscale("log")
    a1.set_ylabel("error (mm)")
    a1.legend(fontsize=8)
    a1.set_title(f"{cfg.robot.model}: {cfg.scenario.fault}, {cfg.vision.noise} noise")
    ids = [m for m, _ in tr["last_link"]]
    order = {m: k for k, m in enumerate(dict.fromkeys(ids))}
    a2.step(t, [order[m] for m in ids], where="post")
    a2.set_yticks(list(order.values()))
    a2.set_yticklabels([f"model {m}: actions {dict(tr['last_link'])[m]}" for m in order], fontsize=7)
    a2.set_xlabel("sample")
    a2.set_ylabel("last link")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "failure_timeline.png"), dpi=120)
    plt.close(fig)
    return ["failure_timeline.png"]


def summary(cfg: BodySchemeExperimentConfig, r: dict) -> str:
    m = r["metrics"]
    if cfg.scenario.kind == "fig7":
        return (f"{cfg.robot.model}, {cfg.vision.noise} noise: prediction beats the marker noise after "
                f"{m['samples_to_beat_noise']} samples; control error {1e3 * m['final_control_error_m']:.1f} mm "
                f"vs noise {1e3 * m['perception_noise_m']:.1f} mm")
    return (f"{cfg.scenario.fault}, {cfg.vision.noise} noise: recovery {m['recovery_after_failure']} / "
            f"{m['recovery_after_repair']} / {m['recovery_after_failure_again']} samples, visibility "
            f"{m['visibility']:.3f}")
