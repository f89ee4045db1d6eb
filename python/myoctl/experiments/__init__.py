"""The experiments ``myoctl run NAME`` knows: config -> run -> result -> figures.

Each entry says which paper result it reproduces. An experiment whose method
has not landed yet is listed with the issue that brings it, and ``run``
refuses it rather than pretending.
"""
from __future__ import annotations

import importlib
import inspect
from dataclasses import dataclass
from typing import Optional


@dataclass(frozen=True)
class Experiment:
    name: str
    reproduces: str
    module: Optional[str]  # python module with run(out_dir, seed, quick) -> dict, or None
    pending: str = ""  # why it cannot run yet

    @property
    def available(self) -> bool:
        return self.module is not None


EXPERIMENTS: tuple[Experiment, ...] = (
    Experiment(
        "muscle_sweep",
        "plant check: each muscle of arm2_muscle4 in turn, hand displacement and workspace",
        "myoctl.experiments.muscle_sweep",
    ),
    Experiment(
        "tracking",
        "Hartmann et al.: goal babbling + ESN + online local GPs, tracking RMSE 0.15 (2-DOF) / 0.3 (6-DOF); "
        "--preset sim1|sim2|real, --camera, --ablate --seeds N",
        "myoctl.experiments.tracking",
    ),
    Experiment(
        "pam_vrc",
        "Buechler et al.: GP forward model of a PAM pair, NRMSE table, variance-regularised control vs PID",
        None,
        "not yet",
    ),
    Experiment(
        "body_scheme",
        "Sturm et al.: body-scheme learning from visual markers, failure detection and recovery",
        None,
        "not yet",
    ),
    Experiment(
        "inverse_dynamics",
        "Polydoros et al.: PC-ESN inverse dynamics vs LWPR/LGP/SSGPR, adaptation to payload changes",
        None,
        "not yet",
    ),
    Experiment(
        "ds_reaching",
        "Hersch et al.: GMM/GMR dynamical-system modulation, reaching success from new start positions",
        None,
        "not yet",
    ),
)


def get(name: str) -> Experiment:
    for e in EXPERIMENTS:
        if e.name == name:
            return e
    known = ", ".join(e.name for e in EXPERIMENTS)
    raise ValueError(f"unknown experiment {name!r}; known: {known}")


def run(name: str, out_dir: str, seed: int = 0, quick: bool = False, **options) -> dict:
    """Runs experiment ``name`` and returns its result document.

    ``options`` are the experiment's own settings (e.g. ``preset`` for
    tracking); one it does not take raises ValueError.
    """
    exp = get(name)
    if not exp.available:
        raise NotImplementedError(f"experiment {name!r} cannot run yet ({exp.pending})")
    module = importlib.import_module(exp.module)
    accepted = inspect.signature(module.run).parameters
    for key in options:
        if key not in accepted:
            raise ValueError(f"experiment {name!r} does not take --{key.replace('_', '-')}")
    return module.run(out_dir=out_dir, seed=seed, quick=quick, **options)
