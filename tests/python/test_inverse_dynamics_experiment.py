"""The inverse_dynamics experiment: the C++ predict-then-learn loop, the scores against numpy, the stream
part on a small file written in the UR10 layout (CI has no real recordings), and its config.

The paper-level numbers (the UR10 stream over 10 seeds) are measured by `myoctl run inverse_dynamics` itself
(docs/results/inverse_dynamics) and reported in the README, not asserted here.
"""
import numpy as np
import pytest
import scipy.io

from myoctl import experiments
from myoctl import evaluate_stream, make_regressor, registered_regressors
from myoctl.config import ConfigError, with_overrides
from myoctl.experiments import inverse_dynamics as ID
from myoctl.experiments.inverse_dynamics import stream as S

SMALL = {"pcesn": dict(n_units=30, n_components=3), "esn": dict(n_units=30), "local_gp_set": {},
         "incremental_gp": dict(max_points=50), "ssgpr": dict(n_features=20), "bayesian_linear_regression": {}}


def _stream(T=120, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(T)[:, None] * 0.05
    X = np.hstack([np.sin(t * [1.0, 1.7, 0.6]), rng.normal(size=(T, 1))])
    Y = np.hstack([X[:, :1] * X[:, 1:2], np.tanh(X[:, 2:3] + X[:, 3:4])])
    return X, Y


@pytest.mark.parametrize("name", sorted(registered_regressors()))
def test_evaluate_stream_equals_the_python_predict_then_update_loop(name):
    X, Y = _stream()
    a = make_regressor(name, 4, 2, **SMALL.get(name, {}))
    b = make_regressor(name, 4, 2, **SMALL.get(name, {}))
    e = evaluate_stream(a, X, Y, with_variance=True)
    assert e["predictions"].shape == (120, 2) and e["update_seconds"].shape == (120,)
    for t in range(len(X)):
        mean, var = b.predict(X[t])
        np.testing.assert_array_equal(e["predictions"][t], mean)
        assert e["variances"][t] == var
        b.update(X[t], Y[t])
    assert (e["predict_seconds"] >= 0).all() and (e["update_seconds"] >= 0).all()


def test_evaluate_stream_predict_only_and_bad_arguments():
    X, Y = _stream()
    m = make_regressor("local_gp_set", 4, 2)
    evaluate_stream(m, X[:60], Y[:60])
    test = evaluate_stream(m, X[60:], learn=False)
    assert test["update_seconds"].size == 0 and test["variances"].size == 0
    np.testing.assert_allclose(test["predictions"], evaluate_stream(m, X[60:], learn=False)["predictions"])
    with pytest.raises(ValueError, match="Y"):
        evaluate_stream(m, X)  # learning needs targets
    with pytest.raises(ValueError, match="X"):
        evaluate_stream(m, X[:, :3], Y)
    bad = Y.copy()
    bad[7, 1] = np.nan
    with pytest.raises(ValueError, match="Y"):
        evaluate_stream(m, X, bad)


def test_scores_against_numpy():
    rng = np.random.default_rng(2)
    T = rng.normal(size=(200, 3)) * [1.0, 5.0, 0.1]
    P = T + rng.normal(size=T.shape) * [0.5, 1.0, 0.1]
    unseen = rng.random(200) < 0.7
    s = S.score(P, T, unseen, 0.2)
    want = [np.mean((P[:, j] - T[:, j]) ** 2) / np.var(T[:, j]) for j in range(3)]
    np.testing.assert_allclose(s["nmse_per_joint"], want)
    assert s["nmse"] == pytest.approx(np.mean(want))
    last = [np.mean((P[160:, j] - T[160:, j]) ** 2) / np.var(T[160:, j]) for j in range(3)]
    assert s["nmse_last"] == pytest.approx(np.mean(last))
    u = [np.mean((P[unseen, j] - T[unseen, j]) ** 2) / np.var(T[unseen, j]) for j in range(3)]
    assert s["nmse_unseen"] == pytest.approx(np.mean(u))
    assert s["max_range_ratio"] == pytest.approx(np.max(np.abs(P) / (T.max(0) - T.min(0))))
    ends, vals = S.running_nmse(P, T, 50)
    assert list(ends) == [50, 100, 150, 200]
    assert vals[1] == pytest.approx(np.mean(np.mean((P[50:100] - T[50:100]) ** 2, 0) / np.var(T, 0)))


def write_ur10(path, T=600, seed=0):
    """A UR10-layout file whose torques are a smooth function of q, q̇, q̈ plus noise; the hyper part is
    stream rows drawn with repetition, as in the real file."""
    rng = np.random.default_rng(seed)
    t = np.arange(T)[:, None] / 125.0
    q = np.sin(2 * np.pi * 0.3 * t * (1 + np.arange(6) / 5) + np.arange(6))
    qd = np.gradient(q, axis=0) * 125.0
    qdd = np.gradient(qd, axis=0) * 125.0
    tau = 3 * np.sin(q) + 0.5 * qd + 0.05 * qdd + 0.01 * rng.normal(size=(T, 6))
    stream = np.hstack([q, qd, qdd, tau])
    hyper = stream[rng.integers(0, T, 250)]
    scipy.io.savemat(path / "URpickNplace.mat", {"urPicknPlace": stream, "urPicknPlaceHyper": hyper})
    return stream, hyper


def _small(tmp_path, **over):
    write_ur10(tmp_path)
    return with_overrides(ID.quick(ID.UR10), {"data.path": str(tmp_path), "data.max_samples": 0,
                                              "data.running_window": 50, "kernel.points": 80, **over})


def test_stream_part_learns_and_reports_every_method_and_the_references(tmp_path):
    cfg = _small(tmp_path)
    r = ID.run(cfg, seed=3)
    m = r["metrics"]
    assert m["stream"]["samples"] == 600 and 0 < m["stream"]["unseen_samples"] < 600
    assert set(m["methods"]) == set(ID.METHODS)
    # The previous torque is a good guess on a smooth stream; the hyper part's mean is not.
    assert m["reference"]["one_step_late"]["nmse"] < 0.1 < m["reference"]["still"]["nmse"]
    for name in ID.METHODS:
        assert 0 <= m["methods"][name]["nmse"] < m["reference"]["still"]["nmse"], name
        assert r["timing"][name]["update_ms"]["max"] >= r["timing"][name]["update_ms"]["median"] > 0
    assert m["ranking"]["best_nmse"] == min(v["nmse"] for v in m["methods"].values())
    assert m["ranking"]["order"][m["ranking"]["pcesn_rank"] - 1] == "pcesn"
    assert len(m["kernel"]["lengthscales"]) == 18 and min(m["kernel"]["lengthscales"]) >= cfg.kernel.min_lengthscale
    v = m["lwpr_validation"]  # LWPR's initial metric: the grid's best on the hyper part
    assert v["hyper_nmse"][f"{v['init_d']:g}"] == min(v["hyper_nmse"].values())
    assert set(v["hyper_nmse"]) == {f"{d:g}" for d in cfg.lwpr.init_d_grid}
    # Deterministic for a seed; another seed moves the reservoirs.
    assert ID.run(cfg, seed=3)["metrics"] == m
    assert ID.run(cfg, seed=4)["metrics"]["methods"]["pcesn"] != m["methods"]["pcesn"]
    names = ID.figures(cfg, r, str(tmp_path))
    assert all((tmp_path / n).stat().st_size > 0 for n in names)
    assert "nMSE" in ID.summary(cfg, r)


def test_previous_torque_inputs_come_from_the_row_before_in_the_stream(tmp_path):
    stream, hyper = write_ur10(tmp_path)
    X, Y = stream[:, :18], stream[:, 18:]
    AX, AH = S.with_previous_targets(X, Y, hyper[:, :18], hyper[:, 18:])
    np.testing.assert_array_equal(AX[5, 18:], Y[4])
    np.testing.assert_array_equal(AX[0, 18:], Y[0])
    for h, row in zip(AH, hyper):
        t = int(np.flatnonzero((stream == row).all(1))[0])
        np.testing.assert_array_equal(h[18:], Y[max(t - 1, 0)])
    with pytest.raises(ValueError, match="not rows of the stream"):
        S.with_previous_targets(X, Y, hyper[:, :18] + 1.0, hyper[:, 18:])
    r = ID.run(_small(tmp_path, **{"data.previous_torque_input": True, "methods": ("local_gp_set",)}), seed=0)
    assert len(r["metrics"]["kernel"]["lengthscales"]) == 24


def test_registry_defaults_run_beside_the_tuned_learners(tmp_path):
    write_ur10(tmp_path, T=1200)
    cfg = with_overrides(ID.quick(ID.PRESETS["defaults_ur10"]), {"data.path": str(tmp_path), "data.max_samples": 0,
                                                                  "kernel.points": 80})
    assert set(cfg.methods) == {"pcesn", "local_gp_set", "incremental_gp", "ssgpr", "lwpr"} | set(ID.DEFAULT_METHODS)
    r = ID.run(cfg, seed=0)
    m = r["metrics"]["methods"]
    for name in ("local_gp_set", "incremental_gp", "ssgpr", "lwpr"):
        d = m[f"{name}_default"]
        assert d["nmse_over_tuned"] == pytest.approx(d["nmse"] / m[name]["nmse"])
        # 1,200 samples: the early fits swapped in (GP family: 25, 50, ..., 400 samples; the local GPs: 100, 200,
        # 400; LWPR: 100, 200), the final one (GP family: 1,600 distinct samples; LWPR: 2,000) not yet
        assert r["timing"][f"{name}_default"]["warmup"]["stage"] == {"lwpr": 2, "local_gp_set": 3}.get(name, 5)
        assert r["timing"][f"{name}_default"]["warmup"]["phase"] == "warming up"
        assert d["tuned_options"] and "tuned_options" not in m[name]
    assert "warmup" not in r["timing"]["pcesn_default"] and "nmse_over_tuned" in m["pcesn_default"]


def write_forward_dynamics(path, lengths=(160, 140, 150, 120), seed=0):
    """A KUKA-layout file: trajectories of q, q̇, τ then q, q̇ one sample later, τ a smooth function of the
    motion plus noise."""
    rng = np.random.default_rng(seed)
    trajs = {}
    for i, T in enumerate(lengths, start=1):
        t = np.arange(T + 1)[:, None] / 100.0
        q = np.sin(2 * np.pi * 0.4 * t * (1 + np.arange(7) / 7) + i + np.arange(7))
        qd = np.gradient(q, axis=0) * 100.0
        tau = 2 * np.sin(q[:-1]) + 0.3 * qd[:-1] + 0.02 * (qd[1:] - qd[:-1]) * 100.0 + 0.01 * rng.normal(size=(T, 7))
        trajs[f"kukatraj{i}"] = np.hstack([q[:-1], qd[:-1], tau, q[1:], qd[1:]])
    scipy.io.savemat(path / "KukaDirectDynamics.mat", trajs)
    return [trajs[f"kukatraj{i}"] for i in range(1, len(lengths) + 1)]


def test_forward_dynamics_recordings_are_inverse_dynamics_streams_with_held_out_trajectories(tmp_path):
    trajs = write_forward_dynamics(tmp_path)
    cfg = with_overrides(ID.quick(ID.PRESETS["kuka"]), {"data.path": str(tmp_path), "data.max_samples": 0,
                                                         "data.standardise_samples": 200, "data.test_trajectories": 1,
                                                         "data.running_window": 50, "kernel.points": 80,
                                                         "methods": ("pcesn", "local_gp_set")})
    s = S.load(cfg, seed=0)
    learned = np.vstack(trajs[:3])
    # inputs q, q̇ and the next q̇; target τ; the last trajectory is the test part, the first 200 rows the hyper part
    np.testing.assert_array_equal(s["X"], np.hstack([learned[:, :14], learned[:, 28:35]]))
    np.testing.assert_array_equal(s["Y"], learned[:, 14:21])
    np.testing.assert_array_equal(s["test_Y"], trajs[3][:, 14:21])
    np.testing.assert_array_equal(s["hyper_X"], s["X"][:200])
    assert s["in_hyper"].sum() == 200 and s["in_hyper"][:200].all()
    assert "kukatraj1, kukatraj2, kukatraj3" in s["source"] and "test kukatraj4" in s["source"]
    r = ID.run(cfg, seed=0)
    m = r["metrics"]
    assert m["stream"]["samples"] == 450 and m["stream"]["test_samples"] == 120
    for name in cfg.methods:
        assert m["methods"][name]["nmse"] < m["reference"]["still"]["nmse"] and np.isfinite(m["methods"][name]["test_nmse"])
    with pytest.raises(ValueError, match="data.test_trajectories: 4 leaves none"):
        S.load(with_overrides(cfg, {"data.test_trajectories": 4}), seed=0)
    assert len(S.load(with_overrides(cfg, {"data.test_trajectories": 0}), seed=0)["test_X"]) == 0


def test_config_and_registry(tmp_path):
    e = experiments.get("inverse_dynamics")
    assert e.available and e.preset("ur10") == ID.UR10 and e.preset("ur10_previous_torque").data.previous_torque_input
    with pytest.raises(ConfigError, match="methods"):
        with_overrides(ID.UR10, {"methods": ("pcesn", "gpr")})
    assert ID.UR10.reservoir.n_units == 600  # the paper's
    assert e.preset("baxter").data.stream == "baxter" and e.preset("reservoir_sim_random").methods == ("pcesn", "esn")
    only = ID.run(_small(tmp_path, methods=("esn",)), seed=0)
    assert "kernel" not in only["metrics"] and "pcesn_rank" not in only["metrics"]["ranking"]  # no GP: no fit
    assert "lwpr_validation" not in only["metrics"]


def test_simulated_streams_are_consistent_recordings():
    from myoctl.experiments.inverse_dynamics import sim_streams as SS

    cfg = SS.SimStreamConfig(train_samples=400, test_samples=150)
    for kind in SS.KINDS:
        rec = SS.record(cfg, kind, seed=1)
        (X, Y), (TX, TY) = rec["train"], rec["test"]
        assert X.shape == (400, 21) and Y.shape == (400, 7) and TX.shape == (150, 21), kind
        assert np.all(np.abs(Y) <= rec["torque_limits"] * 1.1), kind  # the motors' limits, plus the noise
        assert rec["sample_s"] == pytest.approx(0.008)
        # q̇ is the derivative of q (within the noise): the rows are one trajectory in time order.
        dq = np.diff(X[:, :7], axis=0) / rec["sample_s"]
        assert np.corrcoef(dq[:, 1], X[1:, 8])[0, 1] > 0.95, kind
    again = SS.record(cfg, "random", seed=1)
    np.testing.assert_array_equal(again["train"][0], SS.record(cfg, "random", seed=1)["train"][0])
    assert not np.array_equal(again["train"][0], SS.record(cfg, "random", seed=2)["train"][0])
    # The repeated set's test part replays its training part's pattern; the rhythmic set's has other phases.
    rep = SS.record(cfg, "repeated", seed=3)
    assert np.abs(rep["test"][0][:, :7] - rep["train"][0][:150, :7]).max() < 0.05
    rhy = SS.record(cfg, "rhythmic", seed=3)
    assert np.abs(rhy["test"][0][:, :7] - rhy["train"][0][:150, :7]).max() > 0.1
    # Pick and place: the payload is picked up and put down; the shoulder holds more torque while it is carried.
    pp = SS.record(SS.SimStreamConfig(train_samples=2000, test_samples=0), "pick_place", seed=4)
    changes = pp["load_changes"]
    assert len(changes) >= 4 and changes == sorted(changes)
    # The same recording without the payload: the pitch joints' torques differ while it is carried (2 kg at up
    # to ~0.9 m), and only by noise and transients otherwise.
    empty = SS.record(SS.SimStreamConfig(train_samples=2000, test_samples=0, payload_kg=0.0), "pick_place", seed=4)
    assert empty["load_changes"] == []
    loaded = np.zeros(2000, dtype=bool)
    for start, end in zip(changes[0::2], changes[1::2]):
        loaded[start:end] = True
    diff = np.abs(pp["train"][1] - empty["train"][1])[:, [1, 3]].mean(axis=1)
    assert diff[loaded].mean() > 3 * diff[~loaded].mean() and diff[loaded].mean() > 4.0
    with pytest.raises(ValueError, match="kind"):
        SS.record(cfg, "sarcos", seed=0)


def test_simulated_stream_part_scores_generalisation_and_load_changes():
    cfg = with_overrides(ID.quick(ID.PRESETS["sim_pick_place"]), {"sim.train_samples": 1200, "sim.test_samples": 300,
                                                                   "data.standardise_samples": 300,
                                                                   "methods": ("pcesn", "local_gp_set", "lwpr")})
    r = ID.run(cfg, seed=0)
    m = r["metrics"]
    assert m["stream"]["samples"] == 1200 and m["stream"]["test_samples"] == 300 and m["stream"]["load_changes"] >= 2
    assert m["stream"]["unseen_samples"] == 900  # the first 300 standardise and tune
    for name in cfg.methods:
        assert np.isfinite(m["methods"][name]["test_nmse"]) and np.isfinite(m["methods"][name]["nmse_after_change"])
        assert m["methods"][name]["nmse"] < m["reference"]["still"]["nmse"], name
