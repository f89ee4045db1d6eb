"""myoctl.sim through the bindings: the plants as a Python user meets them."""
import math

import numpy as np
import pytest

from myoctl import sim
from threads_util import in_threads  # noqa: E402  (tests/python is on sys.path under pytest)

MODELS = ["arm2_muscle4", "arm6_muscle12", "arm7_pam17", "pam_pair", "arm4_pam8",
          "manipulator6_markers", "arm2_markers", "arm4_reach", "arm7_torque"]


def random_command(plant, rng):
    return rng.uniform(plant.command_min, plant.command_max)


def test_all_models_are_listed():
    names = sim.models()
    assert sim.Plant.models() == names
    for m in MODELS:
        assert m in names


@pytest.mark.parametrize("name", MODELS)
def test_every_model_steps_with_documented_shapes(name):
    plant = sim.Plant(name, seed=1)
    rng = np.random.default_rng(0)
    n, nm, nj, npam = plant.n_commands, plant.n_markers, plant.n_joints, plant.n_pams
    assert plant.command_min.shape == (n,) and plant.command_max.shape == (n,)
    assert np.all(plant.command_min < plant.command_max)
    assert len(plant.command_kinds) == n and len(plant.command_names) == n
    assert plant.physics_steps_per_control * plant.physics_dt == pytest.approx(plant.control_dt)
    for _ in range(20):
        obs = plant.step(random_command(plant, rng))
    assert obs.time == pytest.approx(20 * plant.control_dt)
    assert obs.marker_positions.shape == (nm, 3)
    assert obs.marker_orientations.shape == (nm, 4)
    np.testing.assert_allclose(np.linalg.norm(obs.marker_orientations, axis=1), 1.0, atol=1e-12)
    assert obs.actuator_lengths.shape == (n,)
    assert obs.pressures.shape == (npam,)
    assert obs.joint_positions.shape == (nj,) and obs.joint_velocities.shape == (nj,)
    truth = plant.ground_truth()
    assert truth.dynamics.joint_torques.shape == (nj,)
    assert truth.pam_tensions.shape == (npam,)
    assert np.all(np.isfinite(truth.marker_positions))


def test_readings_are_python_owned_copies_with_read_only_arrays():
    plant = sim.Plant("arm2_muscle4")
    obs = plant.step(np.full(4, 0.3))
    kept = obs.marker_positions.copy()
    with pytest.raises(ValueError, match="read-only"):
        obs.marker_positions[0, 0] = 99.0
    for _ in range(10):
        plant.step(np.array([1.0, 0.0, 0.0, 0.0]))  # the plant moves on ...
    assert np.array_equal(obs.marker_positions, kept)  # ... the reading taken stays as it was
    assert not np.array_equal(plant.observe().marker_positions, kept)


def test_same_seed_same_noisy_trajectory_other_seed_other_noise():
    def run(seed):
        plant = sim.Plant("arm7_pam17", seed=seed)
        rng = np.random.default_rng(4)
        return np.array([plant.step(random_command(plant, rng)).actuator_lengths for _ in range(10)]), plant

    a, pa = run(7)
    b, _ = run(7)
    c, pc = run(8)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    assert np.array_equal(pa.ground_truth().actuator_lengths, pc.ground_truth().actuator_lengths)
    pa.reset(7)
    assert pa.observe().time == 0.0


def test_pam_force_law_from_python():
    p = sim.PamConfig()
    p.tondu_k = 1.0
    eps_max = sim.pam_max_contraction(p)
    assert eps_max == pytest.approx(1 - 1 / (math.sqrt(3) * math.cos(p.braid_angle)))
    f0 = sim.pam_static_force(p, 3.0, 0.0)
    expected = math.pi * p.radius ** 2 * 3e5 * (3 * math.cos(p.braid_angle) ** 2 - 1) / math.sin(p.braid_angle) ** 2
    assert f0 == pytest.approx(expected, rel=1e-12)
    assert sim.pam_static_force(p, 3.0, eps_max + 0.01) == 0.0


