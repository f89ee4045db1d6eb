"""One body_scheme run: babble with a checked random action, let the servos
settle, render, track the markers, learn, and go through the scenario. The
learning itself is C++ (myoctl.bodyscheme.BodyScheme); the observations come
from rendered images through the AprilTag tracker, never from the simulator's
ground truth, which is read only to measure (the noise calibration, the
errors of Fig. 7)."""
from __future__ import annotations

import math
import time

import numpy as np

from ... import bodyscheme, sim, vision
from .config import BodySchemeExperimentConfig


def _rotation(w: np.ndarray) -> np.ndarray:
    """exp of the axis-angle vector w (Rodrigues)."""
    angle = float(np.linalg.norm(w))
    if angle == 0.0:
        return np.eye(3)
    k = w / angle
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


class Robot:
    """The plant, its camera, the babbling check and the observation noise of one run."""

    def __init__(self, cfg: BodySchemeExperimentConfig, seed: int):
        r = cfg.robot
        try:
            self.plant = sim.Plant(r.model, seed=seed)
        except (ValueError, RuntimeError) as e:
            raise ValueError(f"robot.model: cannot load {r.model!r}: {e}") from None
        p = self.plant
        if p.n_commands != p.n_joints or p.n_markers != p.n_joints + 1:
            raise ValueError(f"robot.model {r.model!r}: body_scheme needs one position servo per joint and a tagged "
                             f"marker on the base and on each link (n_joints + 1 markers); it has {p.n_joints} "
                             f"joints, {p.n_commands} commands, {p.n_markers} markers")
        self.check = sim.ConfigurationCheck(p)
        self.observer = vision.MarkerObserver(p, r.camera, r.image_width, r.image_height, use_previous_pose=False)
        self.names = list(p.marker_names)
        lo, hi = np.asarray(p.command_min, float), np.asarray(p.command_max, float)
        mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
        self.lo, self.hi = mid - r.babble_range * half, mid + r.babble_range * half
        self.home = np.clip(np.asarray(p.home_command, float), self.lo, self.hi)
        self.settle_steps = max(1, int(round(r.settle_s / p.control_dt)))
        self.max_angle = math.radians(r.max_angle_deg)
        self.min_visible = p.n_markers if r.min_visible < 0 else min(r.min_visible, p.n_markers)
        self.max_tries = r.max_tries
        self.rng = np.random.default_rng(seed)
        self.noise_rng = np.random.default_rng([seed, 1])
        v = cfg.vision
        # The paper's sigma is the noise of what its local models see, a relative transform between two
        # markers: each marker gets sigma / sqrt(2), so that their difference has sigma; and per axis,
        # sigma / sqrt(3) of the 3-D RMS.
        per_axis = 1.0 / math.sqrt(6) if v.noise == "paper" else 0.0
        self.position_sigma = v.paper_position_sigma_m * per_axis
        self.rotation_sigma = math.radians(v.paper_rotation_sigma_deg) * per_axis
        self.rejected = {"collision": 0, "visibility": 0}
        self.frames = 0
        self.seen = 0
        self.frame_seconds: list[float] = []

    def draw_action(self) -> np.ndarray:
        """A random action that neither collides nor hides markers (checked on the nominal model)."""
        for _ in range(self.max_tries):
            q = self.rng.uniform(self.lo, self.hi)
            report = self.check.check(q)
            if report.collides:
                self.rejected["collision"] += 1
                continue
            views = self.observer.predict_views(report, max_angle=self.max_angle)
            if sum(v.visible for v in views) < self.min_visible:
                self.rejected["visibility"] += 1
                continue
            return q
        raise RuntimeError(f"no safe action with {self.min_visible} visible markers in {self.max_tries} draws "
                           f"(robot.min_visible, robot.babble_range, robot.max_angle_deg)")

    def move(self, q: np.ndarray) -> None:
        for _ in range(self.settle_steps):
            self.plant.step(q)

    def look(self):
        """(observed, truth): one Pose or None per marker as the camera sees it (noise injected at the
        paper's level if asked), and the exact poses."""
        frame = self.observer.observe()
        self.frame_seconds.append(frame.render_seconds + frame.detect_seconds)
        poses, gt = frame.poses, frame.ground_truth
        observed = []
        for name in self.names:
            d = poses.get(name)
            if d is None:
                observed.append(None)
                continue
            R, t = np.asarray(d["rotation"]), np.asarray(d["position"])
            if self.rotation_sigma > 0:
                R = R @ _rotation(self.rotation_sigma * self.noise_rng.standard_normal(3))
            if self.position_sigma > 0:
                t = t + self.position_sigma * self.noise_rng.standard_normal(3)
            observed.append(vision.Pose(R, t))
        truth = [vision.Pose(gt[n]["rotation"], gt[n]["position"]) for n in self.names]
        self.frames += 1
        self.seen += sum(o is not None for o in observed)
        return observed, truth

    def truth(self) -> list:
        """The exact marker poses now (for measuring only)."""
        gt = self.observer.ground_truth()
        return [vision.Pose(gt[n]["rotation"], gt[n]["position"]) for n in self.names]

    def sample(self):
        q = self.draw_action()
        self.move(q)
        observed, truth = self.look()
        return q, observed, truth

    @property
    def visibility(self) -> float:
        return self.seen / max(1, self.frames * len(self.names))


