"""The paper's claims (Sturm et al.) as data, set beside ours by the report."""
from __future__ import annotations

from ..base import Claim
from .config import NOISE_LEVELS

# Table I: recovery time (samples) after the failure / the repair / the same
# failure again, mean ± std over 20 runs each.
PAPER_TABLE_I = {
    "block_joint": {"recovery_after_failure": (16.50, 1.20), "recovery_after_repair": (0.45, 0.8),
                    "recovery_after_failure_again": (0.65, 1.15)},
    "deform_link": {"recovery_after_failure": (20.20, 1.96), "recovery_after_repair": (11.10, 0.83),
                    "recovery_after_failure_again": (12.10, 1.64)},
}
# Scenario 1 (Figs. 5-6, one run): after the block at t = 100 a new local model is sampled at t = 115, in use
# at t = 126 (and trained by about t = 135, which our recovery time measures: Table I's rows).
PAPER_SCENARIO_1 = {"new_model_sampled_after_failure": (15, "a new local model sampled", "t = 115"),
                    "new_model_in_use_after_failure": (26, "a new local model in use", "t = 126")}
PAPER_VISIBILITY = 0.868
PAPER_FIG7_SAMPLES = 7  # "after 7 samples" (caption); "about 15" in the text

_NOISE = {"vision": "at the vision core's own noise", "paper": "with noise injected at the paper's level"}
_RECOVERY_NOTE = ("samples from the event until the end effector (relative to the base marker, predicted through "
                  "the structure in use before the sample is learnt) is within the thresholds on 3 samples in a "
                  "row; thresholds 3 sigma of the base-to-end-effector noise measured in calibration (our choice: "
                  "the paper does not define its recovery time); the claim holds if our mean is within the "
                  "paper's mean + 2 sd; a run that does not recover before the next event counts that whole "
                  "interval, and so does a failure the scheme never noticed (no model of its structure turned "
                  "invalid: the fault stayed within the thresholds)")
_FIG7_NOTE = ("the true chain's local models learnt from n samples (the structure given, as for the paper's "
              "robot with known ground truth); mean end-effector position error over 30 held-out configurations "
              "against the exact pose; the marker noise is the observed end effector's error; never below it "
              "counts as 21")
_CONTROL_NOTE = ("mean exact end-effector error, relative to the base marker, after reaching 5 targets through "
                 "the model learnt from 20 samples, over the perception noise; 'about' read as within 1.5x")

_TIMELINE_NOTE = ("samples from the block at t = 100 until the scheme samples its first new local model / until a "
                  "model created after the block is in the structure; one run in the paper (Figs. 5-6), the mean "
                  "over ours; 'about' read as within 1.5x the paper's; never before the repair counts the whole "
                  "interval")
_SCRATCH_NOTE = ("a scheme learning from scratch out of every marker pair's local models of up to one action "
                 "(147 on the 6-DOF arm) over scenario.scratch_samples samples; 1 if the structure at the end is the "
                 "true chain, the mean over the seeds")
_ARM2, _ARM6 = {"robot.model": "arm2_markers"}, {"robot.model": "manipulator6_markers"}
_EVENTS = (("recovery_after_failure", "after the failure"), ("recovery_after_repair", "after the repair"),
           ("recovery_after_failure_again", "after the same failure again"))
_FAULT_NAMES = {"block_joint": "blocked joint", "deform_link": "deformed limb"}


