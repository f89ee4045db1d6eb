"""The tracking experiment: it learns (quick run, stated bound), determinism,
missing markers, the camera variant, outputs.

The paper-level numbers (relative RMSE 0.15 / 0.3 on the full presets, the
ablation p-values) are measured by `myoctl run tracking` itself and reported
in the README, not asserted here.
"""
import json

import numpy as np
import pytest

from myoctl import control, sim, trajectories
from myoctl.config import with_overrides
from myoctl.experiments import tracking


def tiny_config(**changes):
    cfg = with_overrides(tracking.quick(tracking.SIM1), {
        "babbling.learn_steps": 150, "babbling.warmup_steps": 20, "babbling.opt_obs": 40,
        "babbling.fit_window_steps": 5, "learner.n_units": 30,
        "evaluation.laps": 2, "evaluation.eval_laps": 1, "evaluation.video_laps": 1})
    return with_overrides(cfg, changes) if changes else cfg


def test_quick_sim1_learns_to_track_the_ellipse():
    # Stated bound: on --quick (3,000 babbling steps, about 2 s) the learner
    # tracks within 0.15 of the semi-major axis (median of three seeds, none
    # worse than 0.3). A hand resting at the ellipse's centre would score about
    # 0.8 (the RMS distance of the ellipse from its centre over 0.10 m).
    cfg = tracking.quick(tracking.SIM1)
    runs = [tracking.run(cfg, seed=s)["metrics"] for s in range(3)]
    rel = sorted(r["rmse_relative"] for r in runs)
    assert rel[1] < 0.15, rel
    assert rel[-1] < 0.3, rel


def test_camera_variant_sees_the_tag_every_frame_and_other_presets_refuse():
    r = tracking.run(tiny_config(**{"sensing.camera": True}), seed=0)["metrics"]
    assert r["missing_fraction"] == 0.0
    assert np.isfinite(r["rmse_m"])
    with pytest.raises(ValueError, match="names no camera that sees the hand.*presets with one: sim1"):
        tracking.run(with_overrides(tracking.quick(tracking.SIM2), {"sensing.camera": True}), seed=0)


def test_same_seed_same_run_and_another_seed_differs():
    a = tracking.run(tiny_config(), seed=4)
    b = tracking.run(tiny_config(), seed=4)
    c = tracking.run(tiny_config(), seed=5)
    np.testing.assert_array_equal(a["traces"]["hand_xy"], b["traces"]["hand_xy"])
    assert a["metrics"]["rmse_m"] == b["metrics"]["rmse_m"]
    assert not np.array_equal(a["traces"]["hand_xy"], c["traces"]["hand_xy"])
    assert np.isfinite(a["metrics"]["rmse_m"]) and a["metrics"]["n_local_gps"] >= 1


@pytest.mark.parametrize("variant", tracking.VARIANTS)
def test_every_ablation_variant_runs(variant):
    r = tracking.run(tiny_config(variant=variant), seed=1)["metrics"]
    assert np.isfinite(r["rmse_relative"])


def test_missing_marker_is_skipped_and_nan_sensors_are_rejected():
    cfg = tiny_config()
    plant = sim.Plant(cfg.plant.model, control_dt=cfg.plant.control_dt / 2)
    traj = trajectories.ellipse((0, 0), 0.1, 0.06, 50)
    goals = trajectories.goal_set(traj, 1.4, 50, 0)
    g = control.GoalBabbling(plant.n_commands, 2, plant.command_min, plant.command_max, goals,
                             tracking.babbling_config(cfg, 0))
    sensors = np.tile(plant.observe().actuator_lengths, (2, 1))
    pos = np.zeros(2)
    for t in range(cfg.babbling.warmup_steps + cfg.babbling.opt_obs + cfg.babbling.fit_window_steps + 30):
        seen = pos if t % 3 else np.full(2, np.nan)  # every third frame the marker is not seen
        u = g.learn_step(sensors, seen)
        assert np.all(np.isfinite(u))
    learned = g.n_learned
    bad = sensors.copy()
    bad[0, 1] = np.nan
    with pytest.raises(ValueError, match="sensors"):
        g.learn_step(bad, pos)
    assert g.n_learned == learned


def test_run_writes_result_and_figures(tmp_path):
    from myoctl import runner

    doc = runner.run_to_folder(tracking.EXPERIMENT, tracking.quick(tracking.SIM1), 0, str(tmp_path / "r"),
                               progress=False)
    saved = json.loads((tmp_path / "r" / "result.json").read_text())
    for key in ("rmse_m", "rmse_relative", "n_local_gps", "lap_rmse_m"):
        assert key in saved["metrics"], key
    timing = saved["timing_s"]
    for key in ("stage_s", "control_step_ms", "hyperparameter_fit_s", "fit_wait_s"):
        assert key in timing, key
    for key in ("mean", "p99", "p99_9", "max", "max_stage", "max_by_stage"):
        assert key in timing["control_step_ms"], key
    # The fit ran in the background through its window, which the loop paced
    # at the control period; the fit step itself is in the step budget.
    assert timing["stage_s"]["fit"] >= 0.9 * 25 * 0.04
    assert timing["hyperparameter_fit_s"] > 0 and timing["fit_wait_s"] >= 0
    assert "fit" in timing["control_step_ms"]["max_by_stage"]
    assert saved["metrics"]["rmse_m"] == pytest.approx(doc["metrics"]["rmse_m"])
    assert saved["preset"] == "" and saved["config"]["babbling"]["learn_steps"] == 3000
    for f in ("tracking_laps.png", "tracking_xy.png", "learning_curve.png"):
        assert (tmp_path / "r" / f).stat().st_size > 1000
