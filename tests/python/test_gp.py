"""myoctl.gp through the bindings, against numpy and scikit-learn references."""
import threading

import numpy as np
import pytest

import myoctl
from myoctl import _core, gp
from threads_util import in_threads  # noqa: E402  (tests/python is on sys.path under pytest)


def smooth_data(n, d, m, seed, noise=0.05):
    rng = np.random.default_rng(seed)
    X = rng.uniform(-1.0, 1.0, size=(n, d))
    Y = np.stack([np.sin(2.0 * X[:, 0] + 0.5 * j) + 0.5 * X[:, -1] ** 2 for j in range(m)], axis=1)
    return X, Y + noise * rng.standard_normal(Y.shape)


def exact_numpy(kernel, X, Y, Xq):
    """Plain numpy GP: dense solve, no Cholesky."""
    Ky = kernel(X) + kernel.noise_var * np.eye(len(X))
    Ks = kernel(Xq, X)
    mean = Ks @ np.linalg.solve(Ky, Y)
    var = kernel.params[0] - np.einsum("ij,ji->i", Ks, np.linalg.solve(Ky, Ks.T))
    return mean, var


def test_eigen_round_trip_shapes_and_dtypes():
    # pybind11 2.10 with NumPy 2 segfaults on returned Eigen matrices; this
    # is the smoke test for the gp module's boundary.
    k = gp.SEKernel([0.5, 1.0, 2.0], 1.5, 0.01)
    X = np.asfortranarray(np.random.default_rng(0).uniform(size=(7, 3)))
    K = k(X)
    assert K.shape == (7, 7) and K.dtype == np.float64
    assert np.array_equal(K, K.T)
    assert k(X[:2], X).shape == (2, 7)
    assert k.cross(X[0], X).shape == (7,)
    assert k.cross_grad_x(X[0], X).shape == (7, 3)
    assert k.cross_grad_log_params(X[0], X).shape == (7, 5)
    assert np.array_equal(k.lengthscales, [0.5, 1.0, 2.0])
    assert k.param_names[0] == "log_signal_var"
    np.testing.assert_allclose(k.log_params, np.log([1.5, 0.5, 1.0, 2.0, 0.01]))
    # C-ordered and integer inputs are converted.
    np.testing.assert_allclose(k(np.ascontiguousarray(X)), K)
    assert k(np.zeros((2, 3), dtype=np.int64)).shape == (2, 2)


