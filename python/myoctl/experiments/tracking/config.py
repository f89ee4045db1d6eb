"""The tracking experiment's typed config and its presets."""
from __future__ import annotations

from dataclasses import dataclass, field

from ...config import Config, ConfigError, setting, with_overrides

VARIANTS = ("full", "no_esn", "no_gp", "random_babbling")
PROTOCOLS = ("paper", "ours")
POSITIONS = ("xyz", "xy")
TRAJECTORY_KINDS = ("ellipse", "circle", "figure_eight")


# ---------------------------------------------------------------------------
# Config


@dataclass(frozen=True)
class PlantConfig(Config):
    """The arm: a bundled model or your own MJCF file (docs/user_models.md)."""

    model: str = setting("arm2_muscle4", doc="bundled model name, or a path to an MJCF file following "
                                             "docs/user_models.md")
    control_dt: float = setting(0.04, unit="s", range="(0, 1]", doc="control period: one learner step")
    esn_substeps: int = setting(2, unit="plant steps", range="[1, 20]",
                                doc="plant steps per control step; the reservoir reads the sensors after each")
    hand_marker: str = setting("marker_hand", doc="marker site whose position is the hand")
    dead_time: float = setting(-1.0, unit="s", range="[-1, 10]",
                               doc="command dead time (-1: the model's own, myoctl_dead_time)")
    dead_time_jitter: float = setting(0.0, unit="s", range="[0, 10]",
                                      doc="a varying dead time: each control period it is dead_time plus a "
                                          "uniform draw of 0..dead_time_jitter (0: fixed)")


@dataclass(frozen=True)
class SensingConfig(Config):
    """How the hand is observed."""

    camera: bool = setting(False, doc="observe the hand through the camera and AprilTag tracking "
                                      "instead of the exact marker site")
    camera_name: str = setting("floor_camera", doc="model camera that sees the hand's tag ('' = none)")
    image_width: int = setting(640, unit="px", range="[16, 4096]", doc="camera image width")
    image_height: int = setting(480, unit="px", range="[16, 4096]", doc="camera image height")
    proprioception: str = setting("lengths", choices=("lengths", "pressures_tensions"),
                                  doc="what the learner senses of its actuators: their lengths (the Hill arms' "
                                      "muscle lengths, m), or, as the paper's real PAM arm, the PAM pressures "
                                      "(bar) and cable tensions (N; exact: the plant models no tension sensor); "
                                      "the learner standardises each by its warm-up mean and sd")
    position: str = setting("xyz", choices=POSITIONS,
                            doc="what the learner senses of the hand and is scored on: the 3-D marker (xyz; the "
                                "paper's marker is 3-D) or its projection on the task plane (xy); with xyz the "
                                "trajectory and the babbling goals lie on the surface the hand sweeps (task_surface)")
    marker_noise_m: float = setting(0.0, unit="m", range="[0, 1]",
                                    doc="hand marker noise, std per axis (0 and length_noise_m 0: the model's own "
                                        "noise; the tracking arms have none, like the paper's simulation)")
    length_noise_m: float = setting(0.0, unit="m", range="[0, 1]",
                                    doc="muscle length noise, std (non-zero: replaces the model's noise settings)")


@dataclass(frozen=True)
class LearnerConfig(Config):
    """The inverse model: ESN reservoir + online local GPs (the paper's Table I kinds)."""

    n_units: int = setting(100, unit="units", range="[1, 5000]", doc="reservoir size")
    spectral_radius: float = setting(0.9, range="(0, 2]", doc="spectral radius of the reservoir weights")
    input_scale: float = setting(0.2, range="[0, 100]", doc="scale of the reservoir's input weights")
    sparsity: float = setting(0.1, range="(0, 1]", doc="fraction of non-zero reservoir weights")
    feed_command: bool = setting(False, doc="feed the executed command back into the reservoir (the paper's §V-B)")
    max_models: int = setting(40, unit="models", range="[1, 10000]", doc="maximum number of local GPs")
    max_points: int = setting(200, unit="points", range="[1, 100000]",
                              doc="points per local GP (then Sherman-Morrison replacement)")
    n_pred: int = setting(3, unit="models", range="[1, 1000]", doc="local GPs blended per prediction")
    delay: int = setting(2, unit="control steps", range="[1, 100]",
                         doc="steps between a command and the displacement it is paired with")
    min_closeness: float = setting(0.3, range="[0, 1]", doc="a point closer than this to every model opens a new one")
    refactor_lag: int = setting(16, unit="updates of one local GP", range="[0, 100000]",
                                doc="0: a local GP's O(N^3) rebuild runs inside the control step that asks for it "
                                    "(10-40 ms at 400 points here); > 0: in a worker thread, swapped in this many of "
                                    "its updates later, >= 16 control periods (IncrementalGPConfig.refactor_lag)")
    max_displacement: float = setting(0.0, unit="m", range="[0, inf)",
                                      doc="cap on the wanted displacement (0 = no cap)")


