"""Figures of the inverse_dynamics parts: the running nMSE over the stream (the paper's Fig. 7 on the UR10
stream) with the trivial predictors' lines, and the predictions of one joint."""
from __future__ import annotations

import numpy as np

from ...results import figure_backend, save_figure
from .config import InverseDynamicsConfig
from .stream import LABELS

_REFERENCES = {"reference_still": "hyper part's mean torque (still)",
               "reference_one_step_late": "previous sample's torque (one step late)"}


def _running(cfg, r, out_dir):
    import matplotlib.pyplot as plt

    m, running = r["metrics"], r["traces"]["running"]
    fig, ax = plt.subplots(figsize=(11, 4))
    for name in cfg.methods:
        ends, vals = running[name]
        ax.plot(ends, vals, lw=1.2, label=f"{LABELS[name]}: {m['methods'][name]['nmse']:.3f}")
    for key, label in _REFERENCES.items():
        ends, vals = running[key]
        ref = m["reference"][key.removeprefix("reference_")]["nmse"]
        ax.plot(ends, vals, color="0.4", lw=0.9, ls="--" if key.endswith("still") else ":",
                label=f"{label}: {ref:.3f}")
    for i, c in enumerate(r["traces"].get("load_changes") or []):
        ax.axvline(c, color="0.75", lw=0.6, zorder=0, label="payload picked up / put down" if i == 0 else None)
    ax.set_yscale("log")
    ax.set_xlabel("sample of the stream")
    ax.set_ylabel(f"nMSE over {cfg.data.running_window} samples")
    ax.set_title(f"{m['stream']['name']} stream, predict then learn each sample (nMSE over the stream in the legend)",
                 fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return save_figure(fig, out_dir, "running_nmse.png")


def _joint0(cfg, r, out_dir):
    import matplotlib.pyplot as plt

    tr = r["traces"]["joint0"]
    n = len(tr["target"])
    shown = slice(max(0, n - 600), n)  # the last 600 samples: after the learners have settled
    t = np.arange(n)[shown]
    fig, ax = plt.subplots(figsize=(11, 3.6))
    ax.plot(t, tr["target"][shown], "k-", lw=1.5, label="measured")
    for name in cfg.methods:
        ax.plot(t, tr[name][shown], lw=0.9, label=LABELS[name])
    ax.set_xlabel("sample of the stream")
    ax.set_ylabel("joint 1 torque (stream units)")
    ax.set_title("joint 1: the last 600 predictions, each made before its sample was learned", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return save_figure(fig, out_dir, "joint1_predictions.png")


def _generalisation(cfg, r, out_dir):
    import matplotlib.pyplot as plt

    m = r["metrics"]
    names = [n for n in cfg.methods if "test_nmse" in m["methods"][n]]
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(8, 3.6))
    ax.bar(x - 0.2, [m["methods"][n]["nmse"] for n in names], 0.4, label="online, over the training part")
    ax.bar(x + 0.2, [m["methods"][n]["test_nmse"] for n in names], 0.4, label="test part, learning off")
    ax.set_xticks(x, [LABELS[n] for n in names], rotation=20, ha="right", fontsize=7)
    ax.set_ylabel("nMSE")
    ax.set_yscale("log")
    ax.set_title(f"{m['stream']['name']}: generalisation (the paper's Fig. 5)", fontsize=9)
    ax.legend(fontsize=7)
    return save_figure(fig, out_dir, "generalisation.png")


def figures(cfg: InverseDynamicsConfig, r: dict, out_dir: str) -> list[str]:
    figure_backend()
    names = [_running(cfg, r, out_dir), _joint0(cfg, r, out_dir)]
    if r["metrics"]["stream"].get("test_samples"):
        names.append(_generalisation(cfg, r, out_dir))
    return names


def summary(cfg: InverseDynamicsConfig, r: dict) -> str:
    m, t = r["metrics"], r["timing"]
    parts = [f"{name} {m['methods'][name]['nmse']:.3f} (last {100 * cfg.data.tail_fraction:.0f} %: "
             f"{m['methods'][name]['nmse_last']:.3f}; update {t[name]['update_ms']['median']:.3f} ms)"
             for name in m["ranking"]["order"]]
    return (f"{m['stream']['name']} nMSE over {m['stream']['samples']} samples: " + ", ".join(parts)
            + f"; one step late {m['reference']['one_step_late']['nmse']:.3f}")
