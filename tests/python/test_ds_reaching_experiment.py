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
    out = scene.judge((False, False), scene.piece_position(), hold=q_box)
    assert out["success"] and out["success_object"]
    scene.restore()
    scene.go_to(scene.home)
    out = scene.judge((False, False), scene.piece_position(), hold=scene.home)
    assert not out["object_in_box"] and not out["success"] and not out["success_object"]
    scene.restore()
    scene.go_to(q_box)
    out = scene.judge((True, False), scene.piece_position(), hold=q_box)  # the object touched the box on the way
    assert not out["success"] and not out["success_object"]
    scene.restore()
    scene.go_to(q_box)
    out = scene.judge((False, True), scene.piece_position(), hold=q_box)  # the palm brushed a wall, the object not
    assert not out["success"] and out["success_object"], out


def test_box_contacts_are_told_apart_object_from_arm():
    scene = sc.Scene(dr.PRESETS["box"], 0)
    scene.restore()
    assert scene.task_contact() == (False, False)  # the object held in the hand at home, clear of the box

    class Contacts:  # the plant's contact list, as given
        def __init__(self, pairs):
            self.pairs = pairs

        def contact_pairs(self):
            return self.pairs

    plant = scene.plant
    cases = {(("box_wall_nx", "hand_geom"),): (False, True), (("object_geom", "box_floor"),): (True, False),
             (("thumb", "box_wall_py"), ("box_floor", "object_geom")): (True, True),
             (("table_top", "object_geom"), ("table_top", "hand_geom")): (False, False)}
    for pairs, expected in cases.items():
        scene.plant = Contacts(list(pairs))
        assert scene.task_contact() == expected, pairs
    scene.plant = plant
    grasp = sc.Scene(dr.PRESETS["grasp"], 0)
    grasp.plant = Contacts([("box_wall_nx", "hand_geom")])
    assert grasp.task_contact() == (False, False)  # the grasp task is judged at its end only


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
    out = scene.judge((False, False), piece0)
    assert out["between_thumb_and_fingers"] and out["success"] and out["success_object"], out
    # Driven straight from home in joint space: the hand sweeps through the piece.
    scene.restore()
    scene.drive_to(q_grasp, 100)
    for _ in range(50):
        scene.plant.step(q_grasp)
    assert not scene.judge((False, False), piece0)["success"]


def test_a_run_measures_three_controllers_and_is_deterministic(box_run):
    m = box_run["metrics"]
    for kind in ("velocity", "acceleration", "attractor"):
        assert 0.0 <= m[f"{kind}_success_rate"] <= 1.0
        assert m[f"{kind}_successes"] == round(m[f"{kind}_success_rate"] * m["starts"])
        # The literal reading (only the object must not touch the box) accepts every strict success.
        assert m[f"{kind}_object_success_rate"] >= m[f"{kind}_success_rate"]
    assert m["starts"] == 2 and m["demonstrations"] == 4
    assert 1 <= m["acceleration_components"] <= 4
    traces = box_run["traces"]
    assert traces["acceleration"][0]["gamma"][0] == pytest.approx(1.0, abs=1e-3)
    assert traces["attractor"][0]["gamma"][0] == 0.0
    again = dr.run(small(dr.PRESETS["box"]), seed=3)
    assert again["metrics"] == m


def test_the_task_models_em_starts_from_the_configured_initialisation():
    from myoctl import ds
    from myoctl.experiments.ds_reaching.model import fit, rows
    from myoctl.experiments.ds_reaching.run import demonstrations

    cfg = small(dr.PRESETS["box"])
    scene = sc.Scene(cfg, 3)
    scene.restore()
    demos = demonstrations(scene, np.random.default_rng(3))
    X, progress = rows(demos, "acceleration", cfg.model.row_stride)
    assert progress[0] == 0.0 and 0.98 < progress.max() <= 1.0 and len(progress) == len(X)
    gmm_cfg = ds.GaussianMixtureConfig(covariance_floor=cfg.model.covariance_floor, seed=3)
    for init, expected in (("time", ds.fit_gaussian_mixture_bic(X, cfg.model.max_components, gmm_cfg,
                                                                 progress=progress)),
                           ("kmeans++", ds.fit_gaussian_mixture_bic(X, cfg.model.max_components, gmm_cfg))):
        got = fit(with_overrides(cfg, {"model.initialisation": init}), demos, 3).mixtures["acceleration"]
        np.testing.assert_array_equal(got.means, expected.model.means, err_msg=init)
    assert dr.PRESETS["grasp"].model.initialisation == "time" and dr.PRESETS["box"].model.initialisation == "time"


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