def test_pams_pull_only_and_respect_p_max():
    plant = sim.Plant("arm4_pam8")
    rng = np.random.default_rng(1)
    assert set(plant.command_kinds) == {"pam"}
    for _ in range(200):
        plant.step(rng.uniform(-1.0, 5.0, plant.n_commands))  # clamped to [0, 3] bar by this robot
        t = plant.ground_truth()
        assert np.all(t.pam_tensions >= 0.0)
        assert np.all(t.actuator_forces <= 0.0)
        assert np.all(t.pressures <= 3.0) and np.all(t.pressures >= 0.0)


def test_encoder_quantisation_of_pam_pair():
    plant = sim.Plant("pam_pair")
    step = plant.sensor_noise.joint_position_step
    assert step == pytest.approx(math.radians(0.036), rel=1e-9)
    for _ in range(50):
        q = plant.step(np.array([2.0, 0.5])).joint_positions[0]
        assert q / step == pytest.approx(round(q / step), abs=1e-9)
        assert abs(q - plant.ground_truth().joint_positions[0]) <= step / 2 + 1e-12


def test_bad_input_is_a_value_error():
    plant = sim.Plant("manipulator6_markers")
    with pytest.raises(ValueError, match="command: wrong size: expected 6, got 5"):
        plant.step(np.zeros(5))
    bad = plant.home_command.copy()
    bad[1] = 5.0
    with pytest.raises(ValueError, match=r"entry 1 \(servo2\)"):
        plant.step(bad)
    with pytest.raises(ValueError, match="known: joint1"):
        plant.block_joint("knee")
    with pytest.raises(ValueError, match="no body named 'payload'"):
        plant.set_payload(1.0)
    with pytest.raises(ValueError, match="control_dt"):
        sim.Plant("arm2_muscle4", control_dt=-0.1)
    with pytest.raises(ValueError, match="arm7_torque"):
        sim.Plant("no_such_robot")


def test_a_varying_dead_time_from_python():
    fixed = sim.Plant("arm7_pam17", dead_time=0.5)
    varying = sim.Plant("arm7_pam17", dead_time=0.5, dead_time_jitter=0.2)
    assert fixed.dead_time_jitter == 0.0 and fixed.dead_time_jitter_steps == 0
    assert varying.dead_time == pytest.approx(0.5) and varying.dead_time_jitter == pytest.approx(0.2)
    assert varying.dead_time_jitter_steps == round(0.2 / varying.physics_dt)
    with pytest.raises(ValueError, match="dead_time_jitter"):
        sim.Plant("arm2_muscle4", dead_time_jitter=-0.01)


def test_infinite_command_is_rejected_and_the_plant_goes_on():
    plant = sim.Plant("arm2_muscle4")
    plant.step(np.zeros(4))
    with pytest.raises(ValueError, match=r"entry 2 \(m_py\)"):
        plant.step(np.array([0.0, 0.0, math.inf, 0.0]))
    assert plant.step(np.zeros(4)).time == pytest.approx(2 * plant.control_dt)


def test_faults_from_python():
    plant = sim.Plant("arm2_muscle4")
    for _ in range(30):
        plant.step(np.array([0.6, 0.0, 0.0, 0.0]))
    held = plant.ground_truth().joint_positions[0]
    plant.block_joint("joint_x")
    assert plant.blocked_joints == ["joint_x"]
    for _ in range(60):
        plant.step(np.array([0.0, 1.0, 0.0, 0.0]))
    assert abs(plant.ground_truth().joint_positions[0] - held) < 0.005
    plant.clear_faults()
    assert plant.blocked_joints == []

    arm = sim.Plant("manipulator6_markers")
    before = arm.ground_truth().marker_positions[6].copy()
    arm.set_body_offset("link6", np.array([0.0, 0.0, 0.03]), np.array([1.0, 0.0, 0.0, 0.0]))
    assert np.linalg.norm(arm.ground_truth().marker_positions[6] - before) == pytest.approx(0.03, abs=1e-9)

    torque = sim.Plant("arm7_torque")
    assert torque.has_payload and torque.payload_mass == 0.0
    torque.set_payload(1.5)
    assert torque.payload_mass == 1.5


