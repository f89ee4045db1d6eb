"""``run(config, seed)`` of the ds_reaching experiment: demonstrations, the
models, and reproductions of both task models from the start grid."""
from __future__ import annotations

import time

import numpy as np

from ... import ds
from .config import MODELS, DsReachingConfig
from .model import Models, fit
from .scene import Scene, fork_axes, grasp_pose, start_grid
from .teacher import demonstrate


def demonstrations(scene: Scene, rng: np.random.Generator) -> list:
    """cfg.teacher.demonstrations successful demonstrations from random reachable starts (failed ones are
    counted in scene.failed_demos)."""
    cfg = scene.cfg
    # Demonstration starts: points of the start grid's candidates moved by up to 1 cm in the table
    # plane (so they are not the evaluation's starts).
    pool = start_grid(scene, max(2 * cfg.teacher.demonstrations, 30))
    if cfg.task == "grasp":
        q_grasp = grasp_pose(scene)
        scene.fork = fork_axes(scene, q_grasp)
        final_of = lambda target: q_grasp  # noqa: E731
    else:
        final_of = lambda target: scene.ik(target, scene.home, posture=scene.home)[0]  # noqa: E731
    demos, failed, tries = [], 0, 0
    shift = cfg.scene.box_shift_m
    while len(demos) < cfg.teacher.demonstrations:
        tries += 1
        if tries > 10 * cfg.teacher.demonstrations:
            raise RuntimeError(f"the teacher failed {failed} of {tries - 1} demonstrations")
        q_pool = pool[rng.integers(len(pool))]
        x0 = scene.kin.position(q_pool) + np.r_[rng.uniform(-0.01, 0.01, 2), 0.0]
        q0, err = scene.ik(x0, q_pool, posture=q_pool)
        if err > 2e-3 or scene.collides(q0):
            continue
        offset = rng.uniform(-shift, shift, 2) if cfg.task == "box" else np.zeros(2)
        d = demonstrate(scene, q0, final_of, offset, rng)
        if d.success:
            demos.append(d)
        else:
            failed += 1
    scene.failed_demos = failed
    return demos


def modulation(cfg: DsReachingConfig, demos, base: np.ndarray, gamma0: float = 1.0) -> ds.ReachingModulation:
    """W_theta_bar = the mean distance from base (the arm's base, m) to the end effector over the
    demonstrations (the paper), W_x_bar = 1; the paper's constants
    over controller.time_scale control steps. gamma0 = 0: the attractor alone (the baseline)."""
    reach = float(np.mean([np.linalg.norm(d.x - base, axis=1).mean() for d in demos]))
    c = cfg.controller
    s = c.time_scale
    return ds.ReachingModulation(np.full(4, reach), np.ones(3),
                                 ds.ReachingModulationConfig(alpha=c.alpha / s, beta=c.beta / s,
                                                             alpha_gamma=c.alpha_gamma / s, gamma0=gamma0))


def reproduce(scene: Scene, models: Models, kind: str, q0: np.ndarray, mod: ds.ReachingModulation,
              box_move=None) -> dict:
    """One reproduction from q0 with the task model `kind` ("attractor": none, the spring-damper alone, with
    mod built for gamma0 = 0); the target is read every step (re-planning when the box moves: box_move =
    (step, (dx, dy))). After controller.steps it runs on until the motion has ended (gamma below
    controller.gamma_done and the end effector at rest; at most controller.settle_max_steps more steps);
    success is judged then."""
    cfg = scene.cfg
    c = cfg.controller
    scene.restore()
    scene.go_to(q0)
    p = scene.plant
    piece0 = scene.piece_position()
    tm = models.task.get(kind)
    theta = np.asarray(p.ground_truth().joint_positions, float).copy()
    theta_d = np.zeros(4)
    mod.reset()
    touched = np.zeros(2, bool)  # the object, the arm: touched the box (box task)
    X, G, T = [], [], []
    still = 0  # consecutive steps the end effector moved less than rest_step_m
    for k in range(c.steps + c.settle_max_steps):
        if box_move is not None and k == box_move[0]:
            scene.move_box(box_move[1])
        target = scene.target()
        x, J = scene.kin.jacobian(theta)
        x_d = J @ theta_d
        v = tm.velocity(float(min(k, c.steps - 1)), x - target, x_d) if tm is not None else np.zeros(3)
        theta_d = mod.step(theta, theta_d, models.theta_goal(target), v, J)
        nxt = np.clip(theta + theta_d, scene.lo, scene.hi)
        theta_d = nxt - theta
        theta = nxt
        p.step(theta)
        touched |= scene.task_contact()
        X.append(np.asarray(p.site_position(cfg.scene.end_effector), float))
        G.append(mod.gamma)
        T.append(target)
        still = still + 1 if len(X) > 1 and np.linalg.norm(X[-1] - X[-2]) < c.rest_step_m else 0
        ended = still >= c.rest_window and mod.gamma < c.gamma_done
        if k >= c.steps and ended:
            break
    out = scene.judge(touched, piece0, hold=theta)
    out["steps"] = len(X)
    out["ended"] = bool(ended)
    out.update({"path": np.array(X), "gamma": np.array(G), "targets": np.array(T)})
    return out


