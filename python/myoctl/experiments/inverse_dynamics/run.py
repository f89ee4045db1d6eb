"""``run(config, seed)`` of the inverse_dynamics experiment."""
from __future__ import annotations

import time

from .config import InverseDynamicsConfig
from .stream import run_stream


def run(cfg: InverseDynamicsConfig, seed: int = 0, hooks: dict | None = None) -> dict:
    t0 = time.perf_counter()
    r = run_stream(cfg, seed)
    r["timing"]["run"] = time.perf_counter() - t0
    return r