@dataclass(frozen=True)
class BabblingConfig(Config):
    """Goal babbling: what the learner tries while it learns."""

    learn_steps: int = setting(12000, unit="control steps", range="[0, 10000000]", doc="goal-babbling steps")
    warmup_steps: int = setting(100, unit="control steps", range="[2, 1000000]",
                                doc="random activation before anything is learned")
    opt_obs: int = setting(200, unit="pairs", range="[2, 100000]", doc="pairs for the hyperparameter fit")
    fit_window_steps: int = setting(100, unit="control steps", range="[0, 100000]",
                                    doc="steps the hyperparameter fit runs in the background while random "
                                        "activation goes on (0: the fit blocks one step)")
    pace_fit_window: bool = setting(True, doc="run the fit window at real time (one control period per step), "
                                              "so the background fit gets the wall time it has on a robot")
    noise_stddev: float = setting(0.15, unit="command units", range="[0, inf)",
                                  doc="exploration noise standard deviation")
    noise_hold: int = setting(4, unit="control steps", range="[1, 10000]", doc="steps each noise draw is held")
    goal_timeout: int = setting(20, unit="control steps", range="[1, 100000]", doc="steps before a new goal")
    goal_tolerance: float = setting(0.01, unit="m", range="(0, inf)", doc="a goal closer than this is reached")
    goal_enlarge: float = setting(1.4, range="(0, 100]",
                                  doc="goals fill the trajectory's bounding ellipse enlarged by this factor")
    n_goals: int = setting(200, unit="goals", range="[1, 1000000]", doc="size of the babbling goal set")


@dataclass(frozen=True)
class TrajectoryConfig(Config):
    """The trajectory to track: a curve in the task plane (x, y), lifted onto the surface the hand sweeps
    when the position is 3-D (sensing.position = xyz)."""

    kind: str = setting("ellipse", choices=TRAJECTORY_KINDS, doc="shape")
    centre: tuple[float, float] = setting((0.0, 0.0), unit="m", range="[-10, 10]",
                                          doc="offset of the centre from the origin")
    semi_major: float = setting(0.10, unit="m", range="(0, 10]",
                                doc="ellipse semi-major axis (x); circle radius; figure eight half width")
    semi_minor: float = setting(0.06, unit="m", range="(0, 10]",
                                doc="ellipse semi-minor axis (y); figure eight half height; unused by circle")
    n_points: int = setting(100, unit="points", range="[4, 1000000]", doc="points per lap, one per control step")
    origin: str = setting("relaxed", choices=("relaxed", "workspace"),
                          doc="origin: the relaxed hand, or the mean hand over 40 random commands")


@dataclass(frozen=True)
class EvaluationConfig(Config):
    """How tracking is scored and filmed."""

    protocol: str = setting("paper", choices=PROTOCOLS,
                            doc="paper: the goal is the next trajectory point each step, every lap scored; "
                                "ours: the goal is the point `delay` steps ahead, the last eval_laps scored")
    learn_while_tracking: bool = setting(True, doc="the learner keeps learning (Algorithm 2) while it tracks")
    laps: int = setting(12, unit="laps", range="[1, 100000]", doc="laps tracked")
    eval_laps: int = setting(10, unit="laps", range="[1, 100000]",
                             doc="last laps scored by protocol ours (<= laps); also reported under paper")
    video_laps: int = setting(2, unit="laps", range="[1, 100000]", doc="last laps filmed by --video (<= laps)")
    video_camera: str = setting("overview", doc="model camera filmed by --video")
    video_width: int = setting(640, unit="px", range="[16, 4096]", doc="video width (even)")
    video_height: int = setting(480, unit="px", range="[16, 4096]", doc="video height (even)")


