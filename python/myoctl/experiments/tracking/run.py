"""One tracking run: load and check the plant, drive it through goal babbling and the tracked
laps, measure. The learning itself is C++ (myoctl.control.GoalBabbling)."""
from __future__ import annotations

import time

import numpy as np

from ... import control, sim, trajectories
from .config import PRESETS, TrackingConfig, TrajectoryConfig
from .scoring import _closest_approach_summary, reservoir_correlation, score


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
    dead_time = None if p.dead_time < 0 else p.dead_time
    try:
        plant = sim.Plant(p.model, control_dt=p.control_dt / p.esn_substeps, dead_time=dead_time,
                          dead_time_jitter=p.dead_time_jitter, seed=seed, noise=noise)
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


def _random_postures(plant, hand: int, seed: int, n: int) -> np.ndarray:
    """The exact hand (n, 3) after each of ``n`` random commands held 0.5 s; resets the plant after."""
    rng = np.random.default_rng(seed)
    hold = max(1, int(round(0.5 / plant.control_dt)))
    points = []
    for _ in range(n):
        u = rng.uniform(plant.command_min, plant.command_max)
        for _ in range(hold):
            plant.step(u)
        points.append(plant.ground_truth().marker_positions[hand].copy())
    plant.reset()
    return np.asarray(points)


class TaskSurface:
    """The surface the hand sweeps: z = a quadratic in (x, y), least squares over random postures.

    Our choice, the paper states none: a 3-D target must be one the hand can
    reach, and an arm that hangs from a shoulder (arm2) reaches a curved
    surface, not a plane; on the redundant arms it is the mean height the hand
    takes at each (x, y).
    """

    def __init__(self, points: np.ndarray):
        basis = self._basis(points[:, :2])
        self.coef, *_ = np.linalg.lstsq(basis, points[:, 2], rcond=None)
        self.residual_m = float(np.sqrt(np.mean((basis @ self.coef - points[:, 2]) ** 2)))

    @staticmethod
    def _basis(xy: np.ndarray) -> np.ndarray:
        x, y = xy[:, 0], xy[:, 1]
        return np.stack([np.ones_like(x), x, y, x * x, x * y, y * y], axis=1)

    def lift(self, xy: np.ndarray) -> np.ndarray:
        """(n, 2) points of the task plane -> (n, 3) on the surface."""
        return np.column_stack([xy, self._basis(xy) @ self.coef])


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
    gps.model.max_points = L.max_points
    gps.n_pred = L.n_pred
    gps.min_closeness = L.min_closeness
    gps.model.refactor_lag = L.refactor_lag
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
    """Hand position (3-D, or x, y in the task plane): the marker site, or the AprilTag seen by the camera.

    With the camera, one frame is rendered and detected per control step; a
    frame where the tag is not detected gives NaN (the learner forms no
    learning pair across it).
    """

    def __init__(self, plant, cfg: TrackingConfig):
        self.index = plant.marker_names.index(cfg.plant.hand_marker)
        self.observer = None
        if cfg.sensing.camera:
            from ... import vision

            s = cfg.sensing
            self.marker = cfg.plant.hand_marker
            try:
                self.observer = vision.MarkerObserver(plant, camera=s.camera_name, width=s.image_width,
                                                      height=s.image_height, markers=[self.marker])
            except ValueError as e:
                raise ValueError(f"sensing.camera_name {s.camera_name!r}: {e}") from None

        self.dims = 3 if cfg.sensing.position == "xyz" else 2

    def position(self, obs) -> np.ndarray:
        if self.observer is None:
            return obs.marker_positions[self.index, :self.dims].copy()
        pose = self.observer.observe().poses.get(self.marker)
        if pose is None:
            return np.full(self.dims, np.nan)  # not seen this frame
        return np.asarray(pose["position"])[:self.dims].copy()

    def exact(self, plant) -> np.ndarray:
        return plant.ground_truth().marker_positions[self.index, :self.dims].copy()


