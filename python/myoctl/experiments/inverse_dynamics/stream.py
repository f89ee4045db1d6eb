"""The stream part: every method learns one inverse-dynamics stream online.

The protocol (the paper's, §IV): inputs and targets are standardised on the
hyper part; each sample is predicted, scored, then learned (C++
``evaluate_stream``: the prediction at t is made before sample t is learned).
nMSE per joint = MSE / variance of the evaluated targets, averaged over the
joints; also over the last ``data.tail_fraction`` of the stream and over the
stream rows that are not in the hyper part.
"""
from __future__ import annotations

import time

import numpy as np

from ... import datasets
from ..._core import WarmupTunedRegressor, evaluate_stream, make_regressor
from ...gp import SEKernel, fit_hyperparameters
from . import sim_streams
from .config import InverseDynamicsConfig

# What each method is, for figures and the report.
LABELS = {
    "pcesn": "PC-ESN (PCA layer, torque feedback)",
    "pcesn_no_feedback": "PC-ESN without feedback",
    "esn": "ESN + Bayesian readout (no PCA layer)",
    "local_gp_set": "LGP (local GPs)",
    "incremental_gp": "windowed GP",
    "ssgpr": "SSGPR",
    "lwpr": "LWPR (myoctl's C++)",
}
LABELS.update({f"{m}_default": f"{LABELS[m]}, registry defaults" for m in ("pcesn", "local_gp_set", "incremental_gp",
                                                                          "ssgpr", "lwpr")})
RESERVOIRS = ("pcesn", "pcesn_no_feedback", "esn")
KERNEL_METHODS = ("local_gp_set", "incremental_gp", "ssgpr")


def load(cfg: InverseDynamicsConfig, seed: int) -> dict:
    """The stream, its test part (may be empty), its hyper part (the rows inputs are standardised on and the
    kernel and LWPR's metric are chosen on) and which stream rows the hyper part holds."""
    if cfg.data.stream == "ur10":
        ur = datasets.load_ur10(cfg.data.path or None)
        s = {"name": "ur10", "X": ur.stream.inputs, "Y": ur.stream.targets, "hyper_X": ur.hyper.inputs,
             "hyper_Y": ur.hyper.targets, "in_hyper": ur.in_hyper, "source": ur.stream.source,
             "test_X": np.zeros((0, ur.stream.inputs.shape[1])), "test_Y": np.zeros((0, ur.stream.targets.shape[1])),
             "load_changes": None}
    elif cfg.data.stream in datasets.FORWARD_FILES:
        s = _forward_dynamics_stream(cfg)
    else:
        rec = sim_streams.record(cfg.sim, cfg.data.stream.removeprefix("sim_"), seed)
        s = _with_first_rows_as_hyper(cfg, rec["train"], rec["test"],
                                      f"arm7_torque, {cfg.data.stream.removeprefix('sim_')} (seed {seed})")
        s["load_changes"] = rec["load_changes"]
    if cfg.data.previous_torque_input:
        s["X"], s["hyper_X"] = with_previous_targets(s["X"], s["Y"], s["hyper_X"], s["hyper_Y"])
        s["test_X"] = np.hstack([s["test_X"], previous_rows(s["test_Y"])])
    n = cfg.data.max_samples or len(s["X"])
    for k in ("X", "Y", "in_hyper"):
        s[k] = s[k][:n]
    return s


def _with_first_rows_as_hyper(cfg: InverseDynamicsConfig, train, test, source: str) -> dict:
    """A stream whose first data.standardise_samples rows are its hyper part."""
    X, Y = train
    first = min(cfg.data.standardise_samples, len(X))
    in_hyper = np.zeros(len(X), dtype=bool)
    in_hyper[:first] = True
    return {"name": cfg.data.stream, "X": X, "Y": Y, "hyper_X": X[:first], "hyper_Y": Y[:first],
            "in_hyper": in_hyper, "source": source, "test_X": test[0], "test_Y": test[1], "load_changes": None}


def _forward_dynamics_stream(cfg: InverseDynamicsConfig) -> dict:
    """The Baxter or KUKA recording as one inverse-dynamics stream (ours): its trajectories joined in file
    order, the last data.test_trajectories held out as the test part."""
    trajectories = datasets.load_forward_dynamics(cfg.data.stream, cfg.data.path or None)
    k = cfg.data.test_trajectories
    if k >= len(trajectories):
        raise ValueError(f"data.test_trajectories: {k} leaves none of the {len(trajectories)} trajectories of "
                         f"{trajectories[0].source.split(':')[0]} to learn from")
    learned, held_out = trajectories[:len(trajectories) - k], trajectories[len(trajectories) - k:]

    def joined(parts):
        return (np.vstack([p.inputs for p in parts] or [np.zeros((0, learned[0].inputs.shape[1]))]),
                np.vstack([p.targets for p in parts] or [np.zeros((0, learned[0].targets.shape[1]))]))

    names = ", ".join(p.name for p in learned)
    source = f"{learned[0].source.split(':')[0]}: {names} as inverse dynamics (q, q̇, next q̇ -> τ)"
    if held_out:
        source += f"; test {', '.join(p.name for p in held_out)}"
    return _with_first_rows_as_hyper(cfg, joined(learned), joined(held_out), source)