@dataclass(frozen=True)
class TrackingConfig(Config):
    """The tracking experiment: plant, sensing, learner, babbling, trajectory, evaluation."""

    variant: str = setting("full", choices=VARIANTS,
                           doc="full model or an ablation: no_esn (the reservoir replaced by its input: the "
                               "muscle lengths), no_gp (local linear models: ridge), random_babbling")
    plant: PlantConfig = field(default_factory=PlantConfig)
    sensing: SensingConfig = field(default_factory=SensingConfig)
    learner: LearnerConfig = field(default_factory=LearnerConfig)
    babbling: BabblingConfig = field(default_factory=BabblingConfig)
    trajectory: TrajectoryConfig = field(default_factory=TrajectoryConfig)
    evaluation: EvaluationConfig = field(default_factory=EvaluationConfig)

    def __post_init__(self):
        super().__post_init__()
        ev = self.evaluation
        if ev.eval_laps > ev.laps:
            raise ConfigError(f"evaluation.eval_laps: must be <= evaluation.laps ({ev.laps}), got {ev.eval_laps}")
        if ev.video_laps > ev.laps:
            raise ConfigError(f"evaluation.video_laps: must be <= evaluation.laps ({ev.laps}), got {ev.video_laps}")
        if ev.video_width % 2 or ev.video_height % 2:
            raise ConfigError(f"evaluation.video_width/height: must be even (H.264), "
                              f"got {ev.video_width}x{ev.video_height}")


