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
from threads_util import in_threads  # noqa: E402  (tests/python is on sys.path under pytest)


def tiny_config(**changes):
    cfg = with_overrides(tracking.quick(tracking.SIM1), {
        "babbling.learn_steps": 150, "babbling.warmup_steps": 20, "babbling.opt_obs": 40,
        "babbling.fit_window_steps": 5, "learner.n_units": 30,
        "evaluation.laps": 2, "evaluation.eval_laps": 1, "evaluation.video_laps": 1})
    return with_overrides(cfg, changes) if changes else cfg


def test_quick_sim1_learns_to_track_the_ellipse():
    # Stated bounds on --quick (3,000 babbling steps, about 3 s), three seeds.
    # Our protocol (the goal `delay` steps ahead, the last lap scored): median
    # < 0.15 of the semi-major axis, none worse than 0.3. The paper's (the next
    # point each step, every lap scored, so the dead time and the first lap
    # count, and the error is 3-D): median < 0.3 (measured 0.12-0.27 in 3-D,
    # 0.13-0.21 in x-y), every seed below half of a hand resting at the centre
    # (about 0.8 of the semi-major axis).
    for protocol, median, worst in (("ours", 0.15, 0.3), ("paper", 0.3, None)):
        cfg = with_overrides(tracking.quick(tracking.SIM1), {"evaluation.protocol": protocol})
        runs = [tracking.run(cfg, seed=s)["metrics"] for s in range(3)]
        rel = sorted(r["rmse_relative"] for r in runs)
        assert rel[1] < median, (protocol, rel)
        bound = worst if worst is not None else 0.5 * runs[0]["reference_still_centre_relative"]
        assert rel[-1] < bound, (protocol, rel)


def test_task_surface_fits_a_quadratic_height_and_lifts_the_plane_onto_it():
    rng = np.random.default_rng(0)
    xy = rng.uniform(-0.2, 0.2, size=(50, 2))
    z = -0.6 + 0.3 * xy[:, 0] ** 2 + 0.1 * xy[:, 0] * xy[:, 1] + 0.8 * xy[:, 1] ** 2 - 0.05 * xy[:, 1]
    surface = tracking.TaskSurface(np.column_stack([xy, z]))
    assert surface.residual_m < 1e-12
    ring = trajectories.ellipse([0.01, -0.02], 0.1, 0.06, 20)
    lifted = surface.lift(ring)
    np.testing.assert_array_equal(lifted[:, :2], ring)
    expect = -0.6 + 0.3 * ring[:, 0] ** 2 + 0.1 * ring[:, 0] * ring[:, 1] + 0.8 * ring[:, 1] ** 2 - 0.05 * ring[:, 1]
    np.testing.assert_allclose(lifted[:, 2], expect, atol=1e-12)


