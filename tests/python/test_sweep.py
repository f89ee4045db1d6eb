"""Sweeps: grid x seeds in hashed run folders, resume, failures recorded,
Ctrl-C safe, the same numbers on the process pool and on Ray, Welch's tests."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from myoctl import config as C
from myoctl import sweep
from myoctl.experiments import tracking

from test_runner import TINY

SPEC = tracking.EXPERIMENT


def tiny_cfg(*extra):
    return C.with_overrides(tracking.quick(tracking.SIM1), C.parse_assignments(tracking.TrackingConfig, TINY + list(extra)))


GRID = [("variant", ["full", "no_esn"]), ("learner.delay", [1, 2])]


def per_run_metrics(out):
    rows = json.loads((out / "summary.json").read_text())["rows"]
    return {r["run"]: {k: v for k, v in r.items() if not k.startswith("timing.")} for r in rows}


def test_grid_parsing_and_cells():
    grid = sweep.parse_grid(tracking.TrackingConfig, ["learner.delay=1,2,3", "variant=full,no_gp"])
    assert grid == [("learner.delay", [1, 2, 3]), ("variant", ["full", "no_gp"])]
    assert len(sweep.cells(grid)) == 6 and sweep.cells([]) == [{}]
    with pytest.raises(ValueError, match="did you mean 'learner.delay'"):
        sweep.parse_grid(tracking.TrackingConfig, ["learner.dela=1,2"])
    with pytest.raises(ValueError, match="variant: must be one of"):
        sweep.run_sweep(SPEC, tiny_cfg(), [("variant", ["full", "bogus"])], [0], "/tmp/never-made")


def test_runs_are_hashed_resumed_and_summarised(tmp_path):
    out = tmp_path / "sw"
    res = sweep.run_sweep(SPEC, tiny_cfg(), GRID, [0, 1], str(out), workers=2, reference={"variant": "full"},
                          progress=False)
    assert (res.finished, res.skipped, res.failed) == (8, 0, [])
    runs = json.loads((out / "sweep.json").read_text())["runs"]
    assert len({r["hash"] for r in runs}) == 8
    for r in runs:
        doc = json.loads((out / "runs" / r["hash"] / "result.json").read_text())
        assert doc["seed"] == r["seed"] and doc["config"]["variant"] == r["cell"]["variant"]
        assert sweep.run_hash("tracking", doc["config"], doc["seed"]) == r["hash"]
    header = (out / "summary.csv").read_text().splitlines()[0].split(",")
    for col in ("variant", "learner.delay", "seed", "rmse_m", "rmse_relative", "n_local_gps",
                "timing.control_step_ms.mean"):
        assert col in header, col
    comps = res.summary["comparisons"]
    assert {(c["cell"]["variant"], c["cell"]["learner.delay"]) for c in comps} == {("no_esn", 1), ("no_esn", 2)}
    assert all(c["reference"]["variant"] == "full" and 0 <= c["welch_p"] <= 1 for c in comps)
    assert (out / "sweep.png").stat().st_size > 5000
    # Same sweep again: nothing reruns, the numbers are the same.
    again = sweep.run_sweep(SPEC, tiny_cfg(), GRID, [0, 1], str(out), workers=2, reference={"variant": "full"},
                            progress=False)
    assert (again.finished, again.skipped) == (0, 8)
    # One more seed: only the new runs run.
    more = sweep.run_sweep(SPEC, tiny_cfg(), GRID, [0, 1, 2], str(out), workers=2, progress=False)
    assert (more.finished, more.skipped) == (4, 8)


def test_welch_matches_scipy_and_the_comparison_pairs_the_right_cells():
    from scipy import stats

    a, b = [1.0, 1.2, 0.9, 1.1], [2.0, 2.5, 1.9]
    t, p = sweep.welch(a, b)
    ref = stats.ttest_ind(a, b, equal_var=False)
    assert t == pytest.approx(ref.statistic) and p == pytest.approx(ref.pvalue)
    rows = [{"variant": v, "d": d, "m": x} for v, d, xs in
            [("full", 1, a), ("no", 1, b), ("full", 2, b), ("no", 2, a)] for x in xs]
    comps = sweep.compare(rows, ["variant", "d"], {"variant": "full"}, "m")
    by_d = {c["cell"]["d"]: c for c in comps}
    assert by_d[1]["mean"] == pytest.approx(np.mean(b)) and by_d[1]["reference_mean"] == pytest.approx(np.mean(a))
    assert by_d[2]["mean"] == pytest.approx(np.mean(a)) and by_d[2]["reference_mean"] == pytest.approx(np.mean(b))


def test_a_failing_run_is_recorded_and_does_not_stop_the_others(tmp_path):
    # A model file that does not exist fails in the worker, at run time.
    out = tmp_path / "sw"
    res = sweep.run_sweep(SPEC, tiny_cfg(), [("plant.model", ["arm2_muscle4", str(tmp_path / "missing.xml")])],
                          [0], str(out), workers=2, progress=False)
    assert res.finished == 1 and len(res.failed) == 1
    bad = res.failed[0]
    err = json.loads((out / "runs" / bad["hash"] / "error.json").read_text())["error"]
    assert "Traceback" in err and "plant.model: cannot load" in err
    assert len(res.summary["rows"]) == 1
    # A resume tries the failed run again (and it fails again), the finished one is skipped.
    again = sweep.run_sweep(SPEC, tiny_cfg(), [("plant.model", ["arm2_muscle4", str(tmp_path / "missing.xml")])],
                            [0], str(out), workers=1, progress=False)
    assert again.skipped == 1 and len(again.failed) == 1


def test_ctrl_c_leaves_no_half_written_run_and_the_sweep_resumes(tmp_path):
    out = tmp_path / "sw"
    args = [sys.executable, "-m", "myoctl", "sweep", "tracking", "--quick", "--seeds", "6", "--out", str(out),
            "--workers", "2"] + [a for s in TINY for a in ("--set", s)]
    # SIGINT as a terminal delivers it: a job started in the background (a CI runner's) inherits it ignored.
    p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    runs = out / "runs"
    deadline = time.time() + 120
    while time.time() < deadline:  # interrupt once some, not all, runs have finished
        done = [d for d in runs.iterdir() if not d.name.startswith(".")] if runs.is_dir() else []
        if len(done) >= 1:
            break
        time.sleep(0.05)
    os.killpg(p.pid, signal.SIGINT)  # Ctrl-C reaches the whole process group, workers included
    p.communicate(timeout=60)
    assert p.returncode != 0
    finished = [d for d in runs.iterdir() if not d.name.startswith(".")]
    assert 1 <= len(finished) <= 6
    for d in finished:  # every visible run folder is complete
        assert (d / "result.json").is_file() and (d / "config.toml").is_file(), d
        json.loads((d / "result.json").read_text())
    out2 = subprocess.run(args, capture_output=True, text=True, check=True)
    assert f"{len(finished)} skipped" in out2.stdout
    assert not [d for d in runs.iterdir() if d.name.startswith(".")]  # scratch of the interrupted run cleaned
    assert len(json.loads((out / "summary.json").read_text())["rows"]) == 6


def test_run_seeds_is_a_sweep_without_a_grid(tmp_path):
    out = tmp_path / "seeds"
    subprocess.run([sys.executable, "-m", "myoctl", "run", "tracking", "--quick", "--seeds", "2", "--seed", "5",
                    "--out", str(out)] + [a for s in TINY for a in ("--set", s)], capture_output=True, text=True,
                   check=True)
    rows = json.loads((out / "summary.json").read_text())["rows"]
    assert sorted(r["seed"] for r in rows) == [5, 6]


def test_process_pool_and_local_ray_give_identical_per_run_metrics(tmp_path):
    pytest.importorskip("ray", reason="Ray is not installed (pip install 'myoctl[ray]'): backend ray untested")
    a = sweep.run_sweep(SPEC, tiny_cfg(), GRID[:1] + [("learner.delay", [2, 3])], [0], str(tmp_path / "pool"),
                        workers=2, progress=False)
    b = sweep.run_sweep(SPEC, tiny_cfg(), GRID[:1] + [("learner.delay", [2, 3])], [0], str(tmp_path / "ray"),
                        backend="ray", workers=2, progress=False)
    assert a.finished == b.finished == 4 and not a.failed and not b.failed
    assert per_run_metrics(tmp_path / "pool") == per_run_metrics(tmp_path / "ray")


def test_ray_backend_without_ray_says_how_to_install(tmp_path, monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_ray(name, *args, **kw):
        if name == "ray" or name.startswith("ray."):
            raise ImportError("No module named 'ray'")
        return real_import(name, *args, **kw)

    monkeypatch.setattr(builtins, "__import__", no_ray)
    with pytest.raises(RuntimeError, match=r"pip install 'myoctl\[ray\]'"):
        sweep.run_sweep(SPEC, tiny_cfg(), [], [0], str(tmp_path / "r"), backend="ray", progress=False)
