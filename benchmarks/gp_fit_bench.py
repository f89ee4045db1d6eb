#!/usr/bin/env python3
"""Hyperparameter fitting time: one log-marginal-likelihood evaluation (value
and gradient) across lengthscales, and whole ML-II fits (issue 17).

At small lengthscales the SE kernel's values exp(-r²/2) fall below the
smallest normal double (2.2e-308) and become subnormal numbers, whose
arithmetic costs tens to hundreds of cycles each on x86: an evaluation at such
lengthscales slows down (here up to 2.1× at N = 1000; the issue reported ~15×
elsewhere). myoctl flushes them (gp/se_kernel.h: a kernel value below the smallest normal is 0;
core/flush_subnormals.h: the likelihood and the fit run with flush-to-zero).

Data: the UR10 stream's hyperparameter part (``urPicknPlaceHyper``, 18
inputs q, q̇, q̈ and 6 torques, standardised) through ``myoctl.datasets``,
from ``--data`` when the file is there (shared/data, never copied into the
project), else a synthetic robot-like stream of the same shape (recorded in
the JSON).

- ``evaluations``: N = 1000, isotropic lengthscale 3 … 0.05, the median of
  3 calls of ``gp.log_marginal_likelihood`` (value + gradient), with the
  fraction of kernel values that are subnormal before the flush and zero;
- ``fits``: ``gp.fit_hyperparameters`` with per-input lengthscales (20
  hyperparameters) from lengthscale 1, no restarts, at N = 500 and 1000:
  seconds, evaluations, seconds per evaluation, the value reached and the
  smallest lengthscale found.

Results go to benchmarks/results/gp_fit.json (``--label`` names the run, so
that a run before a change and one after it can sit side by side).

Usage: gp_fit_bench.py [--quick] [--data PATH] [--output PATH] [--label NAME]
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from machine_info import machine  # noqa: E402
import myoctl  # noqa: E402
from myoctl import datasets, gp  # noqa: E402

HERE = Path(__file__).resolve().parent
DEFAULT_DATA = HERE.parent.parent / "shared" / "data" / datasets.UR10_FILE
TINY = np.finfo(float).tiny


def load(path, n, rng):
    if path.exists():
        hyper = datasets.load_ur10(path).hyper
        H = np.hstack([hyper.inputs, hyper.targets])
        source = hyper.source
    else:
        t = np.linspace(0, 40 * np.pi, 2000)[:, None]
        phase = rng.uniform(0, 2 * np.pi, size=(1, 6))
        q = np.sin(0.3 * t + phase)
        H = np.hstack([q, 0.3 * np.cos(0.3 * t + phase), -0.09 * q, q @ rng.normal(size=(6, 6))])
        H[:, 18:] += 0.1 * rng.normal(size=(2000, 6))
        source = "synthetic (no data file)"
    H = H[:n]
    X = (H[:, :18] - H[:, :18].mean(0)) / H[:, :18].std(0)
    Y = (H[:, 18:] - H[:, 18:].mean(0)) / H[:, 18:].std(0)
    return X, Y, source


def evaluations(X, Y, lengthscales, repeats):
    r2 = ((X[:, None, :] - X[None, :, :]) ** 2).sum(-1)
    rows = []
    for ls in lengthscales:
        kernel = gp.SEKernel(np.full(X.shape[1], ls), 1.0, 0.1)
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            value, _ = gp.log_marginal_likelihood(kernel, X, Y)
            times.append(time.perf_counter() - t0)
        e = np.exp(-0.5 * r2 / ls ** 2)
        rows.append({"lengthscale": ls, "seconds": float(np.median(times)), "value": float(value),
                     "subnormal_fraction": float(np.mean((e > 0) & (e < TINY))),
                     "zero_fraction": float(np.mean(e == 0))})
        print(f"lengthscale {ls:5.2f}: {1e3 * rows[-1]['seconds']:8.1f} ms  subnormal "
              f"{rows[-1]['subnormal_fraction']:.3f}  zero {rows[-1]['zero_fraction']:.3f}", flush=True)
    return rows


def fits(X, Y, sizes, max_evaluations):
    rows = []
    for n in sizes:
        kernel0 = gp.SEKernel(np.ones(X.shape[1]), 1.0, 0.1)
        t0 = time.perf_counter()
        fit = gp.fit_hyperparameters(X[:n], Y[:n], kernel0, restarts=0, max_evaluations=max_evaluations)
        seconds = time.perf_counter() - t0
        ls = np.exp(np.asarray(fit.kernel.log_params)[1:-1])
        rows.append({"N": n, "seconds": seconds, "evaluations": int(fit.n_evaluations),
                     "seconds_per_evaluation": seconds / max(fit.n_evaluations, 1),
                     "value": float(fit.log_marginal_likelihood), "min_lengthscale": float(ls.min()),
                     "status": list(fit.start_status)})
        print(f"fit N = {n}: {seconds:.1f} s, {fit.n_evaluations} evaluations "
              f"({1e3 * rows[-1]['seconds_per_evaluation']:.0f} ms each), value {fit.log_marginal_likelihood:.1f}, "
              f"smallest lengthscale {ls.min():.3g}", flush=True)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="tiny sizes (a smoke run for the test suite)")
    ap.add_argument("--data", type=Path, default=DEFAULT_DATA)
    ap.add_argument("--output", type=Path, default=HERE / "results" / "gp_fit.json")
    ap.add_argument("--label", default="HEAD", help="name of this run in the output (other runs kept)")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(0)
    if args.quick:
        n_eval, lengthscales, repeats, sizes, max_evaluations = 60, (3.0, 0.15), 1, (40,), 5
    else:
        n_eval, lengthscales, repeats, sizes, max_evaluations = 1000, (3.0, 1.0, 0.5, 0.3, 0.2, 0.15, 0.1, 0.05), 3, \
            (500, 1000), 200
    X, Y, source = load(args.data, max(n_eval, *sizes), rng)
    t_start = time.perf_counter()
    run = {"machine": machine(), "myoctl": myoctl.__version__, "data": source,
           "setting": {"N_evaluations": n_eval, "repeats": repeats, "fit_sizes": list(sizes),
                       "max_evaluations": max_evaluations, "quick": args.quick}}
    run["evaluations"] = evaluations(X[:n_eval], Y[:n_eval], lengthscales, repeats)
    run["fits"] = fits(X, Y, sizes, max_evaluations)
    run["machine"]["load_average_end"] = list(os.getloadavg())
    run["run_seconds"] = time.perf_counter() - t_start
    result = json.loads(args.output.read_text()) if args.output.exists() else {}
    result[args.label] = run
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(result, indent=1) + "\n")
    print(f"wrote run {args.label!r} of {args.output} in {run['run_seconds']:.0f} s")
    return result


if __name__ == "__main__":
    main()
