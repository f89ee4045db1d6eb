"""Built-in plant check: drive each muscle of a muscle arm in turn.

From the relaxed (hanging) posture each muscle is activated alone at a few
levels, held until the arm settles, then relaxed. The steady hand positions
show that each muscle pulls the hand its own way, how far, and how large the
reachable workspace is: the first thing to know about a plant before any
learner is pointed at it.
"""
from __future__ import annotations

import os
import time
from dataclasses import dataclass

import numpy as np

from .. import sim
from ..config import Config, setting, with_overrides
from ..results import figure_backend
from .base import Experiment


@dataclass(frozen=True)
class MuscleSweepConfig(Config):
    model: str = setting("arm2_muscle4", doc="bundled model name or MJCF path (needs a marker site)")
    levels: tuple[float, ...] = setting((0.25, 0.5, 0.75, 1.0), unit="fraction of the command range",
                                        range="(0, 1]", doc="activation levels tried per muscle")
    hold_s: float = setting(1.5, unit="s", range="(0, 60]", doc="each level is held this long")


def quick(cfg: MuscleSweepConfig) -> MuscleSweepConfig:
    return with_overrides(cfg, {"levels": (0.5, 1.0), "hold_s": 0.6})


def run(cfg: MuscleSweepConfig, seed: int = 0, hooks: dict | None = None) -> dict:
    levels, hold_s, model = list(cfg.levels), cfg.hold_s, cfg.model
    plant = sim.Plant(model, seed=seed)
    steps_per_hold = max(1, int(round(hold_s / plant.control_dt)))
    if not plant.marker_names:
        raise ValueError(f"model {model!r} has no marker site to follow")

    t0 = time.perf_counter()
    n_steps = 0
    path = []  # hand positions over the whole run
    rest = np.zeros(plant.n_commands)
    plant.reset()
    for _ in range(steps_per_hold):
        obs = plant.step(rest)
        n_steps += 1
    home = obs.marker_positions[0].copy()
    steady = np.zeros((plant.n_commands, len(levels), 3))
    for i in range(plant.n_commands):
        for j, level in enumerate(levels):
            u = rest.copy()
            u[i] = level * plant.command_max[i]
            for _ in range(steps_per_hold):
                obs = plant.step(u)
                path.append(obs.marker_positions[0].copy())
                n_steps += 1
            steady[i, j] = obs.marker_positions[0]
        for _ in range(steps_per_hold):  # relax before the next muscle
            obs = plant.step(rest)
            path.append(obs.marker_positions[0].copy())
            n_steps += 1
    wall = time.perf_counter() - t0
    path = np.asarray(path)

    displacement = np.linalg.norm(steady - home, axis=2)  # (muscles, levels), m
    points = np.vstack([home[None, :], steady.reshape(-1, 3)])
    pairwise = np.linalg.norm(points[:, None, :] - points[None, :, :], axis=2)
    if not np.all(np.isfinite(path)):
        raise RuntimeError("the simulation diverged (non-finite hand position)")

    sim_seconds = n_steps * plant.control_dt
    metrics = {
        "home_position_m": home,
        "displacement_m": {name: displacement[i] for i, name in enumerate(plant.command_names)},
        "max_displacement_m": float(displacement.max()),
        "workspace_extent_m": float(pairwise.max()),
        "control_steps": n_steps,
    }
    timing = {"run": wall, "real_time_factor": sim_seconds / wall}
    traces = {"path": path, "steady": steady, "home": home, "command_names": list(plant.command_names)}
    return {"metrics": metrics, "timing": timing, "traces": traces}


def figures(cfg: MuscleSweepConfig, r: dict, out_dir: str) -> list[str]:
    figure_backend()
    import matplotlib.pyplot as plt

    tr = r["traces"]
    path, steady, home = tr["path"], tr["steady"], tr["home"]
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(path[:, 0], path[:, 1], lw=0.8, color="0.6", label="hand path")
    for i, name in enumerate(tr["command_names"]):
        ax.plot(steady[i, :, 0], steady[i, :, 1], "o-", label=name)
    ax.plot(home[0], home[1], "k*", ms=12, label="relaxed")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")
    ax.set_title(f"{cfg.model}: steady hand positions per muscle")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "hand_positions.png"), dpi=120)
    plt.close(fig)
    return ["hand_positions.png"]


def summary(cfg: MuscleSweepConfig, r: dict) -> str:
    m = r["metrics"]
    return (f"{cfg.model}: largest hand displacement {1e3 * m['max_displacement_m']:.0f} mm, "
            f"workspace extent {1e3 * m['workspace_extent_m']:.0f} mm")


EXPERIMENT = Experiment(
    name="muscle_sweep",
    reproduces="plant check: each muscle of arm2_muscle4 in turn, hand displacement and workspace",
    config_class=MuscleSweepConfig,
    presets={"default": MuscleSweepConfig()},
    default_preset="default",
    run=run,
    figures=figures,
    quick=quick,
    summary=summary,
    headline_metric="max_displacement_m",
)
