"""myoctl.bodyscheme from Python: the rigid-transform helpers and the structure
search against numpy / scipy references, learning a synthetic chain's
structure, the argument checks and the threading contract."""
from __future__ import annotations

import itertools
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.sparse.csgraph import minimum_spanning_tree as scipy_mst

sys.path.insert(0, str(Path(__file__).parent))
import planar_chain  # noqa: E402  (beside this file)
from threads_util import in_threads  # noqa: E402

from myoctl import StateError, bodyscheme as bs  # noqa: E402
from myoctl.vision import Pose  # noqa: E402


def config(n_parts=3, n_actions=2):
    c = bs.BodySchemeConfig()
    c.n_parts, c.n_actions = n_parts, n_actions
    c.local.sigma_translation, c.local.sigma_rotation = 0.005, 0.03
    return c


def babble(scheme, rng, n, **chain):
    for _ in range(n):
        q = rng.uniform(-1.2, 1.2, scheme.config.n_actions)
        scheme.observe(q, planar_chain.observe(q, rng, **chain))


def test_relative_transform_and_errors_match_numpy():
    a = Pose(planar_chain.rot([1, 2, 3], 0.7), [0.1, 0.2, 1.0])
    b = Pose(planar_chain.rot([-1, 0, 2], 1.9), [-0.3, 0.0, 1.4])
    z = bs.relative_transform(a, b)
    Ta, Tb = np.eye(4), np.eye(4)
    Ta[:3, :3], Ta[:3, 3] = a.rotation, a.position
    Tb[:3, :3], Tb[:3, 3] = b.rotation, b.position
    T = np.linalg.inv(Ta) @ Tb
    np.testing.assert_allclose(z.rotation, T[:3, :3], atol=1e-12)
    np.testing.assert_allclose(z.position, T[:3, 3], atol=1e-12)
    trans, angle = bs.transform_error(a, b)
    assert trans == pytest.approx(np.linalg.norm(a.position - b.position))
    assert angle == pytest.approx(np.arccos((np.trace(a.rotation.T @ b.rotation) - 1) / 2))


def test_nearest_rotation_matches_the_svd_polar_factor():
    rng = np.random.default_rng(0)
    for _ in range(20):
        m = planar_chain.rot(rng.standard_normal(3), rng.uniform(0, 3)) + 0.05 * rng.standard_normal((3, 3))
        u, _, vt = np.linalg.svd(m)
        np.testing.assert_allclose(bs.nearest_rotation(m), u @ vt, atol=1e-10)
    with pytest.raises(ValueError, match="matrix"):
        bs.nearest_rotation(np.full((3, 3), np.nan))


def test_spanning_tree_weight_matches_scipy():
    rng = np.random.default_rng(1)
    for trial in range(50):
        n = 2 + trial % 6
        pairs = [p for p in itertools.combinations(range(n), 2) if rng.uniform() < 0.7]
        edges = [(a, b, int(rng.integers(0, 3)), float(rng.uniform(0.01, 2))) for a, b in pairs]
        penalty = float(rng.uniform(0, 3))
        dense = np.zeros((n, n))
        for a, b, c, cost in edges:
            dense[a, b] = cost + penalty * c  # one edge per pair: scipy's graph is simple
        reference = scipy_mst(dense)
        connected = reference.nnz == n - 1
        tree = bs.minimum_spanning_tree(n, edges, penalty)
        assert (tree is not None) == connected
        if tree is not None:
            got = sum(edges[i][3] + penalty * edges[i][2] for i in tree)
            assert got == pytest.approx(reference.sum(), abs=1e-12)


def test_learns_the_chain_and_predicts_it():
    scheme = bs.BodyScheme(config())
    rng = np.random.default_rng(2)
    babble(scheme, rng, 60, missing=0.1)
    assert scheme.has_structure
    assert sorted((e.from_part, e.to_part, e.actions) for e in scheme.structure()) == [(0, 1, [0]), (1, 2, [1])]
    q = np.array([0.3, -0.6])
    exact = planar_chain.chain_poses(q)
    predicted = scheme.predict(q)
    truth = bs.relative_transform(exact[0], exact[2])
    assert np.linalg.norm(predicted[2].position - truth.position) < 0.01
    reached = scheme.reach(2, truth.position, np.zeros(2), -1.2 * np.ones(2), 1.2 * np.ones(2))
    assert reached["predicted_error"] < 0.01
    # Either elbow solution: the true chain at the result is at the target.
    at = planar_chain.chain_poses(reached["actions"])
    assert np.linalg.norm(bs.relative_transform(at[0], at[2]).position - truth.position) < 0.01


