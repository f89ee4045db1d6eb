"""One run into one folder: the CLI, exact reruns from config.toml, early
argument errors, atomic folders, --video, and a user's own MJCF model."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from myoctl import experiments, runner
from myoctl.experiments import tracking

# A run of about a second: small enough for many tests, big enough to learn something.
TINY = ["babbling.learn_steps=150", "babbling.warmup_steps=20", "babbling.opt_obs=40", "babbling.fit_window_steps=5",
        "learner.n_units=30", "evaluation.laps=2", "evaluation.eval_laps=1", "evaluation.video_laps=1"]


def myoctl(*args, check=True, **kw):
    out = subprocess.run([sys.executable, "-m", "myoctl", *args], capture_output=True, text=True, **kw)
    if check and out.returncode != 0:
        raise AssertionError(f"myoctl {' '.join(args)} failed ({out.returncode}):\n{out.stdout}\n{out.stderr}")
    return out


def tiny_args():
    return [a for s in TINY for a in ("--set", s)]


def test_rerun_from_config_toml_is_bit_for_bit(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    myoctl("run", "tracking", "--quick", *tiny_args(), "--set", "trajectory.kind=circle", "--seed", "3",
           "--out", str(a), "--no-progress")
    assert (a / "config.toml").read_text().count("seed = 3") == 1
    myoctl("run", "tracking", "--config", str(a / "config.toml"), "--out", str(b), "--no-progress")
    ra, rb = (json.loads((d / "result.json").read_text()) for d in (a, b))
    assert ra["seed"] == rb["seed"] == 3
    assert ra["config"] == rb["config"] and ra["config"]["trajectory"]["kind"] == "circle"
    assert ra["metrics"] == rb["metrics"]  # every learned number, exactly
    assert ra["config"]["babbling"]["learn_steps"] == 150
    for key in ("experiment", "preset", "versions", "machine", "timing_s", "figures"):
        assert key in ra


def test_config_prints_resolved_toml_and_unknown_keys_name_the_closest():
    out = myoctl("config", "tracking", "--preset", "sim2", "--set", "learner.delay=4")
    assert 'model = "arm6_muscle12"' in out.stdout and "delay = 4" in out.stdout
    bad = myoctl("run", "tracking", "--set", "learner.dealy=2", check=False)
    assert bad.returncode == 2 and "did you mean 'learner.delay'" in bad.stderr
    bad = myoctl("run", "tracking", "--preset", "sim9", check=False)
    assert bad.returncode == 2 and "sim1, sim1_noisy, sim2, pam17, paper_sim1" in bad.stderr


def test_help_lists_the_experiments_own_settings_with_units():
    out = myoctl("run", "tracking", "--help")
    assert "learner.delay = 2 [control steps; in [1, 100]]" in out.stdout
    assert "--camera" in out.stdout and "presets: sim1, sim1_noisy, sim2, pam17, paper_sim1, paper_sim2, paper_pam17" in out.stdout
    out = myoctl("run", "muscle_sweep", "--help")
    assert "hold_s = 1.5 [s;" in out.stdout and "learner.delay" not in out.stdout


@pytest.mark.parametrize("args, message", [
    (["--out", ""], "--out: empty path"),
    (["--out", "/proc/version/sub"], "is a file"),
    (["--seeds", "0"], "expected an integer >= 1"),
    (["--workers", "0"], "expected an integer >= 1"),
    (["--set", "learner.delay=0"], r"learner.delay: must be in [1, 100]"),
])
def test_argument_errors_come_before_any_work(tmp_path, args, message):
    out = myoctl("run", "tracking", *args, check=False, cwd=tmp_path)
    assert out.returncode == 2
    assert message in out.stderr
    assert not (tmp_path / "results").exists()  # nothing was run, nothing written


def test_out_refuses_a_folder_that_is_not_a_result(tmp_path):
    (tmp_path / "precious.txt").write_text("keep me")
    with pytest.raises(ValueError, match="not a myoctl result"):
        runner.check_out_dir(str(tmp_path))
    assert (tmp_path / "precious.txt").exists()


def test_interrupted_run_keeps_the_previous_result_and_leaves_no_partial_files(tmp_path):
    out = tmp_path / "res"
    myoctl("run", "tracking", "--quick", *tiny_args(), "--out", str(out), "--no-progress")
    before = (out / "result.json").read_text()
    names = sorted(os.listdir(out))
    # A full sim1 run takes seconds: interrupt it while it learns.
    # SIGINT as a terminal delivers it: a job started in the background (a CI runner's) inherits it ignored.
    p = subprocess.Popen([sys.executable, "-m", "myoctl", "run", "tracking", "--out", str(out), "--no-progress"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(2.5)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert (out / "result.json").read_text() == before
    assert sorted(os.listdir(out)) == names
    assert [n for n in os.listdir(tmp_path) if n != "res"] == []  # its temporary folder is gone too


def test_video_writes_an_mp4_and_a_gif(tmp_path):
    cfg, _ = runner.resolve(tracking.EXPERIMENT, "sim1", None, TINY + ["evaluation.video_width=160",
                                                                        "evaluation.video_height=120"], True)
    doc = runner.run_to_folder(tracking.EXPERIMENT, cfg, 0, str(tmp_path / "v"), video=True, figures=False,
                               progress=False)
    assert doc["videos"] == ["tracking.mp4", "tracking.gif"]
    mp4 = (tmp_path / "v" / "tracking.mp4").read_bytes()
    assert mp4[4:8] == b"ftyp" and len(mp4) > 1000
    assert (tmp_path / "v" / "tracking.gif").read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=nb_read_frames,width,height", "-of", "json", str(tmp_path / "v" / "tracking.mp4")],
                           capture_output=True, text=True, check=True)
    stream = json.loads(probe.stdout)["streams"][0]
    assert (stream["width"], stream["height"]) == (160, 120)
    assert int(stream["nb_read_frames"]) == cfg.trajectory.n_points * cfg.evaluation.video_laps


def test_video_is_refused_by_an_experiment_without_a_plant_to_film(tmp_path):
    spec = experiments.get("muscle_sweep")
    cfg, _ = runner.resolve(spec, None, None, [], True)
    with pytest.raises(ValueError, match="--video is not available"):
        runner.run_to_folder(spec, cfg, 0, str(tmp_path / "m"), video=True)


# A user's own arm: two hinge joints in the horizontal plane, two position
# servos (commands = joint angles), a hand marker. Only what docs/user_models.md asks.
USER_MODEL = """
<mujoco model="my_arm">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 0"/>
  <worldbody>
    <camera name="overview" pos="0 -1.2 1.2" xyaxes="1 0 0 0 0.707 0.707"/>
    <body name="l1" pos="0 0 0.5">
      <joint name="j1" type="hinge" axis="0 0 1" range="-1 1" damping="0.5"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="0.5"/>
      <body name="l2" pos="0.3 0 0">
        <joint name="j2" type="hinge" axis="0 0 1" range="0 2" damping="0.5"/>
        <geom type="capsule" fromto="0 0 0 0.25 0 0" size="0.02" mass="0.3"/>
        <site name="{site}" pos="0.25 0 0" size="0.01"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position joint="j1" kp="8" ctrlrange="-1 1"/>
    <position joint="j2" kp="8" ctrlrange="0 2"/>
  </actuator>
