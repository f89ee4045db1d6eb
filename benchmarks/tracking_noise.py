"""Tracking under sensor noise (issue 14): sim1 without noise, sim1's settings at
5 mm hand-marker and 0.5 mm muscle-length noise, and the sim1_noisy preset (the
same noise, settings tuned for it on seeds 0-9), over held-out seeds, all scored
against the simulator's exact hand. The learner holds up if sim1_noisy's
true-position error stays within 1.5x of the noise-free error; the ratio with
sim1's own settings is reported beside it, and the ratio to sim1_noisy's own
settings on a noise-free arm (they babble twice as long as sim1).

    PYTHONPATH=build/python MYOCTL_MODELS_DIR=models .venv/bin/python benchmarks/tracking_noise.py [--seeds 5]

Writes benchmarks/results/tracking_noise.json (and the sweep folders under
--out, default /tmp/myoctl-tracking-noise).
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np

from machine_info import machine  # noqa: E402

from myoctl import sweep
from myoctl.config import with_overrides
from myoctl.experiments import tracking
from myoctl.results import write_json_atomic

# (name, preset, overrides): the reference first.
CONDITIONS = [
    ("noise_free", "sim1", {}),
    ("noisy_sim1_settings", "sim1", None),  # the noise of sim1_noisy on sim1's settings
    ("noisy_tuned", "sim1_noisy", {}),
    # sim1_noisy's settings without the noise: what they give a clean arm (they learn longer)
    ("noise_free_noisy_settings", "sim1_noisy", {"sensing.marker_noise_m": 0.0, "sensing.length_noise_m": 0.0}),
]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--first-seed", type=int, default=100, help="held-out seeds (0-9 were used for tuning)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="/tmp/myoctl-tracking-noise")
    args = ap.parse_args(argv)
    spec = tracking.EXPERIMENT
    noisy = spec.preset("sim1_noisy").sensing
    noise = {"sensing.marker_noise_m": noisy.marker_noise_m, "sensing.length_noise_m": noisy.length_noise_m}
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    rows = {}
    for name, preset, overrides in CONDITIONS:
        overrides = noise if overrides is None else overrides
        cfg = with_overrides(spec.preset(preset), overrides)
        res = sweep.run_sweep(spec, cfg, [], seeds, os.path.join(args.out, name), workers=args.workers,
                              metrics=["rmse_true_relative", "rmse_relative"], preset=preset)
        if res.failed:
            print(f"failed runs: {res.failed}", file=sys.stderr)
            return 1
        r = res.summary["rows"]
        true = [x["rmse_true_m"] for x in r]
        rows[name] = {
            "preset": preset, "overrides": overrides,
            "marker_noise_m": cfg.sensing.marker_noise_m, "length_noise_m": cfg.sensing.length_noise_m,
            "rmse_true_m": true, "rmse_measured_m": [x["rmse_m"] for x in r],
            "rmse_true_m_mean": float(np.mean(true)), "rmse_true_m_sd": float(np.std(true, ddof=1)),
            "seeds": [x["seed"] for x in r],
        }
    clean = rows["noise_free"]["rmse_true_m_mean"]
    ratio = rows["noisy_tuned"]["rmse_true_m_mean"] / clean
    ratio_stock = rows["noisy_sim1_settings"]["rmse_true_m_mean"] / clean
    ratio_same = rows["noisy_tuned"]["rmse_true_m_mean"] / rows["noise_free_noisy_settings"]["rmse_true_m_mean"]
    doc = {"benchmark": "tracking_noise", "protocol": spec.preset("sim1").evaluation.protocol,
           "tuning_seeds": "0-9 (sim1_noisy's settings)", "conditions": rows,
           "true_error_ratio": ratio, "holds_within_1_5x": bool(ratio <= 1.5),
           "true_error_ratio_sim1_settings": ratio_stock, "true_error_ratio_same_settings": ratio_same,
           "machine": machine()}
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results", "tracking_noise.json")
    write_json_atomic(path, doc)
    print(f"true-position RMSE over seeds {seeds[0]}-{seeds[-1]}: "
          + ", ".join(f"{k} {1e3 * v['rmse_true_m_mean']:.1f} mm" for k, v in rows.items())
          + f"; sim1_noisy / noise-free {ratio:.2f} (bound 1.5), sim1's settings {ratio_stock:.2f}, "
          f"sim1_noisy's settings without noise {ratio_same:.2f} -> {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
