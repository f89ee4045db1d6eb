"""The experiments ``myoctl`` knows: config -> run -> result -> figures.

Each experiment module defines one :class:`~myoctl.experiments.base.Experiment`
(typed config, presets, run, figures, the paper's claims). An experiment whose
method has not landed yet is listed with the issue that brings it, and the
framework refuses to run it rather than pretending.
"""
from __future__ import annotations

from .base import Claim, Experiment, Flag
from . import body_scheme, ds_reaching, inverse_dynamics, muscle_sweep, pam_vrc, tracking

EXPERIMENTS: tuple[Experiment, ...] = (
    muscle_sweep.EXPERIMENT,
    tracking.EXPERIMENT,
    pam_vrc.EXPERIMENT,
    body_scheme.EXPERIMENT,
    inverse_dynamics.EXPERIMENT,
    ds_reaching.EXPERIMENT,
)

__all__ = ["EXPERIMENTS", "Experiment", "Claim", "Flag", "get"]


def get(name: str) -> Experiment:
    """The experiment named ``name``; ValueError listing the known ones otherwise."""
    for e in EXPERIMENTS:
        if e.name == name:
            return e
    known = ", ".join(e.name for e in EXPERIMENTS)
    raise ValueError(f"unknown experiment {name!r}; known: {known}")
