#!/usr/bin/env python3
"""IncrementalGP / LocalGPSet speed and drift, side by side with scikit-learn (issue 3).

One run measures, on the same machine:

- ``IncrementalGP.add`` (N-1 -> N points), ``update`` on a full model (a
  ``replace`` of the oldest point) and ``predict`` (mean + variance) at
  N = 100, 400, 800, 1500, 3000 with D = 20 inputs and M = 12 outputs, in
  both modes ("inverse": K_y^-1 by block inversion / Sherman–Morrison, the
  tracking paper's; "cholesky": the Cholesky factor);
- a from-scratch refit at the same N: myoctl's C++ ``GaussianProcess.fit``
  (Cholesky) and scikit-learn's ``GaussianProcessRegressor(optimizer=None).fit``
  with the same kernel;
- the memory-traffic bound: the time of one read pass and of one read+write
  pass over the stored packed inverse (N(N+1)/2 doubles) and of one read pass
  over a dense N×N matrix;
- ``LocalGPSet`` update and predict with 25 models of 1,500 points;
- mean-only prediction (issue 17): ``predict_mean_into`` against
  ``predict_into`` (mean + variance) for an exact ``GaussianProcess`` at
  N = 2,000, ``IncrementalGP`` at N = 1,500 in both modes (plain Cholesky
  mode keeps no α, so its mean still needs the forward solve), a
  ``LocalGPSet`` of 25 models × 400 points and ``SSGPR`` with 200 features
  (``--only mean_only`` runs this section alone);
- drift: both modes at N = 500 over 20,000 updates, with no refactoring at all
  and with the default refactoring, against an exact GP on the same points,
  in the speed table's setting and on an ill-conditioned robot-like stream
  (smooth trajectory, noise_var = 1e-6);
- the user's loop (issue 13): a sliding window of N = 1000 points over a
  smooth trajectory (each update adds a point and drops the oldest), 20,000
  updates each timed, median / p99 / p99.9 / max, both modes, the default
  refactor_every; then 20,000 updates paced as a 2 ms control loop, the
  blocking rebuild against the background one (refactor_lag = 400), beside
  the machine's own jitter for a fixed O(N²) step paced the same way (a
  learner's worst case cannot be better than that), and the drift against a
  fresh exact GP on the final window
  (``--only sliding_window`` runs this section alone and replaces it in the
  existing JSON).

Every per-call time is measured in C++ (myoctl._bench, monotonic
clock, GIL released) and reported as the median over the calls, with the
minimum; the machine is shared, so the load average is recorded too.
Results go to benchmarks/results/gp.json and a table is printed.

Targets (issue 3): add at N = 1500 within 2× of the memory-traffic bound of one
pass over the stored inverse (~2 ms here), >= 20× faster than the refit at
N = 1500, predict (mean + var) at N = 1500 under 1 ms.

Usage: gp_bench.py [--quick] [--output PATH] [--only sliding_window|mean_only]
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

# The shared helper sits beside this script; tests load the script by path.
sys.path.insert(0, str(Path(__file__).resolve().parent))
from machine_info import machine  # noqa: E402
import myoctl
from myoctl import gp
try:
    from myoctl import _bench  # the build tree's benchmark module (bindings/bench.cpp)
except ImportError as e:  # an installed package has no benchmark module
    raise SystemExit(f"gp_bench.py needs myoctl._bench: build with -DMYOCTL_BUILD_BENCHMARKS=ON and run with "
                     f"PYTHONPATH=<build>/python ({e})")

HERE = Path(__file__).resolve().parent
D, M = 20, 12
LENGTHSCALE, SIGNAL_VAR, NOISE_VAR = 3.0, 1.0, 0.01


def blas_info():
    try:
        from threadpoolctl import threadpool_info

        return [{k: i.get(k) for k in ("internal_api", "version", "num_threads")} for i in threadpool_info()]
    except Exception:  # threadpoolctl is optional
        return []


def data(n, rng):
    X = rng.uniform(-1.0, 1.0, size=(n, D))
    Y = np.stack([np.sin(X[:, j % D] + 0.3 * j) + 0.1 * X[:, (j + 1) % D] for j in range(M)], axis=1)
    return X, Y + 0.05 * rng.standard_normal(Y.shape)


def stats(t):
    t = np.asarray(t) * 1e3
    return {"median_ms": float(np.median(t)), "min_ms": float(t.min()), "n": int(t.size)}


def kernel():
    return gp.SEKernel(np.full(D, LENGTHSCALE), SIGNAL_VAR, NOISE_VAR)


def sklearn_kernel():
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

    return ConstantKernel(SIGNAL_VAR, "fixed") * RBF(np.full(D, LENGTHSCALE), "fixed") + WhiteKernel(NOISE_VAR, "fixed")


def speed_row(n, calls, refit_repeats, rng):
    X, Y = data(n + calls, rng)
    row = {"N": n}
    for mode in ("inverse", "cholesky"):
        g = gp.IncrementalGP(kernel(), max_points=n, n_outputs=M, mode=mode, refactor_every=0)
        g.fit(X[: n - 1], Y[: n - 1])
        add = _bench.time_add(g, X[n:], Y[n:])            # N-1 -> N, then the new point is removed
        g.add(X[n - 1], Y[n - 1])
        replace = _bench.time_update(g, X[n:], Y[n:])     # full: replace the oldest
        predict = _bench.time_predict(g, X[n:])
        row[mode] = {"add": stats(add), "replace": stats(replace), "predict": stats(predict),
                     "check_refactors": g.n_check_refactors, "schur_clamps": g.n_schur_clamps}
    refit = _bench.time_refit(kernel(), X[:n], Y[:n], refit_repeats)
    row["refit_cpp"] = stats(refit)
    try:
        from sklearn.gaussian_process import GaussianProcessRegressor

        times = []
        for _ in range(refit_repeats):
            reg = GaussianProcessRegressor(sklearn_kernel(), alpha=1e-10, optimizer=None)
            t0 = time.perf_counter()
            reg.fit(X[:n], Y[:n])
            times.append(time.perf_counter() - t0)
        row["refit_sklearn"] = stats(times)
    except ImportError:
        row["refit_sklearn"] = None
    packed = n * (n + 1) // 2
    r_packed, rw_packed, _ = _bench.memory_pass(packed, 10)
    r_dense, _, _ = _bench.memory_pass(n * n, 10)
    row["bound"] = {"read_packed_ms": 1e3 * r_packed, "read_write_packed_ms": 1e3 * rw_packed,
                    "read_dense_ms": 1e3 * r_dense}
    add_ms = row["inverse"]["add"]["median_ms"]
    row["ratios"] = {
        "inverse_add_over_read_write_pass": add_ms / row["bound"]["read_write_packed_ms"],
        "inverse_add_over_dense_read_pass": add_ms / row["bound"]["read_dense_ms"],
        "refit_cpp_over_inverse_add": row["refit_cpp"]["median_ms"] / add_ms,
        "refit_cpp_over_cholesky_add": row["refit_cpp"]["median_ms"] / row["cholesky"]["add"]["median_ms"],
    }
    if row["refit_sklearn"]:
        row["ratios"]["refit_sklearn_over_inverse_add"] = row["refit_sklearn"]["median_ms"] / add_ms
    return row


def local_set(n_models, n_points, n_pred, calls, rng):
    """LocalGPSet with n_models full local models. The centres lie on a line,
    two lengthscales apart: a sample is much closer to its own model's centre
    (closeness ~0.8 > min_closeness) than to a neighbour's (~0.1), so every
    model fills, and a prediction blends the n_pred nearest models with
    non-zero weights."""
    centres = np.zeros((n_models, D))
    centres[:, 0] = 2.0 * LENGTHSCALE * np.arange(n_models)
    s = gp.LocalGPSet(kernel(), max_models=n_models, max_points_per_model=n_points, min_closeness=0.5,
                      n_pred=n_pred, n_outputs=M, refactor_every=0)
    t0 = time.perf_counter()
    for chunk in range(n_points):
        X = centres + 0.8 * rng.uniform(-1, 1, size=(n_models, D))
        Y = np.sin(X[:, :M])
        _bench.time_update(s, X, Y)
    fill = time.perf_counter() - t0
    assert s.n_models == n_models and s.size == n_models * n_points, (s.n_models, s.size)
    k = rng.integers(n_models, size=calls)
    X = centres[k] + 0.8 * rng.uniform(-1, 1, size=(calls, D))
    w = np.sort(np.stack([s.closeness(x) for x in X]), axis=1)[:, ::-1]
    predict = _bench.time_predict(s, X)
    update = _bench.time_update(s, X, np.sin(X[:, :M]))
    return {"n_models": n_models, "points_per_model": n_points, "n_pred": n_pred, "fill_s": fill,
            "median_closeness_of_blended_models": np.median(w[:, :n_pred], axis=0).tolist(),
            "update": stats(update), "predict": stats(predict)}


def mean_only(n_exact, n_online, n_models, n_points, n_features, calls, rng):
    """Per-call time of a prediction with and without the variance, for every
    GP model, on the speed table's data (D = 20, M = 12)."""
    X, Y = data(max(n_exact, n_online, n_models * n_points) + calls, rng)
    Q = X[-calls:] + 0.1 * rng.standard_normal((calls, D))
    rows = []

    def row(name, n, model, timer, queries=Q):
        full = stats(timer(model, queries, True))
        mean = stats(timer(model, queries, False))
        rows.append({"model": name, "N": n, "with_variance": full, "mean_only": mean,
                     "speedup": full["median_ms"] / mean["median_ms"]})

    exact = gp.GaussianProcess(kernel())
    exact.fit(X[:n_exact], Y[:n_exact])
    row("GaussianProcess", n_exact, exact, _bench.time_gp_predict)
    for mode in ("inverse", "cholesky"):
        for drop in ("oldest", "least_change"):
            g = gp.IncrementalGP(kernel(), max_points=n_online, n_outputs=M, mode=mode, drop=drop, refactor_every=0)
            g.fit(X[:n_online], Y[:n_online])
            row(f"IncrementalGP {mode}/{drop}", n_online, g, _bench.time_predict)
    s = gp.LocalGPSet(kernel(), max_models=n_models, max_points_per_model=n_points, min_closeness=0.5, n_pred=2,
                      n_outputs=M, refactor_every=0)
    centres = np.zeros((n_models, D))
    centres[:, 0] = 2.0 * LENGTHSCALE * np.arange(n_models)
    for _ in range(n_points):
        Xc = centres + 0.8 * rng.uniform(-1, 1, size=(n_models, D))
        s.update_sequence(Xc, np.sin(Xc[:, :M]))
    Qs = centres[rng.integers(n_models, size=calls)] + 0.8 * rng.uniform(-1, 1, size=(calls, D))
    row("LocalGPSet (n_pred 2)", f"{n_models} x {n_points}", s, _bench.time_predict, Qs)
    sparse = gp.SSGPR(n_features, kernel(), n_outputs=M)
    sparse.update_sequence(X[:n_online], Y[:n_online])
    row("SSGPR", f"F = {n_features}", sparse, _bench.time_predict)
    return rows


