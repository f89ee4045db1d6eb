"""Real robot recordings as learning streams: loaders for the `.mat` layouts
of the inverse_dynamics paper's data (Polydoros et al.).

The files are not part of myoctl (no licence is stated for them); the
loaders read them where they are: ``path`` given, else ``$MYOCTL_DATA_DIR``,
else ``shared/data`` beside the checkout. Every loader checks the layout
(variables, column counts, finite values) and raises ``ValueError`` naming
the file and the variable.

- :func:`load_ur10`: ``URpickNplace.mat``, the UR10 pick-and-place stream
  (``urPicknPlace``, T × 24: q, q̇, q̈ of 6 joints, then the 6 joint torques
  estimated from motor currents) and its hyperparameter part
  (``urPicknPlaceHyper``, 2,000 × 24). The hyper part is rows of the stream
  itself, shuffled and some repeated (1,835 distinct rows in the file we
  have): :attr:`UR10.in_hyper` marks them, so that a score can also be given
  over the stream rows a learner tuned on the hyper part has not seen.
- :func:`load_forward_dynamics`: ``BaxterDirectDynamics.mat`` /
  ``KukaDirectDynamics.mat``, trajectories ``<prefix>1`` … ``<prefix>10`` of
  T × 35 (q, q̇, τ of 7 joints, then q(t+1), q̇(t+1)): forward-dynamics data.
  ``as_inverse=True`` (the default) turns each into an inverse-dynamics
  stream of our own making, not the paper's: inputs q, q̇ and the next q̇
  (the acceleration up to the unknown sampling period), target τ.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["DynamicsStream", "UR10", "data_path", "load_ur10", "load_forward_dynamics"]

UR10_FILE = "URpickNplace.mat"
UR10_JOINTS = 6
FORWARD_FILES = {"baxter": ("BaxterDirectDynamics.mat", "baxtertraj"), "kuka": ("KukaDirectDynamics.mat", "kukatraj")}
FORWARD_JOINTS = 7


@dataclass(frozen=True)
class DynamicsStream:
    """One recorded stream: rows are samples in time order (or, for a hyper
    part, in the file's order)."""

    name: str
    inputs: np.ndarray  # (T, n_inputs)
    targets: np.ndarray  # (T, n_targets)
    input_names: tuple[str, ...]
    target_names: tuple[str, ...]
    source: str  # "<file>: <variable>"

    def __len__(self) -> int:
        return len(self.inputs)


@dataclass(frozen=True)
class UR10:
    """The UR10 pick-and-place recording (:func:`load_ur10`)."""

    stream: DynamicsStream  # urPicknPlace, in time order
    hyper: DynamicsStream  # urPicknPlaceHyper, for hyperparameters only
    in_hyper: np.ndarray  # (len(stream),) bool: the stream row also appears in hyper


def data_path(name: str, path: str | os.PathLike | None = None) -> Path:
    """The data file `name`: `path` itself when given (a file, or a directory
    holding it), else in $MYOCTL_DATA_DIR, else in shared/data beside the
    checkout. FileNotFoundError lists where it looked."""
    tried = []
    if path is not None:
        p = Path(path)
        candidates = [p / name if p.is_dir() else p]
    else:
        candidates = []
        if os.environ.get("MYOCTL_DATA_DIR"):
            candidates.append(Path(os.environ["MYOCTL_DATA_DIR"]) / name)
        here = Path(__file__).resolve()
        candidates += [parent / "shared" / "data" / name for parent in here.parents[1:5]]
    for c in candidates:
        tried.append(str(c))
        if c.is_file():
            return c
    raise FileNotFoundError(f"{name}: not found (looked at {', '.join(tried)}); pass path= or set MYOCTL_DATA_DIR")


def _variable(contents: dict, file: Path, name: str, columns: int) -> np.ndarray:
    if name not in contents:
        found = sorted(k for k in contents if not k.startswith("__"))
        raise ValueError(f"{file.name}: no variable {name!r} (found {found})")
    a = np.asarray(contents[name])
    if a.ndim != 2 or a.shape[1] != columns or a.shape[0] < 1:
        raise ValueError(f"{file.name}: {name!r} must be a T x {columns} matrix, got shape {a.shape}")
    if not np.issubdtype(a.dtype, np.number) or np.iscomplexobj(a):
        raise ValueError(f"{file.name}: {name!r} must hold real numbers, got dtype {a.dtype}")
    a = a.astype(np.float64)
    bad = np.argwhere(~np.isfinite(a))
    if len(bad):
        r, c = bad[0]
        raise ValueError(f"{file.name}: {name!r} holds {len(bad)} NaN/Inf values (first at row {r}, column {c})")
    return a


def _load_mat(file: Path) -> dict:
    import scipy.io

    try:
        return scipy.io.loadmat(str(file))
    except (ValueError, TypeError, OSError) as e:  # scipy's errors for a file that is not a .mat
        raise ValueError(f"{file}: not a readable MATLAB file ({e})") from e


def _joint_names(prefix: str, n: int) -> tuple[str, ...]:
    return tuple(f"{prefix}{j + 1}" for j in range(n))


def load_ur10(path: str | os.PathLike | None = None) -> UR10:
    """The UR10 stream and its hyper part, inputs (q, q̇, q̈) and targets τ
    (see the module docstring); ``path`` as for :func:`data_path`."""
    file = data_path(UR10_FILE, path)
    contents = _load_mat(file)
    J = UR10_JOINTS
    names = _joint_names("q", J) + _joint_names("qd", J) + _joint_names("qdd", J)
    parts = {}
    for key in ("urPicknPlace", "urPicknPlaceHyper"):
        a = _variable(contents, file, key, 4 * J)
        parts[key] = DynamicsStream(key, a[:, : 3 * J], a[:, 3 * J :], names, _joint_names("tau", J),
                                    f"{file.name}: {key}")
    stream, hyper = parts["urPicknPlace"], parts["urPicknPlaceHyper"]
    full = np.hstack([stream.inputs, stream.targets])
    hyper_rows = {row.tobytes() for row in np.hstack([hyper.inputs, hyper.targets])}
    in_hyper = np.fromiter((row.tobytes() in hyper_rows for row in full), dtype=bool, count=len(full))
    return UR10(stream, hyper, in_hyper)


def load_forward_dynamics(robot: str, path: str | os.PathLike | None = None, as_inverse: bool = True
                          ) -> list[DynamicsStream]:
    """The trajectories of ``robot`` ("baxter" or "kuka") in file order
    (``<prefix>1``, ``<prefix>2``, …). ``as_inverse``: inputs (q, q̇, q̇ at
    t+1), target τ — an inverse-dynamics stream made from forward-dynamics
    data, ours and not the paper's; else the file's forward layout, inputs
    (q, q̇, τ), targets (q, q̇ at t+1)."""
    if robot not in FORWARD_FILES:
        raise ValueError(f"robot: expected one of {sorted(FORWARD_FILES)}, got {robot!r}")
    name, prefix = FORWARD_FILES[robot]
    file = data_path(name, path)
    contents = _load_mat(file)
    keys = sorted((k for k in contents if k.startswith(prefix) and k[len(prefix):].isdigit()),
                  key=lambda k: int(k[len(prefix):]))
    if not keys:
        raise ValueError(f"{file.name}: no variable {prefix}<n>")
    J = FORWARD_JOINTS
    q, qd, tau = _joint_names("q", J), _joint_names("qd", J), _joint_names("tau", J)
    q1, qd1 = _joint_names("q_next", J), _joint_names("qd_next", J)
    out = []
    for key in keys:
        a = _variable(contents, file, key, 5 * J)
        source = f"{file.name}: {key}"
        if as_inverse:
            out.append(DynamicsStream(key, np.hstack([a[:, : 2 * J], a[:, 4 * J :]]), a[:, 2 * J : 3 * J].copy(),
                                      q + qd + qd1, tau, source + " (as inverse dynamics)"))
        else:
            out.append(DynamicsStream(key, a[:, : 3 * J].copy(), a[:, 3 * J :].copy(), q + qd + tau, q1 + qd1, source))
    return out