def test_tagged_markers_and_cameras_for_the_vision_core():
    arm = sim.Plant("manipulator6_markers")
    assert arm.camera_names == ["scene_camera"]
    assert [m.tag_id for m in arm.markers] == list(range(7))
    assert all(m.tag_size == 0.06 for m in arm.markers)
    assert arm.markers[0].name == "marker_base" and arm.markers[0].body == "base"
    hand = sim.Plant("arm7_pam17")
    assert hand.camera_names == ["overview", "head_camera"]  # overview: for rollout videos
    assert hand.markers[0].tag_id == 10


def test_home_and_set_joint_positions():
    plant = sim.Plant("arm4_reach")
    rng = np.random.default_rng(3)
    for _ in range(30):
        plant.step(random_command(plant, rng))
    t = plant.observe().time
    obs = plant.home()
    assert obs.time == t
    np.testing.assert_array_equal(plant.ground_truth().applied_commands, plant.home_command)
    q = np.array([0.4, 0.2, 0.1, 0.9])
    plant.set_joint_positions(q)
    np.testing.assert_array_equal(plant.ground_truth().joint_positions, q)


def test_pid_servos_hold_a_target_against_gravity():
    # arm4_reach's joints are myoctl's joint PIDs (sim/joint_pid.h), not MuJoCo position servos.
    plant = sim.Plant("arm4_reach")
    assert plant.command_kinds == ["pid"] * 4
    assert plant.n_pid_servos == 4 and list(plant.pid_commands) == [0, 1, 2, 3]
    gains = plant.pid_gains
    assert gains[0] == {"kp": 40.0, "ki": 160.0, "kd": 0.5, "torque_limit": 4.0}
    target = np.asarray(plant.home_command) + np.array([0.1, 0.0, 0.0, -0.1])
    for _ in range(300):
        plant.step(target)
    q = np.asarray(plant.ground_truth().joint_positions)
    assert np.abs(q - target).max() < 1e-4  # the integral term removes the gravity sag


def test_geom_shape_is_the_models_geometry():
    plant = sim.Plant("arm4_reach")
    wall = plant.geom_shape("box_wall_px")
    assert isinstance(wall, sim.GeomShape)
    assert (wall.type, wall.body) == ("box", "box")
    np.testing.assert_allclose(wall.size, [0.003, 0.055, 0.03])
    np.testing.assert_allclose(wall.pos, [0.053, 0.0, 0.03])
    thumb = plant.geom_shape("thumb")  # fromto 0 0.022 -0.19 .. 0 0.022 -0.245, radius 7 mm
    assert (thumb.type, thumb.body) == ("capsule", "forearm")
    np.testing.assert_allclose(thumb.size[:2], [0.007, 0.0275])
    np.testing.assert_allclose(thumb.pos, [0.0, 0.022, -0.2175])
    assert plant.geom_shape("table_top").body == "world"
    with pytest.raises(ValueError, match="no geom 'nope'.*box_floor"):
        plant.geom_shape("nope")


def test_benchmark_runs_on_its_quick_setting(tmp_path):
    import json
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[2] / "benchmarks" / "sim_bench.py"
    out = tmp_path / "sim.json"
    subprocess.run([sys.executable, str(script), "--quick", "--out", str(out)], check=True, capture_output=True)
    result = json.loads(out.read_text())
    assert set(MODELS) <= set(result["models"])
    for name, m in result["models"].items():
        assert m["realtime_factor"] > 0 and m["simulated_s"] >= 1.9, name
    assert result["target_sim2"]["model"] == "arm6_muscle12"
    assert result["machine"]["mujoco"].startswith("2.2")