def print_mean_only(rows):
    print(f"\n{'mean-only prediction':<34} {'N':>10} {'with variance':>14} {'mean only':>10} {'speedup':>8}")
    for r in rows:
        print(f"{r['model']:<34} {str(r['N']):>10} {r['with_variance']['median_ms']:>11.4f} ms "
              f"{r['mean_only']['median_ms']:>7.4f} ms {r['speedup']:>7.1f}x")


def trajectory(n, d, m, rng):
    """A smooth random walk through the input space (successive inputs close,
    as on a robot), with a smooth target and tiny noise."""
    X = np.empty((n, d))
    x, v = np.zeros(d), np.zeros(d)
    for i in range(n):
        v = 0.95 * v + 0.05 * rng.standard_normal(d)
        x = 0.99 * x + 0.1 * v
        X[i] = x
    Y = np.stack([np.sin(3.0 * X[:, 0] + j) for j in range(m)], axis=1)
    return X, Y + 1e-3 * rng.standard_normal(Y.shape)


DRIFT_SCENARIOS = {
    # The speed table's setting: well conditioned.
    "uniform": {"D": D, "M": M, "lengthscale": LENGTHSCALE, "noise_var": NOISE_VAR, "inputs": "uniform in [-1, 1]^D"},
    # A robot-like stream with little noise: K_y is ill conditioned.
    "trajectory": {"D": 4, "M": 2, "lengthscale": 1.0, "noise_var": 1e-6, "inputs": "smooth random walk"},
}


