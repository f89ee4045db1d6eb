"""The tracking method end to end (Hartmann et al.): goal babbling with an echo
state network and online local GPs learns, from scratch and online, to make
the hand of a muscle arm follow a trajectory from the hand position and the
muscle lengths alone.

The learning itself is C++ (``myoctl.control.GoalBabbling``); this module
holds the typed config and its presets, drives the plant, measures and draws.

Presets follow the parameter kinds of the paper's Table I (learn steps, step
time, ESN units, spectral radius, GP sizes, n_pred, delay, min closeness);
the values are ours, chosen for the simulated arms here.

Tracking error (our protocol; the paper's differs, see the claims): at step
t the controller is given the trajectory point it should reach ``delay``
steps later (its commands show after that dead time) and the error is the
distance between the hand and the trajectory point of step t, in the task
plane (x, y). ``rmse_m`` is over the last ``evaluation.eval_laps`` laps;
``rmse_relative`` divides it by the trajectory's semi-major axis (our
normaliser: the paper states none).
"""
from __future__ import annotations

import os
import time
from dataclasses import dataclass, field

import numpy as np

from .. import control, sim, trajectories
from ..config import Config, ConfigError, setting, with_overrides
from ..results import figure_backend
from .base import Claim, Experiment, Flag

VARIANTS = ("full", "no_esn", "no_gp", "random_babbling")
PROTOCOLS = ("paper", "ours")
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
                                      "muscle lengths), or, as the paper's real PAM arm, the PAM pressures (bar) "
                                      "and cable tensions (N; exact: the plant models no tension sensor)")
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
    """The trajectory to track, in the task plane (x, y)."""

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
# The 7-DOF arm with 17 PAMs, a figure 8 with 150 points. Commands are
# pressures in bar (0..6): the exploration noise is in bar too. It senses the
# PAM lengths; the paper's real arm senses pressures and cable tensions
# (sensing.proprioception=pressures_tensions), which these settings do not
# learn from yet (seed 100: 0.99 of the semi-major axis, worse than a still
# hand). The PAM arm hangs at the edge of its reach, so the trajectory is
# centred on the workspace.
REAL = with_overrides(SIM2, {  # preset "pam17"
    "plant.model": "arm7_pam17", "plant.control_dt": 0.1, "learner.input_scale": 0.5,
    "babbling.learn_steps": 15000, "babbling.noise_stddev": 0.5, "babbling.goal_enlarge": 1.3,
    "trajectory.kind": "figure_eight", "trajectory.semi_major": 0.12, "trajectory.semi_minor": 0.08,
    "trajectory.n_points": 150, "trajectory.origin": "workspace",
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
PRESETS = {"sim1": SIM1, "sim2": SIM2, "pam17": REAL,
           "paper_sim1": PAPER_SIM1, "paper_sim2": PAPER_SIM2, "paper_pam17": PAPER_PAM17}


def quick(cfg: TrackingConfig) -> TrackingConfig:
    """A short run: 3,000 babbling steps, a 25-step fit window, 3 laps (2 scored)."""
    return with_overrides(cfg, {"babbling.learn_steps": 3000, "babbling.fit_window_steps": 25, "evaluation.laps": 3,
                                "evaluation.eval_laps": 2, "evaluation.video_laps": 1})


# ---------------------------------------------------------------------------
# The run


def _trajectory(t: TrajectoryConfig, origin_xy: np.ndarray) -> np.ndarray:
    centre = np.asarray(t.centre, float) + origin_xy
    if t.kind == "ellipse":
        return trajectories.ellipse(centre, t.semi_major, t.semi_minor, t.n_points)
    if t.kind == "circle":
        return trajectories.ellipse(centre, t.semi_major, t.semi_major, t.n_points)
    return trajectories.figure_eight(centre, t.semi_major, t.semi_minor, t.n_points)


def load_plant(cfg: TrackingConfig, seed: int):
    """The plant, checked against the conventions tracking needs (docs/user_models.md);
    a broken convention raises ValueError saying which."""
    p, s = cfg.plant, cfg.sensing
    noise = None
    if s.marker_noise_m > 0 or s.length_noise_m > 0:
        noise = sim.SensorNoise(marker_position_std=s.marker_noise_m, length_std=s.length_noise_m)
    try:
        plant = sim.Plant(p.model, control_dt=p.control_dt / p.esn_substeps, seed=seed, noise=noise)
    except (ValueError, RuntimeError) as e:
        raise ValueError(f"plant.model: cannot load {p.model!r}: {e}") from None
    if plant.n_commands < 1:
        raise ValueError(f"plant.model {p.model!r}: has no actuators (convention: each actuator is one command)")
    if p.hand_marker not in plant.marker_names:
        found = ", ".join(plant.marker_names) or "none"
        raise ValueError(f"plant.model {p.model!r}: no marker site {p.hand_marker!r} (convention: the hand is a "
                         f"site whose name starts with 'marker', named by plant.hand_marker; markers found: {found})")
    if s.proprioception == "pressures_tensions" and (plant.n_pams == 0 or plant.n_pams != plant.n_commands):
        raise ValueError(f"sensing.proprioception: 'pressures_tensions' needs a plant whose every command is a PAM "
                         f"(plant.model {p.model!r} has {plant.n_pams} PAMs for {plant.n_commands} commands)")
    if cfg.sensing.camera:
        marker = plant.markers[plant.marker_names.index(p.hand_marker)]
        if not cfg.sensing.camera_name:
            raise ValueError(f"sensing.camera: this config names no camera that sees the hand "
                             f"(sensing.camera_name is empty); presets with one: {', '.join(_camera_presets())}")
        if marker.tag_id < 0:
            raise ValueError(f"sensing.camera: marker {p.hand_marker!r} carries no AprilTag (convention: a custom "
                             f"numeric 'tag:{p.hand_marker}' = 'ID SIZE_M' and a textured tag geom)")
    return plant


def _camera_presets() -> list[str]:
    return [k for k, v in PRESETS.items() if v.sensing.camera_name]


def _settle_relaxed(plant, steps: int = 25):
    """Every muscle relaxed for ``steps`` control periods; returns the last observation."""
    relaxed = plant.command_min.copy()
    for _ in range(steps):
        obs = plant.step(relaxed)
    return obs


def _workspace_centre(plant, hand: int, seed: int) -> np.ndarray:
    """Mean hand position (task plane) over 40 random commands held 0.5 s each."""
    rng = np.random.default_rng(seed)
    hold = max(1, int(round(0.5 / plant.control_dt)))
    points = []
    for _ in range(40):
        u = rng.uniform(plant.command_min, plant.command_max)
        for _ in range(hold):
            obs = plant.step(u)
        points.append(obs.marker_positions[hand, :2].copy())
    return np.mean(points, axis=0)


def babbling_config(cfg: TrackingConfig, seed: int) -> control.GoalBabblingConfig:
    """The C++ learner's config from the experiment's."""
    c = control.GoalBabblingConfig()
    lc = c.learner
    L, P = cfg.learner, cfg.plant
    esn = lc.esn
    esn.n_units = L.n_units
    esn.spectral_radius = L.spectral_radius
    esn.input_scale = L.input_scale
    esn.sparsity = L.sparsity
    esn.seed = seed
    lc.esn = esn
    gps = lc.gps
    gps.max_models = L.max_models
    gps.max_points_per_model = L.max_points
    gps.n_pred = L.n_pred
    gps.min_closeness = L.min_closeness
    lc.gps = gps
    lc.feed_command = L.feed_command
    lc.esn_substeps = P.esn_substeps
    lc.delay = L.delay
    lc.max_displacement = L.max_displacement
    lc.use_esn = cfg.variant != "no_esn"
    lc.kernel = control.InverseKernel.LINEAR if cfg.variant == "no_gp" else control.InverseKernel.SE
    c.learner = lc
    B = cfg.babbling
    n = c.noise
    n.stddev = B.noise_stddev
    n.hold_steps = B.noise_hold
    c.noise = n
    c.warmup_steps = B.warmup_steps
    c.opt_obs = B.opt_obs
    c.fit_window_steps = B.fit_window_steps
    c.learn_steps = B.learn_steps
    c.goal_timeout = B.goal_timeout
    c.goal_tolerance = B.goal_tolerance
    c.random_babbling = cfg.variant == "random_babbling"
    c.learn_while_tracking = cfg.evaluation.learn_while_tracking
    c.seed = seed
    return c


class _HandSensor:
    """Hand position in the task plane: the marker site, or the AprilTag seen by the camera.

    With the camera, one frame is rendered and detected per control step; a
    frame where the tag is not detected gives NaN (the learner forms no
    learning pair across it).
    """

    def __init__(self, plant, cfg: TrackingConfig):
        self.index = plant.marker_names.index(cfg.plant.hand_marker)
        self.observer = None
        if cfg.sensing.camera:
            from .. import vision

            s = cfg.sensing
            self.marker = cfg.plant.hand_marker
            try:
                self.observer = vision.MarkerObserver(plant, camera=s.camera_name, width=s.image_width,
                                                      height=s.image_height, markers=[self.marker])
            except ValueError as e:
                raise ValueError(f"sensing.camera_name {s.camera_name!r}: {e}") from None

    def position(self, obs) -> np.ndarray:
        if self.observer is None:
            return obs.marker_positions[self.index, :2].copy()
        pose = self.observer.observe().poses.get(self.marker)
        if pose is None:
            return np.full(2, np.nan)  # not seen this frame
        return np.asarray(pose["position"])[:2].copy()


class _Filmer:
    """Renders the plant after each control step of the filmed laps into the video."""

    def __init__(self, plant, cfg: TrackingConfig, recorder):
        from .. import vision

        ev = cfg.evaluation
        self.renderer = vision.OffscreenRenderer(plant, ev.video_width, ev.video_height)
        if ev.video_camera not in self.renderer.camera_names:
            raise ValueError(f"evaluation.video_camera: model has no camera {ev.video_camera!r}; "
                             f"cameras: {', '.join(self.renderer.camera_names) or 'none'}")
        self.camera = ev.video_camera
        self.recorder = recorder
        recorder.open(ev.video_width, ev.video_height, 1.0 / cfg.plant.control_dt)

    def frame(self) -> None:
        self.recorder.add(self.renderer.render(self.camera))


def _progress_bar(total: int, desc: str, enabled: bool):
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    # disable=None: no bar when stderr is not a terminal (logs, CI)
    return tqdm(total=total, desc=desc, unit="step", leave=False, mininterval=0.5, disable=None)


def run(cfg: TrackingConfig, seed: int = 0, hooks: dict | None = None) -> dict:
    """One learning run and its tracking evaluation: metrics, timing and traces."""
    hooks = hooks or {}
    substeps = cfg.plant.esn_substeps
    plant = load_plant(cfg, seed)
    hand = _HandSensor(plant, cfg)
    filmer = _Filmer(plant, cfg, hooks["video"]) if hooks.get("video") is not None else None
    pam_sensors = cfg.sensing.proprioception == "pressures_tensions"
    n_sensors = 2 * plant.n_pams if pam_sensors else plant.n_commands
    relaxed = plant.command_min.copy()
    # The trajectory's centre offset is measured from the relaxed hand (the
    # symmetric hanging arms) or, for an arm whose relaxed posture lies at the
    # edge of its reach (the PAM arm), from the centre of what it reaches.
    if cfg.trajectory.origin == "workspace":
        traj = _trajectory(cfg.trajectory, _workspace_centre(plant, hand.index, seed))
        plant.reset()
        obs = _settle_relaxed(plant)
    else:
        obs = _settle_relaxed(plant)
        traj = _trajectory(cfg.trajectory, obs.marker_positions[hand.index, :2].copy())
    goals = trajectories.goal_set(traj, cfg.babbling.goal_enlarge, cfg.babbling.n_goals, seed)
    learner = control.GoalBabbling(n_sensors, 2, plant.command_min, plant.command_max, goals,
                                   babbling_config(cfg, seed))

    sensors = np.zeros((substeps, n_sensors))
    u = relaxed.copy()

    def advance(command):
        nonlocal obs
        for k in range(substeps):
            obs = plant.step(command)
            if pam_sensors:
                sensors[k, :plant.n_pams] = obs.pressures
                sensors[k, plant.n_pams:] = plant.ground_truth().pam_tensions
            else:
                sensors[k] = obs.actuator_lengths
        return hand.position(obs)

    bar = _progress_bar(learner.learning_steps_total, f"{cfg.plant.model}/{cfg.variant}/seed{seed}",
                        bool(hooks.get("progress")))
    stage_time = {}
    ctrl_time = []  # every step from the one that starts the fit on: the control loop's budget
    ctrl_stage = []  # the stage each of them ran in
    goal_dist, goal_start, last_goal = [], [], None
    t_stage = time.perf_counter()
    stage = learner.stage
    S = control.BabblingStage
    pace = cfg.babbling.pace_fit_window
    while learner.stage != S.TRACK:
        before = learner.stage
        if before == S.FIT and pace:  # hold the control period while the fit runs
            time.sleep(max(0.0, next_tick - time.perf_counter()))
            next_tick += cfg.plant.control_dt
        pos = advance(u)
        t0 = time.perf_counter()
        u = learner.learn_step(sensors, pos)
        dt = time.perf_counter() - t0
        if before != S.WARMUP and (before != S.COLLECT or learner.stage != S.COLLECT):
            ctrl_time.append(dt)
            ctrl_stage.append(before.name.lower())
        if learner.stage == S.FIT and before == S.COLLECT:
            next_tick = time.perf_counter() + cfg.plant.control_dt
        if learner.stage == control.BabblingStage.BABBLE:
            goal = learner.goal
            goal_start.append(last_goal is None or not np.array_equal(goal, last_goal))
            goal_dist.append(float(np.linalg.norm(pos - goal)))
            last_goal = goal.copy()
        if learner.stage != stage:
            now = time.perf_counter()
            stage_time[stage.name.lower()] = now - t_stage
            t_stage, stage = now, learner.stage
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()

    n = len(traj)
    delay = cfg.learner.delay
    laps = cfg.evaluation.laps
    film_from = (laps - cfg.evaluation.video_laps) * n
    states = np.zeros((laps * n, len(learner.state)))  # the learner's state each tracking step
    joints = np.zeros((laps * n, 2, plant.n_joints))  # exact joint positions and velocities
    hand_xy = np.zeros((laps * n, 2))  # as sensed (marker noise, camera)
    true_xy = np.zeros((laps * n, 2))  # the simulator's exact hand
    target_xy = np.zeros((laps * n, 2))
    pos = advance(u)
    # The goal handed to the controller at step t; both protocols score the
    # hand after the step against traj[t + 1] (score()).
    lead = 1 if cfg.evaluation.protocol == "paper" else delay
    for t in range(laps * n):
        t0 = time.perf_counter()
        u = learner.track_step(sensors, pos, traj[(t + lead) % n])
        ctrl_time.append(time.perf_counter() - t0)
        ctrl_stage.append("track")
        pos = advance(u)
        hand_xy[t] = pos
        truth = plant.ground_truth()
        true_xy[t] = truth.marker_positions[hand.index, :2]
        states[t] = learner.state
        joints[t, 0], joints[t, 1] = truth.joint_positions, truth.joint_velocities
        target_xy[t] = traj[(t + 1) % n]
        if filmer is not None and t >= film_from:
            filmer.frame()
    stage_time["track"] = time.perf_counter() - t_stage

    ctrl_time = np.asarray(ctrl_time)
    metrics = score(hand_xy, traj, cfg.evaluation.protocol, cfg.evaluation.eval_laps, cfg.trajectory.semi_major)
    exact = score(true_xy, traj, cfg.evaluation.protocol, cfg.evaluation.eval_laps, cfg.trajectory.semi_major)
    metrics.update({
        # The same error against the simulator's exact hand (equal without
        # sensor noise or a camera): what the arm really did.
        "rmse_true_m": exact["rmse_m"],
        "rmse_true_relative": exact["rmse_relative"],
        "n_local_gps": int(learner.n_models),
        "n_gp_points": int(learner.n_points),
        "n_learned": int(learner.n_learned),
        "fit_log_marginal_likelihood": learner.fit_log_marginal_likelihood,
        "babbling_closest_approach_m": _closest_approach_summary(goal_dist, goal_start),
        "reservoir_correlation": reservoir_correlation(states, joints, cfg.plant.control_dt)
        if cfg.variant != "no_esn" else {},
    })
    timing = {
        "stage_s": stage_time,
        # Every learner step from the one that starts the fit (through the
        # swap step, babbling and tracking): what the control loop must fit
        # into its period.
        "control_step_ms": {"mean": 1e3 * float(ctrl_time.mean()),
                            "p99": 1e3 * float(np.percentile(ctrl_time, 99)),
                            "p99_9": 1e3 * float(np.percentile(ctrl_time, 99.9)),
                            "max": 1e3 * float(ctrl_time.max()), "steps": int(len(ctrl_time)),
                            "max_stage": ctrl_stage[int(np.argmax(ctrl_time))],
                            "max_by_stage": {k: 1e3 * float(max(t for t, g in zip(ctrl_time, ctrl_stage) if g == k))
                                             for k in dict.fromkeys(ctrl_stage)}},
        "hyperparameter_fit_s": learner.fit_seconds,
        "fit_wait_s": learner.fit_wait_seconds,
        "control_dt_s": cfg.plant.control_dt,
    }
    traces = {"hand_xy": hand_xy, "true_xy": true_xy, "target_xy": target_xy, "trajectory": traj, "goal_dist": np.asarray(goal_dist),
              "goal_start": np.asarray(goal_start, bool), "points_per_lap": n}
    return {"metrics": metrics, "timing": timing, "traces": traces}


def score(hand_xy: np.ndarray, traj: np.ndarray, protocol: str, eval_laps: int, normaliser_m: float) -> dict:
    """Tracking error of a trace: ``hand_xy`` (laps * n, 2) is the hand after
    each tracking step t, scored against the trajectory point traj[(t + 1) % n]
    (n = len(traj)). Protocol ``paper`` scores every lap, ``ours`` the last
    ``eval_laps``; both are reported. Missing hand positions (NaN) are left
    out. ``normaliser_m`` divides the RMSEs into the relative ones.

    Two reference lines a trivial controller reaches: a hand resting at the
    trajectory's centre, and a hand on the path one step late (at traj[t]
    when it should be at traj[t + 1]).
    """
    if protocol not in PROTOCOLS:
        raise ValueError(f"protocol must be one of {', '.join(PROTOCOLS)}, got {protocol!r}")
    n = len(traj)
    if hand_xy.ndim != 2 or hand_xy.shape[1] != traj.shape[1] or len(hand_xy) % n:
        raise ValueError(f"hand_xy: expected (laps * {n}, {traj.shape[1]}), got {hand_xy.shape}")
    laps = len(hand_xy) // n
    if not 1 <= eval_laps <= laps:
        raise ValueError(f"eval_laps must be in [1, {laps}], got {eval_laps}")
    target = traj[(np.arange(len(hand_xy)) + 1) % n]
    err = np.linalg.norm(hand_xy - target, axis=1)

    def rms(e):
        return float(np.sqrt(np.nanmean(e ** 2)))

    all_laps, last_laps = rms(err), rms(err[-eval_laps * n:])
    still = rms(np.linalg.norm(traj - traj.mean(axis=0), axis=1))
    late = rms(np.linalg.norm(traj - np.roll(traj, -1, axis=0), axis=1))
    rmse = all_laps if protocol == "paper" else last_laps
    return {
        "protocol": protocol,
        "rmse_m": rmse,
        "rmse_relative": rmse / normaliser_m,
        "normaliser_m": normaliser_m,
        "normaliser": "the trajectory's semi-major axis (our choice: the paper states no normaliser)",
        "rmse_all_laps_m": all_laps,
        "rmse_last_laps_m": last_laps,
        "lap_rmse_m": np.sqrt(np.nanmean(err.reshape(laps, n) ** 2, axis=1)),
        "reference_still_centre_m": still,
        "reference_still_centre_relative": still / normaliser_m,
        "reference_one_step_late_m": late,
        "reference_one_step_late_relative": late / normaliser_m,
        "missing_fraction": float(np.mean(~np.isfinite(err))),
    }


def reservoir_correlation(states: np.ndarray, joints: np.ndarray, dt: float, ridge: float = 1e-3) -> dict:
    """How much of the arm's joint state the reservoir holds (the paper's §IV-C).

    For each joint's position, velocity and acceleration (finite difference of
    the velocity), a ridge readout from the reservoir states is fitted on the
    first half of the tracking steps; ρ is the correlation of its prediction
    with the true quantity on the second half. Returns the mean ρ over joints
    per quantity (our reading of the paper's analysis: it names the quantities,
    not the estimator).
    """
    T = len(states)
    if T < 20 or states.shape[1] == 0:
        return {}
    pos, vel = joints[:, 0], joints[:, 1]
    acc = np.gradient(vel, dt, axis=0)
    half = T // 2
    A = np.hstack([states, np.ones((T, 1))])
    gram = A[:half].T @ A[:half] + ridge * half * np.eye(A.shape[1])
    out = {}
    for name, q in (("position", pos), ("velocity", vel), ("acceleration", acc)):
        rhos = []
        for j in range(q.shape[1]):
            y = q[:, j]
            if np.std(y[half:]) == 0:
                continue
            w = np.linalg.solve(gram, A[:half].T @ y[:half])
            pred = A[half:] @ w
            rhos.append(float(np.corrcoef(pred, y[half:])[0, 1]) if np.std(pred) > 0 else 0.0)
        out[name] = float(np.mean(rhos)) if rhos else float("nan")
    return out


def _closest_approaches(goal_dist, goal_start) -> tuple[np.ndarray, np.ndarray]:
    """Per babbling goal: the step it ended at and how close the hand came to it."""
    d = np.asarray(goal_dist, float)
    starts = np.flatnonzero(np.asarray(goal_start, bool))
    if len(d) == 0 or len(starts) == 0:
        return np.zeros(0), np.zeros(0)
    ends = np.append(starts[1:], len(d))
    closest = np.array([np.nanmin(d[a:b]) if np.isfinite(d[a:b]).any() else np.nan for a, b in zip(starts, ends)])
    return ends, closest


def _closest_approach_summary(goal_dist, goal_start) -> dict:
    """Mean closest approach to the babbling goals in the first and last tenth of babbling:
    the learning curve in two numbers."""
    _, closest = _closest_approaches(goal_dist, goal_start)
    k = max(1, len(closest) // 10)
    if len(closest) < 2:
        return {"first_tenth": float("nan"), "last_tenth": float("nan"), "goals": int(len(closest))}
    return {"first_tenth": float(np.nanmean(closest[:k])), "last_tenth": float(np.nanmean(closest[-k:])),
            "goals": int(len(closest))}


# ---------------------------------------------------------------------------
# Figures and summary


def figures(cfg: TrackingConfig, r: dict, out_dir: str) -> list[str]:
    figure_backend()
    import matplotlib.pyplot as plt

    tr, m = r["traces"], r["metrics"]
    n = tr["points_per_lap"]
    hand, target, traj = tr["hand_xy"], tr["target_xy"], tr["trajectory"]
    label = cfg.plant.model if cfg.variant == "full" else f"{cfg.plant.model} ({cfg.variant})"
    names = []
    # Fig. 3: the last ten tracked laps against the target.
    fig, ax = plt.subplots(figsize=(5.5, 5))
    k = min(10, len(hand) // n)
    ax.plot(np.append(traj[:, 0], traj[0, 0]), np.append(traj[:, 1], traj[0, 1]), "k--", lw=2, label="target")
    for lap in range(k):
        seg = hand[len(hand) - (k - lap) * n: len(hand) - (k - lap - 1) * n]
        ax.plot(seg[:, 0], seg[:, 1], lw=0.8, alpha=0.7)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{label}: last {k} laps; RMSE ({m['protocol']} protocol) {1e3 * m['rmse_m']:.1f} mm "
                 f"({m['rmse_relative']:.3f} rel.)", fontsize=9)
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "tracking_laps.png"), dpi=120)
    plt.close(fig)
    names.append("tracking_laps.png")
    # Fig. 5: x and y over time.
    t = np.arange(len(hand)) * cfg.plant.control_dt
    fig, axes = plt.subplots(2, 1, figsize=(8, 4.5), sharex=True)
    for i, (ax, lab) in enumerate(zip(axes, "xy")):
        ax.plot(t, target[:, i], "k--", lw=1.2, label="target")
        ax.plot(t, hand[:, i], lw=0.9, label="hand")
        ax.set_ylabel(f"{lab} (m)")
    axes[0].legend(loc="upper right")
    axes[1].set_xlabel("tracking time (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "tracking_xy.png"), dpi=120)
    plt.close(fig)
    names.append("tracking_xy.png")
    # Learning curve: how close the hand gets to each babbling goal, and RMSE per tracking lap.
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    ends, closest = _closest_approaches(tr["goal_dist"], tr["goal_start"])
    if len(closest):
        w = max(1, len(closest) // 40)
        smooth = np.convolve(np.nan_to_num(closest, nan=np.nanmean(closest)), np.ones(w) / w, mode="valid")
        axes[0].plot(ends, 1e3 * closest, ".", ms=2, alpha=0.3, color="tab:gray")
        axes[0].plot(ends[w - 1:], 1e3 * smooth, color="tab:blue", label=f"running mean of {w} goals")
        axes[0].legend(loc="upper right")
    axes[0].set_xlabel("babbling step")
    axes[0].set_ylabel("closest approach to the goal (mm)")
    axes[0].set_title("goal babbling")
    axes[1].plot(np.arange(1, len(m["lap_rmse_m"]) + 1), 1e3 * np.asarray(m["lap_rmse_m"]), "o-", label="learner")
    axes[1].axhline(1e3 * m["reference_one_step_late_m"], color="tab:green", ls="--", lw=1,
                    label="hand on the path, one step late")
    axes[1].axhline(1e3 * m["reference_still_centre_m"], color="tab:red", ls=":", lw=1,
                    label="hand still at the centre")
    axes[1].set_yscale("log")
    axes[1].legend(fontsize=7, loc="upper right")
    axes[1].set_xlabel("tracking lap")
    axes[1].set_ylabel("RMSE (mm)")
    axes[1].set_title("tracking, learning online")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "learning_curve.png"), dpi=120)
    plt.close(fig)
    names.append("learning_curve.png")
    rc = m.get("reservoir_correlation") or {}
    if rc:
        fig, ax = plt.subplots(figsize=(5, 3.4))
        keys = list(rc)
        ax.bar(np.arange(len(keys)) - 0.2, [rc[k] for k in keys], width=0.4, label="ours (held-out half)")
        ax.bar(np.arange(len(keys)) + 0.2, [PAPER_RESERVOIR_CORRELATION[k] for k in keys], width=0.4,
               color="0.7", label="paper (approx.)")
        ax.set_xticks(range(len(keys)))
        ax.set_xticklabels([f"joint {k}" for k in keys])
        ax.set_ylabel("correlation ρ")
        ax.set_ylim(0, 1.05)
        ax.set_title("what the reservoir holds of the arm's state", fontsize=10)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, "reservoir_correlation.png"), dpi=120)
        plt.close(fig)
        names.append("reservoir_correlation.png")
    return names


