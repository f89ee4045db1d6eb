"""myoctl.ds: Gaussian mixtures and GMR against scikit-learn and numpy."""
import threading

import numpy as np
import pytest
from sklearn.mixture import GaussianMixture as SkGaussianMixture

from myoctl import ds


def three_clusters(n, seed):
    truth = ds.GaussianMixture(
        [0.5, 0.3, 0.2],
        [[0.0, 0.0], [6.0, 1.0], [2.0, 7.0]],
        [[[1.0, 0.6], [0.6, 0.8]], [[0.5, -0.2], [-0.2, 0.4]], [[0.3, 0.0], [0.0, 1.5]]],
    )
    return truth, truth.sample(n, seed)


def test_log_density_equals_scikit_learns_for_the_same_parameters():
    truth, X = three_clusters(200, 1)
    sk = SkGaussianMixture(3, covariance_type="full")
    sk.weights_, sk.means_, sk.covariances_ = truth.weights, truth.means, truth.covariances
    sk.precisions_cholesky_ = np.linalg.cholesky(np.linalg.inv(truth.covariances))
    np.testing.assert_allclose(truth.log_density(X), sk.score_samples(X), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(truth.responsibilities(X), sk.predict_proba(X), atol=1e-12)
    assert truth.log_density(X[0]) == pytest.approx(sk.score_samples(X[:1])[0], rel=1e-12)


def test_em_reaches_scikit_learns_likelihood():
    _, X = three_clusters(1500, 2)
    ours = ds.fit_gaussian_mixture(X, ds.GaussianMixtureConfig(n_components=3, seed=3))
    sk = SkGaussianMixture(3, covariance_type="full", n_init=3, random_state=3).fit(X)
    per_sample = ours.log_likelihood(X) / len(X)
    assert per_sample == pytest.approx(sk.score(X), abs=2e-3)
    assert ours.converged
    assert np.all(np.diff(ours.history) >= -1e-10 * np.abs(ours.history[:-1]))


def test_bic_matches_scikit_learns_formula_and_picks_three():
    _, X = three_clusters(800, 4)
    sel = ds.fit_gaussian_mixture_bic(X, 5, ds.GaussianMixtureConfig(seed=4))
    assert sel.n_components == 3 and len(sel.bic) == 5
    sk = SkGaussianMixture(3, covariance_type="full")
    model = sel.model
    sk.weights_, sk.means_, sk.covariances_ = model.weights, model.means, model.covariances
    sk.precisions_cholesky_ = np.linalg.cholesky(np.linalg.inv(model.covariances))
    assert model.bic(X) == pytest.approx(sk.bic(X), rel=1e-10)
    assert model.n_parameters == sk._n_parameters()


def test_gmr_of_one_gaussian_is_the_analytic_conditional():
    rng = np.random.default_rng(5)
    A = rng.normal(size=(4, 4))
    S = A @ A.T + 0.5 * np.eye(4)
    mu = rng.normal(size=4)
    gmr = ds.GaussianMixtureRegression(ds.GaussianMixture([1.0], [mu], [S]), inputs=[0, 2], outputs=[1, 3])
    i, o = [0, 2], [1, 3]
    x = np.array([0.4, -1.2])
    gain = S[np.ix_(o, i)] @ np.linalg.inv(S[np.ix_(i, i)])
    mean, cov = gmr.predict(x, return_covariance=True)
    np.testing.assert_allclose(mean, mu[o] + gain @ (x - mu[i]), atol=1e-12)
    np.testing.assert_allclose(cov, S[np.ix_(o, o)] - gain @ S[np.ix_(i, o)], atol=1e-12)
    rows = np.stack([x, x + 1.0])
    means, covs = gmr.predict(rows, return_covariance=True)
    assert means.shape == (2, 2) and covs.shape == (2, 2, 2)
    np.testing.assert_allclose(means[0], mean)


def test_gmr_jacobian_matches_finite_differences():
    _, X = three_clusters(600, 6)
    joint = ds.fit_gaussian_mixture(X, ds.GaussianMixtureConfig(n_components=3))
    gmr = ds.GaussianMixtureRegression(joint, [0], [1])
    for x in (-1.0, 1.5, 4.0):
        mean, J = gmr.predict_with_jacobian(np.array([x]))
        h = 1e-6
        fd = (gmr.predict(np.array([x + h])) - gmr.predict(np.array([x - h]))) / (2 * h)
        np.testing.assert_allclose(J[:, 0], fd, rtol=1e-5, atol=1e-7)
        assert gmr.weights(np.array([x])).sum() == pytest.approx(1.0)


def test_degenerate_data_is_a_clear_error_or_a_regularised_model():
    with pytest.raises(ValueError, match="X: all 10 rows are equal"):
        ds.fit_gaussian_mixture(np.ones((10, 3)))
    with pytest.raises(ValueError, match="n_components"):
        ds.fit_gaussian_mixture(np.repeat([[0.0, 1.0], [1.0, 0.0]], 5, axis=0), ds.GaussianMixtureConfig(n_components=3))
    few = np.random.default_rng(7).normal(size=(3, 5))  # fewer rows than dimensions
    g = ds.fit_gaussian_mixture(few, ds.GaussianMixtureConfig(n_components=2))
    assert np.all(np.isfinite(g.covariances))
    assert np.all(np.linalg.eigvalsh(g.covariances) > 0)
    with pytest.raises(ValueError, match="covariance_floor"):
        ds.GaussianMixtureConfig(covariance_floor=0.0)
    with pytest.raises(ValueError, match="x"):
        g.log_density(np.full(5, np.nan))
    with pytest.raises(ValueError, match="also an input"):
        ds.GaussianMixtureRegression(g, [0, 1], [1])


def test_save_load_round_trip_and_corruption(tmp_path):
    _, X = three_clusters(300, 8)
    g = ds.fit_gaussian_mixture(X, ds.GaussianMixtureConfig(n_components=3))
    path = str(tmp_path / "gmm.bin")
    g.save(path)
    back = ds.GaussianMixture.load(path)
    np.testing.assert_array_equal(back.covariances, g.covariances)
    assert back.history == g.history
    data = bytearray(open(path, "rb").read())
    data[len(data) // 2] ^= 0x10
    open(path, "wb").write(bytes(data))
    with pytest.raises(ValueError):
        ds.GaussianMixture.load(path)


def test_one_model_serves_several_threads():
    _, X = three_clusters(400, 9)
    gmr = ds.GaussianMixtureRegression(ds.fit_gaussian_mixture(X, ds.GaussianMixtureConfig(n_components=3)), [0], [1])
    queries = np.linspace(-2, 8, 200)[:, None]
    expected = gmr.predict(queries)
    results = [None] * 4

    def work(i):
        results[i] = np.stack([gmr.predict(q) for q in queries])

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, expected)


def test_reaching_modulation_blends_and_converges():
    r = ds.ReachingModulation(np.full(4, 0.5), np.ones(2))
    assert r.gamma == 1.0 and r.config.alpha == pytest.approx(0.12)
    J = np.array([[0.3, 0.2, 0.1, 0.05], [0.0, 0.25, 0.2, 0.1]])
    theta, goal, xd = np.full(4, 0.3), np.zeros(4), np.array([0.01, -0.02])
    out = r.step(theta, np.zeros(4), goal, xd, J)
    # gamma = 1: the task model leads (up to the min_joint_weight damping)
    assert np.linalg.norm(J @ out - xd) < 0.02 * np.linalg.norm(xd)
    theta_d = out
    for _ in range(1500):
        theta_d = r.step(theta, theta_d, goal, np.zeros(2), J)
        theta = theta + theta_d
    np.testing.assert_allclose(theta, goal, atol=1e-3)
    assert r.gamma < 1e-5
    with pytest.raises(ValueError, match="J_x_theta"):
        r.step(theta, theta_d, goal, np.zeros(2), J.T)
    with pytest.raises(ValueError, match="alpha_gamma"):
        ds.ReachingModulationConfig(alpha_gamma=2.0)


def test_acceleration_task_model_integrates_one_step():
    rng = np.random.default_rng(10)
    x, xd = rng.uniform(-0.3, 0.3, (500, 2)), rng.uniform(-0.02, 0.02, (500, 2))
    xdd = -0.02 * x - 0.3 * xd
    joint = ds.fit_gaussian_mixture(np.hstack([x, xd, xdd]))
    model = ds.TaskModel(joint, ds.TaskModelKind.ACCELERATION, 2)
    q, qd = np.array([0.1, -0.2]), np.array([0.01, 0.0])
    np.testing.assert_allclose(model.velocity(0.0, q, qd), qd + (-0.02 * q - 0.3 * qd), atol=1e-6)
    with pytest.raises(ValueError, match="joint: a velocity model"):
        ds.TaskModel(joint, ds.TaskModelKind.VELOCITY, 2)


def test_em_does_not_depend_on_the_units_of_each_dimension():
    # Time in steps beside velocities in m per step: a dimension whose spread is tiny next to another's is
    # still data. The fit in other units is the same fit (weights, responsibilities; the log-likelihood
    # shifted by N sum log s). Before the fix, dimensions with 1e-6 of the largest variance were taken as
    # constant, and EM collapsed onto one component.
    rng = np.random.default_rng(0)
    t = np.tile(np.arange(200.0), 5)
    v = np.column_stack([np.sin(t / 30.0), np.cos(t / 50.0)]) * 1e-4 + rng.normal(0, 1e-6, (len(t), 2))
    X = np.column_stack([t, v])
    s = np.array([1e-2, 1e4, 1e4])  # X * s: all three of unit order
    cfg = ds.GaussianMixtureConfig(n_components=4, seed=1)
    a, b = ds.fit_gaussian_mixture(X, cfg), ds.fit_gaussian_mixture(X * s, cfg)
    np.testing.assert_allclose(a.weights, b.weights, atol=1e-6)
    assert a.weights.min() > 0.05
    np.testing.assert_allclose(a.responsibilities(X), b.responsibilities(X * s), atol=1e-6)
    np.testing.assert_allclose(a.log_likelihood(X) - len(X) * np.log(s).sum(), b.log_likelihood(X * s),
                               rtol=1e-7)


def numpy_em_from_labels(X, labels, K, floor, iterations):
    """The reference: EM on the MAP objective (gaussian_mixture.h's floor, Psi = floor (N / K) diag(var)) from
    a hard assignment, in plain numpy."""
    N, D = X.shape
    psi = floor * (N / K) * np.diag(X.var(axis=0))
    R = np.eye(K)[labels]
    for _ in range(iterations):
        nk = R.sum(axis=0)
        means = R.T @ X / nk[:, None]
        covs = np.array([((R[:, k, None] * (X - means[k])).T @ (X - means[k]) + psi) / nk[k] for k in range(K)])
        logp = np.column_stack([
            np.log(nk[k] / N) - 0.5 * np.einsum("nd,de,ne->n", X - means[k], np.linalg.inv(covs[k]), X - means[k])
            - 0.5 * np.linalg.slogdet(2 * np.pi * covs[k])[1] for k in range(K)])
        R = np.exp(logp - logp.max(axis=1, keepdims=True))
        R /= R.sum(axis=1, keepdims=True)
    return nk / N, means, covs


def test_the_time_based_start_is_em_from_the_slices_of_the_motions():
    # Two demonstrations of one curve (time in steps, position in m): the components start as slices of time.
    rng = np.random.default_rng(5)
    t = np.arange(0.0, 200.0)
    X = np.vstack([np.column_stack([t, 0.1 * np.sin(t / 40.0) + 0.003 * rng.standard_normal(len(t))])
                   for _ in range(2)])
    progress = np.tile(t / t[-1], 2)
    K, floor = 4, 1e-3
    cfg = ds.GaussianMixtureConfig(n_components=K, covariance_floor=floor, tolerance=0.0, max_iterations=30)
    ours = ds.fit_gaussian_mixture_by_progress(X, progress, cfg)
    labels = np.minimum((progress * K).astype(int), K - 1)
    weights, means, covs = numpy_em_from_labels(X, labels, K, floor, 31)  # the first M-step and 30 iterations
    np.testing.assert_allclose(ours.means, means, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(ours.weights, weights, rtol=1e-7)
    np.testing.assert_allclose(ours.covariances, covs, rtol=1e-6, atol=1e-12)
    assert np.all(np.diff(ours.means[:, 0]) > 0)  # component k stays the k-th stretch of time
    sel = ds.fit_gaussian_mixture_bic(X, 5, cfg, progress=progress)
    assert sel.model.n_components == sel.n_components
    with pytest.raises(ValueError, match="progress"):
        ds.fit_gaussian_mixture_by_progress(X, progress[:10], cfg)
    with pytest.raises(ValueError, match="progress"):
        ds.fit_gaussian_mixture_bic(X, 2, cfg, progress=progress + 1.0)