def window_queries(X, n, rng):
    """100 query inputs for the model holding the last n rows of X: 50 uniform
    over X's range and 50 near stored points."""
    d = X.shape[1]
    return np.concatenate([rng.uniform(X.min(0), X.max(0), size=(50, d)),
                           X[-n:][rng.integers(n, size=50)] + 0.01 * rng.standard_normal((50, d))])


def rel_errors(k, g, queries):
    """Max relative error of g's mean and variance at the queries against an
    exact GP (Cholesky, from scratch) on g's stored points."""
    exact = gp.GaussianProcess(k)
    exact.fit(g.X, g.Y)
    mu, var = exact.predict_batch(queries)
    m2, v2 = g.predict_batch(queries)
    return float(np.abs(m2 - mu).max() / np.abs(mu).max()), float(np.abs(v2 - var).max() / var.max())


def drift(n, updates, every, rng):
    """Relative error against an exact GP (Cholesky, from scratch) on the same
    points, every `every` updates, for each scenario, mode and refactor setting;
    and the error right after an explicit refactor() at the end (the
    representation's own error, without accumulated drift)."""
    out = {}
    for name, sc in DRIFT_SCENARIOS.items():
        k = gp.SEKernel(np.full(sc["D"], sc["lengthscale"]), SIGNAL_VAR, sc["noise_var"])
        if sc["inputs"].startswith("uniform"):
            X, Y = data(n + updates, rng)
        else:
            X, Y = trajectory(n + updates, sc["D"], sc["M"], rng)
        queries = window_queries(X, n, rng)

        def errors(g):
            return rel_errors(k, g, queries)

        for mode in ("inverse", "cholesky"):
            for label, kwargs in (("no_refactor", {"refactor_every": 0, "check_tolerance": 1e300}),
                                  ("default", {})):
                g = gp.IncrementalGP(k, max_points=n, n_outputs=sc["M"], mode=mode, **kwargs)
                _bench.time_update(g, X[:n], Y[:n])
                curve, times = [], []
                for start in range(n, n + updates, every):
                    times.append(_bench.time_update(g, X[start:start + every], Y[start:start + every]))
                    em, ev = errors(g)
                    curve.append({"updates": start + every - n, "mean_rel_err": em, "var_rel_err": ev})
                refactors, check_refactors, clamps = g.n_refactors, g.n_check_refactors, g.n_schur_clamps
                g.refactor()
                em, ev = errors(g)
                out[f"{name}/{mode}/{label}"] = {
                    "curve": curve, "after_refactor": {"mean_rel_err": em, "var_rel_err": ev},
                    "refactors": refactors, "check_refactors": check_refactors, "schur_clamps": clamps,
                    "update": stats(np.concatenate(times))}
    return out