def test_kernel_and_log_marginal_likelihood_match_scikit_learn():
    skk = pytest.importorskip("sklearn.gaussian_process.kernels")
    from sklearn.gaussian_process import GaussianProcessRegressor

    X, Y = smooth_data(50, 3, 2, 1)
    ours = gp.SEKernel([0.4, 0.8, 1.6], 1.3, 0.02)
    theirs = skk.ConstantKernel(1.3) * skk.RBF([0.4, 0.8, 1.6]) + skk.WhiteKernel(0.02)
    np.testing.assert_allclose(ours.log_params, theirs.theta, rtol=1e-14)
    np.testing.assert_allclose(ours(X, X[:5]), (skk.ConstantKernel(1.3) * skk.RBF([0.4, 0.8, 1.6]))(X, X[:5]),
                               rtol=1e-13)
    reg = GaussianProcessRegressor(theirs, alpha=0.0, optimizer=None).fit(X, Y)
    value, grad = gp.log_marginal_likelihood(ours, X, Y)
    sk_value, sk_grad = reg.log_marginal_likelihood(theirs.theta, eval_gradient=True)
    assert value == pytest.approx(sk_value, rel=1e-10)
    np.testing.assert_allclose(grad, sk_grad, rtol=1e-7, atol=1e-9)
    # Predictions: scikit-learn's variance includes the WhiteKernel noise.
    g = gp.GaussianProcess(ours)
    g.fit(X, Y)
    Xq = np.random.default_rng(2).uniform(-1, 1, size=(20, 3))
    mean, var = g.predict_batch(Xq)
    sk_mean, sk_std = reg.predict(Xq, return_std=True)
    np.testing.assert_allclose(mean, sk_mean, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(var + 0.02, sk_std[:, 0] ** 2, rtol=1e-8)
    assert g.log_marginal_likelihood() == pytest.approx(sk_value, rel=1e-10)


def test_fit_hyperparameters_reaches_at_least_scikit_learns_likelihood():
    skk = pytest.importorskip("sklearn.gaussian_process.kernels")
    from sklearn.gaussian_process import GaussianProcessRegressor

    X, Y = smooth_data(80, 2, 2, 3, noise=0.1)
    sk_kernel = skk.ConstantKernel(1.0) * skk.RBF([1.0, 1.0]) + skk.WhiteKernel(0.1)
    reg = GaussianProcessRegressor(sk_kernel, alpha=0.0, n_restarts_optimizer=3, random_state=0).fit(X, Y)
    sk_value = reg.log_marginal_likelihood_value_
    kernel, value = gp.fit_hyperparameters(X, Y, gp.SEKernel([1.0, 1.0], 1.0, 0.1), restarts=3, seed=0)
    assert isinstance(kernel, gp.SEKernel)
    assert value >= sk_value - 1e-3 * abs(sk_value)
    # The value is the likelihood of the returned kernel, by both implementations.
    assert gp.log_marginal_likelihood(kernel, X, Y)[0] == pytest.approx(value, rel=1e-12)
    assert reg.log_marginal_likelihood(kernel.log_params) == pytest.approx(value, rel=1e-9)
    fit = gp.fit_hyperparameters(X, Y, gp.SEKernel([1.0, 1.0], 1.0, 0.1), restarts=3, seed=0)
    assert fit.log_marginal_likelihood == value and len(fit.start_values) == 4
    np.testing.assert_array_equal(fit.kernel.log_params, kernel.log_params)


def test_predict_with_grad_matches_central_differences():
    X, Y = smooth_data(40, 3, 2, 4)
    g = gp.GaussianProcess(gp.SEKernel([0.6, 0.9, 1.2], 1.0, 0.01))
    g.fit(X, Y)
    h = 1e-6
    for x in (np.array([0.1, -0.3, 0.5]), X[3].copy()):
        mean, var, J_mean_x, J_var_x = g.predict_with_grad(x)
        assert J_mean_x.shape == (2, 3) and J_var_x.shape == (3,)
        for d in range(3):
            e = np.zeros(3)
            e[d] = h
            mp, vp = g.predict(x + e)
            mm, vm = g.predict(x - e)
            np.testing.assert_allclose(J_mean_x[:, d], (mp - mm) / (2 * h), atol=1e-7)
            assert J_var_x[d] == pytest.approx((vp - vm) / (2 * h), abs=1e-7)


@pytest.mark.parametrize("mode", ["inverse", "cholesky"])
@pytest.mark.parametrize("drop", ["oldest", "least_change"])
def test_incremental_gp_equals_a_dense_numpy_gp_after_adds_and_replaces(mode, drop):
    kernel = gp.SEKernel([0.7] * 4, 1.0, 1e-3)
    X, Y = smooth_data(300, 4, 3, 5)
    g = gp.IncrementalGP(kernel, max_points=120, n_outputs=3, drop=drop, mode=mode)
    rng = np.random.default_rng(6)
    for i, (x, y) in enumerate(zip(X, Y)):
        if i > 150 and i % 3 == 0:
            g.replace(int(rng.integers(len(g))), x, y)
        else:
            g.update(x, y)
    assert len(g) == 120 and g.mode == mode and g.drop == drop
    Xq = rng.uniform(-1, 1, size=(25, 4))
    mean, var = g.predict_batch(Xq)
    ref_mean, ref_var = exact_numpy(kernel, g.X, g.Y, Xq)
    np.testing.assert_allclose(mean, ref_mean, atol=1e-8 * np.abs(ref_mean).max())
    np.testing.assert_allclose(var, ref_var, atol=1e-8 * ref_var.max())
    m1, v1 = g.predict(Xq[0])
    np.testing.assert_array_equal(m1, mean[0])


def test_local_gp_set_with_one_model_equals_incremental_gp():
    kernel = gp.SEKernel([0.5, 0.5], 1.0, 1e-3)
    X, Y = smooth_data(100, 2, 2, 7)
    s = gp.LocalGPSet(kernel, max_models=1, max_points_per_model=40, min_closeness=0.9, n_pred=1, n_outputs=2)
    g = gp.IncrementalGP(kernel, 40, 2)
    for x, y in zip(X, Y):
        s.update(x, y)
        g.update(x, y)
    assert s.n_models == 1 and s.size == 40
    a, b = s.predict_batch(X[:10]), g.predict_batch(X[:10])
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])
    np.testing.assert_array_equal(s.model(0).X, g.X)


