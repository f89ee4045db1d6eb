"""The ds_reaching method end to end (Hersch et al.): from demonstrations of a
scripted teacher, learn a Gaussian mixture model of the task (a velocity
model x_d = F(t) or an acceleration model x_dd = F(x, x_d)) and a GMR of the
final arm configuration against the target, then reproduce the task from new
starts by blending a joint-space spring-damper attractor with the task model
through a weighted damped-least-squares step; success is judged in the
simulator (the object into the box, the chess piece grasped).

The models and the control step are C++ (``myoctl.ds``; the Jacobian from
``myoctl.sim.SiteKinematics``); this module holds the typed config and its
presets, the teacher, the scene's checks and the measurements.
"""
from __future__ import annotations

from ..base import Experiment
from .claims import CLAIMS, PAPER_SUCCESSES
from .config import (BASE, MODELS, PRESETS, TASKS, ControllerConfig, DsReachingConfig, EvaluationConfig,
                     ModelConfig, SceneConfig, TeacherConfig, quick)
from .figures import figures, summary
from .run import demonstrations, modulation, reproduce, run

__all__ = ["EXPERIMENT", "DsReachingConfig", "SceneConfig", "TeacherConfig", "ModelConfig", "ControllerConfig",
           "EvaluationConfig", "PRESETS", "BASE", "TASKS", "MODELS", "CLAIMS", "PAPER_SUCCESSES", "quick", "run",
           "demonstrations", "modulation", "reproduce", "figures", "summary"]

EXPERIMENT = Experiment(
    name="ds_reaching",
    reproduces="Hersch et al.: GMM/GMR dynamical-system modulation, reaching success from new start positions "
               "(Figs. 4-8)",
    config_class=DsReachingConfig,
    presets=PRESETS,
    default_preset="box",
    run=run,
    figures=figures,
    quick=quick,
    summary=summary,
    headline_metric="acceleration_success_rate",
    table_metrics=("velocity_success_rate", "attractor_success_rate", "teacher_failures",
                   "timing.loop_step_median_s"),
    claims=CLAIMS,
    reference_lines={"acceleration_success_rate": (("the attractor alone (no task model)",
                                                    "attractor_success_rate"),)},
)
