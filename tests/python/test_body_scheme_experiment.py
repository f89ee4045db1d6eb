"""The body_scheme experiment on quick settings: Fig. 7 on arm2_markers learns
(the error falls, the scheme learnt from scratch finds the true chain), is
deterministic per seed, and a blocked joint on manipulator6_markers is
detected within a few samples and repaired by new local models."""
from __future__ import annotations

import importlib

import numpy as np
import pytest

from myoctl.config import ConfigError, with_overrides
from myoctl.experiments import body_scheme as bs


def small(cfg, **over):
    return with_overrides(bs.quick(cfg), {"robot.image_width": 640, "robot.image_height": 480, **over})


@pytest.fixture(scope="module")
def fig7():
    return bs.run(small(bs.FIG7), seed=0)


def test_fig7_error_falls_and_the_scratch_structure_is_the_chain(fig7):
    m = fig7["metrics"]
    prediction = m["prediction_error_m"]
    assert len(prediction) == 8
    assert np.mean(prediction[-3:]) < 0.5 * np.mean(prediction[:2])
    assert m["perception_noise_m"] > 0
    assert m["scratch_structure_correct"] == 1
    assert 0 < m["scratch_samples_to_structure"] <= 30
    assert m["visibility"] > 0.9  # arm2's tags face the camera; the babbling checks visibility


def test_fig7_error_falls_without_drop_contradicted():
    # The fixture's run has learner.drop_contradicted on (the default), where a young model drops no sample
    # before its window holds test_window samples (with fewer, at this resolution's 7 mm noise, the first
    # link's model took samples at the range's ends for contradicted and its error rose from 44 to 210 mm);
    # its ablation learns too.
    prediction = bs.run(small(bs.FIG7, **{"learner.drop_contradicted": False}), seed=0)["metrics"]["prediction_error_m"]
    assert np.mean(prediction[-3:]) < 0.5 * np.mean(prediction[:2])


def test_fig7_is_deterministic_per_seed(fig7):
    again = bs.run(small(bs.FIG7), seed=0)
    assert again["metrics"] == fig7["metrics"]
    other = bs.run(small(bs.FIG7), seed=1)
    assert other["metrics"]["prediction_error_m"] != fig7["metrics"]["prediction_error_m"]


def test_a_blocked_joint_is_detected_and_repaired():
    cfg = small(bs.PRESETS["blocked_joint"], **{"scenario.samples": 90, "scenario.event_times": (40, 90, 90)})
    r = bs.run(cfg, seed=2)
    tr = r["traces"]
    valid = tr["valid"]
    assert all(valid[30:40]), "the engineered structure holds before the fault"
    detected = next(t for t in range(40, 90) if not valid[t])
    # change_samples (3) in a row beyond the thresholds, counted in samples where the end-effector tag was
    # seen (the blocked roll joint turns it away from the camera), one more for a sample near the stuck angle.
    seen = sum(not np.isnan(e) for e in tr["error_m"][40:detected])
    assert seen <= 4, (detected, seen)
    assert sum(tr["sampled"][40:]) > 0  # new local models were sampled for the changed link
    m = r["metrics"]
    # Scenario 1's timeline: the first sample that sampled a model, then a new model in the structure (the
    # last link's model in use is no longer the engineered one), before the recovery's end.
    first_sampled = next(t for t in range(40, 90) if tr["sampled"][t] > 0)
    assert m["new_model_sampled_after_failure"] == first_sampled - 40
    assert detected - 40 < m["new_model_sampled_after_failure"] <= m["new_model_in_use_after_failure"] < 90 - 40
    engineered = tr["last_link"][39][0]
    assert tr["last_link"][40 + m["new_model_in_use_after_failure"]][0] != engineered
    assert r["metrics"]["recovery_after_failure"] < 90 - 40  # recovered inside the interval (not censored)
    assert r["timing"]["update_ms"]["p99"] > 0


def test_config_rejects_bad_values_by_key():
    with pytest.raises(ConfigError, match="scenario.fault"):
        with_overrides(bs.BASE, {"scenario.fault": "melted"})
    with pytest.raises(ConfigError, match="robot.babble_range"):
        with_overrides(bs.BASE, {"robot.babble_range": 0})


def test_the_learner_settings_reach_the_local_models():
    run = importlib.import_module("myoctl.experiments.body_scheme.run")
    noise = {"sigma_translation_m": 0.002, "sigma_rotation_rad": 0.01}
    for flag in (False, True):
        cfg = with_overrides(bs.BASE, {"learner.drop_contradicted": flag, "learner.learn_beyond_thresholds": flag})
        local = run.scheme_config(cfg, 7, 6, noise, start_empty=True).local
        assert local.drop_contradicted is flag
        assert local.learn_beyond_thresholds is flag
        assert local.threshold_translation == pytest.approx(0.006)