def test_position_is_3d_by_default_and_the_task_plane_on_request():
    xyz = tracking.run(tiny_config(), seed=1)
    xy = tracking.run(tiny_config(**{"sensing.position": "xy"}), seed=1)
    n = len(xyz["traces"]["trajectory"])
    assert xyz["traces"]["hand"].shape == (2 * n, 3) and xyz["traces"]["trajectory"].shape == (n, 3)
    assert xy["traces"]["hand"].shape == (2 * n, 2) and xy["traces"]["trajectory"].shape == (n, 2)
    assert xyz["metrics"]["position"] == "xyz" and xy["metrics"]["position"] == "xy"
    # The 3-D trajectory is the plane's, lifted: same x, y; heights the arm reaches (the hanging
    # 2-DOF arm's hand rises away from its lowest point).
    np.testing.assert_allclose(xyz["traces"]["trajectory"][:, :2], xy["traces"]["trajectory"], atol=1e-12)
    assert np.ptp(xyz["traces"]["trajectory"][:, 2]) > 1e-3
    assert 0 < xyz["metrics"]["task_surface_residual_m"] < 0.01
    assert "task_surface_residual_m" not in xy["metrics"]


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
    np.testing.assert_array_equal(a["traces"]["hand"], b["traces"]["hand"])
    assert a["metrics"]["rmse_m"] == b["metrics"]["rmse_m"]
    assert not np.array_equal(a["traces"]["hand"], c["traces"]["hand"])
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
    for key in ("mean", "p99", "p99_9", "max", "max_stage", "max_by_stage", "rebuild_wait_total_s",
                "steps_waiting_for_rebuild", "p99_9_without_rebuild_wait", "max_without_rebuild_wait"):
        assert key in timing["control_step_ms"], key
    c = timing["control_step_ms"]
    assert 0 <= c["max_without_rebuild_wait"] <= c["max"] and c["rebuild_wait_total_s"] >= 0
    # The fit ran in the background through its window, which the loop paced
    # at the control period; the fit step itself is in the step budget.
    assert timing["stage_s"]["fit"] >= 0.9 * 25 * 0.04
    assert timing["hyperparameter_fit_s"] > 0 and timing["fit_wait_s"] >= 0
    assert "fit" in timing["control_step_ms"]["max_by_stage"]
    assert saved["metrics"]["rmse_m"] == pytest.approx(doc["metrics"]["rmse_m"])
    assert saved["preset"] == "" and saved["config"]["babbling"]["learn_steps"] == 3000
    for f in ("tracking_laps.png", "tracking_xy.png", "learning_curve.png"):
        assert (tmp_path / "r" / f).stat().st_size > 1000


def test_scoring_on_a_synthetic_trace_with_a_known_error():
    traj = trajectories.ellipse((0.0, 0.0), 0.1, 0.06, 20)
    n = len(traj)
    target = traj[(np.arange(3 * n) + 1) % n]
    # Laps 1-2 off by 3 mm in x, lap 3 by 1 mm: paper scores all laps, ours the last one.
    hand = target.copy()
    hand[: 2 * n, 0] += 0.003
    hand[2 * n:, 0] += 0.001
    hand[5] = np.nan  # a missing frame is left out
    paper = tracking.score(hand, traj, "paper", eval_laps=1, normaliser_m=0.1)
    ours = tracking.score(hand, traj, "ours", eval_laps=1, normaliser_m=0.1)
    expected_all = np.sqrt((19 * 0.003 ** 2 + 20 * 0.003 ** 2 + 20 * 0.001 ** 2) / 59)
    assert paper["rmse_m"] == pytest.approx(expected_all, rel=1e-12)
    assert paper["rmse_relative"] == pytest.approx(expected_all / 0.1)
    assert ours["rmse_m"] == pytest.approx(0.001, rel=1e-12)
    assert paper["rmse_last_laps_m"] == ours["rmse_m"] and ours["rmse_all_laps_m"] == paper["rmse_m"]
    np.testing.assert_allclose(paper["lap_rmse_m"][1:], [0.003, 0.001], rtol=1e-12)
    assert paper["missing_fraction"] == pytest.approx(1 / 60)
    # The reference lines: a hand at the centre, a hand one step late.
    assert paper["reference_still_centre_m"] == pytest.approx(np.sqrt(np.mean(np.sum(traj ** 2, axis=1))))
    still = tracking.score(np.zeros_like(hand), traj, "paper", 1, 0.1)
    assert still["rmse_m"] == pytest.approx(paper["reference_still_centre_m"])
    late = tracking.score(np.tile(traj, (3, 1)), traj, "paper", 1, 0.1)
    assert late["rmse_m"] == pytest.approx(paper["reference_one_step_late_m"])
    with pytest.raises(ValueError, match="protocol"):
        tracking.score(hand, traj, "mine", 1, 0.1)
    with pytest.raises(ValueError, match="hand"):
        tracking.score(hand[:-1], traj, "paper", 1, 0.1)


