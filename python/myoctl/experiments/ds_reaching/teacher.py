"""The scripted teacher: demonstrations of the box and the grasp task as a
person guiding the arm would give them, recorded through the joint encoders.

A demonstration is a smooth hand path through one via point (over the box's
rim nearest the start; above the piece, or in front of it when the start is
more than ``teacher.front_reach_m`` nearer the robot than the piece),
followed with a minimum-jerk time profile and turned into joint angles by
inverse kinematics whose redundancy drifts from the start posture to the
teacher's final posture. It is executed on the
plant (the teacher moves the arm; a demonstration that fails its own task is
counted and kept out), the encoders are read at every control step, the
joint angles mapped to end-effector positions by forward kinematics (the
robot's kinematic model), time-normalised to ``controller.steps`` steps and
Gaussian-filtered. The teacher's variability (``teacher.variability_m``, the
via point's spread, and the duration's range) is a setting.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .scene import Scene


@dataclass
class Demonstration:
    """One recorded demonstration, time-normalised: positions x (steps, 3), velocities and accelerations
    per step, the final joint configuration, the target, and whether the teacher's own motion succeeded."""

    x: np.ndarray
    x_d: np.ndarray
    x_dd: np.ndarray
    theta_final: np.ndarray
    target: np.ndarray
    start: np.ndarray
    box_offset: np.ndarray
    success: bool
    approach: str


def via_point(scene: Scene, start_x: np.ndarray, target: np.ndarray, rng: np.random.Generator) -> tuple:
    t = scene.cfg.teacher
    if scene.cfg.task == "box":
        centre = target[:2]
        d = start_x[:2] - centre
        d = d / max(np.linalg.norm(d), 1e-9)
        g = scene.geometry
        rim = centre + g.box_half * d
        top = target[2] - g.box_target_height + g.box_wall_top  # the rim's height
        via = np.array([rim[0], rim[1], top + t.clearance_m])
        approach = "over_rim"
    else:
        # Into the fork along its own axes (scene.fork: along the fingers, across the fork), the via
        # point's spread only along the approach: sideways the fork has 6 mm to spare.
        along, across = scene.fork
        if start_x[0] < target[0] - t.front_reach_m:
            direction, approach = -along, "front"
        else:
            direction, approach = across, "above"
        return target + (t.clearance_m + rng.normal(0.0, t.variability_m)) * direction, approach
    return via + rng.normal(0.0, t.variability_m, 3), approach


def hand_path(points: np.ndarray, n: int) -> np.ndarray:
    """n positions along a cubic spline through points (chord-length parameter), with a minimum-jerk
    time profile (at rest at both ends)."""
    from scipy.interpolate import CubicSpline  # scipy: a recommended dependency, imported when used

    chord = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))]
    spline = CubicSpline(chord / chord[-1], points, bc_type="natural")
    s = np.linspace(0.0, 1.0, n)
    s = 10 * s**3 - 15 * s**4 + 6 * s**5
    return spline(s)


def joint_path(scene: Scene, path: np.ndarray, q0: np.ndarray, q_final: np.ndarray) -> np.ndarray:
    """Joint angles following the hand path, each step's IK warm-started from the last, the redundancy
    pulled toward a posture moving linearly from q0 to q_final (how a person's guidance shapes the arm)."""
    Q = np.empty((len(path), len(q0)))
    q = q0.copy()
    n = len(path)
    for k, x in enumerate(path):
        s = k / max(n - 1, 1)
        q, _ = scene.ik(x, q, posture=(1 - s) * q0 + s * q_final, iterations=8, posture_gain=0.2)
        Q[k] = q
    return Q


def record(scene: Scene, Q: np.ndarray, settle: int) -> tuple[np.ndarray, bool]:
    """Executes the joint path on the plant (from the arm at rest at Q[0]); the encoder readings at every
    control step and whether the teacher's motion succeeded at its task."""
    p = scene.plant
    scene.go_to(Q[0])
    piece0 = scene.piece_position()
    theta, touched = [], np.zeros(2, bool)
    for q in np.vstack([Q, np.repeat(Q[-1:], settle, axis=0)]):
        o = p.step(q)
        theta.append(np.array(o.joint_positions))
        touched |= scene.task_contact()
    return np.array(theta[:len(Q)]), scene.judge(touched, piece0)["success"]


def time_normalise(Y: np.ndarray, n: int, sigma: float) -> np.ndarray:
    from scipy.ndimage import gaussian_filter1d

    s_old = np.linspace(0.0, 1.0, len(Y))
    s_new = np.linspace(0.0, 1.0, n)
    out = np.column_stack([np.interp(s_new, s_old, Y[:, j]) for j in range(Y.shape[1])])
    return gaussian_filter1d(out, sigma, axis=0, mode="nearest") if sigma > 0 else out


def demonstrate(scene: Scene, q0: np.ndarray, q_final_of, box_offset, rng: np.random.Generator) -> Demonstration:
    """One demonstration from joint configuration q0 with the box at box_offset; q_final_of(target) is the
    teacher's final posture for a target."""
    cfg = scene.cfg
    scene.restore(box_offset)
    target = scene.target()
    x0 = scene.kin.position(q0)
    via, approach = via_point(scene, x0, target, rng)
    duration = rng.uniform(*cfg.teacher.duration_s)
    n = max(int(round(duration / scene.dt)), 10)
    q_final = q_final_of(target)
    Q = joint_path(scene, hand_path(np.array([x0, via, target]), n), q0, q_final)
    theta, ok = record(scene, Q, cfg.teacher.hold_steps)
    steps, sigma = cfg.controller.steps, cfg.teacher.smoothing_steps
    theta_n = time_normalise(theta, steps, sigma)
    x = scene.fk(theta_n)
    x_d = np.gradient(x, axis=0)
    x_dd = np.gradient(x_d, axis=0)
    return Demonstration(x=x, x_d=x_d, x_dd=x_dd, theta_final=theta_n[-1], target=target, start=q0,
                         box_offset=np.asarray(box_offset, float), success=ok, approach=approach)