@pytest.mark.parametrize("name", ["arm2_muscle4", "arm7_pam17"])
def test_description_reports_what_the_plant_reports_and_is_read_only(name):
    plant = sim.Plant(name)
    d = plant.description
    assert isinstance(d, sim.PlantDescription)
    assert d.command_names == plant.command_names and d.command_kinds == plant.command_kinds
    np.testing.assert_array_equal(d.command_min, plant.command_min)
    np.testing.assert_array_equal(d.command_max, plant.command_max)
    np.testing.assert_array_equal(d.home_command, plant.home_command)
    assert d.n_pams == plant.n_pams and d.pam_commands == plant.pam_commands
    assert d.joint_names == plant.joint_names and d.marker_names == plant.marker_names
    assert [m.tag_id for m in d.markers] == [m.tag_id for m in plant.markers]
    assert d.model_path == plant.model_path and d.physics_dt == plant.physics_dt
    assert d.default_control_dt == pytest.approx(plant.control_dt)
    assert d.home_actuator_lengths.shape == (plant.n_commands,)
    with pytest.raises(AttributeError):
        d.command_names = []
    with pytest.raises(ValueError, match="read-only"):
        d.command_min[0] = -5.0
    with pytest.raises(ValueError, match="pam index"):
        d.pam_params(d.n_pams)


def test_description_keeps_its_plant_alive_and_ignores_faults():
    import gc

    plant = sim.Plant("arm7_torque")
    d = plant.description
    nominal = d.payload_nominal_mass
    plant.set_payload(0.8)
    assert plant.payload_mass == 0.8 and d.payload_nominal_mass == nominal
    assert d.payload_radius == 0.04 and d.has_payload
    del plant
    gc.collect()
    assert d.n_commands == len(d.command_names) == 7
    assert "PlantDescription(" in repr(d)


def test_sensor_noise_can_replace_the_models():
    exact = sim.Plant("arm2_muscle4")
    assert exact.sensor_noise.exact
    noise = sim.SensorNoise(marker_position_std=0.005, length_std=0.0005)
    assert noise.marker_position_std == 0.005 and noise.joint_position_std == 0.0 and not noise.exact
    noisy = sim.Plant("arm2_muscle4", noise=noise, seed=3)
    assert noisy.sensor_noise.length_std == 0.0005
    errs = []
    for _ in range(400):
        obs = noisy.step(np.zeros(4))
        errs.append(obs.marker_positions[0] - noisy.ground_truth().marker_positions[0])
    assert np.std(errs) == pytest.approx(0.005, rel=0.1)
    with pytest.raises(ValueError, match="SensorNoise.length_std"):
        sim.SensorNoise(length_std=-1.0)
    with pytest.raises(ValueError, match="unknown field 'lenght_std'"):
        sim.SensorNoise(lenght_std=1.0)
    bad = sim.SensorNoise()
    bad.marker_position_std = float("nan")
    with pytest.raises(ValueError, match="noise.marker_position_std"):
        sim.Plant("arm2_muscle4", noise=bad)


def test_step_counts_are_range_checked_before_the_conversion():
    # 0.002 * 2**32 is 2**32 physics steps of 2 ms: it used to wrap to 1 step.
    with pytest.raises(ValueError, match=r"control_dt: .*1000000 steps.*got 8\.58993e\+06"):
        sim.Plant("arm2_muscle4", control_dt=0.002 * 2**32)
    with pytest.raises(ValueError, match="dead_time"):
        sim.Plant("arm2_muscle4", dead_time=0.002 * 2**32)
    with pytest.raises(ValueError, match="dead_time"):
        sim.Plant("arm2_muscle4", dead_time=math.nan)
    plant = sim.Plant("arm2_muscle4", control_dt=0.05, dead_time=0.01)
    assert plant.physics_steps_per_control * plant.physics_dt == pytest.approx(0.05)
    assert plant.dead_time_steps * plant.physics_dt == pytest.approx(0.01)


def wide_motor_model(tmp_path, clamp):
    path = tmp_path / f"wide_motor_{clamp}.xml"
    path.write_text(f"""<mujoco>
  <option timestep="0.002"/>
  <custom><numeric name="myoctl_clamp_commands" data="{clamp}"/></custom>
  <worldbody><body><joint name="j" type="hinge" armature="1e6"/><geom size="0.1" mass="1"/></body></worldbody>
  <actuator><motor name="tau" joint="j" ctrllimited="true" ctrlrange="-1e300 1e300"/></actuator>
</mujoco>""")
    return str(path)


