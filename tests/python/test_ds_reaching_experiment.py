"""The ds_reaching experiment on small settings: the teacher's demonstrations
go over the box's rim and end at the target at rest; the success checks
judge the simulator (a release over the box succeeds, one beside it fails; a
grasp approached along the fork succeeds, one driven straight at the piece
knocks it); a run is deterministic per seed and measures all three
controllers; the config rejects bad values by key."""
from __future__ import annotations

import numpy as np
import pytest

from myoctl.config import ConfigError, with_overrides
from myoctl.experiments import ds_reaching as dr
from myoctl.experiments.ds_reaching import scene as sc
from myoctl.experiments.ds_reaching import teacher


def small(cfg, **over):
    return with_overrides(dr.quick(cfg), {"teacher.demonstrations": 4, "evaluation.starts": 2, **over})


@pytest.fixture(scope="module")
def box_run():
    return dr.run(small(dr.PRESETS["box"]), seed=3)


def test_box_demonstrations_go_over_the_rim_and_end_at_rest_on_the_target():
    cfg = small(dr.PRESETS["box"])
    scene = sc.Scene(cfg, 0)
    scene.restore()
    demos = dr.demonstrations(scene, np.random.default_rng(0))
    assert len(demos) == 4
    rim = scene.geometry.box_wall_top + 0.40  # the table top is at 0.40 m
    for d in demos:
        assert d.x.shape == (cfg.controller.steps, 3)
        assert d.success
        assert np.linalg.norm(d.x[-1] - d.target) < 0.01
        assert np.linalg.norm(d.x_d[0]) < 1e-4 and np.linalg.norm(d.x_d[-1]) < 1e-4
        assert d.x[:, 2].max() > rim + 0.5 * cfg.teacher.clearance_m
    # the box was moved between demonstrations, in the table plane only
    targets = np.array([d.target for d in demos])
    assert np.ptp(targets[:, :2], axis=0).max() > 0.005
    assert np.ptp(targets[:, 2]) < 1e-9


def test_the_box_check_judges_where_the_object_falls():
    scene = sc.Scene(dr.PRESETS["box"], 0)
    scene.restore()
    q_box, err = scene.ik(scene.target(), scene.home, posture=scene.home)
    assert err < 2e-3
    scene.go_to(q_box)
    assert scene.judge(False, scene.piece_position(), hold=q_box)["success"]
    scene.restore()
    scene.go_to(scene.home)
    out = scene.judge(False, scene.piece_position(), hold=scene.home)
    assert not out["object_in_box"] and not out["success"]
    scene.restore()
    scene.go_to(q_box)
    assert not scene.judge(True, scene.piece_position(), hold=q_box)["success"]  # it touched the box on the way


def test_the_grasp_check_needs_the_piece_between_thumb_and_fingers_and_standing():
    cfg = dr.PRESETS["grasp"]
    scene = sc.Scene(cfg, 0)
    scene.restore()
    q_grasp = sc.grasp_pose(scene)
    scene.fork = sc.fork_axes(scene, q_grasp)
    # Approached from above along the fork's open side: a grasp.
    scene.restore()
    piece0 = scene.piece_position()
    above = scene.target() + cfg.teacher.clearance_m * scene.fork[1]
    q_above, _ = scene.ik(above, q_grasp, posture=q_grasp)
    scene.go_to(q_above)
    path = teacher.hand_path(np.array([scene.kin.position(q_above), scene.target()]), 200)
    for q in teacher.joint_path(scene, path, q_above, q_grasp):
        scene.plant.step(q)
    for _ in range(50):
        scene.plant.step(q_grasp)
    out = scene.judge(False, piece0)
    assert out["between_thumb_and_fingers"] and out["success"], out
    # Driven straight from home in joint space: the hand sweeps through the piece.
    scene.restore()
    scene.drive_to(q_grasp, 100)
    for _ in range(50):
        scene.plant.step(q_grasp)
    assert not scene.judge(False, piece0)["success"]


def test_a_run_measures_three_controllers_and_is_deterministic(box_run):
    m = box_run["metrics"]
    for kind in ("velocity", "acceleration", "attractor"):
        assert 0.0 <= m[f"{kind}_success_rate"] <= 1.0
        assert m[f"{kind}_successes"] == round(m[f"{kind}_success_rate"] * m["starts"])
    assert m["starts"] == 2 and m["demonstrations"] == 4
    assert 1 <= m["acceleration_components"] <= 4
    traces = box_run["traces"]
    assert traces["acceleration"][0]["gamma"][0] == pytest.approx(1.0, abs=1e-3)
    assert traces["attractor"][0]["gamma"][0] == 0.0
    again = dr.run(small(dr.PRESETS["box"]), seed=3)
    assert again["metrics"] == m


def test_config_rejects_bad_values_by_key():
    with pytest.raises(ConfigError, match="task"):
        with_overrides(dr.BASE, {"task": "juggle"})
    with pytest.raises(ConfigError, match="controller.time_scale"):
        with_overrides(dr.BASE, {"controller.time_scale": 0.0})


def test_the_grasp_teacher_comes_from_the_front_only_from_far_enough_behind_the_piece():
    cfg = dr.PRESETS["grasp"]
    scene = sc.Scene(cfg, 0)
    scene.restore()
    scene.fork = sc.fork_axes(scene, sc.grasp_pose(scene))
    along, across = scene.fork
    target = scene.target()
    reach = cfg.teacher.front_reach_m
    rng = np.random.default_rng(0)
    for behind, expected in ((reach + 0.01, "front"), (reach - 0.01, "above"), (-0.05, "above")):
        start = target + np.array([-behind, -0.1, -0.01])
        via, approach = teacher.via_point(scene, start, target, rng)
        assert approach == expected, behind
        # the via point lies on the approach's axis through the fork, about clearance_m out
        direction = -along if expected == "front" else across
        offset = via - target
        assert np.linalg.norm(offset - (offset @ direction) * direction) < 1e-9
        assert abs(offset @ direction - cfg.teacher.clearance_m) < 5 * cfg.teacher.variability_m