def test_local_gp_set_learns_a_two_dimensional_function():
    kernel = gp.SEKernel([0.4, 0.4], 1.0, 1e-3)
    rng = np.random.default_rng(8)

    def f(X):
        return np.stack([np.sin(2 * X[:, 0]) * np.cos(1.5 * X[:, 1]), 0.5 * X[:, 0] * X[:, 1]], axis=1)

    s = gp.LocalGPSet(kernel, max_models=30, max_points_per_model=60, min_closeness=0.3, n_pred=3, n_outputs=2)
    Xq = rng.uniform(-1.5, 1.5, size=(150, 2))
    errors = []
    seen = 0
    for n in (20, 80, 320, 1000):
        for x in rng.uniform(-1.5, 1.5, size=(n - seen, 2)):
            s.update(x, f(x[None])[0])
        seen = n
        errors.append(np.sqrt(np.mean((s.predict_batch(Xq)[0] - f(Xq)) ** 2)))
    assert all(b < a for a, b in zip(errors, errors[1:])), errors
    assert errors[-1] < 0.05
    w = s.closeness(Xq[0])
    assert w.shape == (s.n_models,) and np.all(w <= 1.0)


def test_select_subset_methods():
    rng = np.random.default_rng(9)
    centres = np.array([[0, 0], [10, 0], [0, 10], [10, 10], [5, 5]])
    sizes = [300, 100, 40, 20, 10]
    X = np.concatenate([c + 0.5 * rng.standard_normal((s, 2)) for c, s in zip(centres, sizes)])
    label = np.repeat(np.arange(5), sizes)
    idx = gp.select_subset(X, 5, "kmeans", seed=1)
    assert idx.dtype == np.int64 and sorted(set(label[idx])) == [0, 1, 2, 3, 4]
    eq = gp.select_subset(X, 47, "equidistant")
    np.testing.assert_array_equal(eq, (np.arange(47) * len(X)) // 47)
    np.testing.assert_array_equal(eq, gp.select_subset(X, 47, "equidistant", seed=5))
    r = gp.select_subset(X, 30, "random", seed=2)
    assert len(set(r)) == 30 and np.all(np.diff(r) > 0)
    np.testing.assert_array_equal(r, gp.select_subset(X, 30, "random", seed=2))
    with pytest.raises(ValueError, match="method: must be"):
        gp.select_subset(X, 3, "grid")
    with pytest.raises(ValueError, match="n: must be in"):
        gp.select_subset(X, len(X) + 1, "random")


def test_ssgpr_approaches_the_exact_gp_as_features_grow():
    kernel = gp.SEKernel([0.6, 0.6], 1.0, 0.01)
    X, Y = smooth_data(120, 2, 1, 10, noise=0.1)
    Xq = np.random.default_rng(11).uniform(-1, 1, size=(40, 2))
    exact = gp.GaussianProcess(kernel)
    exact.fit(X, Y)
    ref_mean, ref_var = exact.predict_batch(Xq)
    errs = []
    for F in (10, 80, 640):
        e = 0.0
        for seed in (1, 2):
            m = gp.SSGPR(F, kernel, seed=seed)
            for x, y in zip(X, Y):
                m.update(x, y)
            mean, var = m.predict_batch(Xq)
            e += np.abs(mean - ref_mean).max() / np.abs(ref_mean).max() / 2
        errs.append(e)
    assert errs[0] > errs[1] > errs[2] and errs[2] < 0.05, errs
    assert m.n_samples == 120 and m.frequencies.shape == (640, 2) and m.features(Xq[0]).shape == (1280,)


def make_models():
    kernel = gp.SEKernel([0.5, 0.5], 1.0, 1e-3)
    X, Y = smooth_data(80, 2, 2, 12)
    models = [
        gp.IncrementalGP(kernel, 50, 2, drop="least_change"),
        gp.IncrementalGP(kernel, 50, 2, mode="cholesky"),
        gp.LocalGPSet(kernel, 5, 20, 0.4, 2, n_outputs=2),
        gp.SSGPR(30, kernel, seed=3, n_outputs=2),
    ]
    for m in models:
        for x, y in zip(X, Y):
            m.update(x, y)
    return models, X


def test_save_load_round_trip_gives_identical_predictions(tmp_path):
    models, X = make_models()
    for i, m in enumerate(models):
        path = str(tmp_path / f"model{i}.bin")
        m.save(path)
        for loaded in (type(m).load(path), _core.load_regressor(path)):
            assert type(loaded) is type(m)
            a, b = m.predict_batch(X[:8]), loaded.predict_batch(X[:8])
            np.testing.assert_array_equal(a[0], b[0])
            np.testing.assert_array_equal(a[1], b[1])
    g = gp.GaussianProcess(gp.LinearKernel(0.5, 0.1))
    g.fit(X, X[:, :1])
    g.save(str(tmp_path / "exact.bin"))
    h = gp.GaussianProcess.load(str(tmp_path / "exact.bin"))
    assert isinstance(h.kernel, gp.LinearKernel)
    np.testing.assert_array_equal(h.predict_batch(X)[0], g.predict_batch(X)[0])


def test_truncated_or_foreign_files_are_value_errors(tmp_path):
    models, _ = make_models()
    path = tmp_path / "m.bin"
    models[0].save(str(path))
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="truncated"):
        gp.IncrementalGP.load(str(path))
    models[3].save(str(path))
    with pytest.raises(ValueError, match="holds a SSGPR, expected a IncrementalGP"):
        gp.IncrementalGP.load(str(path))
    with pytest.raises(OSError):
        gp.SSGPR.load(str(tmp_path / "missing.bin"))


