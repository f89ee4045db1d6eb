"""Sweeps: one experiment over a grid of settings and seeds, on a process pool
(default) or as Ray tasks, resumable, with a summary table, a figure and
Welch's t-tests against a reference cell.

Layout of a sweep folder::

    sweep.json          what was asked (experiment, preset, base config, grid,
                        seeds, reference) and the state of every run
    summary.csv/.json   one row per finished run: grid values, seed, every
                        scalar metric and timing
    sweep.png           each metric against each grid value (mean +- sd,
                        seeds as dots)
    runs/<hash>/        one run folder (result.json, config.toml, figures);
                        <hash> is a hash of the run's resolved config and seed

A run executes in a scratch folder of the worker and returns its files, which
the sweep writes under a temporary name and renames into place: a crash or
Ctrl-C never leaves a half-written run, and running the same sweep again
skips the finished runs (resume). A run that raised is recorded with its
traceback in ``runs/<hash>/error.json``, does not stop the others, and is
tried again on the next resume.
"""
from __future__ import annotations

import csv
import hashlib
import io
import itertools
import json
import math
import os
import shutil
import sys
import tempfile
import time
import traceback
from dataclasses import dataclass
from typing import Any, Iterable, Mapping, Optional

import numpy as np

from . import config as cfgmod
from .results import jsonable, machine, make_temp_dir, versions, write_json_atomic, write_text_atomic

RUNS = "runs"
SWEEP = "sweep.json"


# ---------------------------------------------------------------------------
# The grid

def parse_grid(config_class, grid: Iterable[str]) -> list[tuple[str, list[Any]]]:
    """``["learner.delay=1,2,3", "variant=full,no_esn"]`` as typed (key, values) pairs."""
    out = []
    seen = set()
    for g in grid:
        if "=" not in g:
            raise ValueError(f"--grid takes KEY=V1,V2,..., got {g!r}")
        key, text = g.split("=", 1)
        key = key.strip()
        if key in seen:
            raise ValueError(f"--grid {key}: given twice")
        seen.add(key)
        values = [v for v in text.split(",") if v.strip()]
        if not values:
            raise ValueError(f"--grid {key}: no values")
        typed = [cfgmod.parse_assignments(config_class, [f"{key}={v}"])[key] for v in values]
        out.append((key, typed))
    return out


def cells(grid: list[tuple[str, list[Any]]]) -> list[dict[str, Any]]:
    """The cartesian product of the grid, in order (one empty cell without a grid)."""
    keys = [k for k, _ in grid]
    return [dict(zip(keys, combo)) for combo in itertools.product(*[v for _, v in grid])]


def parse_cell(config_class, text: Optional[str]) -> dict[str, Any]:
    """``"variant=full,learner.delay=2"`` as a typed partial cell (for --reference)."""
    if not text:
        return {}
    pairs = [p for p in text.split(",") if p.strip()]
    return cfgmod.parse_assignments(config_class, pairs)


def run_hash(experiment: str, config: Mapping[str, Any], seed: int) -> str:
    """The run's folder name: a hash of its resolved config and seed."""
    doc = json.dumps({"experiment": experiment, "config": jsonable(config), "seed": seed}, sort_keys=True)
    return hashlib.sha256(doc.encode()).hexdigest()[:16]


# ---------------------------------------------------------------------------
# One run, in a worker (a process of the pool or a Ray task)