SLIDING_SCENARIOS = {
    # Robot-like inputs (the drift table's smooth random walk) at a moderate
    # and at a low noise level; the kernel of the drift table's trajectory.
    "noise_1e-2": {"D": 4, "M": 2, "lengthscale": 1.0, "noise_var": 1e-2},
    "noise_1e-6": {"D": 4, "M": 2, "lengthscale": 1.0, "noise_var": 1e-6},
}


def percentiles(t):
    t = np.asarray(t) * 1e3
    p50, p99, p999 = np.percentile(t, [50.0, 99.0, 99.9])
    return {"median_ms": float(p50), "p99_ms": float(p99), "p999_ms": float(p999), "max_ms": float(t.max()),
            "max_over_median": float(t.max() / p50), "n": int(t.size)}


# The paced rows of the sliding-window section: a control loop of
# PACED_PERIOD_S, PACED_UPDATES updates, the blocking rebuild (lag 0) against
# the background one with PACED_LAG updates (0.8 s here). The worker has to
# fit (about 0.33 s at N = 1000 in inverse mode on this machine, more while
# the control thread shares the memory bus) and replay the lag's updates
# (about 0.45 ms each) within the lag, or the update that swaps waits: 256
# (0.5 s) was measured too short once in 20 rebuilds (a 127 ms wait).
PACED_PERIOD_S = 0.002
PACED_UPDATES = 20000
PACED_LAG = 400