def summary(cfg: TrackingConfig, r: dict) -> str:
    m, t = r["metrics"], r["timing"]
    laps = cfg.evaluation.laps if m["protocol"] == "paper" else cfg.evaluation.eval_laps
    return (f"{cfg.plant.model} ({cfg.variant}, {m['protocol']} protocol): tracking RMSE "
            f"{1e3 * m['rmse_m']:.1f} mm over {laps} laps = {m['rmse_relative']:.3f} of the semi-major axis; "
            f"still hand {m['reference_still_centre_relative']:.3f}, one step late "
            f"{m['reference_one_step_late_relative']:.3f}; "
            f"{t['control_step_ms']['mean']:.2f} ms per control step (max {t['control_step_ms']['max']:.1f}) "
            f"of {1e3 * cfg.plant.control_dt:.0f} ms")


# ---------------------------------------------------------------------------
# The paper's claims (Hartmann et al.), set beside ours by the report

_PAPER_NOTE = ("the paper gives 'RMSEs 0.15 and 0.3' with no unit and no normaliser. Here: its goal timing "
               "(the next trajectory point each step) and every lap scored, while learning goes on; the error in "
               "the task plane x-y (the paper's marker is 3-D), divided by the trajectory's semi-major axis (our "
               "choice of normaliser); RMSE in metres in result.json")