def _table_claims() -> tuple:
    out = []
    for fault, rows in PAPER_TABLE_I.items():
        for metric, label in _EVENTS:
            mean, sd = rows[metric]
            for noise in NOISE_LEVELS:
                out.append(Claim(
                    f"{fault}_{metric}_{noise}",
                    f"Table I, {_FAULT_NAMES[fault]}: recovery {label} ({_NOISE[noise]})",
                    f"{mean:.2f} ± {sd:.2f} samples", metric, "<=", mean + 2 * sd,
                    where={"scenario.kind": "failure", "scenario.fault": fault, "vision.noise": noise,
                           "learner.rival_recall": True},
                    protocol=_RECOVERY_NOTE, unit="samples"))
        for noise in NOISE_LEVELS:
            out.append(Claim(f"{fault}_full_recovery_{noise}",
                             f"Table I, {_FAULT_NAMES[fault]}: full recovery in every run ({_NOISE[noise]})",
                             "20 of 20 runs", "full_recovery", ">=", 1.0,
                             where={"scenario.kind": "failure", "scenario.fault": fault, "vision.noise": noise,
                           "learner.rival_recall": True},
                             protocol="mean over the runs of 1 (all three recoveries happened) or 0"))
    for metric, (samples, what, when) in PAPER_SCENARIO_1.items():
        for noise in NOISE_LEVELS:
            out.append(Claim(f"scenario1_{metric}_{noise}",
                             f"Figs. 5-6, blocked joint: {what} {samples} samples after the block ({_NOISE[noise]})",
                             f"{samples} samples ({when}, one run)", metric, "<=", 1.5 * samples,
                             where={"scenario.kind": "failure", "scenario.fault": "block_joint", "vision.noise": noise,
                                    "learner.rival_recall": True},
                             protocol=_TIMELINE_NOTE, unit="samples"))
    return tuple(out)


CLAIMS = (
    _table_claims()
    + tuple(Claim(f"fig7_prediction_{noise}",
                  f"Fig. 7: the prediction beats the marker noise after {PAPER_FIG7_SAMPLES} samples ({_NOISE[noise]})",
                  f"{PAPER_FIG7_SAMPLES} samples (caption; 'about 15' in the text)", "samples_to_beat_noise", "<=",
                  float(PAPER_FIG7_SAMPLES), where={"scenario.kind": "fig7", "vision.noise": noise, **_ARM2},
                  protocol=_FIG7_NOTE, unit="samples") for noise in NOISE_LEVELS)
    + tuple(Claim(f"fig7_control_{noise}", f"Fig. 7: control error about the perception noise ({_NOISE[noise]})",
                  "≈ perception noise", "control_over_noise", "<=", 1.5,
                  where={"scenario.kind": "fig7", "vision.noise": noise, **_ARM2}, protocol=_CONTROL_NOTE,
                  unit="ratio")
            for noise in NOISE_LEVELS)
    # The extension beyond the paper: Fig. 7's protocol on the 6-DOF arm (fig7_arm6*), and its chain from scratch.
    + tuple(Claim(f"arm6_{what}_{noise}", f"extension beyond the paper: the 6-DOF arm, {text} ({_NOISE[noise]})",
                  "— (not in the paper: its Fig. 7 robot had 2 DOF)", metric, relation, threshold,
                  where={"scenario.kind": "fig7", "vision.noise": noise, **_ARM6},
                  protocol=note, unit=unit)
            for what, text, metric, relation, threshold, note, unit in (
                ("scratch", "learnt from scratch, the structure is its kinematic chain", "scratch_structure_correct",
                 ">=", 1.0, _SCRATCH_NOTE, ""),
                ("prediction", "the prediction beats the marker noise within 20 samples", "samples_to_beat_noise",
                 "<=", 20.0, _FIG7_NOTE, "samples"),
                ("control", "control error about the perception noise", "control_over_noise", "<=", 1.5,
                 _CONTROL_NOTE, "ratio"))
            for noise in NOISE_LEVELS)
    + (Claim("visibility", "markers visible 86.8 % of the time (the paper's hardware)", "0.868", "visibility", ">=",
             PAPER_VISIBILITY, where={"scenario.kind": "failure", "vision.noise": "vision"},
             protocol="fraction of marker observations detected over all frames of the run (babbling checked "
                      "for predicted visibility, so ours is not the paper's free babbling)"),
       Claim("real_time", "the whole method runs in real time for the camera loop: its update per sample (every "
                          "local model's, and the structure search) is faster than a camera frame",
             "(not the paper's: issue 16's target) update p99 < frame time", "timing.update_ms.p99", "<", 0.05,
             kind="beats_metric", other="timing.frame_ms.median",
             where={"scenario.kind": "failure", "vision.noise": "vision"},
             protocol="wall clock per sample on this project's 2-core machine with 2 runs at once: BodyScheme.observe's "
                      "p99 against the median frame (rendering the 1280 x 960 image and detecting the tags); Welch's "
                      "t-test over the seeds", unit="ms"),)
)
