"""The ds_reaching experiment's typed config and its presets."""
from __future__ import annotations

from dataclasses import dataclass, field

from ...config import Config, setting, with_overrides

TASKS = ("box", "grasp")
MODELS = ("velocity", "acceleration")


@dataclass(frozen=True)
class SceneConfig(Config):
    """The robot and where things are (arm4_reach)."""

    model: str = setting("arm4_reach", doc="bundled model: 4-DOF arm, hand with thumb and fingers, box, piece")
    end_effector: str = setting("grasp_center", doc="the site the task space is the position of")
    start_height_m: float = setting(0.44, unit="m", range="[0.41, 0.7]",
                                    doc="starts: the end effector this high above the floor (the table top is at "
                                        "0.40 m)")
    grid_x_m: tuple[float, float] = setting((0.14, 0.34), unit="m", range="[-1, 1]",
                                            doc="starts: the grid's extent in x (forward)")
    grid_y_m: tuple[float, float] = setting((-0.30, 0.05), unit="m", range="[-1, 1]",
                                            doc="starts: the grid's extent in y (left is +y)")
    box_shift_m: float = setting(0.04, unit="m", range="[0, 0.2]",
                                 doc="demonstrations: the box is moved uniformly within +- this in x and y on the "
                                     "table (the paper: only within the table plane)")


@dataclass(frozen=True)
class TeacherConfig(Config):
    """The scripted teacher: smooth via-point motions of the hand, as a person guiding the arm."""

    demonstrations: int = setting(26, unit="motions", range="[2, 1000]",
                                  doc="demonstrations (the paper: 26 for the box task, 24 for the grasp task)")
    duration_s: tuple[float, float] = setting((4.0, 6.0), unit="s", range="(0, 60]",
                                              doc="each demonstration lasts uniformly this long (time-normalised "
                                                  "to `steps` afterwards)")
    clearance_m: float = setting(0.10, unit="m", range="[0, 0.3]",
                                 doc="box task: the hand passes this high above the box's rim (via point over the "
                                     "edge nearest the start); grasp task: the approach via point this far from "
                                     "the piece (above it or in front of it)")
    variability_m: float = setting(0.01, unit="m", range="[0, 0.1]",
                                   doc="the teacher's variability: sd of each via point's offset per axis")
    front_reach_m: float = setting(0.09, unit="m", range="[-1, 1]",
                                   doc="grasp task: a start more than this behind the piece (toward the robot, in "
                                       "x) is approached from the front, any other from above (the paper does not "
                                       "say where its teacher switched). 0.09 was chosen among 0, 0.03, 0.06 and "
                                       "0.09 on the grasp tuning seeds 11-18 for the acceleration model's "
                                       "successes (tuning_front_reach_grasp_seeds11_18); at it the start grid's "
                                       "two rows nearest the robot (10 and 12 cm behind the piece) are "
                                       "approached from the front, beyond 0.10 only one")
    smoothing_steps: float = setting(5.0, unit="steps", range="[0, 100]",
                                     doc="sd of the Gaussian filter on the time-normalised demonstrations")
    hold_steps: int = setting(200, unit="steps", range="[0, 100000]",
                              doc="the teacher holds the final posture this long before its own success is "
                                  "judged (the servos settle within it)")


@dataclass(frozen=True)
class ModelConfig(Config):
    """The GMMs: the task model (velocity or acceleration) and the target configuration's GMR."""

    max_components: int = setting(8, unit="components", range="[1, 30]",
                                  doc="the task model's K is chosen by BIC among 1..max_components")
    target_max_components: int = setting(3, unit="components", range="[1, 10]",
                                         doc="the GMR of the final arm configuration against the target location: "
                                             "K by BIC among 1..this")
    initialisation: str = setting("time", choices=("time", "kmeans++"),
                                  doc="how EM starts for the task models: time = the time-based start (component "
                                      "k from the k-th of K equal slices of every demonstration's time, "
                                      "Calinon's initialisation as in PbDlib); kmeans++ = k-means++ seeding, "
                                      "best of three. The paper does not say; time was chosen on the grasp tuning "
                                      "seeds 11-18 (acceleration model: 0.863 against 0.768 of 21 starts, "
                                      "tuning_initialisation_grasp_seeds11_18), the box's seed 0 the same (24 of 24 "
                                      "either way)")
    covariance_floor: float = setting(1e-4, range="(0, 1)",
                                      doc="the EM's covariance floor, a fraction of each dimension's variance")
    row_stride: int = setting(2, unit="steps", range="[1, 50]",
                              doc="every this-many time steps of each demonstration are fitted")
    tau: float = setting(1.0, unit="steps", range="(0, 100]", doc="the acceleration model's tau (Eq. 4; paper 1)")


