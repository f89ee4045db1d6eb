"""myoctl.reservoir against plain references (numpy, scipy, scikit-learn)."""
import threading
import time

import numpy as np
import pytest
from scipy.linalg import subspace_angles

from myoctl import _core, reservoir
from myoctl.reservoir import (
    PCESN,
    BayesianLinearRegression,
    EchoStateNetwork,
    HebbianPCA,
    RidgeReadout,
)


def narma10(drive):
    """NARMA-10 driven by `drive` (T,): y(t+1) = 0.3 y(t) + 0.05 y(t) sum_{i<10} y(t-i)
    + 1.5 drive(t-9) drive(t) + 0.1. Returns y (T+1,)."""
    y = np.zeros(len(drive) + 1)
    for t in range(9, len(drive)):
        y[t + 1] = 0.3 * y[t] + 0.05 * y[t] * y[t - 9 : t + 1].sum() + 1.5 * drive[t - 9] * drive[t] + 0.1
    return y


def nmse(prediction, target):
    """Mean squared error over the (population) variance of the targets."""
    return float(np.mean((prediction - target) ** 2) / np.var(target))


# --- EchoStateNetwork ---------------------------------------------------------


@pytest.mark.parametrize("n_units", [150, 450])  # dense eigenvalues / Arnoldi at construction
@pytest.mark.parametrize("alpha", [0.7, 1.25])
def test_reservoir_spectral_radius_equals_the_requested_value(n_units, alpha):
    esn = EchoStateNetwork(3, n_units, spectral_radius=alpha, sparsity=0.03, seed=4)
    W = esn.recurrent_weights
    assert W.shape == (n_units, n_units)
    per_unit = max(1, int(np.floor(0.03 * n_units + 0.5)))  # rounded half away from zero
    assert np.count_nonzero(W) == esn.n_connections == n_units * per_unit
    radius = np.abs(np.linalg.eigvals(W)).max()
    assert radius == pytest.approx(alpha, rel=1e-6)
    assert reservoir.spectral_radius(W, "arnoldi") == pytest.approx(radius, rel=1e-9)
    if n_units <= 150:
        assert reservoir.spectral_radius(W, "dense") == pytest.approx(radius, rel=1e-10)


def test_two_initial_states_driven_by_the_same_input_converge():
    rng = np.random.default_rng(0)
    a = EchoStateNetwork(2, 300, spectral_radius=0.7, sparsity=0.05, seed=1)
    b = EchoStateNetwork(2, 300, spectral_radius=0.7, sparsity=0.05, seed=1)
    a.state = rng.uniform(-1, 1, 300)
    b.state = rng.uniform(-1, 1, 300)
    d0 = np.linalg.norm(a.state - b.state)
    U = rng.uniform(-1, 1, (300, 2))
    distance = np.linalg.norm(a.run(U) - b.run(U), axis=1) / d0
    assert distance[-1] < 1e-6
    first = int(np.argmax(distance < 1e-6))
    assert 0 < first < 300


@pytest.mark.parametrize("activation", ["tanh", "fermi"])
def test_step_follows_the_leaky_update_with_feedback_and_bias(activation):
    esn = EchoStateNetwork(3, 40, spectral_radius=0.9, input_scale=0.5, sparsity=0.2, leak_rate=0.4,
                           activation=activation, feedback=2, feedback_scale=0.3, bias_scale=0.1, seed=2)
    rng = np.random.default_rng(1)
    x0 = rng.uniform(-0.5, 0.5, 40)
    esn.state = x0
    u, y = rng.normal(size=3), rng.normal(size=2)
    z = esn.recurrent_weights @ x0 + esn.input_weights @ u + esn.feedback_weights @ y + esn.bias
    f = np.tanh(z) if activation == "tanh" else 1.0 / (1.0 + np.exp(-z))
    np.testing.assert_allclose(esn.step(u, y), 0.6 * x0 + 0.4 * f, rtol=0, atol=1e-14)