def test_bad_input_is_a_value_error_naming_the_argument():
    k = gp.SEKernel([1.0, 1.0], 1.0, 0.01)
    g = gp.IncrementalGP(k, 5, 2)
    with pytest.raises(ValueError, match="x: must be finite"):
        g.update([0.0, np.nan], [0.0, 0.0])
    with pytest.raises(ValueError, match="y: wrong size: expected 2, got 3"):
        g.update([0.0, 0.0], [0.0, 0.0, 0.0])
    assert len(g) == 0
    with pytest.raises(ValueError, match="max_points"):
        gp.IncrementalGP(k, 0)
    with pytest.raises(ValueError, match="noise_var"):
        gp.SEKernel([1.0], 1.0, -0.1)
    with pytest.raises(ValueError, match="kernel.noise_var"):
        gp.IncrementalGP(gp.SEKernel([1.0], 1.0, 0.0), 5)
    with pytest.raises(ValueError, match="lengthscales\\[0\\]"):
        gp.SEKernel([0.0, 1.0])
    with pytest.raises(ValueError, match="mode: must be 'inverse' or 'cholesky'"):
        gp.IncrementalGP(k, 5, mode="qr")
    with pytest.raises(ValueError, match="n_inputs"):
        gp.IncrementalGP(gp.LinearKernel(), 5)
    with pytest.raises(ValueError, match="i: must be in"):
        g.replace(0, [0.0, 0.0], [0.0, 0.0])
    with pytest.raises(ValueError, match="n_pred"):
        gp.LocalGPSet(k, max_models=2, n_pred=3)
    e = gp.GaussianProcess(k)
    with pytest.raises(myoctl.StateError, match="call fit first"):
        e.predict([0.0, 0.0])
    with pytest.raises(ValueError, match="Y: wrong shape"):
        e.fit(np.zeros((4, 2)), np.zeros((3, 1)))
    with pytest.raises(ValueError, match="lower"):
        gp.fit_hyperparameters(np.zeros((4, 2)), np.zeros(4), k, lower=np.ones(3))


def test_online_models_are_in_the_registry():
    assert {"incremental_gp", "local_gp_set", "ssgpr"} <= set(_core.registered_regressors())
    m = _core.make_regressor("incremental_gp", 3, 2, max_points=20, mode="cholesky", hyperparameters="given")
    assert isinstance(m, gp.IncrementalGP) and isinstance(m, _core.OnlineRegressor)
    assert m.max_points == 20 and m.mode == "cholesky" and m.n_inputs == 3
    # The registry's own defaults (incremental_gp.h): 1,000 points, rebuilt in the background.
    d = _core.make_regressor("incremental_gp", 3, 2, hyperparameters="given")
    assert (d.max_points, d.refactor_lag) == (1000, 400)
    assert (gp.IncrementalGPConfig().max_points, gp.IncrementalGPConfig().refactor_lag) == (500, 0)
    assert isinstance(_core.make_regressor("local_gp_set", 2, 1, lengthscale=0.5), gp.LocalGPSet)
    assert isinstance(_core.make_regressor("ssgpr", 2, 1, n_features=10, hyperparameters="given"), gp.SSGPR)
    # Without a given hyperparameter the registry tunes them on the first samples (test_warmup_tuning.py).
    assert isinstance(_core.make_regressor("local_gp_set", 2, 1), _core.WarmupTunedRegressor)
    with pytest.raises(ValueError, match="unknown option 'max_pts'"):
        _core.make_regressor("incremental_gp", 3, 2, max_pts=20)