@dataclass(frozen=True)
class ControllerConfig(Config):
    """The reproduction: Eqs. 5-12 with the paper's constants, per control step."""

    alpha: float = setting(0.12, range="(0, 1]", doc="Eq. 5 damping gain per step (paper 0.12)")
    beta: float = setting(0.06, range="(0, 10]", doc="Eq. 5 stiffness over alpha per step (paper 0.06)")
    alpha_gamma: float = setting(0.06, range="(0, 1]", doc="Eq. 6 gain per step (paper 0.06)")
    time_scale: float = setting(12.0, unit="control steps", range="(0, 100]",
                                doc="control steps one step of the paper's constants spans (alpha / s, beta / s, "
                                    "alpha_gamma / s: the same dynamics, slower). The paper does not state the time "
                                    "unit of its constants; read per control step (1), gamma has fallen to 0.2 by "
                                    "step 100 of a 500-step motion and the attractor, not the task model, makes "
                                    "most of it. 12 was chosen on seed 0 among 4, 8 and 12 as the value with the "
                                    "most successes over both tasks and both models (tuning_time_scale_*); the grasp preset uses 10, chosen "
                                    "among 8-14 on tuning seeds 0 and 11-17 for the acceleration model's grasp "
                                    "successes (tuning_time_scale_grasp_seeds11_18 keeps 8, 10, 12 on seeds 11-18)")
    steps: int = setting(500, unit="steps", range="[10, 100000]",
                         doc="the time-normalised motion's length (the paper's 500); the velocity model's t runs "
                             "over it")
    settle_max_steps: int = setting(2500, unit="steps", range="[0, 100000]",
                                    doc="after the motion's length the controller runs on until the motion has "
                                        "ended (gamma below gamma_done, the end effector at rest: rest_step_m), "
                                        "at most this many steps; success is judged then. The paper does not say "
                                        "when it judged; with its constants per step gamma is below 0.05 by step "
                                        "160, within the 500 steps, but slowed by time_scale 12 only by step "
                                        "1900: judged at a fixed step 700, gamma was still 0.5 and the motion "
                                        "half done")
    gamma_done: float = setting(0.05, range="(0, 1)",
                                doc="the motion has ended once gamma (Eq. 6) is below this and the end effector "
                                    "is at rest")
    rest_step_m: float = setting(2e-5, unit="m/step", range="(0, 0.01]",
                                 doc="at rest: the end effector moved less than this in each of the last "
                                     "rest_window steps")
    rest_window: int = setting(20, unit="steps", range="[1, 10000]", doc="see rest_step_m")
    release_steps: int = setting(100, unit="steps", range="[0, 100000]",
                                 doc="box task: steps the released object gets to fall into the box")


@dataclass(frozen=True)
class EvaluationConfig(Config):
    """Success, judged in the simulator."""

    starts: int = setting(24, unit="starts", range="[1, 1000]",
                          doc="reproductions from this many grid starts (the paper: 24 box, 21 grasp)")
    upright_deg: float = setting(15.0, unit="deg", range="(0, 90]",
                                 doc="grasp task: the piece counts as knocked over when tilted more than this")
    piece_moved_m: float = setting(0.02, unit="m", range="(0, 1]",
                                   doc="grasp task: ... or pushed further than this on the table")
    move_box_at_step: int = setting(-1, unit="steps", range="[-1, 100000]",
                                    doc="Fig. 6: the box moves at this step of each reproduction (-1: never)")
    move_box_by_m: tuple[float, float] = setting((0.0, -0.06), unit="m", range="[-0.3, 0.3]",
                                                 doc="Fig. 6: the box's move in x and y (the default: 6 cm to "
                                                     "the right, away from the starts; moved 6 cm left, toward "
                                                     "them, the box lands on the hands of the starts beside it)")


@dataclass(frozen=True)
class DsReachingConfig(Config):
    task: str = setting("box", choices=TASKS, doc="box: put the carried object into the box; grasp: reach to "
                                                   "grasp the chess piece")
    scene: SceneConfig = field(default_factory=SceneConfig)
    teacher: TeacherConfig = field(default_factory=TeacherConfig)
    model: ModelConfig = field(default_factory=ModelConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    evaluation: EvaluationConfig = field(default_factory=EvaluationConfig)


BASE = DsReachingConfig()
BOX = BASE
GRASP = with_overrides(BASE, {"task": "grasp", "teacher.demonstrations": 24, "evaluation.starts": 21,
                             "controller.time_scale": 10.0})
BOX_MOVED = with_overrides(BOX, {"evaluation.move_box_at_step": 60})
PRESETS = {"box": BOX, "grasp": GRASP, "box_moved": BOX_MOVED}


def quick(cfg: DsReachingConfig) -> DsReachingConfig:
    """A short run: 6 demonstrations, 4 starts, K up to 4."""
    return with_overrides(cfg, {"teacher.demonstrations": 6, "evaluation.starts": 4, "model.max_components": 4,
                                "model.row_stride": 5, "controller.settle_max_steps": 100,
                                "teacher.hold_steps": 50})
