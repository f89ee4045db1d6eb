"""The arm4_reach scene of the ds_reaching experiment: the plant, its kinematic
model, inverse kinematics for the teacher and the starts, the grasp pose, the
start grid and the success checks (all judged in the simulator)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ... import sim
from .config import DsReachingConfig

BOX_AWAY = (-0.3, -0.7)  # m: where the grasp task puts the box (off the table, out of reach)
START_CLEARANCE = 0.06  # m: starts are at least this far from the box's walls (a hand does not start against them)
DROP_POSTURE = np.array([0.0, 1.5, 0.0, 0.0])  # the arm out sideways: the hand beyond the table's -y edge
FORK_HALF_DEPTH = 0.02  # m: the grasp check's tolerance across the fork's plane (forearm x), a criterion
FINGER_GEOMS = ("finger_index", "finger_middle")
HAND_GEOMS = ("hand_geom", "finger_index", "finger_middle", "thumb", "forearm_geom", "upper_arm_geom")


def quat_matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


@dataclass(frozen=True)
class SceneGeometry:
    """What the experiment judges against, read from the model's geoms (Plant.geom_shape) rather than
    restated: the box (its floor plate's half-width, the walls' inner faces and top above the table), the
    carried cube, the piece's place, and the hand's fork (the gap between the fingers' and the thumb's
    surfaces, and the fork's extent along the forearm, in the forearm's frame). Metres."""

    box_half: float
    box_inner_half: float
    box_wall_top: float
    box_target_height: float
    object_half: float
    piece_xy: np.ndarray
    fork_half_gap: float
    fork_z: tuple

    @staticmethod
    def of(plant) -> "SceneGeometry":
        wall = plant.geom_shape("box_wall_px")
        thumb = plant.geom_shape("thumb")
        fingers = [plant.geom_shape(g) for g in FINGER_GEOMS]
        fork = [thumb, *fingers]  # capsules along the forearm's z
        return SceneGeometry(
            box_half=float(plant.geom_shape("box_floor").size[0]),
            box_inner_half=float(wall.pos[0] - wall.size[0]),
            box_wall_top=float(wall.pos[2] + wall.size[2]),
            box_target_height=float(plant.site_position("target_box")[2] - plant.body_pose("box")[0][2]),
            object_half=float(plant.geom_shape("object_geom").size[0]),
            piece_xy=np.asarray(plant.body_pose("chess_piece")[0][:2], float).copy(),
            fork_half_gap=float(min([thumb.pos[1] - thumb.size[0]] + [-(f.pos[1] + f.size[0]) for f in fingers])),
            fork_z=(float(min(g.pos[2] - g.size[1] for g in fork)), float(max(g.pos[2] + g.size[1] for g in fork))))


class Scene:
    """One plant, its kinematic model of the end effector, and the scene's geometry."""

    def __init__(self, cfg: DsReachingConfig, seed: int):
        self.cfg = cfg
        self.plant = sim.Plant(cfg.scene.model, seed=seed)
        self.geometry = SceneGeometry.of(self.plant)  # at home: the piece on its place, the box unmoved
        self.kin = sim.SiteKinematics(self.plant, cfg.scene.end_effector)
        self.check = sim.ConfigurationCheck(self.plant)
        self.lo = np.asarray(self.plant.command_min, float)
        self.hi = np.asarray(self.plant.command_max, float)
        self.home = np.asarray(self.plant.home_command, float)
        self.dt = self.plant.control_dt
        self.target_site = "target_box" if cfg.task == "box" else "target_piece"

    # -- kinematics -------------------------------------------------------
    def ik(self, target, q0, posture=None, iterations: int = 300, posture_gain: float = 0.05,
           damping: float = 1e-4) -> tuple[np.ndarray, float]:
        """Joint angles putting the end effector at ``target`` (damped least squares from ``q0``, the
        redundancy pulled toward ``posture``); and the remaining error, m."""
        q = np.clip(np.asarray(q0, float), self.lo, self.hi)
        posture = q.copy() if posture is None else np.asarray(posture, float)
        for _ in range(iterations):
            x, J = self.kin.jacobian(q)
            A = J @ J.T + damping * np.eye(3)
            dq = J.T @ np.linalg.solve(A, target - x)
            dq += posture_gain * (np.eye(len(q)) - J.T @ np.linalg.solve(A, J)) @ (posture - q)
            q = np.clip(q + dq, self.lo, self.hi)
        return q, float(np.linalg.norm(target - self.kin.position(q)))

    def fk(self, Q: np.ndarray) -> np.ndarray:
        return np.array([self.kin.position(q) for q in Q])

    def collides(self, q) -> bool:
        return self.check.check(np.asarray(q, float)).collides

    # -- the scene --------------------------------------------------------
    def restore(self, box_offset=(0.0, 0.0)):
        """Everything back in place, the box moved by box_offset (x, y) on the table (the grasp task: off
        the table, out of reach), the object in the hand."""
        p = self.plant
        p.clear_faults()
        p.home()
        self.move_box(box_offset if self.cfg.task == "box" else BOX_AWAY)
        if self.cfg.task == "grasp":
            # The hand is empty: the arm carries the object out beside the table and drops it onto the
            # floor, out of reach (a teleport would put it back at its keyframe place, on the table).
            self.drive_to(DROP_POSTURE, 60)
            p.set_equality_active("grasp", False)
            for _ in range(60):
                p.step(DROP_POSTURE)
            self.drive_to(self.home, 60)

    def move_box(self, offset):
        self.box_offset = np.array([offset[0], offset[1]], float)
        self.plant.set_body_offset("box", np.array([offset[0], offset[1], 0.0]), np.array([1.0, 0, 0, 0]))

    def target(self) -> np.ndarray:
        return np.asarray(self.plant.site_position(self.target_site), float)

    def nominal_box_target(self) -> np.ndarray:
        return self.target() - np.array([self.box_offset[0], self.box_offset[1], 0.0])

    def go_to(self, q, settle_steps: int = 100):
        """The arm to q, at rest: teleported in the box task (the welded object goes along); driven there
        by the servos in the grasp task (a teleport would put the dropped object back on the table)."""
        p = self.plant
        q = np.asarray(q, float)
        if self.cfg.task == "grasp":
            self.drive_to(q, 150)
        else:
            p.set_joint_positions(q)
        for _ in range(settle_steps):
            p.step(q)

    def drive_to(self, q, steps: int):
        """Servo commands moving linearly from the measured joint angles to q over `steps` control steps
        (the measured angles clipped to the command range: a joint pressed against its limit sits a little
        beyond it)."""
        q0 = np.clip(np.asarray(self.plant.ground_truth().joint_positions, float), self.lo, self.hi)
        for s in np.linspace(0.0, 1.0, steps):
            self.plant.step((1 - s) * q0 + s * np.asarray(q, float))

    # -- success ----------------------------------------------------------
    def touches_box(self) -> tuple[bool, bool]:
        """Whether the carried object, and whether the arm or the hand, is in contact with the box."""
        obj = arm = False
        for a, b in self.plant.contact_pairs():
            other = b if a.startswith("box_") else a if b.startswith("box_") else None
            obj |= other == "object_geom"
            arm |= other in HAND_GEOMS
        return obj, arm

    def task_contact(self) -> tuple[bool, bool]:
        """What a box task's success depends on during the motion: the object's and the arm's contact with
        the box (never in the grasp task, judged at the end: the piece knocked over or pushed away)."""
        return self.touches_box() if self.cfg.task == "box" else (False, False)

    def judge(self, touched: tuple[bool, bool], piece_start: np.ndarray, hold=None) -> dict:
        """Success at the end of a motion. touched: whether the object, and whether the arm, touched the
        box during it (task_contact, accumulated). Box: the object released (the weld off), given
        evaluation.release_steps with the arm holding ``hold`` (default: the last command), ends inside the
        box, and neither the object nor the arm touched the box before; ``success_object`` asks only that
        the object did not touch it (the criterion as this project's issue words it, "the object ends
        inside the box without touching its walls", read literally; a second labelled row: under it the
        attractor alone, whose arm sweeps into the box, often succeeds too).
        Grasp: the piece between thumb and fingers, upright within evaluation.upright_deg and moved less
        than evaluation.piece_moved_m (``success_object`` the same)."""
        e = self.cfg.evaluation
        if self.cfg.task == "box":
            object_touched, arm_touched = (bool(t) for t in touched)
            p = self.plant
            hold = np.asarray(p.ground_truth().applied_commands if hold is None else hold, float)
            p.set_equality_active("grasp", False)
            for _ in range(self.cfg.controller.release_steps):
                p.step(hold)
            inside = self.object_in_box()
            return {"success": bool(inside and not object_touched and not arm_touched),
                    "success_object": bool(inside and not object_touched), "object_in_box": inside,
                    "object_touched_box": object_touched, "arm_touched_box": arm_touched}
        st = self.piece_state(piece_start)
        ok = st["between_thumb_and_fingers"] and st["tilt_deg"] < e.upright_deg and st["moved_m"] < e.piece_moved_m
        return {"success": bool(ok), "success_object": bool(ok), **st}

    def object_in_box(self) -> bool:
        pos, _ = self.plant.body_pose("object")
        box, _ = self.plant.body_pose("box")
        d = pos - box
        g = self.geometry
        inside = g.box_inner_half - g.object_half + 0.005  # a little slack: it may rest against a wall
        return bool(abs(d[0]) < inside and abs(d[1]) < inside and d[2] < g.box_wall_top)

    def piece_state(self, piece_start: np.ndarray) -> dict:
        pos, quat = self.plant.body_pose("chess_piece")
        tilt = float(np.degrees(np.arccos(np.clip(quat_matrix(quat)[2, 2], -1, 1))))
        fore_pos, fore_quat = self.plant.body_pose("forearm")
        R = quat_matrix(fore_quat)
        stem = R.T @ (np.asarray(self.plant.site_position("target_piece")) - fore_pos)
        g = self.geometry
        between = bool(abs(stem[1]) < g.fork_half_gap and g.fork_z[0] < stem[2] < g.fork_z[1]
                       and abs(stem[0]) < FORK_HALF_DEPTH)
        return {"tilt_deg": tilt, "moved_m": float(np.linalg.norm(pos[:2] - piece_start[:2])),
                "between_thumb_and_fingers": between}

    def piece_position(self) -> np.ndarray:
        return np.asarray(self.plant.body_pose("chess_piece")[0], float)