def test_long_calls_release_the_gil():
    X, Y = smooth_data(1500, 3, 2, 13)
    g = gp.GaussianProcess(gp.SEKernel([0.5] * 3, 1.0, 0.01))
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    try:
        before = count[0]
        g.fit(X, Y)
        during = count[0] - before
    finally:
        stop.set()
        t.join()
    assert during > 1000, during


def test_package_exports():
    assert "gp" in myoctl.__all__
    for name in gp.__all__:
        assert getattr(gp, name) is getattr(_core.gp, name)


def test_benchmark_module_is_apart_from_the_production_module():
    assert not hasattr(_core.gp, "_bench")
    _bench = pytest.importorskip("myoctl._bench", reason="the benchmark module is built into the build tree only")
    # time_predict times any online regressor through the interface (a PC-ESN too).
    model = myoctl.make_regressor("pcesn", 3, 2, n_units=20)
    t = _bench.time_predict(model, np.random.default_rng(0).uniform(-1, 1, size=(5, 3)))
    assert t.shape == (5,) and (t >= 0).all()
    with pytest.raises(ValueError, match="X"):
        _bench.time_predict(model, np.zeros((2, 4)))


def test_benchmark_thread_cpu_clock_is_the_calls_own_time():
    # thread_cpu=True adds each call's thread-CPU time beside its wall time:
    # never more than the wall time (it leaves out preemption), and not zero.
    _bench = pytest.importorskip("myoctl._bench", reason="the benchmark module is built into the build tree only")
    wall = _bench.time_rank_one(200, 50)
    assert wall.shape == (50,)
    t = _bench.time_rank_one(200, 50, 0.001, thread_cpu=True)
    assert t.shape == (50, 2) and np.all(t > 0)
    assert np.all(t[:, 1] <= t[:, 0] + 2e-5)  # the two clocks' reads are a few us apart
    model = gp.IncrementalGP(gp.SEKernel([0.6] * 3, 1.0, 0.01), 40)
    X, Y = smooth_data(60, 3, 1, 27)
    u = _bench.time_update(model, X, Y, thread_cpu=True)
    assert u.shape == (60, 2) and np.all(u[:, 1] > 0) and np.all(u[:, 1] <= u[:, 0] + 2e-5)


def test_benchmark_runs_on_a_short_setting(tmp_path):
    # benchmarks/gp_bench.py --quick, so the benchmark cannot rot.
    import importlib.util
    import pathlib

    pytest.importorskip("sklearn")
    pytest.importorskip("myoctl._bench", reason="the benchmark module is built into the build tree only")
    script = pathlib.Path(__file__).resolve().parents[2] / "benchmarks" / "gp_bench.py"
    spec = importlib.util.spec_from_file_location("gp_bench", script)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    out = tmp_path / "gp.json"
    result = bench.main(["--quick", "--output", str(out)])
    assert out.exists() and [r["N"] for r in result["speed"]] == [50, 120]
    for row in result["speed"]:
        for mode in ("inverse", "cholesky"):
            assert row[mode]["add"]["median_ms"] > 0 and row[mode]["predict"]["median_ms"] > 0
    assert len(result["drift"]) == 8
    for name, d in result["drift"].items():
        assert len(d["curve"]) == 2
        if name.startswith("uniform/"):
            assert d["curve"][-1]["mean_rel_err"] < 1e-8, name
    sw = result["sliding_window"]
    # 2 scenarios x 2 modes, unpaced (blocking rebuild) and paced (blocking and background).
    assert len(sw["results"]) == 12 and sw["refactor_every"] == gp.IncrementalGPConfig().refactor_every
    assert sorted({r["refactor_lag"] for r in sw["results"].values()}) == [0, sw["paced"]["refactor_lag"]]
    for name, r in sw["results"].items():
        u = r["update"]
        assert u["n"] == r["updates"] == (sw["updates"] if r["period_s"] == 0
                                          else min(sw["updates"], sw["paced"]["updates"])), name
        assert 0 < u["median_ms"] <= u["p99_ms"] <= u["p999_ms"] <= u["max_ms"], name
        c = r["update_thread_cpu"]
        assert c["n"] == u["n"] and 0 < c["median_ms"] <= c["max_ms"], name
        assert np.isfinite(r["final_window"]["mean_rel_err"]) and np.isfinite(r["final_window"]["var_rel_err"]), name
    ref = sw["reference"]["update"]
    assert ref["n"] == min(sw["updates"], sw["paced"]["updates"]) and 0 < ref["median_ms"] <= ref["max_ms"]