def _rms_robust(et: list, er: list) -> tuple[float, float, float]:
    """RMS translational and rotational error without the gross errors (beyond 5 x the median: a flipped
    tag, a misdetection), and the fraction left out."""
    et, er = np.asarray(et), np.asarray(er)
    keep = (et <= 5 * np.median(et)) & (er <= 5 * np.median(er))
    return float(np.sqrt(np.mean(et[keep] ** 2))), float(np.sqrt(np.mean(er[keep] ** 2))), float(1 - keep.mean())


def calibrate(robot: Robot, n: int) -> dict:
    """The noise the learner faces, over n babbling frames: each observed transform between consecutive
    markers (a link; for the thresholds of the local models) and between the base and the end effector
    (for scoring the combined model) against the same transform of the nominal model at the commanded
    action. That is the observation noise plus what the action does not determine (the servos' sag and
    residual lag), measured against the simulator's model (a calibration, not learnt from)."""
    links_t, links_r, ee_t, ee_r = [], [], [], []
    ee = len(robot.names) - 1
    for _ in range(n):
        q, observed, _ = robot.sample()
        report = robot.check.check(q)
        nominal = [vision.Pose.from_quaternion(report.marker_orientations[k], report.marker_positions[k])
                   for k in range(len(observed))]
        for i, j, et, er in [(k, k + 1, links_t, links_r) for k in range(ee)] + [(0, ee, ee_t, ee_r)]:
            if observed[i] is None or observed[j] is None:
                continue
            t, r = bodyscheme.transform_error(bodyscheme.relative_transform(observed[i], observed[j]),
                                              bodyscheme.relative_transform(nominal[i], nominal[j]))
            et.append(t)
            er.append(r)
    if not links_t or not ee_t:
        raise RuntimeError("calibration: no consecutive markers, or not the base and the end effector, were "
                           "seen together (vision.calibration_samples)")
    st, sr, gross = _rms_robust(links_t, links_r)
    eet, eer, _ = _rms_robust(ee_t, ee_r)
    return {"sigma_translation_m": st, "sigma_rotation_rad": sr, "gross_error_fraction": gross,
            "pairs": len(links_t), "ee_sigma_translation_m": eet, "ee_sigma_rotation_rad": eer}


def scheme_config(cfg: BodySchemeExperimentConfig, n_parts: int, n_actions: int, noise: dict,
                  start_empty: bool) -> bodyscheme.BodySchemeConfig:
    c = bodyscheme.BodySchemeConfig()
    lc = cfg.learner
    c.n_parts, c.n_actions, c.root = n_parts, n_actions, 0
    c.max_complexity = min(lc.max_complexity, n_actions)
    c.complexity_penalty, c.patience, c.start_empty = lc.complexity_penalty, lc.patience, start_empty
    c.score_seed_window = lc.score_seed_window
    c.patience_from_first_failure = lc.patience_from_first_failure
    c.rival_recall = lc.rival_recall
    c.trial_samples = lc.trial_samples
    loc = c.local
    loc.sigma_translation = lc.threshold_scale * noise["sigma_translation_m"]
    loc.sigma_rotation = lc.threshold_scale * noise["sigma_rotation_rad"]
    loc.lengthscale, loc.train_window, loc.test_window = lc.lengthscale, lc.train_window, lc.test_window
    loc.min_test = min(lc.min_test, lc.test_window)
    loc.outlier_factor, loc.min_inlier_fraction = lc.outlier_factor, lc.min_inlier_fraction
    loc.change_samples = lc.change_samples
    loc.learn_beyond_thresholds = lc.learn_beyond_thresholds
    loc.drop_contradicted = lc.drop_contradicted
    c.local = loc
    c.validate()
    return c