def execute(experiment: str, config: dict, seed: int, figures: bool) -> dict:
    """Runs one cell and seed in a scratch folder; returns its files or its traceback.

    Module-level and argument-only, so a process pool or Ray can ship it.
    """
    from . import experiments, runner

    scratch = tempfile.mkdtemp(prefix="myoctl-run-")
    try:
        spec = experiments.get(experiment)
        cfg = cfgmod.from_dict(spec.config_class, config)
        doc = runner.run_to_folder(spec, cfg, seed, os.path.join(scratch, "run"), figures=figures, progress=False)
        folder = doc["path"]
        files = {}
        for name in sorted(os.listdir(folder)):
            with open(os.path.join(folder, name), "rb") as f:
                files[name] = f.read()
        return {"status": "ok", "files": files, "metrics": doc["metrics"]}
    except Exception:  # recorded, never lost: the sweep writes it to error.json
        return {"status": "failed", "error": traceback.format_exc()}
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def _write_run(runs_dir: str, key: str, outcome: dict) -> None:
    tmp = make_temp_dir(os.path.join(runs_dir, key))
    try:
        if outcome["status"] == "ok":
            for name, data in outcome["files"].items():
                with open(os.path.join(tmp, name), "wb") as f:
                    f.write(data)
        else:
            with open(os.path.join(tmp, "error.json"), "w", encoding="utf-8") as f:
                json.dump({"error": outcome["error"]}, f, indent=2)
        final = os.path.join(runs_dir, key)
        if os.path.isdir(final):  # a failed attempt being replaced
            shutil.rmtree(final)
        os.rename(tmp, final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


# ---------------------------------------------------------------------------
# Backends

class _LocalBackend:
    def __init__(self, workers: int):
        from concurrent.futures import ProcessPoolExecutor
        from multiprocessing import get_context

        self.pool = ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn"))

    def submit_all(self, jobs):
        from concurrent.futures import as_completed

        futures = {self.pool.submit(execute, *args): tag for tag, args in jobs}
        for f in as_completed(futures):
            yield futures[f], f.result()

    def close(self, cancel: bool = False):
        self.pool.shutdown(wait=not cancel, cancel_futures=cancel)


class _RayBackend:
    def __init__(self, workers: int, address: Optional[str]):
        try:
            import ray
        except ImportError:
            raise RuntimeError("--backend ray needs Ray, which is not installed; install it with "
                               "pip install 'myoctl[ray]' (or pip install 'ray>=2.9')") from None
        self.ray = ray
        self.started = not ray.is_initialized()
        if self.started:
            env = {"env_vars": {k: os.environ[k] for k in ("PYTHONPATH", "MYOCTL_MODELS_DIR", "MUJOCO_GL")
                                if k in os.environ}}
            if address:
                ray.init(address=address, runtime_env=env, log_to_driver=False)
            else:  # a local Ray for this sweep only
                ray.init(num_cpus=workers, runtime_env=env, include_dashboard=False, log_to_driver=False)
        self.remote = ray.remote(num_cpus=1)(execute)

    def submit_all(self, jobs):
        refs = {}
        for tag, args in jobs:
            refs[self.remote.remote(*args)] = tag
        pending = list(refs)
        while pending:
            done, pending = self.ray.wait(pending, num_returns=1)
            for ref in done:
                yield refs[ref], self.ray.get(ref)

    def close(self, cancel: bool = False):
        if self.started:
            self.ray.shutdown()


# ---------------------------------------------------------------------------
# Statistics and the summary

def welch(a: Iterable[float], b: Iterable[float]) -> tuple[float, float]:
    """Welch's t statistic and two-sided p of a against b (NaN with < 2 values each)."""
    from scipy import stats

    a, b = np.asarray(list(a), float), np.asarray(list(b), float)
    if len(a) < 2 or len(b) < 2:
        return float("nan"), float("nan")
    t, p = stats.ttest_ind(a, b, equal_var=False)
    return float(t), float(p)


def flatten(prefix: str, value: Any, out: dict) -> dict:
    """Scalar leaves of nested metrics as ``a.b`` keys (lists are left out)."""
    if isinstance(value, Mapping):
        for k, v in value.items():
            flatten(f"{prefix}.{k}" if prefix else str(k), v, out)
    elif isinstance(value, bool):
        out[prefix] = value
    elif isinstance(value, (int, float)) or value is None:
        out[prefix] = value
    return out


def mean_sd(values: Iterable) -> tuple[float, float, int]:
    """Mean, sample sd and count of the finite values (None and NaN left out)."""
    v = np.asarray([x for x in values if x is not None and math.isfinite(x)], float)
    if len(v) == 0:
        return float("nan"), float("nan"), 0
    return float(v.mean()), float(v.std(ddof=1)) if len(v) > 1 else 0.0, len(v)


def cell_label(cell: Mapping[str, Any]) -> str:
    return ", ".join(f"{k}={v}" for k, v in cell.items()) or "(base)"


def _hashable(v: Any) -> Any:
    return tuple(v) if isinstance(v, list) else v


def compare(rows: list[dict], grid_keys: list[str], reference: Mapping[str, Any], metric: str) -> list[dict]:
    """Welch's t-test of every cell against its reference cell (the cell with the
    reference's values and the same values of the other grid keys)."""
    by_cell: dict[tuple, list[float]] = {}
    for r in rows:
        by_cell.setdefault(tuple(_hashable(r[k]) for k in grid_keys), []).append(r.get(metric))
    out = []
    for key, vals in by_cell.items():
        cell = dict(zip(grid_keys, key))
        if all(cell.get(k) == v for k, v in reference.items()):
            continue
        ref_key = tuple(_hashable(reference.get(k, cell[k])) for k in grid_keys)
        if ref_key not in by_cell:
            continue
        ref_vals = by_cell[ref_key]
        t, p = welch(ref_vals, vals)
        m, s, n = mean_sd(vals)
        rm, rs, rn = mean_sd(ref_vals)
        out.append({"metric": metric, "cell": cell, "reference": dict(zip(grid_keys, ref_key)),
                    "mean": m, "sd": s, "n": n, "reference_mean": rm, "reference_sd": rs, "reference_n": rn,
                    "welch_t": t, "welch_p": p})
    return out


def _summary_figure(out: str, rows: list[dict], grid_keys: list[str], metrics: list[str], title: str,
                    reference_lines: Optional[Mapping[str, tuple]] = None) -> str:
    from .results import figure_backend

    figure_backend()
    import matplotlib.pyplot as plt

    reference_lines = reference_lines or {}
    panels = grid_keys or ["seed"]
    fig, axes = plt.subplots(len(metrics), len(panels), figsize=(4.8 * len(panels), 3.6 * len(metrics)),
                             squeeze=False)
    for i, metric in enumerate(metrics):
        for j, key in enumerate(panels):
            ax = axes[i][j]
            others = [k for k in grid_keys if k != key]
            series: dict[tuple, dict[Any, list]] = {}
            for r in rows:
                x = r[key] if key != "seed" else "all seeds"
                series.setdefault(tuple(r[k] for k in others), {}).setdefault(x, []).append(r.get(metric))
            xs = list(dict.fromkeys(r[key] if key != "seed" else "all seeds" for r in rows))
            width = 0.6 / max(1, len(series))
            for s_i, (skey, by_x) in enumerate(series.items()):
                off = (s_i - (len(series) - 1) / 2) * width
                label = ", ".join(f"{k}={v}" for k, v in zip(others, skey)) or None
                for x_i, x in enumerate(xs):
                    vals = [v for v in by_x.get(x, []) if v is not None and math.isfinite(v)]
                    if not vals:
                        continue
                    m, s, _ = mean_sd(vals)
                    jitter = np.linspace(-width / 4, width / 4, len(vals)) if len(vals) > 1 else [0.0]
                    ax.plot(x_i + off + np.asarray(jitter), vals, ".", color="0.55", ms=4, zorder=1)
                    ax.errorbar(x_i + off, m, yerr=s, fmt="o", color=f"C{s_i}", capsize=4, zorder=2,
                                label=label if x_i == 0 else None)
            for r_i, (label, ref_key) in enumerate(reference_lines.get(metric, ())):
                m, _, n = mean_sd([r.get(ref_key) for r in rows])
                if n:
                    ax.axhline(m, color=("tab:red", "tab:green", "tab:purple")[r_i % 3], ls=(":", "--", "-.")[r_i % 3],
                               lw=1, label=label, zorder=0)
            ax.set_xticks(range(len(xs)))
            ax.set_xticklabels([str(x) for x in xs], rotation=20 if len(xs) > 3 else 0)
            ax.set_xlabel(key)
            ax.set_ylabel(metric)
            if len(series) > 1 or reference_lines.get(metric):
                ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sweep.png"), dpi=110)
    plt.close(fig)
    return "sweep.png"


def summarise(out: str) -> dict:
    """(Re)writes summary.csv / summary.json / sweep.png of the sweep folder ``out``
    from its finished runs; returns the summary document."""
    with open(os.path.join(out, SWEEP), encoding="utf-8") as f:
        sweep_doc = json.load(f)
    grid_keys = [k for k, _ in sweep_doc["grid"]]
    rows = []
    for run in sweep_doc["runs"]:
        path = os.path.join(out, RUNS, run["hash"], "result.json")
        if not os.path.isfile(path):
            continue
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
        row = dict(run["cell"], seed=run["seed"], run=run["hash"])
        flatten("", doc["metrics"], row)
        flatten("timing", doc.get("timing_s", {}), row)
        rows.append(row)
    metrics = sweep_doc["metrics"]
    comparisons = []
    if sweep_doc.get("reference"):
        for m in metrics:
            comparisons += compare(rows, grid_keys, sweep_doc["reference"], m)
    columns = list(dict.fromkeys(k for r in rows for k in r))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns)
    w.writeheader()
    for r in rows:
        w.writerow(r)
    write_text_atomic(os.path.join(out, "summary.csv"), buf.getvalue())
    stats = []
    for cell in sweep_doc["cells"]:
        sel = [r for r in rows if all(r.get(k) == v for k, v in cell.items())]
        entry = {"cell": cell, "n": len(sel)}
        for m in metrics:
            mean, sd, n = mean_sd([r.get(m) for r in sel])
            entry[m] = {"mean": mean, "sd": sd, "n": n, "values": [r.get(m) for r in sel]}
        stats.append(entry)
    summary = {"rows": rows, "cells": stats, "comparisons": comparisons, "metrics": metrics}
    write_json_atomic(os.path.join(out, "summary.json"), summary)
    figs = []
    if rows:
        title = f"{sweep_doc['experiment']} sweep ({sweep_doc.get('preset') or 'config'}), {len(rows)} runs"
        from . import experiments

        lines = experiments.get(sweep_doc["experiment"]).reference_lines
        figs.append(_summary_figure(out, rows, grid_keys, metrics, title, lines))
    sweep_doc["figures"] = figs
    write_json_atomic(os.path.join(out, SWEEP), sweep_doc)
    return summary