def test_rejects_bad_arguments_by_name():
    scheme = bs.BodyScheme(config())
    with pytest.raises(ValueError, match="observed"):
        scheme.observe(np.zeros(2), [None, None])
    with pytest.raises(ValueError, match=r"observed\[1\]"):
        scheme.observe(np.zeros(2), [None, "pose", None])
    with pytest.raises(ValueError, match=r"observed\[0\].rotation"):
        scheme.observe(np.zeros(2), [{"rotation": 2 * np.eye(3), "position": np.zeros(3)}, None, None])
    with pytest.raises(ValueError, match="a:"):
        scheme.observe(np.array([0.0, np.nan]), [None] * 3)
    with pytest.raises(StateError, match="no structure"):
        scheme.predict(np.zeros(2))
    bad = config()
    bad.max_complexity = 3
    with pytest.raises(ValueError, match="max_complexity"):
        bs.BodyScheme(bad)
    with pytest.raises(ValueError, match=r"edges\[0\]"):
        bs.minimum_spanning_tree(2, [(0, 0, 0, 1.0)], 1.0)


def test_threads_on_one_scheme_are_serialised():
    """Four threads observing one scheme at once: the lock serialises them, so
    the pool and its models stay consistent (every model saw every sample)."""
    c = config()
    c.local.drop_contradicted = False  # every model keeps every sample it saw: what is counted below
    scheme = bs.BodyScheme(c)
    rng = np.random.default_rng(3)
    samples = []
    for _ in range(40):
        q = rng.uniform(-1.2, 1.2, 2)
        samples.append((q, planar_chain.observe(q, rng)))

    def run(i):
        for q, obs in samples[i::4]:
            scheme.observe(q, obs)
        return scheme.n_models

    in_threads(4, run)
    assert all(scheme.model(i).n_train == 30 for i in scheme.model_ids())
    assert scheme.has_structure


def test_local_model_error_of_a_trained_model_is_its_prediction_against_z():
    """LocalModel.error past its checks (it once built its tuple without the GIL and crashed)."""
    scheme = bs.BodyScheme(config())
    babble(scheme, np.random.default_rng(2), 40)
    m = scheme.model(scheme.structure()[0].model)
    q = np.array([0.3, -0.6])
    exact = planar_chain.chain_poses(q)
    z = bs.relative_transform(exact[m.from_part], exact[m.to_part])
    assert m.error(q, z) == pytest.approx(bs.transform_error(m.predict(q), z), rel=0, abs=0)


def test_save_and_load_continue_the_same_learning(tmp_path):
    """A body scheme saved mid-run and loaded goes on as the original (the C++
    tests check it bit for bit through a block); a damaged file is a ValueError."""
    scheme = bs.BodyScheme(config())
    rng = np.random.default_rng(4)
    babble(scheme, rng, 45, missing=0.1)
    path = tmp_path / "scheme.bin"
    scheme.save(str(path))
    loaded = bs.BodyScheme.load(str(path))
    assert loaded.model_ids() == scheme.model_ids()
    for _ in range(15):
        q = rng.uniform(-1.2, 1.2, 2)
        obs = planar_chain.observe(q, rng, missing=0.1)
        a, b = scheme.observe(q, obs), loaded.observe(q, obs)
        assert (a.tree_found, a.outliers, a.models_updated) == (b.tree_found, b.outliers, b.models_updated)
    q = np.array([0.3, -0.6])
    np.testing.assert_array_equal(loaded.predict(q)[2].position, scheme.predict(q)[2].position)

    model = scheme.model(scheme.structure()[0].model)
    model_path = tmp_path / "model.bin"
    model.save(str(model_path))
    again = bs.LocalModel.load(str(model_path))
    assert (again.from_part, again.to_part, again.actions, again.n_scored) == (
        model.from_part, model.to_part, model.actions, model.n_scored)
    np.testing.assert_array_equal(again.predict(q).position, model.predict(q).position)

    data = bytearray(path.read_bytes())
    data[len(data) // 3] ^= 0x10
    path.write_bytes(bytes(data))
    with pytest.raises(ValueError, match="checksum mismatch"):
        bs.BodyScheme.load(str(path))
    with pytest.raises(ValueError, match="LocalModel"):
        bs.BodyScheme.load(str(model_path))