def true_chain(n_joints: int) -> list[tuple[int, int, list[int]]]:
    """The kinematic chain of the models here: marker k + 1 rides on the link joint k moves."""
    return [(k, k + 1, [k]) for k in range(n_joints)]


def structure_of(scheme: bodyscheme.BodyScheme) -> list[tuple[int, int, list[int]]]:
    return sorted((min(e.from_part, e.to_part), max(e.from_part, e.to_part), list(e.actions))
                  for e in scheme.structure())


def _relative_position(a, b) -> np.ndarray:
    return np.asarray(bodyscheme.relative_transform(a, b).position)


def percentiles(x) -> dict:
    """median, p99 and max of x."""
    x = np.asarray(x, float)
    return {"median": float(np.median(x)), "p99": float(np.percentile(x, 99)), "max": float(x.max())}


def holds_from(flags: list):
    """The 1-based index from which every flag to the end is true, or None."""
    return next((n + 1 for n in range(len(flags)) if all(flags[n:])), None)


def run_fig7(cfg: BodySchemeExperimentConfig, robot: Robot, noise: dict) -> dict:
    """Prediction and control error of the true chain's local models against the number of samples they
    learnt from (the structure given, as the paper's 2-DOF robot with known ground truth), plus the
    structure a scheme learns from scratch."""
    sc = cfg.scenario
    nj, ee = robot.plant.n_joints, robot.plant.n_markers - 1
    train = [robot.sample() for _ in range(sc.samples)]
    test = [robot.sample() for _ in range(sc.test_points)]
    truth_ee = [_relative_position(t[0], t[ee]) for _, _, t in test]
    # The perception noise: the observed end effector (relative to the base) against the exact one.
    seen = [np.linalg.norm(_relative_position(o[0], o[ee]) - te)
            for (_, o, _), te in zip(test, truth_ee) if o[0] is not None and o[ee] is not None]
    perception = float(np.mean(seen)) if seen else float("nan")

    # The structure is given and kept: no new local models are sampled (patience beyond the run).
    fixed = scheme_config(cfg, nj + 1, nj, noise, start_empty=True)
    fixed.patience = sc.samples + 1
    scheme = bodyscheme.BodyScheme(fixed)
    chain = [scheme.add_model(a, b, acts) for a, b, acts in true_chain(nj)]
    scheme.set_structure(chain)
    targets = truth_ee[: sc.control_targets]
    # Reaching starts: home and the corners of the babbling box halfway out (the descent is local).
    corners = np.array(np.meshgrid(*[[-0.5, 0.5]] * nj)).reshape(nj, -1).T
    starts = np.vstack([robot.home, 0.5 * (robot.lo + robot.hi) + corners * 0.5 * (robot.hi - robot.lo)])
    prediction, control = [], []
    for q, observed, _ in train:
        scheme.observe(q, observed)
        if not all(scheme.model(i).trained for i in chain):
            # A link whose markers were not both seen yet has no sample: no prediction (the 2-DOF arm's tags
            # always face the camera; the 6-DOF arm's are hidden in some postures).
            prediction.append(float("nan"))
            control.append(float("nan"))
            continue
        prediction.append(float(np.mean([np.linalg.norm(scheme.predict(qt)[ee].position - te)
                                         for (qt, _, _), te in zip(test, truth_ee)])))
        errors = []
        for target in targets:
            r = scheme.reach(ee, target, starts, robot.lo, robot.hi)
            robot.move(r["actions"])
            reached = robot.truth()
            errors.append(float(np.linalg.norm(_relative_position(reached[0], reached[ee]) - target)))
        control.append(float(np.mean(errors)))
    # Never below the noise: one more than the samples (a lower bound), so the mean over seeds stays one.
    beats_at = holds_from([e < perception for e in prediction]) or len(prediction) + 1

    scratch_at, scratch_ok = -1, False
    if sc.scratch_samples > 0:
        s2 = bodyscheme.BodyScheme(scheme_config(cfg, nj + 1, nj, noise, start_empty=False))
        want = true_chain(nj)
        history = []
        for _ in range(sc.scratch_samples):
            q, observed, _ = robot.sample()
            s2.observe(q, observed)
            history.append(s2.has_structure and structure_of(s2) == want)
        scratch_ok = bool(history[-1])
        scratch_at = holds_from(history) or -1
    metrics = {
        "prediction_error_m": prediction, "control_error_m": control, "perception_noise_m": perception,
        "samples_to_beat_noise": beats_at,
        "final_prediction_error_m": prediction[-1], "final_control_error_m": control[-1],
        "control_over_noise": control[-1] / perception if perception > 0 else float("nan"),
        "scratch_structure_correct": int(scratch_ok), "scratch_samples_to_structure": scratch_at,
    }
    return {"metrics": metrics, "traces": {"prediction": prediction, "control": control, "perception": perception}}