_OURS_NOTE = ("our protocol, not the paper's: the controller is given the point `delay` steps ahead (the dead "
              "time drops out of the error) and only the last eval_laps laps are scored (a burn-in)")
_BEATS_NOTE = ("Welch's t-test over the sweep's seeds, p < 0.01 (the paper states no test), under the paper's "
               "protocol; error measure as for the RMSE claims")


def _rmse_claims(key: str, arm: str, model: str, paper: float) -> tuple:
    """The paper's RMSE on one arm: under its protocol (the headline) and under ours (labelled)."""
    where = {"plant.model": model, "variant": "full"}
    return (
        Claim(f"{key}_rmse", f"{arm}: tracking RMSE {paper:g}", f"{paper:g} (no unit stated)", "rmse_relative",
              "<=", paper, where=dict(where, **{"evaluation.protocol": "paper"}), protocol=_PAPER_NOTE,
              unit="relative", also=("rmse_m", "mm", 1e3)),
        Claim(f"{key}_rmse_ours", f"{arm}: tracking RMSE {paper:g} — our protocol", f"{paper:g} (no unit stated)",
              "rmse_relative", "<=", paper, where=dict(where, **{"evaluation.protocol": "ours"}),
              protocol=_OURS_NOTE, unit="relative", also=("rmse_m", "mm", 1e3)),
    )