def test_fig7_predicts_nothing_before_every_link_has_a_sample():
    # The 6-DOF arm's tags are hidden in some postures: with the end marker unseen in the first sample, the last
    # link's model has no sample there, and the first prediction and control errors are missing (it raised).
    run_module = importlib.import_module("myoctl.experiments.body_scheme.run")
    cfg = small(bs.PRESETS["fig7_arm6"], **{"scenario.samples": 3, "scenario.scratch_samples": 0})
    robot = bs.Robot(cfg, seed=0)
    robot.move(robot.home)
    noise = bs.calibrate(robot, cfg.vision.calibration_samples)
    sample, calls = robot.sample, []

    def end_marker_unseen_first(*args, **kwargs):
        q, observed, truth = sample(*args, **kwargs)
        calls.append(1)
        if len(calls) == 1:
            observed = list(observed[:-1]) + [None]
        return q, observed, truth

    robot.sample = end_marker_unseen_first
    m = run_module.run_fig7(cfg, robot, noise)["metrics"]
    assert np.isnan(m["prediction_error_m"][0]) and np.isnan(m["control_error_m"][0])
    assert np.all(np.isfinite(m["prediction_error_m"][1:])) and np.isfinite(m["final_control_error_m"])


def test_the_six_dof_arm_learns_its_chain_from_scratch():
    """manipulator6_markers, nothing wrong: from the pool of every marker pair at complexity <= 1
    (147 local models) the structure found is the true kinematic chain."""
    cfg = small(bs.PRESETS["blocked_joint"])
    robot = bs.Robot(cfg, seed=3)
    robot.move(robot.home)
    noise = bs.calibrate(robot, 10)
    from myoctl import bodyscheme

    scheme = bodyscheme.BodyScheme(bs.scheme_config(cfg, 7, 6, noise, start_empty=False))
    assert scheme.n_models == 147
    found = None
    for t in range(150):
        q, observed, _ = robot.sample()
        scheme.observe(q, observed)
        if scheme.structure_valid and bs.structure_of(scheme) == bs.true_chain(6):
            found = t + 1
            break
    assert found is not None, bs.structure_of(scheme) if scheme.has_structure else "no structure"


class _Arm:
    """What _apply_event needs of the experiment's Robot: the plant and a move that lets the servos settle."""

    def __init__(self):
        from myoctl import sim
        self.plant = sim.Plant("manipulator6_markers", seed=0)

    def move(self, q):
        for _ in range(300):
            self.plant.step(q)


@pytest.mark.parametrize("refault", ["same", "where_it_is"])
def test_the_same_failure_again_blocks_the_joint_at_the_first_blocks_angle(refault):
    # The package's `run` is the function; the module is imported by name.
    run_module = importlib.import_module("myoctl.experiments.body_scheme.run")
    cfg = with_overrides(bs.PRESETS["blocked_joint"], {"scenario.refault": refault})
    arm = _Arm()
    j = list(arm.plant.joint_names).index(cfg.scenario.fault_joint)
    angle = lambda: float(arm.plant.ground_truth().joint_positions[j])  # noqa: E731
    q = np.zeros(arm.plant.n_joints)
    q[j] = 0.6
    arm.move(q)
    blocked_at = {}
    run_module._apply_event(arm, cfg, 0, blocked_at)  # the fault
    first = angle()
    assert blocked_at["angle"] == pytest.approx(first)
    run_module._apply_event(arm, cfg, 1, blocked_at)  # the repair
    q[j] = -0.6
    arm.move(q)
    assert abs(angle() - first) > 1.0
    run_module._apply_event(arm, cfg, 2, blocked_at)  # the fault again
    q[j] = 0.0
    arm.move(q)  # commanded elsewhere: the joint stays where it was blocked
    if refault == "same":
        assert angle() == pytest.approx(first, abs=0.01)
    else:
        assert angle() == pytest.approx(-0.6, abs=0.05)


def test_a_remembered_structure_recalled_within_the_failing_sample_counts_as_noticed():
    # With the joint blocked again at the first block's angle, the structure that explained the first
    # failure is recalled as the structure in use turns invalid: the scheme may never be without a valid
    # structure, yet it noticed the failure (the structure changed) and recovered.
    cfg = small(bs.PRESETS["blocked_joint"], **{"scenario.samples": 150, "scenario.event_times": (40, 80, 120)})
    r = bs.run(cfg, seed=2)
    m = r["metrics"]
    assert m["failures_noticed"] == 2
    assert m["detected_after_failure_again"] >= 0
    assert m["recovery_after_failure_again"] < 150 - 120
