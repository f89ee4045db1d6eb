"""The ds_reaching models fitted to the demonstrations (C++ ``myoctl.ds``):
the task model (velocity, Eq. 2, or acceleration, Eqs. 3-4), each a GMM over
the demonstrations' rows with K chosen by BIC, and the GMR of the final arm
configuration against the target location (redundancy resolution)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ... import ds
from .config import DsReachingConfig


@dataclass
class Models:
    task: dict            # "velocity" / "acceleration" -> ds.TaskModel
    components: dict      # the same keys -> K chosen by BIC
    mixtures: dict        # the same keys -> the joint ds.GaussianMixture
    target_gmr: object    # ds.GaussianMixtureRegression (target (3) -> theta_final), or None
    theta_final_mean: np.ndarray
    fit_seconds: dict

    def theta_goal(self, target: np.ndarray) -> np.ndarray:
        if self.target_gmr is None:
            return self.theta_final_mean
        return np.asarray(self.target_gmr.predict(np.asarray(target, float)), float)


def rows(demos, kind: str, stride: int) -> tuple[np.ndarray, np.ndarray]:
    """The task model's rows over the demonstrations (every stride-th step) and each row's progress through
    its demonstration in [0, 1] (for EM's time-based start)."""
    out, progress = [], []
    for d in demos:
        k = np.arange(0, len(d.x), stride)
        if kind == "velocity":
            out.append(np.column_stack([k.astype(float), d.x_d[k]]))
        else:
            out.append(np.column_stack([d.x[k] - d.target, d.x_d[k], d.x_dd[k]]))
        progress.append(k / max(len(d.x) - 1, 1))
    return np.vstack(out), np.concatenate(progress)


def fit(cfg: DsReachingConfig, demos, seed: int) -> Models:
    import time

    m = cfg.model
    gmm_cfg = ds.GaussianMixtureConfig(covariance_floor=m.covariance_floor, seed=seed)
    task, comps, secs, mixtures = {}, {}, {}, {}
    for kind, enum in (("velocity", ds.TaskModelKind.VELOCITY), ("acceleration", ds.TaskModelKind.ACCELERATION)):
        t0 = time.perf_counter()
        X, progress = rows(demos, kind, m.row_stride)
        sel = ds.fit_gaussian_mixture_bic(X, m.max_components, gmm_cfg,
                                          progress=progress if m.initialisation == "time" else None)
        secs[kind] = time.perf_counter() - t0
        task[kind] = ds.TaskModel(sel.model, enum, 3, m.tau)
        comps[kind] = int(sel.n_components)
        mixtures[kind] = sel.model
    targets = np.array([d.target for d in demos])
    finals = np.array([d.theta_final for d in demos])
    gmr = None
    # The piece does not move in the grasp task: every target is the same point, the GMR of the final
    # configuration against it is the mean final configuration.
    if np.ptp(targets, axis=0).max() > 1e-3:
        sel = ds.fit_gaussian_mixture_bic(np.column_stack([targets, finals]),
                                          min(m.target_max_components, max(1, len(demos) // 8)), gmm_cfg)
        gmr = ds.GaussianMixtureRegression(sel.model, [0, 1, 2], [3, 4, 5, 6])
    return Models(task=task, components=comps, mixtures=mixtures, target_gmr=gmr, theta_final_mean=finals.mean(0), fit_seconds=secs)
