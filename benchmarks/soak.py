#!/usr/bin/env python3
"""Soak: 10^6 updates of every online learner, checked for silent corruption.

For each learner (every registered online regressor, ``myoctl.registered_regressors()``,
plus the echo state network) and each setting:

- excitation ``rich``: every input channel is N(0, 1); ``poor``: the last input
  channel is always 0, so a readout feature (BayesianLinearRegression's own
  input, PCESN's raw-input feature) is never excited;
- forgetting ``none`` / ``0.99`` where the learner has a forgetting factor
  (BayesianLinearRegression, PCESN); the GPs bound their memory by their
  point budget instead and run once per excitation;

it records, over ``--updates`` updates (default 10^6):

- ``drift``: the largest relative difference, over ``--checkpoints``
  checkpoints, between the online model and a fresh exact solve on the same
  data, where one exists: BayesianLinearRegression and PCESN's readout against
  the weighted least-squares posterior (regularised forgetting,
  bayesian_linear_regression.h; for PCESN on the features the readout saw),
  SSGPR against the batch solve on its random features, IncrementalGP and each
  of LocalGPSet's local models against an exact GP (myoctl.gp.GaussianProcess)
  on the points it holds, at probe inputs. None where no exact solve exists
  (the echo state network learns nothing);
- ``nan``: non-finite predictions (mean or variance) at 64 probe inputs at
  every checkpoint, plus non-finite states;
- ``rss_growth_bytes``: resident set size at the end minus after the second
  chunk and the first checkpoint (each setting runs in its own process);
- ``update_ms``: median, p99, p99.9 and max of the per-update time. Learners
  behind the OnlineRegressor interface are timed in C++
  (``myoctl._bench.time_update``); PCESN (whose readout features are read
  after each update) and the echo state network are timed in Python around the
  bound call, which adds about 1 us of call overhead;
- ``runtime_s``: wall time of the setting.

Targets (issue 13): no NaN, drift <= 1e-8 relative, RSS growth <= 1 MB over
10^6 updates for every learner.

Usage: soak.py [--updates N] [--learners a,b,...] [--checkpoints K] [--in-process] [--output PATH]
A quick smoke run: ``soak.py --updates 2000 --in-process`` (a few seconds). Results go to
benchmarks/results/soak.json (written to a temporary name, then renamed); the GP
learners' 10^6-update run is ``--learners incremental_gp,local_gp_set,ssgpr --output
benchmarks/results/soak_gp.json``.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from machine_info import machine  # noqa: E402
import myoctl  # noqa: E402
from myoctl import gp, reservoir  # noqa: E402

HERE = Path(__file__).resolve().parent
D = 4            # input channels
CHUNK = 10_000   # samples generated (and timed) at once
N_PROBES = 64
NOISE_VAR = 1e-2
FORGETTING = 0.99
PCESN_UNITS = 50
# The registered learners that are reservoirs with a Bayesian readout.
RESERVOIRS = ("pcesn", "esn")
ESN_UNITS = 100

# Learner settings: small enough that 10^6 updates of every learner run in a
# few minutes on one core, large enough to exercise each update path (the GPs
# are full after a few hundred samples, so every later update replaces).
# IncrementalGP's refactor_every is prime (997, near the default 1000): with
# the default, every checkpoint (a multiple of CHUNK) would fall right after a
# rebuild and measure no drift at all.
GP_OPTIONS = {
    "incremental_gp": dict(max_points=150, noise_var=NOISE_VAR, refactor_every=997),
    "local_gp_set": dict(max_models=4, max_points_per_model=40, noise_var=NOISE_VAR),
    "ssgpr": dict(n_features=40, noise_var=NOISE_VAR),
}


def rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def settings(learner: str) -> list[dict]:
    forgets = learner in ("bayesian_linear_regression", *RESERVOIRS)
    return [dict(excitation=e, forgetting=f) for e in ("rich", "poor")
            for f in ((None, FORGETTING) if forgets else (None,))]


class Stream:
    """Seeded inputs (CHUNK, D) and targets (CHUNK, 1): y = sin(x . w) + noise
    for the GPs and the reservoir, y = x . w + noise for the linear model."""

    def __init__(self, excitation: str, linear: bool, seed: int):
        self.rng = np.random.default_rng(seed)
        self.poor = excitation == "poor"
        self.linear = linear
        self.w = self.rng.normal(size=D) / np.sqrt(D)

    def chunk(self, n: int):
        X = self.rng.normal(size=(n, D))
        if self.poor:
            X[:, -1] = 0.0
        s = X @ self.w
        Y = (s if self.linear else np.sin(s)) + np.sqrt(NOISE_VAR) * self.rng.normal(size=n)
        return X, Y[:, None]


def rel(a, b) -> float:
    scale = np.linalg.norm(b)
    return float(np.linalg.norm(a - b) / scale) if scale > 0 else float(np.linalg.norm(a))


class WeightedLeastSquares:
    """The exact posterior recursive Bayesian regression with regularised
    forgetting equals (bayesian_linear_regression.h):
    J = lambda^t I / s0^2 + sum_s lambda^(t-s) (c_s c_s^T / sigma^2 + w e_i(s) e_i(s)^T),
    M = J^-1 sum_s lambda^(t-s) c_s y_s^T / sigma^2, i(s) = s mod F, w = F (1 - lambda) / s0^2.
    Kept as running sums, discounted chunk by chunk."""

    def __init__(self, F: int, forgetting: float | None, prior_var: float, noise_var: float):
        self.F, self.lam = F, 1.0 if forgetting is None else forgetting
        self.prior_var, self.noise_var = prior_var, noise_var
        self.J = np.eye(F) / prior_var
        self.h = np.zeros((F, 1))
        self.t = 0

    def add(self, C, Y):
        n = len(C)
        ages = np.arange(n - 1, -1, -1, dtype=float)
        weights = self.lam ** ages / self.noise_var
        decay = self.lam ** n
        self.J *= decay
        self.h *= decay
        self.J += (C * weights[:, None]).T @ C
        self.h += (C * weights[:, None]).T @ Y
        if self.lam < 1.0:
            w = self.F * (1.0 - self.lam) / self.prior_var
            idx = (self.t + np.arange(n)) % self.F
            np.add.at(self.J, (idx, idx), w * self.lam ** ages)
        self.t += n

    def solve(self):
        S = np.linalg.inv(self.J)
        S = 0.5 * (S + S.T)
        return S @ self.h, S


def exact_gp_drift(model, probes) -> float:
    """Relative difference of an IncrementalGP's mean from an exact GP on its points."""
    exact = gp.GaussianProcess(model.kernel)
    exact.fit(model.X, model.Y)
    a = np.array([model.predict(x).mean for x in probes])
    b = np.array([exact.predict(x).mean for x in probes])
    return rel(a, b)