def previous_rows(Y: np.ndarray) -> np.ndarray:
    """Row t - 1 of Y at row t (row 0 keeps its own): the previous sample, one step late."""
    return np.vstack([Y[:1], Y[:-1]])


def with_previous_targets(X, Y, HX, HY):
    """Inputs with the previous sample's measured targets appended (the first sample gets its own). The hyper
    rows are rows of the stream, so each gets the targets of the stream row before the one it copies."""
    prev = previous_rows(Y)
    index = {}
    for t, row in enumerate(np.hstack([X, Y])):
        index.setdefault(row.tobytes(), t)
    at = np.array([index.get(row.tobytes(), -1) for row in np.hstack([HX, HY])])
    if (at < 0).any():
        raise ValueError(f"data.previous_torque_input: {int((at < 0).sum())} hyper rows are not rows of the stream, "
                         "so they have no previous sample")
    return np.hstack([X, prev]), np.hstack([HX, prev[at]])


def standardiser(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean and std of the columns of A (a constant column keeps unit scale)."""
    mu, sd = A.mean(axis=0), A.std(axis=0)
    return mu, np.where(sd > 0, sd, 1.0)


def fit_kernel(cfg: InverseDynamicsConfig, HX: np.ndarray, HY: np.ndarray, seed: int):
    """ML-II on the first ``kernel.points`` distinct hyper rows (standardised); the fitted kernel and seconds."""
    k = cfg.kernel
    rows = distinct_rows(HX, k.points)
    D = HX.shape[1]
    t0 = time.perf_counter()
    fit = fit_hyperparameters(np.asfortranarray(HX[rows]), np.asfortranarray(HY[rows]),
                              SEKernel(np.full(D, k.initial_lengthscale), 1.0, 0.1), restarts=k.restarts, seed=seed,
                              # the kernel's parameter order: signal variance, lengthscales, noise variance
                              lower=np.r_[1e-3, np.full(D, k.min_lengthscale), 1e-4], upper=1e3,
                              max_evaluations=k.max_evaluations)
    return fit.kernel, time.perf_counter() - t0, len(rows)


def distinct_rows(HX: np.ndarray, n: int) -> np.ndarray:
    """Indices of the first n distinct rows of HX, in the file's order."""
    _, first = np.unique(HX, axis=0, return_index=True)
    return np.sort(first)[:n]


def lwpr(cfg: InverseDynamicsConfig, n_in: int, n_out: int, init_d: float):
    return make_regressor("lwpr", n_in, n_out, init_d=init_d, learning_rate=cfg.lwpr.learning_rate,
                          max_receptive_fields=cfg.lwpr.max_receptive_fields)


def choose_lwpr_init_d(cfg: InverseDynamicsConfig, HX: np.ndarray, HY: np.ndarray) -> tuple[float, dict, float]:
    """The initial metric of cfg.lwpr.init_d_grid with the lowest online nMSE over the hyper part's distinct
    rows (standardised); the grid's scores and the seconds it took."""
    rows = distinct_rows(HX, len(HX))
    t0 = time.perf_counter()
    scores = {}
    for d in cfg.lwpr.init_d_grid:
        P = evaluate_stream(lwpr(cfg, HX.shape[1], HY.shape[1], d), HX[rows], HY[rows])["predictions"]
        scores[f"{d:g}"] = float(nmse_per_joint(P, HY[rows]).mean())
    best = min(cfg.lwpr.init_d_grid, key=lambda d: scores[f"{d:g}"])
    return best, scores, time.perf_counter() - t0


def make_method(name: str, cfg: InverseDynamicsConfig, n_in: int, n_out: int, kernel, seed: int,
                lwpr_init_d: float = 1.0):
    r, g = cfg.reservoir, cfg.gp
    if name.endswith("_default"):  # nothing given but the seed of the learners that draw random weights
        base = name.removesuffix("_default")
        return make_regressor(base, n_in, n_out, **({"seed": seed} if base in ("pcesn", "ssgpr") else {}))
    if name == "lwpr":
        return lwpr(cfg, n_in, n_out, lwpr_init_d)
    if name in RESERVOIRS:
        options = dict(n_units=r.n_units, forgetting=r.forgetting, seed=seed,
                       feedback_scale=0.0 if name == "pcesn_no_feedback" else r.feedback_scale)
        if name != "esn":
            options["n_components"] = min(r.n_components, n_in)
        return make_regressor("esn" if name == "esn" else "pcesn", n_in, n_out, **options)
    k = dict(lengthscales=[float(v) for v in kernel.lengthscales], signal_var=float(kernel.signal_var),
             noise_var=float(kernel.noise_var))
    if name == "local_gp_set":
        return make_regressor(name, n_in, n_out, max_models=g.local_max_models, max_points_per_model=g.local_points,
                              min_closeness=g.local_min_closeness, **k)
    if name == "incremental_gp":
        # refactor_lag 0 (the struct's, not the registry's 400): the tuned window rebuilds inside the update,
        # as its results were measured (the same numbers up to the drift between rebuilds).
        return make_regressor(name, n_in, n_out, max_points=g.window_points, refactor_lag=0, **k)
    return make_regressor("ssgpr", n_in, n_out, n_features=g.ssgpr_features, seed=seed, **k)


def target_variance(T: np.ndarray) -> np.ndarray:
    """The nMSE normaliser: the variance of each target column (a constant column: 1)."""
    var = T.var(axis=0)
    return np.where(var > 0, var, 1.0)


def nmse_per_joint(P: np.ndarray, T: np.ndarray) -> np.ndarray:
    """MSE / variance of the evaluated targets, per column."""
    return ((P - T) ** 2).mean(axis=0) / target_variance(T)


def _window_nmse(P: np.ndarray, T: np.ndarray, var: np.ndarray, start: int, end: int) -> float:
    """nMSE of rows start..end-1 with a given normaliser, averaged over the columns."""
    return float((((P[start:end] - T[start:end]) ** 2).mean(axis=0) / var).mean())


def score(P: np.ndarray, T: np.ndarray, unseen: np.ndarray, tail_fraction: float) -> dict:
    """The stream's scores of predictions P of targets T (original units)."""
    n = len(T)
    tail = slice(int(round((1.0 - tail_fraction) * n)), n)
    per_joint = nmse_per_joint(P, T)
    out = {"nmse": float(per_joint.mean()), "nmse_per_joint": per_joint.tolist(),
           "nmse_last": float(nmse_per_joint(P[tail], T[tail]).mean()),
           "nmse_unseen": float(nmse_per_joint(P[unseen], T[unseen]).mean()) if unseen.any() else float("nan"),
           # the largest prediction against the target's range (max - min) on the stream, any joint
           "max_range_ratio": float(np.max(np.abs(P) / np.ptp(T, axis=0)))}
    return out


def running_nmse(P: np.ndarray, T: np.ndarray, window: int) -> tuple[np.ndarray, np.ndarray]:
    """nMSE over consecutive windows (normaliser: the whole stream's target variance per joint, so that
    windows are comparable); the window ends (sample index) and the values."""
    var = target_variance(T)
    ends = np.arange(window, len(T) + 1, window)
    vals = np.array([_window_nmse(P, T, var, e - window, e) for e in ends])
    return ends, vals


def _times_ms(seconds: np.ndarray) -> dict:
    if len(seconds) == 0:
        return {}
    ms = 1e3 * np.asarray(seconds)
    return {"median": float(np.median(ms)), "p99_9": float(np.quantile(ms, 0.999)), "max": float(ms.max()),
            "mean": float(ms.mean())}


def after_changes(P: np.ndarray, T: np.ndarray, changes, window: int) -> float:
    """nMSE over the `window` samples after each load change (normaliser: the whole stream's target
    variance per joint, as the running nMSE), averaged over the changes; NaN without changes."""
    var = target_variance(T)
    vals = [_window_nmse(P, T, var, c, c + window) for c in changes if c + window <= len(T)]
    return float(np.mean(vals)) if vals else float("nan")


def run_stream(cfg: InverseDynamicsConfig, seed: int) -> dict:
    s = load(cfg, seed)
    X, Y = s["X"], s["Y"]
    mu, sd = standardiser(s["hyper_X"])
    ymu, ysd = standardiser(s["hyper_Y"])
    Xs, Ys = (X - mu) / sd, (Y - ymu) / ysd
    unseen = ~s["in_hyper"]
    metrics: dict = {"stream": {"name": s["name"], "source": s["source"], "samples": len(X),
                                "unseen_samples": int(unseen.sum())}}
    if s["load_changes"] is not None:
        metrics["stream"]["load_changes"] = len(s["load_changes"])
    if len(s["test_X"]):
        metrics["stream"]["test_samples"] = len(s["test_X"])
    timing: dict = {}
    traces: dict = {"running": {}, "joint0": {"target": Y[:, 0]}, "load_changes": s["load_changes"]}

    HXs, HYs = (s["hyper_X"] - mu) / sd, (s["hyper_Y"] - ymu) / ysd
    kernel = None
    if any(m in KERNEL_METHODS for m in cfg.methods):
        kernel, fit_s, n_fit = fit_kernel(cfg, HXs, HYs, seed)
        metrics["kernel"] = {"lengthscales": kernel.lengthscales.tolist(), "signal_var": float(kernel.signal_var),
                             "noise_var": float(kernel.noise_var), "points": n_fit}
        timing["kernel_fit_s"] = fit_s
    lwpr_init_d = 1.0
    if "lwpr" in cfg.methods:
        lwpr_init_d, scores, search_s = choose_lwpr_init_d(cfg, HXs, HYs)
        metrics["lwpr_validation"] = {"init_d": lwpr_init_d, "hyper_nmse": scores}
        timing["lwpr_validation_s"] = search_s

    # Reference lines a trivial predictor reaches: the hyper part's mean torque, and the measured torque of
    # the previous sample (one sample late).
    references = {"still": np.broadcast_to(ymu, Y.shape), "one_step_late": previous_rows(Y)}
    metrics["reference"] = {k: score(P, Y, unseen, cfg.data.tail_fraction) for k, P in references.items()}
    for k, P in references.items():
        traces["running"][f"reference_{k}"] = running_nmse(P, Y, cfg.data.running_window)

    metrics["methods"] = {}
    for name in cfg.methods:
        model = make_method(name, cfg, X.shape[1], Y.shape[1], kernel, seed, lwpr_init_d)
        t0 = time.perf_counter()
        e = evaluate_stream(model, Xs, Ys)
        wall = time.perf_counter() - t0
        P = e["predictions"] * ysd + ymu
        metrics["methods"][name] = score(P, Y, unseen, cfg.data.tail_fraction)
        timing[name] = {"update_ms": _times_ms(e["update_seconds"]), "predict_ms": _times_ms(e["predict_seconds"]),
                        "wall_s": wall}
        if isinstance(model, WarmupTunedRegressor):
            timing[name]["warmup"] = {"tuning_s": model.tuning_seconds, "wait_s": model.wait_seconds,
                                      "phase": model.phase, "stage": model.stage, "kept": model.n_kept}
            metrics["methods"][name]["tuned_options"] = model.tuned_options
        traces["running"][name] = running_nmse(P, Y, cfg.data.running_window)
        traces["joint0"][name] = P[:, 0]
        if s["load_changes"]:
            metrics["methods"][name]["nmse_after_change"] = after_changes(P, Y, s["load_changes"],
                                                                         cfg.data.change_window)
        if len(s["test_X"]):
            # Generalisation (the paper's Fig. 5): the learned model predicts the test part without learning.
            T = evaluate_stream(model, (s["test_X"] - mu) / sd, learn=False)["predictions"] * ysd + ymu
            metrics["methods"][name]["test_nmse"] = float(nmse_per_joint(T, s["test_Y"]).mean())

    for name in cfg.methods:
        tuned = name.removesuffix("_default")
        if name != tuned and tuned in cfg.methods:
            for key in ("nmse", "nmse_last"):
                metrics["methods"][name][f"{key}_over_tuned"] = (metrics["methods"][name][key]
                                                                 / metrics["methods"][tuned][key])
    ranked = sorted(cfg.methods, key=lambda m: metrics["methods"][m]["nmse"])
    metrics["ranking"] = {"best": ranked[0], "best_nmse": metrics["methods"][ranked[0]]["nmse"],
                          "order": ranked,
                          "max_range_ratio": max(metrics["methods"][m]["max_range_ratio"] for m in cfg.methods)}
    metrics["ranking"]["rank"] = {m: ranked.index(m) + 1 for m in cfg.methods}  # 1 = lowest nMSE
    if "pcesn" in cfg.methods:
        metrics["ranking"]["pcesn_rank"] = ranked.index("pcesn") + 1
    if len(s["test_X"]):
        best_test = min(metrics["methods"][m]["test_nmse"] for m in cfg.methods)
        metrics["ranking"]["test_over_best"] = {m: metrics["methods"][m]["test_nmse"] / best_test
                                                for m in cfg.methods}
    return {"metrics": metrics, "timing": timing, "traces": traces}