class _Filmer:
    """Renders the plant after each control step of the filmed laps into the video."""

    def __init__(self, plant, cfg: TrackingConfig, recorder):
        from ... import vision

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
    surface = None
    if cfg.trajectory.origin == "workspace" or hand.dims == 3:
        postures = _random_postures(plant, hand.index, seed, 100 if hand.dims == 3 else 40)
        surface = TaskSurface(postures) if hand.dims == 3 else None
    obs = _settle_relaxed(plant)
    if cfg.trajectory.origin == "workspace":
        origin = postures[:40, :2].mean(axis=0)
    else:
        origin = plant.ground_truth().marker_positions[hand.index, :2].copy()
    traj = _trajectory(cfg.trajectory, origin)
    goals = trajectories.goal_set(traj, cfg.babbling.goal_enlarge, cfg.babbling.n_goals, seed)
    if surface is not None:
        traj, goals = surface.lift(traj), surface.lift(goals)
    learner = control.GoalBabbling(n_sensors, hand.dims, plant.command_min, plant.command_max, goals,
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
    ctrl_wait = []  # of which waiting for a local GP's background rebuild (a run faster than real time)
    ctrl_stage = []  # the stage each of them ran in
    goal_dist, goal_start, last_goal = [], [], None
    t_stage = time.perf_counter()
    stage = learner.stage
    S = control.BabblingStage
    pace = cfg.babbling.pace_fit_window
    next_tick = 0.0  # when the next paced step of the fit window starts (perf_counter s)
    while learner.stage != S.TRACK:
        before = learner.stage
        if before == S.FIT and pace:  # hold the control period while the fit runs
            time.sleep(max(0.0, next_tick - time.perf_counter()))
            next_tick += cfg.plant.control_dt
        pos = advance(u)
        w0 = learner.refactor_wait_seconds
        t0 = time.perf_counter()
        u = learner.learn_step(sensors, pos)
        dt = time.perf_counter() - t0
        if before != S.WARMUP and (before != S.COLLECT or learner.stage != S.COLLECT):
            ctrl_time.append(dt)
            ctrl_wait.append(learner.refactor_wait_seconds - w0)
            ctrl_stage.append(before.name.lower())
        if learner.stage == S.FIT and before == S.COLLECT:
            next_tick = time.perf_counter() + cfg.plant.control_dt
        if learner.stage == S.BABBLE:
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
    sensed = np.zeros((laps * n, hand.dims))  # the hand as sensed (marker noise, camera)
    exact = np.zeros((laps * n, hand.dims))  # the simulator's exact hand
    target = np.zeros((laps * n, hand.dims))
    pos = advance(u)
    # The goal handed to the controller at step t; both protocols score the
    # hand after the step against traj[t + 1] (score()).
    lead = 1 if cfg.evaluation.protocol == "paper" else delay
    for t in range(laps * n):
        w0 = learner.refactor_wait_seconds
        t0 = time.perf_counter()
        u = learner.track_step(sensors, pos, traj[(t + lead) % n])
        ctrl_time.append(time.perf_counter() - t0)
        ctrl_wait.append(learner.refactor_wait_seconds - w0)
        ctrl_stage.append("track")
        pos = advance(u)
        sensed[t] = pos
        truth = plant.ground_truth()
        exact[t] = hand.exact(plant)
        states[t] = learner.state
        joints[t, 0], joints[t, 1] = truth.joint_positions, truth.joint_velocities
        target[t] = traj[(t + 1) % n]
        if filmer is not None and t >= film_from:
            filmer.frame()
    stage_time["track"] = time.perf_counter() - t_stage

    ctrl_time = np.asarray(ctrl_time)
    ctrl_wait = np.asarray(ctrl_wait)
    ctrl_work = ctrl_time - ctrl_wait
    ev = cfg.evaluation
    metrics = score(sensed, traj, ev.protocol, ev.eval_laps, cfg.trajectory.semi_major)
    true_score = score(exact, traj, ev.protocol, ev.eval_laps, cfg.trajectory.semi_major)
    metrics.update({
        "position": cfg.sensing.position,
        # The same error against the simulator's exact hand (equal without
        # sensor noise or a camera): what the arm really did.
        "rmse_true_m": true_score["rmse_m"],
        "rmse_true_relative": true_score["rmse_relative"],
        "n_local_gps": int(learner.n_models),
        "n_gp_points": int(learner.n_points),
        "n_learned": int(learner.n_learned),
        "fit_log_marginal_likelihood": learner.fit_log_marginal_likelihood,
        "babbling_closest_approach_m": _closest_approach_summary(goal_dist, goal_start),
        "reservoir_correlation": reservoir_correlation(states, joints, cfg.plant.control_dt)
        if cfg.variant != "no_esn" else {},
    })
    if surface is not None:
        # How far the hand's random postures lie from the fitted surface the
        # 3-D trajectory is on (their height spread, not a tracking error).
        metrics["task_surface_residual_m"] = surface.residual_m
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
                                             for k in dict.fromkeys(ctrl_stage)},
                            # A local GP's background rebuild is due a fixed number of its updates after it
                            # starts; a run faster than real time can reach that point before the worker is
                            # done, and the step then waits. A paced loop (a robot) never does: the step's
                            # own work is the time without that wait.
                            "rebuild_wait_total_s": float(ctrl_wait.sum()),
                            "steps_waiting_for_rebuild": int(np.count_nonzero(ctrl_wait > 0)),
                            "p99_9_without_rebuild_wait": 1e3 * float(np.percentile(ctrl_work, 99.9)),
                            "max_without_rebuild_wait": 1e3 * float(ctrl_work.max())},
        "hyperparameter_fit_s": learner.fit_seconds,
        "fit_wait_s": learner.fit_wait_seconds,
        "control_dt_s": cfg.plant.control_dt,
    }
    traces = {"hand": sensed, "true_hand": exact, "target": target, "trajectory": traj,
              "goal_dist": np.asarray(goal_dist), "goal_start": np.asarray(goal_start, bool), "points_per_lap": n}
    return {"metrics": metrics, "timing": timing, "traces": traces}