def run(cfg: DsReachingConfig, seed: int = 0, hooks: dict | None = None) -> dict:
    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    scene = Scene(cfg, seed)
    scene.restore()
    demos = demonstrations(scene, rng)
    t_demo = time.perf_counter() - t0
    models = fit(cfg, demos, seed)
    base = np.asarray(scene.plant.body_pose("upper_arm")[0], float)  # the shoulder, fixed to the world
    mods = {kind: modulation(cfg, demos, base) for kind in MODELS}
    mods["attractor"] = modulation(cfg, demos, base, gamma0=0.0)
    scene.restore()
    starts = start_grid(scene, cfg.evaluation.starts)
    e = cfg.evaluation
    box_move = (e.move_box_at_step, e.move_box_by_m) if e.move_box_at_step >= 0 else None
    zeros = np.zeros(3)
    acc = models.mixtures["acceleration"]
    metrics, traces = {}, {"demos": [d.x for d in demos], "demo_velocities": [d.x_d for d in demos],
                           "demo_targets": [d.target for d in demos], "starts": scene.fk(starts),
                           "velocity_model": np.array([models.task["velocity"].velocity(float(t), zeros, zeros)
                                                       for t in range(cfg.controller.steps)]),
                           "acceleration_means": np.asarray(acc.means)[:, :3],
                           "acceleration_covariances": np.asarray(acc.covariances)[:, :3, :3],
                           "box_xy": scene.target()[:2]}
    step_times = []
    for kind in (*MODELS, "attractor"):
        results = []
        for q0 in starts:
            ts = time.perf_counter()
            results.append(reproduce(scene, models, kind, q0, mods[kind], box_move))
            step_times.append((time.perf_counter() - ts) / results[-1]["steps"])
        ok = [r["success"] for r in results]
        metrics[f"{kind}_success_rate"] = float(np.mean(ok))
        metrics[f"{kind}_successes"] = int(np.sum(ok))
        if cfg.task == "box":  # the criterion as the issue words it, read literally (scene.judge)
            by_object = [r["success_object"] for r in results]
            metrics[f"{kind}_object_success_rate"] = float(np.mean(by_object))
            metrics[f"{kind}_object_successes"] = int(np.sum(by_object))
        metrics[f"{kind}_ended"] = int(sum(r["ended"] for r in results))
        if kind in models.components:
            metrics[f"{kind}_components"] = models.components[kind]
        keys = [k for k in results[0] if k not in ("path", "gamma", "targets", "success", "success_object")]
        metrics[f"{kind}_detail"] = {k: [r[k] for r in results] for k in keys}
        traces[kind] = [{"path": r["path"], "gamma": r["gamma"], "targets": r["targets"], "success": r["success"]}
                        for r in results]
    metrics["starts"] = int(len(starts))
    metrics["demonstrations"] = len(demos)
    metrics["teacher_failures"] = int(scene.failed_demos)
    metrics["approaches"] = {a: sum(d.approach == a for d in demos) for a in sorted({d.approach for d in demos})}
    timing = {"run": time.perf_counter() - t0, "demonstrations": t_demo,
              "fit_velocity": models.fit_seconds["velocity"], "fit_acceleration": models.fit_seconds["acceleration"],
              "loop_step_median_s": float(np.median(step_times))}
    return {"metrics": metrics, "timing": timing, "traces": traces}