def _apply_event(robot: Robot, cfg: BodySchemeExperimentConfig, event: int, blocked_at: dict) -> None:
    """event 0 and 2: the fault; 1: the repair. blocked_at keeps the angle the first block held the joint at
    (scenario.refault = "same" moves the joint back there before blocking it again)."""
    sc, p = cfg.scenario, robot.plant
    if event == 1:
        p.clear_faults()
        return
    if sc.fault == "block_joint":
        j = list(p.joint_names).index(sc.fault_joint)
        if event == 2 and sc.refault == "same":
            q = np.asarray(p.ground_truth().joint_positions, float).copy()
            q[j] = blocked_at["angle"]
            robot.move(q)
        p.block_joint(sc.fault_joint)
        blocked_at.setdefault("angle", float(p.ground_truth().joint_positions[j]))
        return
    axis = np.asarray(sc.fault_axis, float)
    if not np.linalg.norm(axis) > 0:
        raise ValueError("scenario.fault_axis: must not be zero")
    half = math.radians(sc.fault_angle_deg) / 2
    quat = np.concatenate([[math.cos(half)], math.sin(half) * axis / np.linalg.norm(axis)])
    p.set_body_offset(sc.fault_body, np.asarray(sc.fault_offset_m, float), quat)


def run_failure(cfg: BodySchemeExperimentConfig, robot: Robot, noise: dict) -> dict:
    """Table I: an engineered start (the true chain, pretrained), then the fault, the repair and the fault
    again; the end effector's prediction error and the structure in use at every sample."""
    sc = cfg.scenario
    nj, ee = robot.plant.n_joints, robot.plant.n_markers - 1
    scheme = bodyscheme.BodyScheme(scheme_config(cfg, nj + 1, nj, noise, start_empty=True))
    ids = [scheme.add_model(a, b, acts) for a, b, acts in true_chain(nj)]
    for _ in range(sc.pretrain_samples):
        q, observed, _ = robot.sample()
        scheme.observe(q, observed)
    scheme.set_structure(ids)
    # The combined model is scored like a local model: within 3 sigma of the base-to-end-effector noise.
    scale = 3.0 * cfg.learner.threshold_scale
    theta_t, theta_r = scale * noise["ee_sigma_translation_m"], scale * noise["ee_sigma_rotation_rad"]

    errors_t, errors_r, within, scored, last_link, valid, sampled, recalled, update_s = [], [], [], [], [], [], [], [], []
    in_use = []  # the structure's model ids after each sample
    newest_before_fault = -1  # the newest model's id at the first event (ids count up, stable for a model's life)
    events = list(sc.event_times)
    blocked_at: dict = {}
    for t in range(sc.samples):
        if t in events:
            _apply_event(robot, cfg, events.index(t), blocked_at)
        q, observed, _ = robot.sample()
        ok = observed[0] is not None and observed[ee] is not None
        et = er = float("nan")
        if ok:
            predicted = scheme.predict(q)[ee]
            et, er = bodyscheme.transform_error(predicted, bodyscheme.relative_transform(observed[0], observed[ee]))
        if t == events[0]:
            newest_before_fault = max(scheme.model_ids())
        t0 = time.perf_counter()
        report = scheme.observe(q, observed)
        update_s.append(time.perf_counter() - t0)
        structure = scheme.structure()
        edge = next(e for e in structure if ee in (e.from_part, e.to_part))
        errors_t.append(et)
        errors_r.append(er)
        scored.append(ok)
        within.append(ok and et < theta_t and er < theta_r)
        last_link.append((edge.model, list(edge.actions)))
        valid.append(scheme.structure_valid)
        in_use.append(sorted(e.model for e in structure))
        sampled.append(report.models_sampled)
        recalled.append(report.models_recalled)

    recovery, recovered, detection = [], [], []
    bounds = events + [sc.samples]
    for k, start in enumerate(events):
        got = _recovery(within, scored, start, bounds[k + 1], sc.recovery_hold)
        # Noticed: the structure in use turned invalid (a local model of it failed its test), or was replaced
        # within the sample that failed it (a remembered structure recalled at once).
        detection.append(next((t - start for t in range(start, bounds[k + 1])
                               if not valid[t] or (t > 0 and in_use[t] != in_use[t - 1])), -1))
        # A failure (not the repair) the scheme never noticed was not recovered from: the fault stayed
        # within the thresholds and the scheme did not adapt.
        if k != 1 and detection[-1] < 0:
            got = -1
        # Not recovered before the next event: the whole interval (a lower bound; full_recovery says so).
        recovery.append(got if got >= 0 else bounds[k + 1] - start)
        recovered.append(got >= 0)
    # Scenario 1's timeline after the first failure (the paper's Figs. 5-6: a new local model sampled at t = 115,
    # in use at t = 126, after the block at 100): samples from the event until the first new local model is
    # sampled, and until a model created after the event is in the structure; never before the next event
    # counts that whole interval.
    first, span = events[0], bounds[1] - events[0]
    new_sampled = next((t - first for t in range(first, bounds[1]) if sampled[t] > 0), span)
    new_in_use = next((t - first for t in range(first, bounds[1]) if max(in_use[t]) > newest_before_fault), span)
    metrics = {
        "detected_after_failure": detection[0],
        "new_model_sampled_after_failure": new_sampled, "new_model_in_use_after_failure": new_in_use,
        "detected_after_failure_again": detection[2],
        "failures_noticed": int(detection[0] >= 0) + int(detection[2] >= 0),
        "recovery_after_failure": recovery[0], "recovery_after_repair": recovery[1],
        "recovery_after_failure_again": recovery[2],
        "full_recovery": int(all(recovered)),
        "visibility": robot.visibility,
        "rejected_collision": robot.rejected["collision"], "rejected_visibility": robot.rejected["visibility"],
        "models_sampled": int(sum(sampled)), "models_at_end": scheme.n_models,
        "models_recalled": int(sum(recalled)),
        # Structure changes before the first event, while nothing is wrong (a rival recalled by a noisy sample).
        "switches_while_healthy": sum(in_use[t] != in_use[t - 1] for t in range(1, events[0])),
        "ee_threshold_m": theta_t, "ee_threshold_rad": theta_r,
        "healthy_ee_error_m": float(np.nanmedian(errors_t[: events[0]])) if events[0] > 0 else float("nan"),
    }
    timing = {"update_ms": {k: 1e3 * v for k, v in percentiles(update_s).items()}}
    traces = {"error_m": errors_t, "error_rad": errors_r, "within": within, "last_link": last_link,
              "valid": valid, "sampled": sampled, "events": events, "theta_t": theta_t}
    return {"metrics": metrics, "timing": timing, "traces": traces}


def _recovery(within: list, scored: list, start: int, stop: int, hold: int) -> int:
    """Samples from `start` until the first of `hold` scored samples in a row within the thresholds
    (samples without both markers seen are skipped); -1 if that does not happen before `stop`."""
    run_start, run = -1, 0
    for t in range(start, stop):
        if not scored[t]:
            continue
        if within[t]:
            if run == 0:
                run_start = t
            run += 1
            if run >= hold:
                return run_start - start
        else:
            run = 0
    return -1


def run(cfg: BodySchemeExperimentConfig, seed: int = 0, hooks: dict | None = None) -> dict:
    t0 = time.perf_counter()
    robot = Robot(cfg, seed)
    robot.move(robot.home)
    noise = calibrate(robot, cfg.vision.calibration_samples)
    out = run_fig7(cfg, robot, noise) if cfg.scenario.kind == "fig7" else run_failure(cfg, robot, noise)
    out["metrics"].update({f"noise_{k}": v for k, v in noise.items()})
    out["metrics"]["visibility"] = robot.visibility
    timing = out.setdefault("timing", {})
    timing["frame_ms"] = {k: 1e3 * v for k, v in percentiles(robot.frame_seconds).items()}
    timing["run"] = time.perf_counter() - t0
    return out
