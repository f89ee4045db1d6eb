#!/usr/bin/env python3
"""Is the body scheme real time for the camera loop? The cost per sample of
BodyScheme.observe (every local model whose two markers were seen is scored
and refitted, then the structure search) against the frame time (render +
AprilTag detection + pose) on manipulator6_markers.

Samples: checked babbling frames of the body_scheme experiment (its Robot:
collision and visibility check, 2 s settle, rendered at --width x --height),
collected once, then fed to schemes learning from scratch with every pair of
the 7 markers at complexity <= 1 (21 x 7 = 147 local models) and <= 2 (21 x
22 = 462; reported: whether the structure is the true chain at the end, and since which
sample it has been), and to the engineered start of the failure scenarios (the true
chain's 6 models). Times: median, p99 and max over the samples (the machine
is shared: max is the noisiest).

Writes benchmarks/results/bodyscheme.json and prints a table.

Usage: bodyscheme_bench.py [--samples N] [--width W --height H] [--quick] [--output PATH]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path


sys.path.insert(0, str(Path(__file__).resolve().parent))
from machine_info import machine  # noqa: E402
import myoctl  # noqa: E402
from myoctl import bodyscheme  # noqa: E402
from myoctl.config import with_overrides  # noqa: E402
from myoctl.experiments import body_scheme  # noqa: E402

HERE = Path(__file__).resolve().parent


def stats_ms(seconds) -> dict:
    return {k: 1e3 * v for k, v in body_scheme.percentiles(seconds).items()}


def time_scheme(cfg, samples, noise, max_complexity: int | None) -> dict:
    nj = len(samples[0][0])
    start_empty = max_complexity is None
    c = body_scheme.scheme_config(cfg, nj + 1, nj, noise, start_empty=start_empty)
    if not start_empty:
        c.max_complexity = max_complexity
    scheme = bodyscheme.BodyScheme(c)
    if start_empty:
        scheme.set_structure([scheme.add_model(a, b, acts) for a, b, acts in body_scheme.true_chain(nj)])
    models = scheme.n_models
    times, is_true = [], []
    want = body_scheme.true_chain(nj)
    for q, observed in samples:
        t0 = time.perf_counter()
        scheme.observe(q, observed)
        times.append(time.perf_counter() - t0)
        is_true.append(scheme.structure_valid and body_scheme.structure_of(scheme) == want)
    true_since = body_scheme.holds_from(is_true)
    return {"models": models, "models_at_end": scheme.n_models, "structure_is_true_chain": true_since is not None,
            "true_chain_since_sample": true_since, "observe_ms": stats_ms(times)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--samples", type=int, default=120)
    ap.add_argument("--width", type=int, default=1280)
    ap.add_argument("--height", type=int, default=960)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--quick", action="store_true", help="10 samples at 320x240 (a smoke test)")
    ap.add_argument("--output", default=str(HERE / "results" / "bodyscheme.json"))
    a = ap.parse_args()
    if a.quick:
        a.samples, a.width, a.height = 10, 320, 240
    cfg = with_overrides(body_scheme.PRESETS["blocked_joint"],
                         {"robot.image_width": a.width, "robot.image_height": a.height})
    robot = body_scheme.Robot(cfg, a.seed)
    robot.move(robot.home)
    noise = body_scheme.calibrate(robot, 5 if a.quick else cfg.vision.calibration_samples)
    robot.frame_seconds.clear()
    samples = []
    for _ in range(a.samples):
        q, observed, _ = robot.sample()
        samples.append((q, observed))
    frame = stats_ms(robot.frame_seconds)
    cases = {"engineered_chain": time_scheme(cfg, samples, noise, None),
             "scratch_complexity_1": time_scheme(cfg, samples, noise, 1),
             "scratch_complexity_2": time_scheme(cfg, samples, noise, 2)}
    doc = {
        "benchmark": "bodyscheme",
        "command": " ".join(["python", "benchmarks/bodyscheme_bench.py"] + sys.argv[1:]),
        "scene": f"manipulator6_markers, scene_camera at {a.width}x{a.height}, {a.samples} checked babbling "
                 f"samples (seed {a.seed}), thresholds from {cfg.vision.calibration_samples} calibration frames",
        "machine": machine(),
        "versions": {"myoctl": myoctl.__version__},
        "frame_ms": frame,
        "cases": cases,
    }
    out = Path(a.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(doc, indent=2) + "\n")
    print(f"frame (render + detect + pose): median {frame['median']:.1f} ms, p99 {frame['p99']:.1f}, "
          f"max {frame['max']:.1f}")
    for name, c in cases.items():
        o = c["observe_ms"]
        print(f"{name:24s} {c['models']:4d} -> {c['models_at_end']:4d} models: observe median {o['median']:.2f} ms, "
              f"p99 {o['p99']:.2f}, max {o['max']:.2f}")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