def sliding_window(n, updates, rng):
    """The user's loop (issue 13): a window of the last n points of a smooth
    trajectory, each update() adding a point and dropping the oldest (the
    default drop policy), every update timed (C++ clock, GIL released), with
    the default refactor_every; then paced as a control loop (PACED_*), the
    blocking rebuild against the background one; then the drift of mean and
    variance against a fresh exact GP on the final window. The first n
    points fill the model untimed."""
    defaults = gp.IncrementalGPConfig()
    out = {"N": n, "updates": updates, "refactor_every": defaults.refactor_every, "drop": "oldest",
           "paced": {"period_s": PACED_PERIOD_S, "updates": PACED_UPDATES, "refactor_lag": PACED_LAG},
           "scenarios": SLIDING_SCENARIOS, "results": {}}
    # The jitter floor: a fixed rank-one update of an N×N matrix, paced as the rows below.
    ref = _bench.time_rank_one(n, min(updates, PACED_UPDATES), PACED_PERIOD_S, thread_cpu=True)
    out["reference"] = {"what": "fixed symmetric rank-one update of an N×N matrix, paced as the paced rows",
                        "period_s": PACED_PERIOD_S, "updates": int(ref.shape[0]), "update": percentiles(ref[:, 0]),
                        "update_thread_cpu": percentiles(ref[:, 1])}
    for name, sc in SLIDING_SCENARIOS.items():
        k = gp.SEKernel(np.full(sc["D"], sc["lengthscale"]), SIGNAL_VAR, sc["noise_var"])
        X, Y = trajectory(n + updates, sc["D"], sc["M"], rng)
        queries = window_queries(X, n, rng)
        rows = [(m, 0, 0.0, updates) for m in ("inverse", "cholesky")]
        rows += [(m, lag, PACED_PERIOD_S, min(updates, PACED_UPDATES)) for m in ("inverse", "cholesky")
                 for lag in (0, PACED_LAG)]
        for mode, lag, period, count in rows:
            g = gp.IncrementalGP(k, max_points=n, n_outputs=sc["M"], mode=mode, drop="oldest", refactor_lag=lag)
            _bench.time_update(g, X[:n], Y[:n])
            before = (g.n_refactors, g.n_check_refactors, g.n_schur_clamps)
            t, cpu = _bench.time_update(g, X[n:n + count], Y[n:n + count], period, thread_cpu=True).T
            em, ev = rel_errors(k, g, queries)
            slowest = np.argsort(t)[::-1][:5]
            key = f"{name}/{mode}" + (f"/paced/lag{lag}" if period else "")
            out["results"][key] = {
                "refactor_lag": lag, "period_s": period, "updates": count,
                "update": percentiles(t),
                # The same calls' thread-CPU time: their own cost without the
                # time the thread was preempted (the VM's jitter, see the
                # reference row) or waited for the worker (refactor_wait_s).
                "update_thread_cpu": percentiles(cpu),
                "slowest": [{"update": int(i), "ms": float(1e3 * t[i])} for i in slowest],
                "refactors": g.n_refactors - before[0], "check_refactors": g.n_check_refactors - before[1],
                "schur_clamps": g.n_schur_clamps - before[2],
                "refactor_wait_s": g.refactor_wait_seconds,
                "final_window": {"mean_rel_err": em, "var_rel_err": ev}}
    return out


