"""The body_scheme experiment's typed config and its presets."""
from __future__ import annotations

from dataclasses import dataclass, field

from ...config import Config, setting, with_overrides

KINDS = ("fig7", "failure")
FAULTS = ("block_joint", "deform_link", "tool")
REFAULTS = ("same", "where_it_is")
NOISE_LEVELS = ("vision", "paper")


@dataclass(frozen=True)
class RobotConfig(Config):
    """The robot, its camera and how it babbles."""

    model: str = setting("manipulator6_markers", doc="bundled model with tagged markers and a fixed camera")
    camera: str = setting("scene_camera", doc="the model camera that sees the markers")
    image_width: int = setting(1280, unit="px", range="[64, 4096]", doc="camera image width (the paper's 1280)")
    image_height: int = setting(960, unit="px", range="[48, 4096]", doc="camera image height (the paper's 960)")
    settle_s: float = setting(2.0, unit="s", range="(0, 60]",
                              doc="each action is held this long before the frame is taken (the servos settle)")
    babble_range: float = setting(0.5, range="(0, 1]",
                                  doc="actions are drawn uniformly from this fraction of each joint's range, "
                                      "centred on the range's middle")
    max_angle_deg: float = setting(60.0, unit="deg", range="(0, 90]",
                                   doc="the babbling check: a marker counts as visible if its tag faces the camera "
                                       "within this angle (and projects inside the image)")
    min_visible: int = setting(-1, unit="markers", range="[-1, 1000]",
                               doc="markers predicted visible for an action to be sent (-1: all)")
    max_tries: int = setting(2000, unit="draws", range="[1, 1000000]",
                             doc="random draws per accepted action before the run gives up")


@dataclass(frozen=True)
class VisionConfig(Config):
    """The observations: the vision core's own noise, or with noise injected at the paper's level."""

    noise: str = setting("vision", choices=NOISE_LEVELS,
                         doc="vision: the rendered tags as the AprilTag tracker measures them; paper: plus "
                             "Gaussian noise per marker at the paper's level")
    paper_position_sigma_m: float = setting(0.044, unit="m", range="[0, 1]",
                                            doc="injected position noise: RMS (3-D) of the difference of two "
                                                "markers, each marker getting 1/sqrt(2) of it (the paper's "
                                                "sigma = 44 mm at 2 m)")
    paper_rotation_sigma_deg: float = setting(15.0, unit="deg", range="[0, 90]",
                                              doc="injected rotation noise: RMS angle of the relative rotation of "
                                                  "two markers, 1/sqrt(2) each (the paper's 3 sigma_rot = 45 deg)")
    calibration_samples: int = setting(20, unit="frames", range="[2, 10000]",
                                       doc="babbling frames that measure the noise of each link's observed "
                                           "transform against the nominal model at the commanded action (not "
                                           "learnt from)")