def grasp_pose(scene: Scene) -> np.ndarray:
    """The teacher's grasp: joint angles putting grasp_center at the piece's target_piece with the piece
    between thumb and fingers and touching nothing (a contact-free grasp among IK solutions from several
    postures; the one closest to the home posture)."""
    target = scene.target()
    best, best_d = None, np.inf
    for flex in (0.2, 0.5, 0.8):
        for abd in (-0.3, 0.0, 0.3):
            for rot in (-0.8, -0.4, 0.0, 0.4, 0.8):
                q0 = np.array([flex, abd, rot, 1.1])
                q, err = scene.ik(target, q0, posture=q0)
                if err > 1e-3:
                    continue
                scene.plant.set_joint_positions(q)
                report = scene.check.check(q)
                ok = scene.piece_state(scene.piece_position())["between_thumb_and_fingers"]
                touching = any("piece" in a or "piece" in b for a, b in scene.plant.contact_pairs()
                               if not ("table_top" in (a, b)))
                if ok and not touching and not report.collides:
                    d = float(np.linalg.norm(q - scene.home))
                    if d < best_d:
                        best, best_d = q, d
    scene.plant.home()
    if best is None:
        raise RuntimeError("no contact-free grasp pose of the chess piece within the joint ranges")
    return best


def fork_axes(scene: Scene, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World directions of the hand's fork at joint angles q: along the fingers (toward their tips) and
    across the fork's plane (its open side, the forearm's x axis, upward at a grasp over the table). A
    piece enters the fork moving against either."""
    scene.plant.set_joint_positions(np.asarray(q, float))
    R = quat_matrix(scene.plant.body_pose("forearm")[1])
    scene.plant.home()
    x_axis = R[:, 0] if R[2, 0] >= 0 else -R[:, 0]
    return -R[:, 2], x_axis


def start_grid(scene: Scene, n: int) -> np.ndarray:
    """n start configurations spread across the reachable table: candidates on a 2 cm grid at the start
    height over grid_x x grid_y, kept when inverse kinematics reaches them within 2 mm, the arm collides
    with nothing there and the end effector is clear of the box and the piece; then n of them by
    farthest-point sampling (deterministic). Rows: joint angles."""
    c = scene.cfg.scene
    xs = np.arange(c.grid_x_m[0], c.grid_x_m[1] + 1e-9, 0.02)
    ys = np.arange(c.grid_y_m[0], c.grid_y_m[1] + 1e-9, 0.02)
    box_xy = scene.nominal_box_target()[:2]
    cand, qs = [], []
    for x in xs:
        for y in ys:
            p = np.array([x, y, c.start_height_m])
            near_box = (scene.cfg.task == "box"
                        and np.max(np.abs(p[:2] - box_xy)) < scene.geometry.box_half + START_CLEARANCE)
            if near_box or np.linalg.norm(p[:2] - scene.geometry.piece_xy) < 0.06:
                continue
            q, err = scene.ik(p, scene.home, posture=scene.home)
            if err < 2e-3 and not scene.collides(q):
                cand.append(p)
                qs.append(q)
    if len(cand) < n:
        raise RuntimeError(f"only {len(cand)} reachable starts on the table grid, {n} asked")
    cand = np.array(cand)
    chosen = [int(np.argmin(np.linalg.norm(cand[:, :2] - cand[:, :2].mean(0), axis=1)))]
    d = np.linalg.norm(cand[:, :2] - cand[chosen[0], :2], axis=1)
    while len(chosen) < n:
        k = int(np.argmax(d))
        chosen.append(k)
        d = np.minimum(d, np.linalg.norm(cand[:, :2] - cand[k, :2], axis=1))
    return np.array([qs[k] for k in chosen])