def test_run_equals_repeated_steps_and_warmup_keeps_the_last_state():
    U = np.random.default_rng(2).normal(size=(30, 3))
    F = np.random.default_rng(3).normal(size=(30, 1))
    a, b, c = (EchoStateNetwork(3, 50, feedback=1, seed=5) for _ in range(3))
    states = a.run(U, F)
    assert states.shape == (30, 50) and states.dtype == np.float64
    steps = np.array([b.step(u, f) for u, f in zip(U, F)])
    np.testing.assert_array_equal(states, steps)
    c.warmup(U, F)
    np.testing.assert_array_equal(c.state, b.state)
    c.reset()
    assert not c.state.any()


def test_same_seed_same_network():
    a, b, c = EchoStateNetwork(2, 80, seed=3), EchoStateNetwork(2, 80, seed=3), EchoStateNetwork(2, 80, seed=4)
    np.testing.assert_array_equal(a.recurrent_weights, b.recurrent_weights)
    np.testing.assert_array_equal(a.input_weights, b.input_weights)
    assert not np.array_equal(a.recurrent_weights, c.recurrent_weights)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(sparsity=0.0), "sparsity"),
        (dict(sparsity=1.5), "sparsity"),
        (dict(spectral_radius=0.0), "spectral_radius"),
        (dict(spectral_radius=-0.5), "spectral_radius"),
        (dict(leak_rate=0.0), "leak_rate"),
        (dict(activation="relu"), "activation"),
        (dict(input_scale=float("nan")), "input_scale"),
    ],
)
def test_bad_reservoir_parameters_raise_value_error_naming_them(kwargs, name):
    with pytest.raises(ValueError, match=f"^{name}:"):
        EchoStateNetwork(2, 20, **kwargs)


def test_bad_reservoir_input_is_rejected_and_leaves_the_state_unchanged():
    esn = EchoStateNetwork(2, 20, seed=1)
    esn.step(np.ones(2))
    before = esn.state
    with pytest.raises(ValueError, match=r"u: must be finite, found nan at index 1"):
        esn.step(np.array([0.0, np.nan]))
    with pytest.raises(ValueError, match=r"u: wrong size: expected 2, got 3"):
        esn.step(np.ones(3))
    with pytest.raises(ValueError, match=r"^U:"):
        esn.run(np.full((4, 2), np.inf))
    with pytest.raises(ValueError, match=r"^feedback:"):
        EchoStateNetwork(2, 20, feedback=1).step(np.ones(2))
    np.testing.assert_array_equal(esn.state, before)


# --- HebbianPCA -----------------------------------------------------------------


def test_hebbian_pca_finds_the_top_eigenvectors_of_correlated_gaussian_data():
    rng = np.random.default_rng(7)
    D, K = 10, 3
    Q, _ = np.linalg.qr(rng.normal(size=(D, D)))
    scales = np.sqrt(np.array([5.0, 3.0, 2.0, 0.4, 0.35, 0.3, 0.25, 0.2, 0.15, 0.1]))
    U = rng.normal(size=(30000, D)) * scales @ Q.T + np.linspace(-2, 2, D)
    pca = HebbianPCA(D, K, learning_rate=0.01, decay=1e-3, seed=3)
    out = pca.update_sequence(U)
    assert out.shape == (30000, K)
    evals, evecs = np.linalg.eigh(np.cov(U, rowvar=False))
    top = evecs[:, ::-1][:, :K]  # (D, K), decreasing eigenvalue
    angles = subspace_angles(pca.weights.T, top)
    assert np.cos(angles).min() > 0.99
    for i in range(K):  # each row is one eigenvector, in order, of unit length
        w = pca.weights[i]
        assert abs(w @ top[:, i]) / np.linalg.norm(w) > 0.98
        assert np.linalg.norm(w) == pytest.approx(1.0, abs=0.05)
    np.testing.assert_allclose(pca.mean, U.mean(axis=0), atol=1e-9)
    u = U[-1]
    np.testing.assert_allclose(pca.transform(u), pca.weights @ (u - pca.mean), atol=1e-12)
    np.testing.assert_allclose(pca.transform_sequence(U[:5]), (U[:5] - pca.mean) @ pca.weights.T, atol=1e-12)


def test_hebbian_pca_bad_arguments():
    with pytest.raises(ValueError, match="^n_components:"):
        HebbianPCA(3, 4)
    with pytest.raises(ValueError, match="^learning_rate:"):
        HebbianPCA(3, 2, learning_rate=0.0)
    pca = HebbianPCA(3, 2)
    with pytest.raises(ValueError, match="^u:"):
        pca.update(np.array([1.0, np.inf, 0.0]))
    assert pca.n_updates == 0