def _online_models():
    """A trained IncrementalGP (each mode), LocalGPSet and SSGPR on the same data."""
    X, Y = smooth_data(400, 3, 2, 21)
    k = gp.SEKernel([0.6] * 3, 1.0, 0.01)
    models = [gp.IncrementalGP(k, 150, n_outputs=2, mode=mode) for mode in ("inverse", "cholesky")]
    models += [gp.LocalGPSet(k, max_models=8, max_points_per_model=40, n_pred=3, n_outputs=2),
               gp.SSGPR(60, k, seed=1, n_outputs=2)]
    for m in models:
        for x, y in zip(X, Y):
            m.update(x, y)
    return models


def test_four_threads_predicting_on_one_model_match_one_thread():
    # predict_batch releases the GIL: before each call had a workspace of its
    # own, the threads overwrote each other's scratch and returned wrong rows.
    Xq = np.random.default_rng(22).uniform(-1.2, 1.2, size=(3000, 3))
    for model in _online_models():
        mean, var = model.predict_batch(Xq)
        for m4, v4 in in_threads(4, lambda i: model.predict_batch(Xq)):
            assert np.array_equal(m4, mean) and np.array_equal(v4, var), model.name
        one = in_threads(4, lambda i: model.predict(Xq[i]))
        for i, p in enumerate(one):
            assert np.array_equal(p.mean, mean[i]) and p.variance == var[i], model.name


def test_predictions_never_see_a_half_written_model():
    # A writer refits between two data sets while readers predict: under the
    # object's lock every batch is entirely the one model or the other.
    XA, YA = smooth_data(120, 3, 2, 23)
    XB, YB = smooth_data(120, 3, 2, 24)
    Xq = np.random.default_rng(25).uniform(-1, 1, size=(500, 3))
    g = gp.IncrementalGP(gp.SEKernel([0.6] * 3, 1.0, 0.01), 120, n_outputs=2)
    g.fit(XB, YB)
    mean_b, _ = g.predict_batch(Xq)
    g.fit(XA, YA)
    mean_a, _ = g.predict_batch(Xq)

    def work(i):
        if i == 0:
            for r in range(20):
                g.fit(*((XB, YB) if r % 2 == 0 else (XA, YA)))
            return None
        return [g.predict_batch(Xq)[0] for _ in range(20)]

    for batches in in_threads(4, work)[1:]:
        for m in batches:
            assert np.array_equal(m, mean_a) or np.array_equal(m, mean_b)


def test_local_model_view_is_read_only():
    X, Y = smooth_data(200, 2, 1, 26)
    s = gp.LocalGPSet(gp.SEKernel([0.5, 0.5], 1.0, 0.01), max_models=4, max_points_per_model=30)
    for x, y in zip(X, Y):
        s.update(x, y)
    view = s.model(0)
    assert isinstance(view, gp.IncrementalGPView)
    centre = s.centre(0)
    for call in (lambda: view.fit(X[:5], Y[:5]), lambda: view.update(X[0], Y[0]),
                 lambda: view.add(X[0], Y[0]), lambda: view.replace(0, X[0], Y[0]),
                 lambda: view.remove(0), lambda: view.refactor()):
        with pytest.raises(AttributeError):
            call()
    assert np.array_equal(s.centre(0), centre)
    # The reads work and agree with the set's model; the view keeps the set alive.
    assert len(view) == view.size and view.X.shape == (view.size, 2)
    np.testing.assert_allclose(view.X.mean(axis=0), centre, rtol=1e-12)
    m, v = view.predict(X[0])
    assert np.array_equal(view.predict_batch(X[:1])[0][0], m)
    del s
    assert view.predict(X[0]).variance == v
    with pytest.raises(ValueError, match="k"):
        gp.LocalGPSet(gp.SEKernel([0.5, 0.5], 1.0, 0.01)).model(0)


def test_kernel_calls_check_the_input_dimension():
    # These read past the end of the inputs (a segfault for 0 or 10^6 rows,
    # garbage otherwise) before every kernel entry checked its dimensions.
    se = gp.SEKernel(np.ones(2))
    for bad in (np.zeros((0, 5)), np.ones((10**6, 1)), np.ones((3, 3))):
        with pytest.raises(ValueError, match=rf"X columns.*expected 2, got {bad.shape[1]}"):
            se(bad)
        with pytest.raises(ValueError, match=r"columns.*expected 2"):
            se(np.ones((2, 2)), bad)
    with pytest.raises(ValueError, match=r"x.*expected 2, got 1"):
        se.closeness(np.ones(1), np.ones(3))
    with pytest.raises(ValueError, match=r"z.*expected 2, got 3"):
        se.closeness(np.ones(2), np.ones(3))
    lin = gp.LinearKernel()
    with pytest.raises(ValueError, match=r"B columns.*expected 2, got 5"):
        lin(np.ones((1, 2)), np.ones((1, 5)))
    with pytest.raises(ValueError, match=r"z.*expected 2, got 5"):
        lin.closeness(np.ones(2), np.ones(5))
    with pytest.raises(ValueError, match=r"X.*"):
        se.cross(np.ones(2), np.ones((4, 3)))


