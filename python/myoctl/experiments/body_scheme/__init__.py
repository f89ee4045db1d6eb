"""The body_scheme method end to end (Sturm et al.): from action signals and
the 6-D poses of AprilTag markers seen by one camera, no proprioception, a
robot learns local models between its body parts, chooses the structure
(the spanning tree of valid models), predicts and reaches with it, and
notices and repairs it when a joint blocks or a link deforms.

The learning is C++ (``myoctl.bodyscheme.BodyScheme``); this module holds
the typed config and its presets, babbles with checked actions, renders and
tracks the markers, and measures. Observations come from the rendered images
through the AprilTag tracker (with the flip ambiguity left to the learner:
``use_previous_pose`` is off, since babbling jumps between unrelated
postures), at the vision core's own noise or with noise injected at the
paper's level; the thresholds are 3 sigma of the noise measured against the
simulator's ground truth on calibration frames.
"""
from __future__ import annotations

from ..base import Experiment
from .claims import CLAIMS, PAPER_TABLE_I, PAPER_VISIBILITY
from .config import (BASE, FAULTS, FIG7, KINDS, NOISE_LEVELS, PRESETS, BodySchemeExperimentConfig, LearnerConfig,
                     RobotConfig, ScenarioConfig, VisionConfig, quick)
from .figures import figures, summary
from .run import Robot, calibrate, holds_from, percentiles, run, scheme_config, structure_of, true_chain

__all__ = ["EXPERIMENT", "BodySchemeExperimentConfig", "RobotConfig", "VisionConfig", "LearnerConfig",
           "ScenarioConfig", "PRESETS", "BASE", "FIG7", "KINDS", "FAULTS", "NOISE_LEVELS", "CLAIMS",
           "PAPER_TABLE_I", "PAPER_VISIBILITY", "quick", "run", "Robot", "calibrate", "scheme_config", "structure_of",
           "true_chain", "holds_from", "percentiles",
           "figures", "summary"]

EXPERIMENT = Experiment(
    name="body_scheme",
    reproduces="Sturm et al.: body-scheme learning from visual markers, failure detection and recovery "
               "(Table I, Fig. 7)",
    config_class=BodySchemeExperimentConfig,
    presets=PRESETS,
    default_preset="blocked_joint",
    run=run,
    figures=figures,
    quick=quick,
    summary=summary,
    headline_metric="recovery_after_failure",
    table_metrics=("failures_noticed", "recovery_after_repair", "recovery_after_failure_again", "full_recovery",
                   "switches_while_healthy",
                   "visibility", "samples_to_beat_noise", "control_over_noise"),
    claims=CLAIMS,
)