# --- BayesianLinearRegression --------------------------------------------------


def batch_posterior(C, Y, prior_var, noise_var):
    precision = np.eye(C.shape[1]) / prior_var + C.T @ C / noise_var
    S = np.linalg.inv(precision)
    return S @ C.T @ Y / noise_var, S


def test_recursive_bayesian_regression_equals_the_batch_posterior():
    rng = np.random.default_rng(3)
    F, O, N = 15, 4, 400
    C = rng.normal(size=(N, F))
    Y = C @ rng.normal(size=(F, O)) + 0.1 * rng.normal(size=(N, O))
    blr = BayesianLinearRegression(F, O, prior_var=3.0, noise_var=0.02)
    means, variances = blr.update_sequence(C, Y)
    M, S = batch_posterior(C, Y, 3.0, 0.02)
    assert np.linalg.norm(blr.weights - M) / np.linalg.norm(M) < 1e-8
    assert np.linalg.norm(blr.covariance - S) / np.linalg.norm(S) < 1e-8
    # The prior prediction for sample t is the posterior after t - 1 samples.
    M9, S9 = batch_posterior(C[:9], Y[:9], 3.0, 0.02)
    np.testing.assert_allclose(means[9], C[9] @ M9, rtol=1e-9)
    assert variances[9] == pytest.approx(0.02 + C[9] @ S9 @ C[9], rel=1e-9)
    c = rng.normal(size=F)
    mean, variance = blr.predict(c)
    np.testing.assert_allclose(mean, c @ M, rtol=1e-8)
    assert variance == pytest.approx(0.02 + c @ S @ c, rel=1e-8)
    np.testing.assert_allclose(blr.predict_mean(c), mean, rtol=1e-14)


def test_forgetting_tracks_a_switched_target():
    rng = np.random.default_rng(4)
    w1, w2 = np.array([1.0, -2.0, 0.5, 3.0]), np.array([-1.0, 1.0, 2.0, -0.5])
    C = rng.normal(size=(2000, 4))
    y = np.where(np.arange(2000) < 1000, C @ w1, C @ w2) + 0.05 * rng.normal(size=2000)
    forgetful = BayesianLinearRegression(4, 1, noise_var=0.01, forgetting=0.98)
    plain = BayesianLinearRegression(4, 1, noise_var=0.01)
    prior_f, _ = forgetful.update_sequence(C, y[:, None])
    prior_p, _ = plain.update_sequence(C, y[:, None])
    assert np.linalg.norm(forgetful.weights[:, 0] - w2) < 0.05
    assert np.linalg.norm(plain.weights[:, 0] - w2) > 1.0
    late = slice(1200, 2000)  # online error once the forgetting model has re-converged
    assert nmse(prior_f[late, 0], y[late]) < 0.01 < nmse(prior_p[late, 0], y[late])


def test_bayesian_regression_rejects_non_finite_samples():
    blr = BayesianLinearRegression(3, 1)
    blr.update(np.ones(3), np.ones(1))
    M = blr.weights
    with pytest.raises(ValueError, match=r"y: must be finite, found nan at index 0"):
        blr.update(np.ones(3), np.array([np.nan]))
    with pytest.raises(ValueError, match="^c:"):
        blr.update(np.ones(4), np.ones(1))
    with pytest.raises(ValueError, match="^forgetting:"):
        BayesianLinearRegression(3, 1, forgetting=0.0)
    np.testing.assert_array_equal(blr.weights, M)
    assert blr.n_updates == 1


# --- RidgeReadout ----------------------------------------------------------------