# ---------------------------------------------------------------------------
# The sweep

@dataclass
class SweepOutcome:
    out: str
    finished: int
    skipped: int
    failed: list[dict]
    summary: dict
    wall_s: float


def run_sweep(spec, base_cfg, grid: list[tuple[str, list[Any]]], seeds: list[int], out: str, *,
              backend: str = "local", address: Optional[str] = None, workers: int = 2,
              reference: Optional[Mapping[str, Any]] = None, metrics: Optional[list[str]] = None,
              run_figures: bool = False, preset: str = "", progress: bool = True) -> SweepOutcome:
    """Runs every grid cell for every seed into sweep folder ``out`` (resuming)."""
    if backend not in ("local", "ray"):
        raise ValueError(f"--backend must be local or ray, got {backend!r}")
    if workers < 1:
        raise ValueError(f"--workers must be >= 1, got {workers}")
    if not seeds:
        raise ValueError("--seeds must be >= 1")
    if any(isinstance(s, bool) or not isinstance(s, int) or s < 0 for s in seeds):
        raise ValueError(f"seeds must be integers >= 0, got {seeds}")
    grid_keys = [k for k, _ in grid]
    reference = dict(reference or {})
    for k in reference:
        if k not in grid_keys:
            raise ValueError(f"--reference {k}: not a grid key (grid: {', '.join(grid_keys) or 'none'})")
    all_cells = cells(grid)
    if reference and not any(all(c[k] == v for k, v in reference.items()) for c in all_cells):
        raise ValueError(f"--reference {cell_label(reference)}: not a cell of the grid")
    metrics = list(metrics or [spec.headline_metric])
    configs = [cfgmod.with_overrides(base_cfg, c) if c else base_cfg for c in all_cells]  # checks every cell
    if not out or not str(out).strip():
        raise ValueError("--out: empty path; give a folder for the sweep")
    out = os.path.abspath(out)
    if os.path.exists(out) and not os.path.isdir(out):
        raise ValueError(f"--out {out}: exists and is not a folder")
    if os.path.isdir(out) and os.listdir(out) and not os.path.isfile(os.path.join(out, SWEEP)):
        raise ValueError(f"--out {out}: an existing folder that is not a sweep (no {SWEEP}); refusing to use it")
    runs_dir = os.path.join(out, RUNS)
    os.makedirs(runs_dir, exist_ok=True)
    for name in os.listdir(runs_dir):  # scratch of an interrupted earlier sweep
        if name.startswith(".") and ".tmp-" in name:
            shutil.rmtree(os.path.join(runs_dir, name), ignore_errors=True)

    runs = []
    for cell, cfg in zip(all_cells, configs):
        cdict = cfgmod.to_dict(cfg)
        for s in seeds:
            runs.append({"cell": cell, "seed": s, "hash": run_hash(spec.name, cdict, s), "config": cdict})
    sweep_doc = {
        "experiment": spec.name, "preset": preset, "base_config": cfgmod.to_dict(base_cfg),
        "grid": [[k, v] for k, v in grid], "cells": all_cells, "seeds": seeds, "reference": reference,
        "metrics": metrics, "backend": backend, "workers": workers,
        "runs": [{k: r[k] for k in ("cell", "seed", "hash")} for r in runs],
        "versions": versions(), "machine": machine(), "command": sys.argv,
    }
    write_json_atomic(os.path.join(out, SWEEP), sweep_doc)

    todo = [r for r in runs if not os.path.isfile(os.path.join(runs_dir, r["hash"], "result.json"))]
    skipped = len(runs) - len(todo)
    if progress:
        print(f"sweep {spec.name}: {len(runs)} runs ({len(all_cells)} cells x {len(seeds)} seeds), "
              f"{skipped} already finished, {len(todo)} to run on {backend} with {workers} workers", flush=True)
    t0 = time.perf_counter()
    failed, finished = [], 0
    if todo:
        be = _RayBackend(workers, address) if backend == "ray" else _LocalBackend(workers)
        jobs = [(i, (spec.name, r["config"], r["seed"], run_figures)) for i, r in enumerate(todo)]
        try:
            for i, outcome in be.submit_all(jobs):
                r = todo[i]
                _write_run(runs_dir, r["hash"], outcome)
                if outcome["status"] == "ok":
                    finished += 1
                    note = ""
                    if progress and spec.headline_metric in outcome["metrics"]:
                        note = f": {spec.headline_metric} {outcome['metrics'][spec.headline_metric]:.4g}"
                else:
                    failed.append({"cell": r["cell"], "seed": r["seed"], "hash": r["hash"],
                                   "error": outcome["error"].strip().splitlines()[-1]})
                    note = f": FAILED ({failed[-1]['error']}; traceback in runs/{r['hash']}/error.json)"
                if progress:
                    print(f"  [{finished + len(failed)}/{len(todo)}] {cell_label(r['cell'])} seed {r['seed']}{note}",
                          flush=True)
        except KeyboardInterrupt:
            be.close(cancel=True)
            raise
        be.close()
    summary = summarise(out)
    return SweepOutcome(out=out, finished=finished, skipped=skipped, failed=failed, summary=summary,
                        wall_s=time.perf_counter() - t0)