@dataclass(frozen=True)
class LearnerConfig(Config):
    """The body scheme (myoctl.bodyscheme.BodySchemeConfig and LocalModelConfig)."""

    max_complexity: int = setting(1, unit="actions", range="[0, 6]", doc="most actions one local model depends on")
    complexity_penalty: float = setting(2.5, range="[0, inf)", doc="per action dependency, in cost units")
    patience: int = setting(15, unit="samples", range="[1, 10000]",
                            doc="samples without a valid structure before new models are sampled (|D_test|)")
    score_seed_window: bool = setting(True, doc="new models are scored leave-one-out on the patience samples "
                                                "they are trained on, so a right one is valid at once (the paper "
                                                "evaluates on the last |D_test| samples; whether in or out of "
                                                "sample it does not say); false: only on the samples that "
                                                "follow")
    patience_from_first_failure: bool = setting(
        True, doc="patience counts from the first sample of the run of failing samples that made the structure "
                  "invalid (the body was without a valid structure from then; our reading of the paper's "
                  "'|D_test| steps without a valid spanning tree'); false: from the sample in which the "
                  "structure turned invalid")
    rival_recall: bool = setting(
        True, doc="a remembered frozen model that predicts a sample within the thresholds which the structure's "
                  "model of the same two parts mispredicts replaces it at once (our addition: the paper does not "
                  "say how fast a remembered model returns); false: each needs change_samples samples in a row")
    trial_samples: int = setting(60, unit="samples", range="[1, 100000]",
                                 doc="samples a newly sampled model may learn without being valid before it is "
                                     "dropped")
    train_window: int = setting(30, unit="samples", range="[1, 10000]", doc="training window (the paper's 30)")
    test_window: int = setting(15, unit="samples", range="[1, 10000]", doc="test window (the paper's 15)")
    min_test: int = setting(5, unit="samples", range="[1, 10000]", doc="test samples before a model can be valid")
    lengthscale: float = setting(2.0, unit="rad", range="(0, 100]",
                                 doc="GP lengthscale on every action (chosen against 1 rad on dev seeds: 0-17 "
                                     "for Table I, 0-5 for Fig. 7; the tuning_lengthscale_* sweeps of "
                                     "docs/results/body_scheme, where the deformed limb recovered sooner)")
    outlier_factor: float = setting(3.0, range="[1, 100]", doc="outlier gate in units of the threshold 3 sigma")
    min_inlier_fraction: float = setting(0.8, range="(0, 1]", doc="inliers a valid model needs in its test window")
    change_samples: int = setting(3, unit="samples", range="[1, 1000]",
                                  doc="this many samples in a row beyond the thresholds make a model invalid at once")
    learn_beyond_thresholds: bool = setting(
        False, doc="an established valid model learns the samples it mispredicts beyond a threshold; false (chosen "
                   "on dev seeds 0-5: the tuning_learn_beyond_thresholds sweep, where a blocked roll joint at the "
                   "paper's noise was first noticed in 5 runs of 6 against 3): it does not, so the first samples of a "
                   "body change are not absorbed before change_samples of them notice it")
    drop_contradicted: bool = setting(
        True, doc="a young model that mispredicts most of its test window drops from its training window the "
                   "sample the others contradict most (its leave-one-out error beyond the outlier gate plus 3 of "
                   "the prediction's RMS errors), once the window holds test_window samples (fewer are "
                   "extrapolation everywhere): it learns every sample, flipped tag poses too, and a kept flip "
                   "spoils its fit (a bent link's new model at the vision core's noise, 3 flips among 29 samples, "
                   "never became valid). Chosen against false on the dev seeds (the tuning_drop_contradicted_* "
                   "sweeps: the deformed limb at the vision core's noise recovered sooner, the paper's noise the "
                   "same); the *_no_drop_contradicted rows are its ablation")
    threshold_scale: float = setting(1.0, range="(0, 100]",
                                     doc="the thresholds are threshold_scale x 3 sigma of the measured noise "
                                         "(1: the paper's theta = 3 sigma)")


@dataclass(frozen=True)
class ScenarioConfig(Config):
    """What the robot goes through."""

    kind: str = setting("failure", choices=KINDS,
                        doc="fig7: prediction and control error against training samples; failure: a fault at "
                            "event_times[0], repaired at [1], again at [2] (Table I)")
    samples: int = setting(400, unit="samples", range="[1, 100000]", doc="learning samples (failure) or the most "
                                                                         "training samples (fig7)")
    fault: str = setting("block_joint", choices=FAULTS,
                         doc="block_joint: the fault joint is blocked where it is; deform_link / tool: the fault "
                             "body is offset by fault_offset_m and turned by fault_angle_deg about fault_axis")
    fault_joint: str = setting("joint6", doc="the joint block_joint blocks (the end effector's)")
    refault: str = setting("same", choices=REFAULTS,
                           doc="block_joint at event_times[2] (Table I's 'same failure again'): same = the fault "
                               "joint is first moved to the angle it was blocked at the first time, then blocked "
                               "(the body returns to the failed state it had; our reading of 'same'); "
                               "where_it_is = blocked wherever it is then (another body state, which no "
                               "remembered model describes)")
    fault_body: str = setting("link6", doc="the body deform_link and tool offset")
    fault_offset_m: tuple[float, float, float] = setting((0.0, 0.0, 0.05), unit="m", range="[-1, 1]",
                                                         doc="offset of the fault body in its parent's frame")
    fault_axis: tuple[float, float, float] = setting((1.0, 0.0, 0.0), range="[-1, 1]",
                                                     doc="axis of the fault body's extra rotation")
    fault_angle_deg: float = setting(20.0, unit="deg", range="[-180, 180]", doc="the fault body's extra rotation")
    event_times: tuple[int, int, int] = setting((100, 200, 300), unit="samples", range="[0, 100000]",
                                                doc="fault, repair, fault again")
    pretrain_samples: int = setting(30, unit="samples", range="[0, 10000]",
                                    doc="failure: the engineered start's models (the true chain) learn from this "
                                        "many samples before t = 0")
    recovery_hold: int = setting(3, unit="samples", range="[1, 100]",
                                 doc="recovered once the end effector is predicted within the thresholds on this "
                                     "many samples in a row")
    test_points: int = setting(30, unit="configurations", range="[1, 10000]",
                               doc="fig7: held-out configurations the prediction error is measured on")
    control_targets: int = setting(5, unit="targets", range="[1, 1000]",
                                   doc="fig7: reachable targets the learned model drives the arm to, per size")
    scratch_samples: int = setting(80, unit="samples", range="[0, 100000]",
                                   doc="fig7: a scheme learnt from scratch on this many samples, to check the "
                                       "structure it finds (0: skip)")