def test_ridge_readout_matches_scikit_learn():
    sklearn = pytest.importorskip("sklearn.linear_model")
    rng = np.random.default_rng(5)
    X = rng.normal(size=(300, 20)) + 1.5
    Y = X @ rng.normal(size=(20, 3)) + 4.0 + 0.1 * rng.normal(size=(300, 3))
    ridge = RidgeReadout(20, 3, ridge=0.5)
    ridge.fit(X, Y)
    reference = sklearn.Ridge(alpha=0.5, fit_intercept=True, solver="cholesky").fit(X, Y)
    np.testing.assert_allclose(ridge.weights, reference.coef_.T, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(ridge.intercept, reference.intercept_, rtol=1e-8)
    np.testing.assert_allclose(ridge.predict(X[:7]), reference.predict(X[:7]), rtol=1e-8)


def test_ridge_readout_predict_before_fit_raises_not_fitted():
    ridge = RidgeReadout(3, 1)
    with pytest.raises(_core.StateError, match="not fitted"):
        ridge.predict(np.ones((2, 3)))


# --- PCESN -------------------------------------------------------------------------


def test_pcesn_learns_narma10_to_nmse_below_five_percent():
    """4000 predict-then-learn steps, then 1000 free-running predictions."""
    rng = np.random.default_rng(11)
    u = rng.uniform(0.0, 0.5, 5200)
    y = narma10(u)
    model = PCESN(1, 1, n_units=200, input_scale=0.5, sparsity=0.05, feedback_scale=0.1, noise_var=1e-4, seed=1)
    model.update_sequence(u[10:4200, None], y[11:4201, None])
    prediction = model.predict_sequence(u[4200:, None])
    assert prediction.shape == (1000, 1)
    score = nmse(prediction[:, 0], y[4201:])
    assert score < 0.05, score


def correlated_inputs_online_nmse(n_components, seed):
    """20 noisy, correlated observations of 3 latent inputs; the target is a
    NARMA-10 system of two of them. Online (prequential) nMSE, second half."""
    rng = np.random.default_rng(seed)
    T, D = 5000, 20
    A = rng.normal(size=(D, 3))
    Z = rng.uniform(0.0, 0.5, (T, 3))
    y = narma10(0.5 * (Z[:, 0] + Z[:, 1]))
    y[2:] += 0.2 * Z[1:, 2] * Z[:-1, 2]
    X = 2.0 * (Z - 0.25) @ A.T + 0.5 * rng.normal(size=(T, D))
    model = PCESN(D, 1, n_components=n_components, n_units=200, input_scale=0.1, sparsity=0.02,
                  pca_learning_rate=1e-2, noise_var=1e-4, seed=seed)
    prior, _ = model.update_sequence(X[10:], y[11:, None])
    half = (T - 10) // 2
    return nmse(prior[half:, 0], y[11 + half :])


@pytest.mark.parametrize("seed", [1, 2])
def test_pca_layer_lowers_the_online_error_on_correlated_inputs(seed):
    """The paper's Fig. 3 comparison: the same network with and without the layer."""
    with_layer = correlated_inputs_online_nmse(3, seed)
    without = correlated_inputs_online_nmse(0, seed)
    assert with_layer < 0.85 * without, (with_layer, without)


def test_pcesn_update_is_predict_then_learn(tmp_path):
    rng = np.random.default_rng(6)
    model = PCESN(4, 2, n_components=2, n_units=50, feedback_scale=0.2, seed=3)
    model.update_sequence(rng.normal(size=(20, 4)), rng.normal(size=(20, 2)))
    model.save(str(tmp_path / "m.bin"))
    twin = PCESN.load(str(tmp_path / "m.bin"))
    u, y = rng.normal(size=4), rng.normal(size=2)
    prior = model.update(u, y)
    predicted = twin.predict(u)
    np.testing.assert_array_equal(prior.mean, predicted.mean)
    assert prior.variance == predicted.variance
    np.testing.assert_array_equal(model.fed_back_output, y)
    np.testing.assert_array_equal(twin.fed_back_output, predicted.mean)
    assert model.features.shape == (model.n_features,) == (50 + 2 + 1,)
    assert model.features[-1] == 1.0


def test_save_load_round_trip_gives_identical_outputs(tmp_path):
    rng = np.random.default_rng(8)
    U, Y = rng.normal(size=(200, 5)), rng.normal(size=(200, 2))
    model = PCESN(5, 2, n_components=3, n_units=80, seed=2)
    model.update_sequence(U[:100], Y[:100])
    path = str(tmp_path / "pcesn.bin")
    model.save(path)
    loaded = _core.load_regressor(path)  # the registry returns the concrete class
    assert isinstance(loaded, PCESN) and loaded.name == "pcesn"
    a, va = model.update_sequence(U[100:150], Y[100:150])
    b, vb = loaded.update_sequence(U[100:150], Y[100:150])
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(va, vb)
    np.testing.assert_array_equal(model.predict_sequence(U[150:]), loaded.predict_sequence(U[150:]))

    esn = EchoStateNetwork(5, 60, feedback=2, leak_rate=0.5, seed=1)
    esn.run(U[:10], Y[:10])
    esn.save(path)
    esn2 = EchoStateNetwork.load(path)
    np.testing.assert_array_equal(esn.run(U[10:20], Y[10:20]), esn2.run(U[10:20], Y[10:20]))

    pca = HebbianPCA(5, 2, seed=1)
    pca.update_sequence(U[:50])
    pca.save(path)
    np.testing.assert_array_equal(pca.update_sequence(U[50:60]), HebbianPCA.load(path).update_sequence(U[50:60]))

    blr = BayesianLinearRegression(5, 2, forgetting=0.99)
    blr.update_sequence(U[:50], Y[:50])
    blr.save(path)
    blr2 = BayesianLinearRegression.load(path)
    np.testing.assert_array_equal(blr.covariance, blr2.covariance)
    np.testing.assert_array_equal(blr.predict_sequence(U[50:])[0], blr2.predict_sequence(U[50:])[0])

    ridge = RidgeReadout(5, 2)
    ridge.fit(U, Y)
    ridge.save(path)
    np.testing.assert_array_equal(ridge.predict(U), RidgeReadout.load(path).predict(U))

    with pytest.raises(ValueError, match="holds a RidgeReadout, expected a PCESN"):
        PCESN.load(path)


def test_pcesn_bad_input_raises_value_error_and_changes_nothing(tmp_path):
    model = PCESN(3, 2, n_components=2, n_units=30, seed=1)
    model.update(np.ones(3), np.ones(2))
    model.save(str(tmp_path / "before.bin"))
    with pytest.raises(ValueError, match=r"y: must be finite, found nan at index 1"):
        model.update(np.ones(3), np.array([0.0, np.nan]))
    with pytest.raises(ValueError, match=r"u: wrong size: expected 3, got 2"):
        model.predict(np.ones(2))
    with pytest.raises(ValueError, match="^Y:"):
        model.update_sequence(np.ones((4, 3)), np.full((4, 2), np.inf))
    before = PCESN.load(str(tmp_path / "before.bin"))
    np.testing.assert_array_equal(model.predict_mean(np.ones(3)), before.predict_mean(np.ones(3)))
    for kwargs, name in [(dict(n_components=4), "n_components"), (dict(sparsity=0.0), "sparsity"),
                         (dict(spectral_radius=0.0), "spectral_radius"), (dict(noise_var=-1.0), "noise_var"),
                         (dict(pca_learning_rate=0.0), "pca_learning_rate")]:
        with pytest.raises(ValueError, match=f"^{name}:"):
            PCESN(3, 2, n_units=20, **kwargs)


def test_pcesn_and_bayesian_regression_are_registered_online_regressors():
    names = _core.registered_regressors()
    assert "pcesn" in names and "bayesian_linear_regression" in names
    model = _core.make_regressor("pcesn", 4, 2, n_units=40, n_components=2, seed=1)
    assert isinstance(model, PCESN) and model.n_features == 43
    blr = _core.make_regressor("bayesian_linear_regression", 4, 2, noise_var=0.1)
    assert isinstance(blr, BayesianLinearRegression)
    blr.update(np.ones(4), np.ones(2))
    assert blr.predict(np.ones(4)).mean.shape == (2,)
    with pytest.raises(ValueError, match="unknown option 'units'"):
        _core.make_regressor("pcesn", 4, 2, units=40)


def test_the_online_esn_is_registered_and_loads_back_as_itself(tmp_path):
    """make_regressor("esn"): an online ESN with a Bayesian readout (a PC-ESN
    without its PCA layer) under its own name."""
    model = _core.make_regressor("esn", 4, 2, n_units=40, feedback_scale=0.0, seed=2)
    assert isinstance(model, PCESN) and model.name == "esn" and model.pca is None and model.n_features == 45
    rng = np.random.default_rng(3)
    model.update_sequence(rng.normal(size=(30, 4)), rng.normal(size=(30, 2)))
    model.save(str(tmp_path / "esn.bin"))
    loaded = _core.load_regressor(str(tmp_path / "esn.bin"))
    assert loaded.name == "esn" and PCESN.load(str(tmp_path / "esn.bin")).name == "esn"
    u = rng.normal(size=4)
    np.testing.assert_array_equal(loaded.predict(u).mean, model.predict(u).mean)
    with pytest.raises(ValueError, match="esn: unknown option 'n_components'"):
        _core.make_regressor("esn", 4, 2, n_components=2)


def test_sequence_calls_release_the_gil():
    model = PCESN(21, 7, n_components=10, n_units=400, seed=1)
    U = np.random.default_rng(0).normal(size=(3000, 21))
    counter = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            counter[0] += 1

    thread = threading.Thread(target=spin)
    thread.start()
    time.sleep(0.05)
    start = counter[0]
    t0 = time.perf_counter()
    model.predict_sequence(U)
    elapsed = time.perf_counter() - t0
    during = counter[0] - start
    stop.set()
    thread.join()
    # With the GIL held the spinning thread could not run at all during the call.
    assert elapsed > 0.01 and during > 1000, (elapsed, during)


def test_update_sequence_is_all_or_nothing(tmp_path):
    rng = np.random.default_rng(3)
    U, Y = rng.normal(size=(8, 3)), rng.normal(size=(8, 2))
    U_bad = U.copy()
    U_bad[5] = 1e200  # finite: past the up-front check, rejected while learned
    pcesn = PCESN(3, 2, n_components=2, n_units=30, seed=1)
    pcesn.update_sequence(U, Y)
    pcesn.save(str(tmp_path / "before.bin"))
    with pytest.raises(ValueError, match=r"^row 5 of 8: u: too large.*no row learned"):
        pcesn.update_sequence(U_bad, Y)
    before = PCESN.load(str(tmp_path / "before.bin"))
    np.testing.assert_array_equal(pcesn.readout.weights, before.readout.weights)
    np.testing.assert_array_equal(pcesn.reservoir.state, before.reservoir.state)
    np.testing.assert_array_equal(pcesn.update_sequence(U, Y)[0], before.update_sequence(U, Y)[0])

    blr = BayesianLinearRegression(3, 2, forgetting=0.9)
    blr.update_sequence(U, Y)
    weights, n = blr.weights, blr.n_updates
    with pytest.raises(ValueError, match=r"^row 5 of 8: c: too large"):
        blr.update_sequence(U_bad, Y)
    np.testing.assert_array_equal(blr.weights, weights)
    assert blr.n_updates == n

    pca = HebbianPCA(3, 2)
    pca.update_sequence(U)
    W = pca.weights
    with pytest.raises(ValueError, match=r"^row 5 of 8: u: too large"):
        pca.update_sequence(np.vstack([U[:5], [[1e200, -1e200, 1e200]], U[6:]]))
    np.testing.assert_array_equal(pca.weights, W)
    assert pca.n_updates == 8


def test_forgetting_readout_never_winds_up_on_an_unexcited_feature():
    # Plain exponential forgetting at 0.8: the variance of the last feature
    # grew as 0.8^-t, inf (then NaN predictions) after ~3,200 updates.
    rng = np.random.default_rng(4)
    C = np.column_stack([rng.normal(size=5000), np.ones(5000), np.zeros(5000)])
    y = 2.0 * C[:, :1] - 1.0
    blr = BayesianLinearRegression(3, 1, forgetting=0.8)
    means, variances = blr.update_sequence(C, y)
    assert np.isfinite(means).all() and np.isfinite(variances).all()
    assert np.isfinite(blr.covariance).all() and np.linalg.eigvalsh(blr.covariance).max() < 10.0
    # The prior's penalty against a memory of ~5 samples: a ridge bias of ~0.3 %.
    np.testing.assert_allclose(blr.weights[:2, 0], [2.0, -1.0], atol=1e-2)
    assert blr.weights[2, 0] == 0.0
