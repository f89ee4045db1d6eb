#!/usr/bin/env python3
"""The registry's hyperparameter warm-up at a control rate: does any update wait for a fit? (issue 17)

``make_regressor(name, n_inputs, n_outputs)`` of the GP family and LWPR tunes its hyperparameters on a worker
thread (core/warmup_tuned_regressor.h): the GP family's early fits on the first 25, 50, ..., 400 distinct
samples (local_gp_set: 100, 200, 400), each swapped in as many samples after it starts (local_gp_set: half as
many), then a fit on every 2nd of the first 1,600, swapped in
2,500 samples later (LWPR: 100 and 200, then every 5th of 2,000, 500 later). At a control rate the fits finish
within those lags, so no update waits; replayed as fast as possible, the update of a swap waits for the whole
fit.

For each learner, on one synthetic 7-joint inverse-dynamics-like stream (21 standardised inputs, 7 targets; no
recording needed), two runs of the same samples:

- ``paced``: one predict + update per control period (``--rate`` Hz, default 125 as the UR10's; the loop sleeps
  until the next period), as a controller runs;
- ``unpaced``: back to back, as ``evaluate_stream`` replays a recording.

Each gives the update time per sample (median, p99.9, max; the max over the updates of the swaps), the time
the swaps waited (``wait_seconds``) and the fits took (``tuning_seconds``), and the same for the learner as
configured (``hyperparameters="given"``) paced, for reference.

Results go to benchmarks/results/warmup.json (``--label`` names the run).

Usage: warmup_bench.py [--quick] [--rate HZ] [--output PATH] [--label NAME]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from machine_info import machine  # noqa: E402
import myoctl  # noqa: E402

HERE = Path(__file__).resolve().parent
LEARNERS = ("incremental_gp", "local_gp_set", "ssgpr", "lwpr")


def stream(T: int, seed: int = 0):
    """q, q̇, q̈ of 7 joints along sums of sinusoids, torques a smooth nonlinear function of them plus noise;
    standardised."""
    rng = np.random.default_rng(seed)
    t = np.arange(T)[:, None] / 125.0
    f = rng.uniform(0.1, 0.6, (3, 7))
    p = rng.uniform(0, 2 * np.pi, (3, 7))
    q = sum(np.sin(2 * np.pi * f[k] * t + p[k]) for k in range(3))
    qd = np.gradient(q, axis=0) * 125.0
    qdd = np.gradient(qd, axis=0) * 125.0
    X = np.hstack([q, qd, qdd])
    Y = 3 * np.sin(q) + 0.5 * qd * np.cos(q) + 0.05 * qdd + 0.02 * rng.normal(size=q.shape)
    return (X - X.mean(0)) / X.std(0), (Y - Y.mean(0)) / Y.std(0)


def run(model, X, Y, period: float | None) -> dict:
    """Predict then update each row, paced to `period` seconds per sample (None: back to back)."""
    ms = np.empty(len(X))
    next_tick = time.perf_counter()
    swaps = []
    stage = getattr(model, "stage", None)
    for t, (x, y) in enumerate(zip(X, Y)):
        if period is not None:
            next_tick += period
        model.predict_mean(x)
        t0 = time.perf_counter()
        model.update(x, y)
        ms[t] = 1e3 * (time.perf_counter() - t0)
        if stage is not None and model.stage != stage:
            stage = model.stage
            swaps.append(t)
        if period is not None:
            pause = next_tick - time.perf_counter()
            if pause > 0:
                time.sleep(pause)
    out = {"update_ms": {"median": float(np.median(ms)), "p99_9": float(np.quantile(ms, 0.999)),
                         "max": float(ms.max())}}
    if isinstance(model, myoctl.WarmupTunedRegressor):
        out.update({"swaps_at": swaps, "swap_update_ms": [float(ms[t]) for t in swaps],
                    "wait_seconds": model.wait_seconds, "tuning_seconds": model.tuning_seconds,
                    "phase": model.phase, "stage": model.stage})
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="a short stream and warm-up (a smoke run for the tests)")
    ap.add_argument("--rate", type=float, default=None, help="control rate of the paced run, Hz (default 125; "
                                                             "--quick: 1000)")
    ap.add_argument("--output", type=Path, default=HERE / "results" / "warmup.json")
    ap.add_argument("--label", default="HEAD", help="name of this run in the output (other runs kept)")
    args = ap.parse_args(argv)
    if args.rate is None:
        args.rate = 1000.0 if args.quick else 125.0
    if not args.rate > 0:
        ap.error("--rate must be > 0")
    T = 700 if args.quick else 4400  # past the final swap (1,600 distinct samples + 2,500)
    warm = dict(warmup_samples=60, warmup_lag=100) if args.quick else {}
    X, Y = stream(T)
    t_run = time.perf_counter()
    learners = {}
    for name in LEARNERS:
        options = dict(warm, **({"warmup_evaluations": 20} if args.quick and name != "lwpr" else {}))
        learners[name] = {
            "paced": run(myoctl.make_regressor(name, 21, 7, **options), X, Y, 1.0 / args.rate),
            "unpaced": run(myoctl.make_regressor(name, 21, 7, **options), X, Y, None),
            "given_paced": run(myoctl.make_regressor(name, 21, 7, hyperparameters="given"), X, Y, 1.0 / args.rate),
        }
        p = learners[name]["paced"]
        print(f"{name}: paced at {args.rate:g} Hz update max {p['update_ms']['max']:.2f} ms (swaps at "
              f"{p['swaps_at']}: {', '.join(f'{v:.2f}' for v in p['swap_update_ms'])} ms; waited "
              f"{1e3 * p['wait_seconds']:.1f} ms, fits {p['tuning_seconds']:.2f} s); unpaced waited "
              f"{1e3 * learners[name]['unpaced']['wait_seconds']:.0f} ms", flush=True)
    run_doc = {"machine": machine(), "samples": T, "rate_hz": args.rate, "quick": args.quick,
               "warmup_options": warm, "learners": learners, "run_seconds": time.perf_counter() - t_run}
    result = json.loads(args.output.read_text()) if args.output.exists() else {}
    result[args.label] = run_doc
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(result, indent=1) + "\n")
    print(f"wrote run {args.label!r} of {args.output} in {run_doc['run_seconds']:.0f} s")


if __name__ == "__main__":
    main()