def test_commands_beyond_mujocos_limit_are_rejected_or_clamped_to_what_is_applied(tmp_path):
    # MuJoCo zeroes every control beyond +-1e10 (mjMAXVAL): the plant's range
    # stops there, so applied_commands is what acts.
    plant = sim.Plant(wide_motor_model(tmp_path, 0))
    assert plant.command_max[0] == 1e10 and plant.command_min[0] == -1e10
    with pytest.raises(ValueError, match=r"command: entry 0 \(tau\).*1e\+200"):
        plant.step(np.array([1e200]))
    plant.step(np.array([1e9]))
    assert plant.ground_truth().applied_commands[0] == 1e9
    assert plant.ground_truth().actuator_forces[0] == pytest.approx(1e9)
    clamping = sim.Plant(wide_motor_model(tmp_path, 1))
    clamping.step(np.array([1e200]))
    truth = clamping.ground_truth()
    assert truth.applied_commands[0] == 1e10
    assert truth.actuator_forces[0] == pytest.approx(1e10)  # applied, not zeroed


def test_threads_stepping_one_plant_are_serialised():
    """step releases the GIL: several threads on one plant used to crash."""
    plant = sim.Plant("arm2_muscle4")
    n_threads, n_steps = 4, 100

    def work(seed):
        rng = np.random.default_rng(seed)
        for _ in range(n_steps):
            plant.step(random_command(plant, rng))
            plant.observe()
            plant.ground_truth()

    in_threads(n_threads, work)
    # Every step ran whole, one after the other.
    assert plant.observe().time == pytest.approx(n_threads * n_steps * plant.control_dt)


def test_plants_stepped_in_parallel_threads_match_serial_runs():
    commands = np.random.default_rng(3).uniform(0.0, 1.0, size=(100, 4))

    def run(plant):
        return np.array([plant.step(u).actuator_lengths for u in commands])

    serial = run(sim.Plant("arm2_muscle4", seed=1))
    plants = [sim.Plant("arm2_muscle4", seed=1) for _ in range(3)]
    for o in in_threads(len(plants), lambda i: run(plants[i])):
        assert np.array_equal(o, serial)


def test_equality_constraints_release_and_restore():
    plant = sim.Plant("arm4_reach")
    assert plant.equality_active("grasp")
    plant.set_equality_active("grasp", False)
    assert not plant.equality_active("grasp")
    plant.clear_faults()
    assert plant.equality_active("grasp")
    with pytest.raises(ValueError, match="known: grasp"):
        plant.set_equality_active("glue", True)
    with pytest.raises(ValueError, match="known: none"):
        sim.Plant("arm2_muscle4").equality_active("grasp")


def test_site_kinematics_matches_the_plant_and_finite_differences():
    plant = sim.Plant("arm4_reach")
    kin = sim.SiteKinematics(plant, "grasp_center")
    q = np.array([0.6, 0.3, -0.4, 1.1])
    x, J = kin.jacobian(q)
    assert J.shape == (3, 4)
    h = 1e-6
    fd = np.column_stack([(kin.position(q + h * e) - kin.position(q - h * e)) / (2 * h) for e in np.eye(4)])
    np.testing.assert_allclose(J, fd, atol=1e-7)
    plant.set_joint_positions(q)
    np.testing.assert_allclose(plant.site_position("grasp_center"), x, atol=1e-12)
    with pytest.raises(ValueError, match="joint_positions"):
        kin.position(np.zeros(3))
    with pytest.raises(ValueError, match="grasp_center"):
        sim.SiteKinematics(plant, "nope")


def test_plant_scene_queries_name_what_they_read():
    plant = sim.Plant("arm4_reach")
    for _ in range(5):
        plant.step(plant.home_command)
    pos, quat = plant.body_pose("chess_piece")
    np.testing.assert_allclose(pos[:2], [0.26, 0.0], atol=1e-3)
    assert quat[0] > 0.999
    assert ("table_top", "piece_foot") in plant.contact_pairs()
    with pytest.raises(ValueError, match="chess_piece"):
        plant.body_pose("nope")
