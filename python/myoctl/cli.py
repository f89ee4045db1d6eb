"""The ``myoctl`` command: ``--version``, ``list``, ``run NAME``."""
from __future__ import annotations

import argparse
import os
import sys

from . import __version__, experiments


def _cmd_list(_args: argparse.Namespace) -> int:
    width = max(len(e.name) for e in experiments.EXPERIMENTS)
    for e in experiments.EXPERIMENTS:
        status = "" if e.available else f"  [{e.pending}]"
        print(f"{e.name:<{width}}  {e.reproduces}{status}")
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    out = args.out or os.path.join("results", args.name)
    options = {k: getattr(args, k) for k in ("preset", "camera", "ablate", "seeds", "workers")
               if getattr(args, k) not in (None, False)}
    try:
        result = experiments.run(args.name, out_dir=out, seed=args.seed, quick=args.quick, **options)
    except (ValueError, NotImplementedError) as e:
        print(f"myoctl run: {e}", file=sys.stderr)
        return 2
    if result.get("summary"):
        print(f"{args.name}: {result['summary']}")
    print(f"{args.name}: results in {os.path.abspath(out)} ({result['result']})")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="myoctl", description="Learned control of muscle-driven robots.")
    parser.add_argument("--version", action="version", version=f"myoctl {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    p_list = sub.add_parser("list", help="the experiments and what each reproduces")
    p_list.set_defaults(func=_cmd_list)
    p_run = sub.add_parser("run", help="run an experiment, writing result.json and figures")
    p_run.add_argument("name", help="experiment name (see 'myoctl list')")
    p_run.add_argument("--out", help="output folder (default: results/NAME)")
    p_run.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p_run.add_argument("--quick", action="store_true", help="a short run (for tests and smoke checks)")
    p_run.add_argument("--preset", help="parameter set of the experiment (tracking: sim1, sim2, real)")
    p_run.add_argument("--camera", action="store_true",
                       help="observe the hand through the camera and AprilTag tracking (tracking)")
    p_run.add_argument("--ablate", action="store_true", help="run the ablations too (tracking)")
    p_run.add_argument("--seeds", type=int, help="seeds per ablation variant (default 10)")
    p_run.add_argument("--workers", type=int, help="parallel processes for multi-seed runs (default 2)")
    p_run.set_defaults(func=_cmd_run)
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    raise SystemExit(main())