@dataclass(frozen=True)
class BodySchemeExperimentConfig(Config):
    robot: RobotConfig = field(default_factory=RobotConfig)
    vision: VisionConfig = field(default_factory=VisionConfig)
    learner: LearnerConfig = field(default_factory=LearnerConfig)
    scenario: ScenarioConfig = field(default_factory=ScenarioConfig)


BASE = BodySchemeExperimentConfig()
# Table I, blocked joint: the end-effector joint (joint6) blocked at t = 100,
# released at 200, blocked again at 300.
BLOCKED_JOINT = BASE
# Table I, deformed limb: the last link bent by 60 deg and pushed 10 cm out.
# The paper gives no magnitude; this one exceeds its thresholds (3 sigma =
# 150 mm, 45 deg), so that it can be noticed at the paper's noise too (a 20 deg,
# 5 cm bend is within them: seed 100 at the paper's noise never noticed it).
# The bend is about the link's y axis, the tag's normal, so the tag still faces
# the camera (bent about x it turned away: the end effector was seen too
# rarely to relearn, seeds 200-203 at the vision core's noise).
DEFORMED_LIMB = with_overrides(BASE, {"scenario.fault": "deform_link", "scenario.fault_offset_m": (0.0, 0.0, 0.10),
                                      "scenario.fault_axis": (0.0, 1.0, 0.0), "scenario.fault_angle_deg": 60.0})
# Scenario 2: a tool in the gripper held at another pose (10 cm further, turned 30 deg about z).
TOOL = with_overrides(BASE, {"scenario.fault": "tool", "scenario.fault_offset_m": (0.0, 0.0, 0.10),
                             "scenario.fault_axis": (0.0, 0.0, 1.0), "scenario.fault_angle_deg": 30.0})
# Fig. 7: the 2-DOF arm, up to 20 training samples.
FIG7 = with_overrides(BASE, {"robot.model": "arm2_markers", "robot.babble_range": 0.8, "scenario.kind": "fig7",
                             "scenario.samples": 20, "scenario.fault_joint": "joint2", "scenario.fault_body": "link2"})

# An extension beyond the paper (its Fig. 7 robot had 2 DOF): the Fig. 7 protocol on the 6-DOF arm of the
# failure scenarios, and its chain learnt from scratch out of every marker pair's local models.
FIG7_ARM6 = with_overrides(BASE, {"scenario.kind": "fig7", "scenario.samples": 20, "scenario.scratch_samples": 150})


def _paper_noise(cfg: BodySchemeExperimentConfig) -> BodySchemeExperimentConfig:
    return with_overrides(cfg, {"vision.noise": "paper"})


PRESETS = {"blocked_joint": BLOCKED_JOINT, "blocked_joint_paper_noise": _paper_noise(BLOCKED_JOINT),
           "deformed_limb": DEFORMED_LIMB, "deformed_limb_paper_noise": _paper_noise(DEFORMED_LIMB),
           "tool": TOOL, "tool_paper_noise": _paper_noise(TOOL),
           "fig7": FIG7, "fig7_paper_noise": _paper_noise(FIG7),
           "fig7_arm6": FIG7_ARM6, "fig7_arm6_paper_noise": _paper_noise(FIG7_ARM6)}


def quick(cfg: BodySchemeExperimentConfig) -> BodySchemeExperimentConfig:
    """A short run at 640 x 480: failure with events at 40 / 80 / 120 of 150 samples; fig7 up to 8 samples."""
    over = {"robot.image_width": 640, "robot.image_height": 480, "vision.calibration_samples": 5}
    if cfg.scenario.kind == "failure":
        over.update({"scenario.samples": 150, "scenario.event_times": (40, 80, 120), "scenario.pretrain_samples": 20})
    else:
        over.update({"scenario.samples": 8, "scenario.test_points": 10, "scenario.control_targets": 2,
                     "scenario.scratch_samples": 30})
    return with_overrides(cfg, over)

