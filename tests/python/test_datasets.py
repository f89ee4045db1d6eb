"""myoctl.datasets: the .mat loaders, on small files written here in the
layouts of shared/data (never on the real recordings, which CI does not have)."""
import numpy as np
import pytest
import scipy.io

from myoctl import datasets


def write_ur10(path, T=50, seed=0):
    rng = np.random.default_rng(seed)
    stream = rng.normal(size=(T, 24))
    hyper = stream[rng.permutation(T)[:20]]
    hyper = np.vstack([hyper, hyper[:3]])  # drawn with repetition, as in the real file
    scipy.io.savemat(path, {"urPicknPlace": stream, "urPicknPlaceHyper": hyper})
    return stream, hyper


def test_ur10_columns_split_into_q_qd_qdd_and_torques_and_the_hyper_rows_are_marked(tmp_path):
    stream, hyper = write_ur10(tmp_path / "URpickNplace.mat")
    ur = datasets.load_ur10(tmp_path)  # a directory holding the file
    assert len(ur.stream) == 50 and len(ur.hyper) == 23
    np.testing.assert_array_equal(ur.stream.inputs, stream[:, :18])
    np.testing.assert_array_equal(ur.stream.targets, stream[:, 18:])
    np.testing.assert_array_equal(ur.hyper.inputs, hyper[:, :18])
    assert ur.stream.input_names[:2] == ("q1", "q2") and ur.stream.input_names[6] == "qd1"
    assert ur.stream.input_names[12] == "qdd1" and ur.stream.target_names == tuple(f"tau{j}" for j in range(1, 7))
    assert ur.in_hyper.dtype == bool and ur.in_hyper.sum() == 20
    hyper_rows = {r.tobytes() for r in hyper}
    assert all((r.tobytes() in hyper_rows) == m for r, m in zip(stream, ur.in_hyper))
    assert ur.stream.source == "URpickNplace.mat: urPicknPlace"


def test_forward_dynamics_as_inverse_dynamics_streams(tmp_path):
    rng = np.random.default_rng(1)
    trajs = {f"kukatraj{i}": rng.normal(size=(30 + i, 35)) for i in (10, 1, 2)}  # file order is not numeric
    scipy.io.savemat(tmp_path / "KukaDirectDynamics.mat", trajs)
    streams = datasets.load_forward_dynamics("kuka", tmp_path / "KukaDirectDynamics.mat")
    assert [s.name for s in streams] == ["kukatraj1", "kukatraj2", "kukatraj10"]
    a = trajs["kukatraj2"]
    s = streams[1]
    np.testing.assert_array_equal(s.inputs, np.hstack([a[:, :14], a[:, 28:]]))  # q, qd, qd(t+1)
    np.testing.assert_array_equal(s.targets, a[:, 14:21])  # tau
    assert s.input_names[14] == "qd_next1" and "inverse" in s.source
    forward = datasets.load_forward_dynamics("kuka", tmp_path, as_inverse=False)[1]
    np.testing.assert_array_equal(forward.inputs, a[:, :21])
    np.testing.assert_array_equal(forward.targets, a[:, 21:])


def test_a_bad_file_or_layout_is_a_value_error_naming_it(tmp_path, monkeypatch):
    scipy.io.savemat(tmp_path / "URpickNplace.mat", {"urPicknPlace": np.ones((5, 23)), "urPicknPlaceHyper": np.ones((2, 24))})
    with pytest.raises(ValueError, match=r"'urPicknPlace' must be a T x 24 matrix, got shape \(5, 23\)"):
        datasets.load_ur10(tmp_path)
    bad = np.ones((5, 24))
    bad[3, 7] = np.nan
    scipy.io.savemat(tmp_path / "URpickNplace.mat", {"urPicknPlace": bad, "urPicknPlaceHyper": np.ones((2, 24))})
    with pytest.raises(ValueError, match=r"1 NaN/Inf values \(first at row 3, column 7\)"):
        datasets.load_ur10(tmp_path)
    scipy.io.savemat(tmp_path / "URpickNplace.mat", {"urPicknPlace": np.ones((5, 24))})
    with pytest.raises(ValueError, match=r"no variable 'urPicknPlaceHyper' \(found \['urPicknPlace'\]\)"):
        datasets.load_ur10(tmp_path)
    (tmp_path / "junk.mat").write_bytes(b"not a mat file at all" * 10)
    with pytest.raises(ValueError, match="not a readable MATLAB file"):
        datasets.load_ur10(tmp_path / "junk.mat")
    with pytest.raises(ValueError, match="robot: expected one of"):
        datasets.load_forward_dynamics("ur10", tmp_path)
    monkeypatch.setenv("MYOCTL_DATA_DIR", str(tmp_path / "nowhere"))
    with pytest.raises(FileNotFoundError, match="BaxterDirectDynamics.mat: not found"):
        datasets.load_forward_dynamics("baxter", tmp_path / "empty_dir_that_does_not_exist")


def test_the_data_directory_comes_from_the_environment(tmp_path, monkeypatch):
    write_ur10(tmp_path / "URpickNplace.mat", T=12)
    monkeypatch.setenv("MYOCTL_DATA_DIR", str(tmp_path))
    assert datasets.data_path("URpickNplace.mat") == tmp_path / "URpickNplace.mat"
    assert len(datasets.load_ur10().stream) == 12
