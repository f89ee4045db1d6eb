"""The registry's hyperparameter warm-up from Python (make_regressor of the GP family and LWPR without a given
hyperparameter): phases, the swap to the model tuned up front, save/load, options, threads.

The C++ tests (tests/cpp/gp/test_warmup_tuning.cpp) cover the tuners, a failing tuner and that the fit is off the
update path; the defaults against tuned learners on the inverse-dynamics streams are measured by the inverse_dynamics
experiment's defaults_* presets (scripts/inverse_dynamics_results.sh), not asserted here."""
import threading

import numpy as np
import pytest

import myoctl
from myoctl import gp


def _stream(T=400, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(T, 3))
    Y = np.c_[np.sin(3 * X[:, 0]) * X[:, 1], np.cos(X[:, 0])] + 0.05 * rng.normal(size=(T, 2))
    return X, Y


OPTIONS = {"incremental_gp": dict(max_points=80), "local_gp_set": dict(max_points_per_model=40),
           "ssgpr": dict(n_features=30), "lwpr": dict(max_receptive_fields=30)}


@pytest.mark.parametrize("name", sorted(OPTIONS))
def test_swaps_at_a_fixed_sample_to_the_model_tuned_up_front(name, tmp_path):
    X, Y = _stream()
    warm = dict(warmup_samples=50, warmup_stride=2, warmup_lag=50, warmup_first_samples=0, **OPTIONS[name])
    if name != "lwpr":
        warm["warmup_evaluations"] = 20
    m = myoctl.make_regressor(name, 3, 2, **warm)
    assert isinstance(m, myoctl.WarmupTunedRegressor) and m.name == name
    assert (m.phase, m.current, m.tuned_options, m.warmup_samples, m.warmup_lag) == ("warming up", "provisional", {},
                                                                                  50, 50)
    with pytest.raises(myoctl.StateError, match="100 more distinct samples before the final fit"):
        m.save(str(tmp_path / "early.bin"))
    myoctl.evaluate_stream(m, X[:120], Y[:120])
    with pytest.raises(myoctl.StateError, match="tuned 30 samples from now"):
        m.save(str(tmp_path / "early.bin"))
    e = myoctl.evaluate_stream(m, X[120:], Y[120:])
    e = {"predictions": np.vstack([myoctl.evaluate_stream(myoctl.make_regressor(name, 3, 2, **warm), X[:120],
                                                          Y[:120])["predictions"], e["predictions"]])}
    assert (m.phase, m.current, m.n_updates) == ("tuned", "tuned", 400) and m.tuning_seconds > 0
    # The provisional model's predictions up to the swap, then the tuned model's, fed every sample from the start.
    # (the GP family's provisional kernel: lengthscale sqrt(D) when none is given)
    provisional = myoctl.make_regressor(name, 3, 2, hyperparameters="given", **OPTIONS[name],
                                        **({} if name == "lwpr" else {"lengthscale": np.sqrt(3)}))
    np.testing.assert_array_equal(e["predictions"][:151], myoctl.evaluate_stream(provisional, X[:151], Y[:151])["predictions"])
    tuned = myoctl.make_regressor(name, 3, 2, hyperparameters="given", **OPTIONS[name], **m.tuned_options)
    np.testing.assert_array_equal(e["predictions"][151:], myoctl.evaluate_stream(tuned, X, Y)["predictions"][151:])
    # Once tuned it saves as the tuned class.
    m.save(str(tmp_path / "tuned.bin"))
    loaded = myoctl.load_regressor(str(tmp_path / "tuned.bin"))
    assert type(loaded).__name__ == {"incremental_gp": "IncrementalGP", "local_gp_set": "LocalGPSet",
                                     "ssgpr": "SSGPR", "lwpr": "LWPR"}[name]
    np.testing.assert_array_equal(loaded.predict_mean(X[0]), m.predict_mean(X[0]))
    means, variances = m.predict_batch(X[:5])
    np.testing.assert_array_equal(means, np.array([m.predict(x).mean for x in X[:5]]))
    np.testing.assert_array_equal(variances, [m.predict(x).variance for x in X[:5]])
    np.testing.assert_array_equal(m.predict_batch(X[:5], return_variance=False), means)
    with pytest.raises(ValueError, match="X"):
        m.predict_batch(X[:5, :2])


def test_the_kernel_fit_finds_the_relevant_input():
    X, Y = _stream(300, 1)
    m = myoctl.make_regressor("incremental_gp", 3, 2, warmup_samples=200, warmup_stride=1, warmup_lag=0,
                              warmup_evaluations=60)
    myoctl.evaluate_stream(m, X, Y)
    lengthscales = m.tuned_options["lengthscales"]
    assert len(lengthscales) == 3 and lengthscales[0] < lengthscales[2]  # x2 is irrelevant
    assert set(m.tuned_options) == {"lengthscales", "signal_var", "noise_var"}


def test_options_and_the_classes_themselves():
    assert isinstance(myoctl.make_regressor("incremental_gp", 3, 1, lengthscale=0.5), gp.IncrementalGP)
    assert isinstance(myoctl.make_regressor("lwpr", 3, 1, init_d=0.5), gp.LWPR)
    # The class's own constructor is the class as configured, never the warm-up.
    assert isinstance(gp.LWPR(3, 1), gp.LWPR)
    with pytest.raises(ValueError, match="hyperparameters"):
        gp.LWPR(3, 1, hyperparameters="warmup")
    with pytest.raises(ValueError, match="'hyperparameters'"):
        myoctl.make_regressor("ssgpr", 3, 1, hyperparameters="auto")
    with pytest.raises(ValueError, match="'warmup_samples'"):
        myoctl.make_regressor("ssgpr", 3, 1, warmup_samples=0)
    with pytest.raises(ValueError, match="for hyperparameters=\"warmup\" only"):
        myoctl.make_regressor("incremental_gp", 3, 1, lengthscale=1.0, warmup_lag=3)
    with pytest.raises(ValueError, match="'max_points'"):  # the learner's own options are checked up front
        myoctl.make_regressor("incremental_gp", 3, 1, max_points=0)
    m = myoctl.make_regressor("local_gp_set", 3, 1)
    with pytest.raises(ValueError, match="x"):
        m.update(np.full(3, np.nan), np.zeros(1))
    assert m.n_updates == 0


def test_threads_share_one_warming_model_safely():
    X, Y = _stream(600, 2)
    m = myoctl.make_regressor("incremental_gp", 3, 2, max_points=60, warmup_samples=100, warmup_stride=1,
                              warmup_lag=100, warmup_evaluations=10)
    errors = []

    def learn(rows):
        try:
            for t in rows:
                m.update(X[t], Y[t])
                m.predict(X[t])
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=learn, args=(range(k, 600, 3),)) for k in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and m.n_updates == 600 and m.phase == "tuned"