def test_kmeans_subset_of_huge_inputs_is_valid():
    # |x| >~ 1e154 overflowed the squared distances and indexed row -1.
    rng = np.random.default_rng(27)
    X = np.concatenate([rng.uniform(-1, 1, (20, 2)) + 10, rng.uniform(-1, 1, (20, 2)) - 10])
    for scale in (1e154, 1e250):
        idx = gp.select_subset(X * scale, 2, "kmeans", seed=3)
        assert sorted(set(idx // 20)) == [0, 1]


def test_local_gp_set_config_nests_the_local_models_config_with_the_struct_defaults():
    c = gp.LocalGPSetConfig()
    assert isinstance(c.model, gp.IncrementalGPConfig)
    assert not hasattr(c, "max_points_per_model") and not hasattr(c, "mode")
    assert (c.max_models, c.min_closeness, c.n_pred) == (25, 0.5, 2)
    m = c.model
    assert (m.max_points, m.n_outputs, m.n_inputs, m.mode, m.drop) == (200, 1, 0, "inverse", "oldest")
    assert (m.refactor_every, m.check_tolerance, m.variance_floor) == (1000, 1e-6, 1e-12)
    c.model.mode = "cholesky"  # the nested config is set in place
    assert c.model.mode == "cholesky"
    with pytest.raises(ValueError, match="drop"):
        c.model.drop = "newest"
    # The keyword constructors' defaults are the structs'; a config builds the same model.
    k = gp.SEKernel([0.5, 0.5], 1.0, 0.01)
    X, Y = smooth_data(150, 2, 1, 28)
    c.model.max_points = 20
    a, b = gp.LocalGPSet(k, c), gp.LocalGPSet(k, max_points_per_model=20, mode="cholesky")
    for x, y in zip(X, Y):
        a.update(x, y)
        b.update(x, y)
    assert a.n_models == b.n_models and a.model(0).mode == "cholesky" and a.model(0).max_points == 20
    assert np.array_equal(a.predict_batch(X)[0], b.predict_batch(X)[0])
    g = gp.IncrementalGP(k, gp.IncrementalGPConfig())
    assert (g.max_points, g.mode, g.drop) == (500, "inverse", "oldest")


@pytest.mark.parametrize("mode", ["inverse", "cholesky"])
def test_a_background_rebuild_swaps_in_what_a_blocking_one_holds(mode, tmp_path):
    # refactor_lag > 0: the rebuild runs in a worker thread; once swapped in,
    # the model predicts exactly as one that rebuilt inside the update.
    rng = np.random.default_rng(4)
    k = gp.SEKernel(np.full(3, 0.8), 1.0, 1e-3)
    opts = dict(max_points=40, n_outputs=2, mode=mode, refactor_every=15, check_tolerance=1e300)
    bg, blocking = gp.IncrementalGP(k, refactor_lag=5, **opts), gp.IncrementalGP(k, **opts)
    assert (bg.refactor_lag, blocking.refactor_lag) == (5, 0)
    Xq = rng.uniform(-1, 1, (10, 3))
    swaps, was_pending = 0, False
    for t in range(200):
        x = rng.uniform(-1, 1, 3)
        y = np.array([np.sin(2 * x[0]), x[1] * x[2]])
        bg.update(x, y)
        blocking.update(x, y)
        if bg.refactor_pending:
            was_pending = True
        elif was_pending:
            was_pending, swaps = False, swaps + 1
            assert bg.n_refactors == blocking.n_refactors
            for a, b in zip(bg.predict_batch(Xq), blocking.predict_batch(Xq)):
                np.testing.assert_array_equal(a, b)
    assert swaps >= 10
    assert bg.refactor_wait_seconds >= 0.0 and blocking.refactor_wait_seconds == 0.0
    # The lag is kept by archives, the config and the registry.
    bg.save(str(tmp_path / "bg.myoctl"))
    assert gp.IncrementalGP.load(str(tmp_path / "bg.myoctl")).refactor_lag == 5
    c = gp.LocalGPSetConfig()
    c.model.refactor_lag = 3
    s = gp.LocalGPSet(k, c)
    s.save(str(tmp_path / "set.myoctl"))
    assert myoctl.load_regressor(str(tmp_path / "set.myoctl")) is not None
    assert gp.IncrementalGPConfig().refactor_lag == 0
    assert myoctl.make_regressor("incremental_gp", 3, 2, refactor_lag=4, hyperparameters="given").refactor_lag == 4
    with pytest.raises(ValueError, match="refactor_lag"):
        gp.IncrementalGP(k, max_points=10, refactor_lag=-1)


def test_inverse_mode_at_low_noise_warns_and_a_1d_matrix_argument_is_explained():
    with pytest.warns(RuntimeWarning, match="cholesky"):
        gp.IncrementalGP(gp.SEKernel(np.ones(2), 1.0, 1e-7), max_points=10)
    c = gp.LocalGPSetConfig()
    with pytest.warns(RuntimeWarning, match="noise_var"):
        gp.LocalGPSet(gp.SEKernel(np.ones(2), 1.0, 1e-7), c)
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        gp.IncrementalGP(gp.SEKernel(np.ones(2), 1.0, 1e-7), max_points=10, mode="cholesky")
        gp.IncrementalGP(gp.SEKernel(np.ones(2), 1.0, 1e-2), max_points=10)
    g = gp.IncrementalGP(gp.SEKernel(np.ones(3)), 10)
    with pytest.raises(ValueError, match=r"got \(2, 1\) \(a 1-D array of length 2 is read as one column"):
        g.fit(np.ones(2), np.ones((2, 1)))


def test_mean_only_predictions_match_the_full_ones_and_a_numpy_gp():
    """predict_mean / predict_batch(return_variance=False) of every GP model:
    the means of the full prediction, which for the exact GP is a dense numpy
    solve; a local model's view has them too."""
    kernel = gp.SEKernel([0.5, 0.7], 1.2, 1e-2)
    X, Y = smooth_data(150, 2, 2, 31)
    Xq = np.random.default_rng(32).uniform(-1.2, 1.2, size=(25, 2))
    exact = gp.GaussianProcess(kernel)
    exact.fit(X, Y)
    online = [gp.IncrementalGP(kernel, 100, 2), gp.IncrementalGP(kernel, 100, 2, mode="cholesky"),
              gp.LocalGPSet(kernel, max_models=6, max_points_per_model=40, min_closeness=0.5, n_pred=2, n_outputs=2),
              gp.SSGPR(50, kernel, n_outputs=2)]
    for model in online:
        for x, y in zip(X, Y):
            model.update(x, y)
    reference, _ = exact_numpy(kernel, X, Y, Xq)
    np.testing.assert_allclose(exact.predict_batch(Xq, return_variance=False), reference, rtol=1e-8, atol=1e-10)
    for model in [exact, *online, online[2].model(0)]:
        means, _ = model.predict_batch(Xq)
        only = model.predict_batch(Xq, return_variance=False)
        assert isinstance(only, np.ndarray) and only.shape == (25, 2)
        np.testing.assert_allclose(only, means, rtol=1e-9, atol=1e-12, err_msg=type(model).__name__)
        np.testing.assert_allclose(model.predict_mean(Xq[3]), means[3], rtol=1e-9, atol=1e-12)
        with pytest.raises(ValueError, match="x"):
            model.predict_mean(np.ones(3))


def test_leave_one_out_means_match_scikit_learn_refits():
    """GaussianProcess.leave_one_out_means against N refits of scikit-learn's
    exact GP with the same fixed kernel (no optimiser, no normalisation)."""
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel

    rng = np.random.default_rng(3)
    X = rng.uniform(-1, 1, (20, 2))
    Y = np.column_stack([np.sin(2 * X[:, 0]) + X[:, 1], np.cos(X[:, 1])]) + 0.05 * rng.standard_normal((20, 2))
    g = gp.GaussianProcess(gp.SEKernel([0.7, 1.1], 1.5, 0.01))
    g.fit(X, Y)
    loo = g.leave_one_out_means(Y)
    kernel = ConstantKernel(1.5, "fixed") * RBF([0.7, 1.1], "fixed")
    for i in range(20):
        others = np.arange(20) != i
        ref = GaussianProcessRegressor(kernel, alpha=0.01, optimizer=None).fit(X[others], Y[others])
        np.testing.assert_allclose(loo[i], ref.predict(X[i:i + 1])[0], rtol=0, atol=1e-9)
    with pytest.raises(ValueError, match="T"):
        g.leave_one_out_means(np.zeros((19, 1)))