def print_sliding(sw):
    print(f"\nSliding window, N = {sw['N']} (add one, drop the oldest), refactor_every = {sw['refactor_every']}; "
          f"paced rows: a {1e3 * sw['paced']['period_s']:g} ms control loop: ms per update; drift vs a fresh exact "
          f"GP on the final window")
    def line(u):
        return (f"median {u['median_ms']:.3f} p99 {u['p99_ms']:.3f} p99.9 {u['p999_ms']:.3f} max {u['max_ms']:.1f} "
                f"(max/median {u['max_over_median']:.1f})")

    r = sw["reference"]
    print(f"  {'machine jitter (rank-one, paced)':>32} ({r['updates']:>5} steps): wall {line(r['update'])}; "
          f"thread CPU {line(r['update_thread_cpu'])}")
    for name, r in sw["results"].items():
        f = r["final_window"]
        print(f"  {name:>32} ({r['updates']:>5} updates): wall {line(r['update'])}; thread CPU "
              f"{line(r['update_thread_cpu'])}; refactors {r['refactors']} (check {r['check_refactors']}), waited "
              f"{r['refactor_wait_s']:.3f} s; mean {f['mean_rel_err']:.1e} var {f['var_rel_err']:.1e}")


def print_table(result):
    print(f"\nIncrementalGP, D = {D}, M = {M}: median ms per call (machine: {result['machine']['cpu']}, "
          f"load {result['machine']['load_average'][0]:.1f})")
    head = ("N", "inv add", "inv repl", "inv pred", "chol add", "chol repl", "chol pred", "refit C++",
            "refit skl", "rw pass", "dense rd", "add/rw", "refit/add")
    print(" ".join(f"{h:>9}" for h in head))
    for r in result["speed"]:
        skl = r["refit_sklearn"]["median_ms"] if r["refit_sklearn"] else float("nan")
        vals = (r["N"], r["inverse"]["add"]["median_ms"], r["inverse"]["replace"]["median_ms"],
                r["inverse"]["predict"]["median_ms"], r["cholesky"]["add"]["median_ms"],
                r["cholesky"]["replace"]["median_ms"], r["cholesky"]["predict"]["median_ms"],
                r["refit_cpp"]["median_ms"], skl, r["bound"]["read_write_packed_ms"], r["bound"]["read_dense_ms"],
                r["ratios"]["inverse_add_over_read_write_pass"], r["ratios"]["refit_cpp_over_inverse_add"])
        print(f"{vals[0]:>9d} " + " ".join(f"{v:>9.3f}" if v < 1000 else f"{v:>9.1f}" for v in vals[1:]))
    ls = result["local_gp_set"]
    print(f"\nLocalGPSet {ls['n_models']} models × {ls['points_per_model']} points, n_pred = {ls['n_pred']}: "
          f"update {ls['update']['median_ms']:.3f} ms, predict {ls['predict']['median_ms']:.3f} ms "
          f"(weights of the blended models ~{', '.join(f'{w:.2f}' for w in ls['median_closeness_of_blended_models'])}; "
          f"filled in {ls['fill_s']:.1f} s)")
    print(f"\nDrift at N = {result['drift_setting']['N']} (max relative error vs an exact GP on the same points; "
          f"'fresh' = right after refactor()):")
    for name, d in result["drift"].items():
        last, fresh = d["curve"][-1], d["after_refactor"]
        print(f"  {name:>31}: after {last['updates']:>6} updates mean {last['mean_rel_err']:.1e} "
              f"var {last['var_rel_err']:.1e} (fresh {fresh['mean_rel_err']:.1e} / {fresh['var_rel_err']:.1e}); "
              f"refactors {d['refactors']} (check {d['check_refactors']}), "
              f"median {d['update']['median_ms']:.3f} ms/update")


