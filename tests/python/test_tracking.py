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
from myoctl.experiments import tracking


def tiny_config():
    cfg = tracking.preset_config("sim1", quick=True)
    cfg.update(learn_steps=150, warmup_steps=20, opt_obs=40, n_units=30, laps=2, eval_laps=1)
    return cfg


def test_quick_sim1_learns_to_track_the_ellipse():
    # Stated bound: on --quick (3,000 babbling steps, about 2 s) the learner
    # tracks within 0.15 of the semi-major axis (median of three seeds, none
    # worse than 0.3). A hand resting at the ellipse's centre would score about
    # 0.8 (the RMS distance of the ellipse from its centre over 0.10 m).
    cfg = tracking.preset_config("sim1", quick=True)
    runs = [tracking.run_once(cfg, "full", seed=s) for s in range(3)]
    rel = sorted(r["rmse_relative"] for r in runs)
    assert rel[1] < 0.15, rel
    assert rel[-1] < 0.3, rel


def test_camera_variant_sees_the_tag_every_frame_and_other_presets_refuse():
    cfg = tiny_config()
    r = tracking.run_once(cfg, "full", seed=0, camera=True)
    assert r["missing_fraction"] == 0.0
    assert np.isfinite(r["rmse_m"])
    with pytest.raises(ValueError, match="no camera view"):
        tracking.run_once(tracking.preset_config("sim2", quick=True), "full", seed=0, camera=True)


def test_same_seed_same_run_and_another_seed_differs():
    a = tracking.run_once(tiny_config(), "full", seed=4)
    b = tracking.run_once(tiny_config(), "full", seed=4)
    c = tracking.run_once(tiny_config(), "full", seed=5)
    np.testing.assert_array_equal(a["traces"]["hand_xy"], b["traces"]["hand_xy"])
    assert a["rmse_m"] == b["rmse_m"]
    assert not np.array_equal(a["traces"]["hand_xy"], c["traces"]["hand_xy"])
    assert np.isfinite(a["rmse_m"]) and a["n_local_gps"] >= 1


@pytest.mark.parametrize("variant", tracking.VARIANTS)
def test_every_ablation_variant_runs(variant):
    r = tracking.run_once(tiny_config(), variant, seed=1)
    assert np.isfinite(r["rmse_relative"])


def test_missing_marker_is_skipped_and_nan_sensors_are_rejected():
    cfg = tiny_config()
    plant = sim.Plant(cfg["model"], control_dt=cfg["control_dt"] / 2)
    traj = trajectories.ellipse((0, 0), 0.1, 0.06, 50)
    goals = trajectories.goal_set(traj, 1.4, 50, 0)
    g = control.GoalBabbling(plant.n_commands, 2, plant.command_min, plant.command_max, goals,
                             tracking.babbling_config(cfg, "full", 0))
    sensors = np.tile(plant.observe().actuator_lengths, (2, 1))
    pos = np.zeros(2)
    for t in range(cfg["warmup_steps"] + cfg["opt_obs"] + 30):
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
    from myoctl import experiments

    out = experiments.run("tracking", out_dir=str(tmp_path), seed=0, quick=True, progress=False)
    doc = json.loads((tmp_path / "result.json").read_text())
    for key in ("rmse_m", "rmse_relative", "n_local_gps", "stage_time_s", "control_step_ms"):
        assert key in doc["metrics"], key
    assert doc["metrics"]["rmse_m"] == pytest.approx(out["metrics"]["rmse_m"])
    for f in ("tracking_laps.png", "tracking_xy.png", "learning_curve.png"):
        assert (tmp_path / f).stat().st_size > 1000
    with pytest.raises(ValueError, match="does not take --camera-typo"):
        experiments.run("tracking", out_dir=str(tmp_path), camera_typo=True)