# Presets: sim1 is the base; the others change only what differs.
SIM1 = TrackingConfig()  # arm2_muscle4: 2-DOF arm, 4 Hill muscles, ellipse
SIM2 = with_overrides(SIM1, {  # arm6_muscle12: 6-DOF arm, 12 Hill muscles, ellipse
    "plant.model": "arm6_muscle12", "plant.control_dt": 0.06, "sensing.camera_name": "",
    "learner.n_units": 150, "learner.max_models": 60, "learner.max_points": 400, "learner.delay": 3,
    "babbling.learn_steps": 30000, "babbling.warmup_steps": 150, "babbling.opt_obs": 300,
    "babbling.noise_stddev": 0.1, "babbling.goal_tolerance": 0.015, "babbling.n_goals": 300,
    "trajectory.semi_major": 0.15, "trajectory.semi_minor": 0.09,
})
# sim1 with a noisy hand marker (5 mm std per axis) and noisy muscle
# lengths (0.5 mm): a camera-grade sensor (benchmarks/tracking_noise.py).
# Tuned for the noise on seeds 0-9 (true-position error, mm, 10 seeds:
# opt_obs 200 / 600 / 1000 at delay 3: 16.5 / 15.4 / 15.5, at delay 4: 19.6 /
# 18.9 / 18.4; sim1's own 200 at delay 2: 16.9 on seeds 0-4; sim1 noise-free
# 11.5 on seeds 0-4): a larger hyperparameter fit sees the noise level better,
# and one more step of delay doubles the displacement each pair measures
# against the same noise. Tried and rejected (seeds 0-4): an alpha-beta
# filter on the measured position (alpha 0.15-0.5, beta 0-0.05, on the
# learning pairs and the command or on the pairs only) lags the babbling
# motions: 16.1 mm at best (alpha 0.5, beta 0), up to 76 mm. Then, on seeds
# 0-9 at opt_obs 600, delay 3 (15.4 mm): points per local GP 400 / 800: 14.9
# / 14.9; 400 points and 24,000 babbling steps: 14.5; 36,000 steps: 15.0 (400)
# / 15.8 (800): more samples to average the noise over, up to a point.
SIM1_NOISY = with_overrides(SIM1, {
    "sensing.marker_noise_m": 0.005, "sensing.length_noise_m": 0.0005,
    "babbling.opt_obs": 600, "learner.delay": 3, "learner.max_points": 400, "babbling.learn_steps": 24000,
})
# The 7-DOF arm with 17 PAMs, a figure 8 with 150 points. Commands are
# pressures in bar (0..6): the exploration noise is in bar too. As the
# paper's real arm, it senses the PAM pressures and cable tensions, no
# lengths, through a dead time of about 6 x 100 ms that varies (the paper
# gives delay 6 at 100 ms and says it varies, not how: here 0.5 s plus a
# uniform 0..0.2 s drawn each control period). These settings do not learn
# through that dead time yet (tuning seed 0, 3-D error over the semi-major
# axis: 3.5; learner.delay 9 / 12: 0.86 / 2.7; the PAM lengths instead of
# pressures and tensions: 1.2, delay 9: 2.5; a still hand: 0.95), while
# pam17_lengths, sensing the PAM lengths through the model's own 10 ms dead
# time, did on tuning seed 0 (0.55) but not on held-out seed 100 (0.99, a
# still hand 0.94: docs/results/tracking/pam17_lengths). The PAM arm hangs at the
# edge of its reach, so the trajectory is centred on the workspace.
PAM17_LENGTHS = with_overrides(SIM2, {  # preset "pam17_lengths": our sensing, not the paper's
    "plant.model": "arm7_pam17", "plant.control_dt": 0.1, "learner.input_scale": 0.5,
    "babbling.learn_steps": 15000, "babbling.noise_stddev": 0.5, "babbling.goal_enlarge": 1.3,
    "trajectory.kind": "figure_eight", "trajectory.semi_major": 0.12, "trajectory.semi_minor": 0.08,
    "trajectory.n_points": 150, "trajectory.origin": "workspace",
})
REAL = with_overrides(PAM17_LENGTHS, {  # preset "pam17"
    "sensing.proprioception": "pressures_tensions", "plant.dead_time": 0.5, "plant.dead_time_jitter": 0.2,
    "learner.delay": 6,
})
# The paper's own parameters (its Table I: learn steps, step time, reservoir
# update period, units, spectral radius, maximum local GPs, points per GP,
# minimum closeness, delay, hyperparameter points) on our arms; every other
# setting is ours, as in the preset it derives from. Their larger fits (400-800
# points on 200 inputs take 10-40 s here) get a fit window to match (40-48 s).
PAPER_SIM1 = with_overrides(SIM1, {
    "plant.control_dt": 0.06, "plant.esn_substeps": 2, "learner.n_units": 200, "learner.spectral_radius": 0.7,
    "learner.max_models": 5, "learner.max_points": 800, "learner.min_closeness": 0.7, "learner.delay": 1,
    "babbling.learn_steps": 16000, "babbling.opt_obs": 800, "babbling.fit_window_steps": 800,
})
PAPER_SIM2 = with_overrides(SIM2, {
    "plant.control_dt": 0.06, "plant.esn_substeps": 2, "learner.n_units": 180, "learner.spectral_radius": 0.6,
    "learner.max_models": 25, "learner.max_points": 1500, "learner.min_closeness": 0.3, "learner.delay": 2,
    "babbling.learn_steps": 30000, "babbling.opt_obs": 600, "babbling.fit_window_steps": 800,
})
PAPER_PAM17 = with_overrides(REAL, {
    "plant.control_dt": 0.1, "plant.esn_substeps": 2, "learner.n_units": 200, "learner.spectral_radius": 0.7,
    "learner.max_models": 10, "learner.max_points": 1100, "learner.min_closeness": 0.35, "learner.delay": 6,
    "babbling.learn_steps": 20000, "babbling.opt_obs": 400, "babbling.fit_window_steps": 400,
})
# "pam17", not "real": a simulated arm like the paper's real one (17 PAMs), not hardware.
PRESETS = {"sim1": SIM1, "sim1_noisy": SIM1_NOISY, "sim2": SIM2, "pam17": REAL,
           "paper_sim1": PAPER_SIM1, "paper_sim2": PAPER_SIM2, "paper_pam17": PAPER_PAM17,
           "pam17_lengths": PAM17_LENGTHS}


def quick(cfg: TrackingConfig) -> TrackingConfig:
    """A short run: 3,000 babbling steps, a 25-step fit window, 3 laps (2 scored)."""
    return with_overrides(cfg, {"babbling.learn_steps": 3000, "babbling.fit_window_steps": 25, "evaluation.laps": 3,
                                "evaluation.eval_laps": 2, "evaluation.video_laps": 1})