def time_python(call, n: int, times: np.ndarray, offset: int):
    for i in range(n):
        t0 = time.perf_counter_ns()
        call(i)
        times[offset + i] = (time.perf_counter_ns() - t0) * 1e-9


def run_setting(learner: str, excitation: str, forgetting: float | None, updates: int, checkpoints: int,
                seed: int = 0) -> dict:
    from myoctl import _bench  # the build tree's timing helpers (bindings/bench.cpp)

    start = time.perf_counter()
    times = np.full(updates, np.nan)  # written now, so its pages are resident before the RSS baseline
    probes = np.random.default_rng(seed + 1).normal(size=(N_PROBES, D))
    if excitation == "poor":
        probes[:, -1] = 0.0
    stream = Stream(excitation, linear=learner == "bayesian_linear_regression", seed=seed)
    every = max(CHUNK, updates // max(checkpoints, 1))
    nan, drift, exact = 0, [], None
    features = None

    if learner == "echo_state_network":
        model = reservoir.EchoStateNetwork(D, ESN_UNITS, seed=seed)
    elif learner in RESERVOIRS:
        # Both without a PCA layer (whose features the exact check would not
        # see): "esn" through the registry, "pcesn" as the class.
        if learner == "esn":
            model = myoctl.make_regressor("esn", D, 1, n_units=PCESN_UNITS, noise_var=NOISE_VAR,
                                          forgetting=forgetting or 1.0, seed=seed)
        else:
            model = reservoir.PCESN(D, 1, n_components=0, n_units=PCESN_UNITS, noise_var=NOISE_VAR,
                                    forgetting=forgetting or 1.0, seed=seed)
        exact = WeightedLeastSquares(model.n_features, forgetting, 1.0, NOISE_VAR)
        features = np.zeros((CHUNK, model.n_features))
    elif learner == "bayesian_linear_regression":
        model = myoctl.make_regressor(learner, D, 1, noise_var=NOISE_VAR, forgetting=forgetting or 1.0)
        exact = WeightedLeastSquares(D, forgetting, 1.0, NOISE_VAR)
    else:
        model = myoctl.make_regressor(learner, D, 1, **GP_OPTIONS.get(learner, {}))
        if learner == "ssgpr":
            exact = WeightedLeastSquares(2 * model.n_features, None, 1.0, NOISE_VAR)
            exact.J = NOISE_VAR * np.eye(2 * model.n_features)  # A = sigma_n^2 I + sum phi phi^T
            exact.noise_var = 1.0
            features = np.zeros((CHUNK, 2 * model.n_features))

    rss_start = None
    done = 0
    while done < updates:
        n = min(CHUNK, updates - done)
        X, Y = stream.chunk(n)
        if learner == "echo_state_network":
            time_python(lambda i: model.step(X[i]), n, times, done)
            nan += int(not np.isfinite(model.state).all())
        elif learner in RESERVOIRS:
            for i in range(n):
                t0 = time.perf_counter_ns()
                model.update(X[i], Y[i])
                times[done + i] = (time.perf_counter_ns() - t0) * 1e-9
                features[i] = model.features
            exact.add(features[:n], Y)
        else:
            times[done:done + n] = _bench.time_update(model, X, Y)
            if learner == "bayesian_linear_regression":
                exact.add(X, Y)
            elif learner == "ssgpr":
                for i in range(n):
                    features[i] = model.features(X[i])
                exact.add(features[:n], Y)
        done += n
        # A checkpoint after the first chunk too: it also loads the code and
        # buffers of the checks (LAPACK, the exact GP) before the RSS baseline.
        if done == n or done % every == 0 or done == updates:
            nan += count_nan(learner, model, probes)
            d = checkpoint_drift(learner, model, exact, probes)
            if d is not None:
                drift.append(d)
        # The baseline after two chunks: from then on the stream's arrays of
        # the previous and the next chunk are both allocated and reused.
        if rss_start is None and (done >= 2 * CHUNK or done == updates):
            rss_start = rss_bytes()
    rss_end = rss_bytes()
    t_ms = np.sort(times) * 1e3
    return {
        "learner": learner, "excitation": excitation, "forgetting": forgetting, "updates": updates,
        "drift": max(drift) if drift else None, "drift_checkpoints": len(drift), "nan": nan,
        "rss_growth_bytes": rss_end - rss_start,
        "update_ms": {"median": float(np.median(t_ms)), "p99": float(np.quantile(t_ms, 0.99)),
                      "p99.9": float(np.quantile(t_ms, 0.999)), "max": float(t_ms[-1])},
        "timer": "python" if learner in (*RESERVOIRS, "echo_state_network") else "c++",
        "runtime_s": time.perf_counter() - start,
    }


def count_nan(learner: str, model, probes) -> int:
    if learner == "echo_state_network":
        return 0  # its state is checked after every chunk
    if learner in RESERVOIRS:
        # predict() would advance the stream: probe a copy of the readout on
        # features c = [reservoir state in (-1, 1), raw input, 1] instead.
        readout = model.readout
        states = np.random.default_rng(2).uniform(-1.0, 1.0, size=(len(probes), PCESN_UNITS))
        C = np.hstack([states, probes, np.ones((len(probes), 1))])
        means, variances = readout.predict_sequence(C)
        return int((~np.isfinite(means).all(axis=1)).sum() + (~np.isfinite(variances)).sum())
    return int(sum(not (np.isfinite(p.mean).all() and np.isfinite(p.variance))
                   for p in (model.predict(x) for x in probes)))


def checkpoint_drift(learner: str, model, exact, probes) -> float | None:
    if learner in ("bayesian_linear_regression", *RESERVOIRS):
        blr = model if learner == "bayesian_linear_regression" else model.readout
        M, S = exact.solve()
        return max(rel(blr.weights, M), rel(blr.covariance, S))
    if learner == "ssgpr":
        M, _ = exact.solve()
        return rel(model.weights, M)
    if learner == "incremental_gp":
        return exact_gp_drift(model, probes)
    if learner == "local_gp_set":
        return max((exact_gp_drift(model.model(k), probes) for k in range(model.n_models)), default=None)
    return None


def all_learners() -> list[str]:
    return sorted(set(myoctl.registered_regressors()) | {"echo_state_network"})


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--updates", type=int, default=1_000_000)
    ap.add_argument("--learners", default="all", help="comma-separated names, or 'all': " + ", ".join(all_learners()))
    ap.add_argument("--checkpoints", type=int, default=10)
    ap.add_argument("--output", type=Path, default=HERE / "results" / "soak.json")
    ap.add_argument("--in-process", action="store_true",
                    help="run every setting in this process (faster start; RSS growth then not isolated)")
    ap.add_argument("--one", help=argparse.SUPPRESS)  # internal: one setting as JSON on stdout
    args = ap.parse_args(argv)
    if args.updates < 1:
        ap.error(f"--updates must be >= 1, got {args.updates}")
    if args.checkpoints < 1:
        ap.error(f"--checkpoints must be >= 1, got {args.checkpoints}")
    if args.one:
        learner, excitation, forgetting = args.one.split(":")
        print(json.dumps(run_setting(learner, excitation, None if forgetting == "none" else float(forgetting),
                                     args.updates, args.checkpoints)))
        return {}
    learners = all_learners() if args.learners == "all" else args.learners.split(",")
    unknown = set(learners) - set(all_learners())
    if unknown:
        ap.error(f"--learners: unknown {sorted(unknown)}; known: {all_learners()}")
    rows = []
    for learner in learners:
        for s in settings(learner):
            one = f"{learner}:{s['excitation']}:{'none' if s['forgetting'] is None else s['forgetting']}"
            if args.in_process:
                row = run_setting(learner, s["excitation"], s["forgetting"], args.updates, args.checkpoints)
            else:
                # One process per setting, so its RSS growth is its own.
                out = subprocess.run([sys.executable, __file__, "--one", one, "--updates", str(args.updates),
                                      "--checkpoints", str(args.checkpoints)],
                                     capture_output=True, text=True, env=os.environ)
                if out.returncode != 0:
                    raise SystemExit(f"soak.py: setting {one} failed (exit {out.returncode}):\n{out.stderr}")
                row = json.loads(out.stdout.strip().splitlines()[-1])
            row["isolated"] = not args.in_process
            rows.append(row)
            drift = "-" if row["drift"] is None else f"{row['drift']:.3g}"
            print(f"{one:<45} drift {drift:<10} nan {row['nan']:<3} "
                  f"rss {row['rss_growth_bytes'] / 1e6:6.2f} MB  median {row['update_ms']['median']:.4f} ms  "
                  f"p99.9 {row['update_ms']['p99.9']:.4f} ms  max {row['update_ms']['max']:.3f} ms  "
                  f"{row['runtime_s']:.1f} s", flush=True)
    result = {"machine": machine(), "myoctl": myoctl.__version__, "updates": args.updates,
              "targets": {"nan": 0, "drift_rel": 1e-8, "rss_growth_bytes": 1_000_000},
              "settings": rows}
    args.output.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.output.with_name(args.output.name + f".{os.getpid()}.tmp")
    tmp.write_text(json.dumps(result, indent=2) + "\n")
    tmp.replace(args.output)
    return result


if __name__ == "__main__":
    main()