def write_json(path, result):
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(result, indent=2) + "\n")
    tmp.replace(path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="tiny sizes (a smoke run for the test suite)")
    ap.add_argument("--output", type=Path, default=HERE / "results" / "gp.json")
    ap.add_argument("--only", choices=("sliding_window", "mean_only"),
                    help="run this section only and replace it in the existing --output (other sections kept)")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(0)
    t_start = time.perf_counter()
    if args.quick:
        sizes, calls, refit_repeats = (50, 120), 10, 1
        local = dict(n_models=3, n_points=40, n_pred=2, calls=10)
        drift_setting = dict(n=60, updates=200, every=100)
        sliding_setting = dict(n=60, updates=300)
        mean_setting = dict(n_exact=80, n_online=60, n_models=3, n_points=20, n_features=20, calls=10)
    else:
        sizes, calls, refit_repeats = (100, 400, 800, 1500, 3000), 60, 3
        local = dict(n_models=25, n_points=1500, n_pred=2, calls=200)
        drift_setting = dict(n=500, updates=20000, every=2000)
        sliding_setting = dict(n=1000, updates=20000)
        mean_setting = dict(n_exact=2000, n_online=1500, n_models=25, n_points=400, n_features=200, calls=200)
    if args.only == "mean_only":
        info = machine()
        rows = mean_only(rng=np.random.default_rng(17), **mean_setting)
        result = json.loads(args.output.read_text()) if args.output.exists() else {}
        result["mean_only"] = {"machine": info, "rows": rows, "setting": mean_setting}
        result["mean_only"]["machine"]["load_average_end"] = list(os.getloadavg())
        write_json(args.output, result)
        print_mean_only(rows)
        print(f"\nwrote the mean_only section of {args.output} in {time.perf_counter() - t_start:.0f} s")
        return result
    if args.only == "sliding_window":
        # Its own seed, so that the section gives the same data alone or in a full run.
        info = machine()  # before the run: its load average is the load the run started in
        sw = sliding_window(rng=np.random.default_rng(13), **sliding_setting)
        sw["machine"] = info
        sw["machine"]["load_average_end"] = list(os.getloadavg())
        sw["run_seconds"] = time.perf_counter() - t_start
        result = json.loads(args.output.read_text()) if args.output.exists() else {}
        result["sliding_window"] = sw
        write_json(args.output, result)
        print_sliding(sw)
        print(f"\nwrote the sliding_window section of {args.output} in {sw['run_seconds']:.0f} s")
        return result
    result = {"machine": machine(), "blas": blas_info(),
              "versions": {"myoctl": myoctl.__version__, "numpy": np.__version__},
              "setting": {"D": D, "M": M, "kernel": repr(kernel()), "calls_per_size": calls,
                          "refit_repeats": refit_repeats, "quick": args.quick}}
    try:
        import sklearn

        result["versions"]["scikit-learn"] = sklearn.__version__
    except ImportError:
        pass
    result["speed"] = [speed_row(n, calls, refit_repeats, rng) for n in sizes]
    result["local_gp_set"] = local_set(rng=rng, **local)
    result["drift_setting"] = {"N": drift_setting["n"], "updates": drift_setting["updates"],
                               "scenarios": DRIFT_SCENARIOS}
    result["drift"] = drift(rng=rng, **drift_setting)
    result["sliding_window"] = sliding_window(rng=np.random.default_rng(13), **sliding_setting)
    result["mean_only"] = {"rows": mean_only(rng=np.random.default_rng(17), **mean_setting), "setting": mean_setting}
    result["machine"]["load_average_end"] = list(os.getloadavg())
    result["run_seconds"] = time.perf_counter() - t_start
    write_json(args.output, result)
    print_table(result)
    print_sliding(result["sliding_window"])
    print_mean_only(result["mean_only"]["rows"])
    print(f"\nwrote {args.output} in {result['run_seconds']:.0f} s")
    return result


if __name__ == "__main__":
    main()