def test_paper_protocol_hands_the_next_point_and_ours_the_point_delay_steps_ahead():
    # Same learning (same seed): the tracking phase differs only in the goal.
    a = tracking.run(tiny_config(**{"evaluation.protocol": "paper"}), seed=2)
    b = tracking.run(tiny_config(**{"evaluation.protocol": "ours"}), seed=2)
    assert a["metrics"]["protocol"] == "paper" and b["metrics"]["protocol"] == "ours"
    assert a["metrics"]["n_local_gps"] == b["metrics"]["n_local_gps"]
    assert not np.array_equal(a["traces"]["hand"], b["traces"]["hand"])  # delay 2: different goals
    same = tracking.run(tiny_config(**{"evaluation.protocol": "ours", "learner.delay": 1}), seed=2)
    paper1 = tracking.run(tiny_config(**{"evaluation.protocol": "paper", "learner.delay": 1}), seed=2)
    np.testing.assert_array_equal(same["traces"]["hand"], paper1["traces"]["hand"])  # delay 1: same goals


def test_learning_can_be_frozen_while_tracking():
    on = tracking.run(tiny_config(), seed=3)["metrics"]
    off = tracking.run(tiny_config(**{"evaluation.learn_while_tracking": False}), seed=3)["metrics"]
    assert off["n_learned"] < on["n_learned"]


def test_error_against_the_exact_hand_is_reported_and_differs_only_with_noise():
    clean = tracking.run(tiny_config(), seed=1)["metrics"]
    assert clean["rmse_true_m"] == clean["rmse_m"]
    noisy = tracking.run(tiny_config(**{"sensing.marker_noise_m": 0.005, "sensing.length_noise_m": 0.0005}),
                         seed=1)["metrics"]
    assert noisy["rmse_true_m"] != noisy["rmse_m"] and np.isfinite(noisy["rmse_true_m"])


def test_reservoir_correlation_finds_what_the_state_holds():
    rng = np.random.default_rng(0)
    dt, T = 0.04, 400
    t = np.arange(T) * dt
    pos = np.stack([np.sin(t), np.cos(1.3 * t)], axis=1)
    vel = np.gradient(pos, dt, axis=0)
    joints = np.stack([pos, vel], axis=1)  # (T, 2, n_joints)
    holds_position = np.hstack([pos, rng.normal(size=(T, 5))])
    rc = tracking.reservoir_correlation(holds_position, joints, dt)
    assert rc["position"] > 0.999
    unrelated = rng.normal(size=(T, 7))
    assert abs(tracking.reservoir_correlation(unrelated, joints, dt)["velocity"]) < 0.3
    assert tracking.reservoir_correlation(unrelated[:10], joints[:10], dt) == {}


def test_learner_config_nests_the_reservoir_and_local_gp_configs_with_their_defaults():
    c = control.TrackingLearnerConfig()
    assert c.esn.n_units == 100 and c.esn.spectral_radius == 0.9 and c.esn.activation == "tanh"
    assert c.gps.max_models == 50 and c.gps.model.max_points == 300 and c.gps.model.mode == "inverse"
    c.esn.n_units = 7  # a nested field is set in place
    c.gps.model.mode = "cholesky"
    assert c.esn.n_units == 7 and c.gps.model.mode == "cholesky"
    with pytest.raises(ValueError, match="mode"):
        c.gps.model.mode = "fast"
    g = control.GoalBabblingConfig()
    g.learner.esn.n_units = 0
    with pytest.raises(ValueError, match="esn.n_units"):
        control.GoalBabbling(2, 2, np.zeros(2), np.ones(2), np.zeros((1, 2)), g)


