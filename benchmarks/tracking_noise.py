"""Tracking under sensor noise (issue 14): sim1 with and without hand-marker
and muscle-length noise, over 5 seeds, scored against the simulator's exact
hand. The learner holds up if the true-position error at 5 mm / 0.5 mm noise
stays within 1.5x of the noise-free error.

    PYTHONPATH=build/python MYOCTL_MODELS_DIR=models .venv/bin/python benchmarks/tracking_noise.py [--seeds 5]

Writes benchmarks/results/tracking_noise.json (and the sweep folder under
--out, default /tmp/myoctl-tracking-noise).
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

from machine_info import machine  # noqa: E402

from myoctl import sweep
from myoctl.config import with_overrides
from myoctl.experiments import tracking
from myoctl.results import write_json_atomic

NOISE = [(0.0, 0.0), (0.005, 0.0005)]  # (marker std, length std), m


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--first-seed", type=int, default=100, help="held-out seeds (0-9 were used for tuning)")
    ap.add_argument("--preset", default="sim1")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="/tmp/myoctl-tracking-noise")
    args = ap.parse_args(argv)
    spec = tracking.EXPERIMENT
    base = spec.preset(args.preset)
    rows = {}
    for marker, length in NOISE:
        cfg = with_overrides(base, {"sensing.marker_noise_m": marker, "sensing.length_noise_m": length})
        out = os.path.join(args.out, f"marker{marker}_length{length}")
        res = sweep.run_sweep(spec, cfg, [], list(range(args.first_seed, args.first_seed + args.seeds)), out,
                              workers=args.workers, metrics=["rmse_true_relative", "rmse_relative"], preset=args.preset)
        if res.failed:
            print(f"failed runs: {res.failed}", file=sys.stderr)
            return 1
        r = res.summary["rows"]
        rows[f"{marker}/{length}"] = {
            "marker_noise_m": marker, "length_noise_m": length,
            "rmse_true_m": [x["rmse_true_m"] for x in r], "rmse_measured_m": [x["rmse_m"] for x in r],
            "rmse_true_m_mean": float(np.mean([x["rmse_true_m"] for x in r])),
            "rmse_true_m_sd": float(np.std([x["rmse_true_m"] for x in r], ddof=1)),
            "seeds": [x["seed"] for x in r],
        }
    clean, noisy = rows["0.0/0.0"], rows[f"{NOISE[1][0]}/{NOISE[1][1]}"]
    ratio = noisy["rmse_true_m_mean"] / clean["rmse_true_m_mean"]
    doc = {"benchmark": "tracking_noise", "preset": args.preset, "protocol": base.evaluation.protocol,
           "conditions": rows, "true_error_ratio": ratio, "holds_within_1_5x": bool(ratio <= 1.5),
           "machine": machine()}
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results", "tracking_noise.json")
    write_json_atomic(path, doc)
    print(f"{args.preset}: true-position RMSE {1e3 * clean['rmse_true_m_mean']:.1f} mm noise-free, "
          f"{1e3 * noisy['rmse_true_m_mean']:.1f} mm at {1e3 * NOISE[1][0]:.0f} mm / {1e3 * NOISE[1][1]:.1f} mm "
          f"noise: ratio {ratio:.2f} (bound 1.5) -> {path}")
    print(json.dumps({k: v["rmse_true_m_mean"] for k, v in rows.items()}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