</mujoco>
"""


def test_tracking_runs_on_a_user_model(tmp_path):
    model = tmp_path / "my_arm.xml"
    model.write_text(USER_MODEL.format(site="marker_hand"))
    out = tmp_path / "out"
    myoctl("run", "tracking", "--quick", *tiny_args(), "--set", f"plant.model={model}",
           "--set", "trajectory.origin=workspace", "--set", "trajectory.kind=circle",
           "--set", "trajectory.semi_major=0.05", "--set", "babbling.noise_stddev=0.1",
           "--out", str(out), "--no-progress")
    doc = json.loads((out / "result.json").read_text())
    assert doc["config"]["plant"]["model"] == str(model)
    assert doc["metrics"]["rmse_m"] is not None and doc["metrics"]["rmse_m"] < 1.0


def test_a_user_model_that_breaks_a_convention_is_told_which(tmp_path):
    no_marker = tmp_path / "no_marker.xml"
    no_marker.write_text(USER_MODEL.format(site="tip"))
    cfg, _ = runner.resolve(tracking.EXPERIMENT, "sim1", None, TINY + [f"plant.model={no_marker}"], True)
    with pytest.raises(ValueError, match="no marker site 'marker_hand'.*name starts with 'marker'"):
        tracking.run(cfg, 0)
    good = tmp_path / "good.xml"
    good.write_text(USER_MODEL.format(site="marker_hand"))
    cfg, _ = runner.resolve(tracking.EXPERIMENT, "sim1", None, TINY + [f"plant.model={good}", "sensing.camera=true"],
                            True)
    with pytest.raises(ValueError, match="carries no AprilTag"):
        tracking.run(cfg, 0)
    missing = tmp_path / "nope.xml"
    cfg, _ = runner.resolve(tracking.EXPERIMENT, "sim1", None, [f"plant.model={missing}"], True)
    with pytest.raises(ValueError, match="plant.model: cannot load"):
        tracking.run(cfg, 0)
    broken = tmp_path / "broken.xml"
    broken.write_text("<mujoco><worldbody><body></mujoco>")
    cfg, _ = runner.resolve(tracking.EXPERIMENT, "sim1", None, [f"plant.model={broken}"], True)
    with pytest.raises(ValueError, match="plant.model: cannot load"):
        tracking.run(cfg, 0)