def test_pam_arm_can_sense_pressures_and_tensions_and_other_arms_refuse():
    cfg = with_overrides(tracking.quick(tracking.REAL), {
        "sensing.proprioception": "pressures_tensions", "babbling.learn_steps": 100, "babbling.warmup_steps": 20,
        "babbling.opt_obs": 40, "babbling.fit_window_steps": 5, "learner.n_units": 20, "evaluation.laps": 1,
        "evaluation.eval_laps": 1, "evaluation.video_laps": 1, "trajectory.n_points": 20})
    r = tracking.run(cfg, seed=0)
    assert np.isfinite(r["metrics"]["rmse_m"])
    with pytest.raises(ValueError, match="every command is a PAM"):
        tracking.run(tiny_config(**{"sensing.proprioception": "pressures_tensions"}), seed=0)


def test_pam17_senses_what_the_real_arm_senses_through_a_varying_dead_time():
    real = tracking.PRESETS["pam17"]
    assert real.sensing.proprioception == "pressures_tensions" and real.learner.delay == 6
    plant = tracking.load_plant(real, seed=0)
    assert plant.dead_time == pytest.approx(0.5) and plant.dead_time_jitter == pytest.approx(0.2)
    assert tracking.PRESETS["pam17_lengths"].sensing.proprioception == "lengths"
    # Muscles of the order of the paper's (up to 1.2 kN each).
    q = plant.pam_params(0)
    assert 500 < sim.pam_static_force(q, q.p_max, 0.0) < 2000


def small_babbling_config(**fields):
    g = control.GoalBabblingConfig()
    g.learner.esn.n_units = 10
    g.warmup_steps, g.opt_obs, g.fit_window_steps, g.learn_steps = 4, 5, 0, 5
    for k, v in fields.items():
        setattr(g, k, v)
    return g


def test_a_marker_never_seen_raises_after_max_unobserved_steps():
    g = small_babbling_config(max_unobserved_steps=30)
    b = control.GoalBabbling(2, 2, np.zeros(2), np.ones(2), np.zeros((1, 2)), g)
    sensors = np.full((g.learner.esn_substeps, 2), 0.5)
    unseen = np.full(2, np.nan)
    for _ in range(29):
        b.learn_step(sensors, unseen)
    b.learn_step(sensors, np.zeros(2))  # one sighting restarts the count
    for _ in range(30):
        b.learn_step(sensors, unseen)
    assert b.stage == control.BabblingStage.COLLECT  # no pair without a position: it would wait forever
    with pytest.raises(RuntimeError, match=r"not observed \(NaN\) in 31 consecutive steps.*max_unobserved_steps = 30"):
        b.learn_step(sensors, unseen)
    with pytest.raises(ValueError, match="max_unobserved_steps"):
        control.GoalBabbling(2, 2, np.zeros(2), np.ones(2), np.zeros((1, 2)),
                             small_babbling_config(max_unobserved_steps=0))
    assert control.GoalBabblingConfig().max_unobserved_steps == 1000


def test_threads_sharing_one_goal_babbling_are_serialised():
    g = small_babbling_config(learn_steps=400)
    b = control.GoalBabbling(2, 2, np.zeros(2), np.ones(2), np.zeros((1, 2)), g)
    sensors = np.full((g.learner.esn_substeps, 2), 0.5)
    rng = np.random.default_rng(0)

    def work(_):
        for _ in range(100):
            u = b.learn_step(sensors + 0.01 * rng.standard_normal(sensors.shape), rng.uniform(-1, 1, 2))
            assert np.all(np.isfinite(u))
            b.state, b.n_points, b.stage  # reads race with the other threads' steps unless locked

    in_threads(4, work)
    assert b.learning_steps_done == 400


def test_an_impossible_allocation_is_a_memory_error_with_a_message():
    # opt_obs sizes the pairs kept for the fit (opt_obs x inputs doubles).
    g = small_babbling_config(opt_obs=2**31 - 1)
    with pytest.raises(MemoryError, match="out of memory"):
        control.GoalBabbling(2, 2, np.zeros(2), np.ones(2), np.zeros((1, 2)), g)