# §IV-C: correlation of the reservoir states with the joint positions,
# velocities and accelerations (≈ 0.9 / 0.3 / 0.2; our reading of the order).
PAPER_RESERVOIR_CORRELATION = {"position": 0.9, "velocity": 0.3, "acceleration": 0.2}
_PLURAL = {"position": "positions", "velocity": "velocities", "acceleration": "accelerations"}
_RESERVOIR_NOTE = ("ρ of a ridge readout from the reservoir states to each joint quantity, fitted on the first half "
                   "of the tracking steps and scored on the second, mean over joints; the paper names the "
                   "quantities, not the estimator, and its three values are read as position / velocity / "
                   "acceleration")

CLAIMS = (_rmse_claims("sim1", "Sim1 (2-DOF arm, 4 muscles)", "arm2_muscle4", 0.15)
          + _rmse_claims("sim2", "Sim2 (6-DOF arm, 12 muscles)", "arm6_muscle12", 0.3)
          + tuple(Claim(f"sim2_beats_{v}", f"the full model tracks better than the {v.replace('_', ' ')} ablation",
                        "better (no test stated)", "rmse_relative", "<", 0.01,
                        where={"plant.model": "arm6_muscle12", "evaluation.protocol": "paper"},
                        kind="beats", cell={"variant": v}, protocol=_BEATS_NOTE, unit="relative")
                  for v in VARIANTS[1:])
          + tuple(Claim(f"sim1_reservoir_{k}", f"Sim1: the reservoir state correlates with the joint {_PLURAL[k]}",
                        f"ρ ≈ {v:g}", f"reservoir_correlation.{k}", ">=", v,
                        where={"plant.model": "arm2_muscle4", "variant": "full", "evaluation.protocol": "paper"},
                        protocol=_RESERVOIR_NOTE)
                  for k, v in PAPER_RESERVOIR_CORRELATION.items()))


EXPERIMENT = Experiment(
    name="tracking",
    reproduces="Hartmann et al.: goal babbling + ESN + online local GPs, tracking RMSE 0.15 (2-DOF) / 0.3 (6-DOF)",
    config_class=TrackingConfig,
    presets=PRESETS,
    default_preset="sim1",
    run=run,
    figures=figures,
    quick=quick,
    summary=summary,
    headline_metric="rmse_relative",
    table_metrics=("rmse_m", "reference_still_centre_relative", "reference_one_step_late_relative"),
    claims=CLAIMS,
    reference_lines={"rmse_relative": (("hand still at the centre", "reference_still_centre_relative"),
                                       ("hand on the path, one step late", "reference_one_step_late_relative")),
                     "rmse_m": (("hand still at the centre", "reference_still_centre_m"),
                                ("hand on the path, one step late", "reference_one_step_late_m"))},
    flags=(Flag("camera", "sensing.camera", "true",
                "observe the hand through the camera and AprilTag tracking (sim1)"),),
    video=True,
)
