"""Experiment output: one folder per run with result.json, config.toml and PNG figures.

Every experiment records its resolved config, seed, metrics, timing, the
versions of everything that produced it and the machine, so a result can be
traced and rerun. Files are written to a temporary name and renamed into
place, so an interrupted write never leaves a half-written result.
"""
from __future__ import annotations

import json
import math
import os
import platform
import sys
import tempfile
from typing import Any, Mapping

import numpy as np

from . import _core


def versions() -> dict[str, str]:
    """Versions of myoctl, MuJoCo, Python and numpy in use."""
    return {
        "myoctl": _core.version(),
        "mujoco": _core.sim.mujoco_version(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "platform": platform.platform(),
    }


def cpu_model() -> str:
    """The CPU's model name from /proc/cpuinfo, else what platform knows."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine() -> dict:
    """Platform, CPU, cores, memory, Python and the load average now (the machine may be shared)."""
    try:
        memory_gib = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    except (ValueError, OSError):
        memory_gib = float("nan")
    return {"platform": platform.platform(), "cpu": cpu_model(), "cores": os.cpu_count(),
            "memory_gib": round(memory_gib, 1), "python": sys.version.split()[0],
            "load_average": list(os.getloadavg())}


def jsonable(value: Any) -> Any:
    """``value`` with numpy types as plain ones and NaN/Inf as None (JSON has neither)."""
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, (np.floating, float)):
        v = float(value)
        return v if math.isfinite(v) else None
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    return value


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def make_temp_dir(target: str, tag: str = "tmp") -> str:
    """A new hidden folder beside ``target`` (same file system, so a rename moves it
    into place), with the permissions of a plain mkdir (mkdtemp's are 0700)."""
    folder = os.path.dirname(os.path.abspath(target))
    tmp = tempfile.mkdtemp(prefix=f".{os.path.basename(target)}.{tag}-", dir=folder)
    os.chmod(tmp, 0o777 & ~_umask())
    return tmp


def write_text_atomic(path: str, text: str) -> None:
    """Writes ``path`` through a unique temporary file in the same folder and a rename."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(path)}.", suffix=".tmp", dir=folder)
    try:
        os.chmod(tmp, 0o666 & ~_umask())
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_json_atomic(path: str, doc: Any) -> None:
    write_text_atomic(path, json.dumps(jsonable(doc), indent=2) + "\n")


def figure_backend() -> None:
    """Selects matplotlib's file-only backend (no display on robots or CI)."""
    import matplotlib

    matplotlib.use("Agg", force=True)


def save_figure(fig, out_dir: str, name: str) -> str:
    """Lays out and writes ``fig`` as ``out_dir/name`` (120 dpi), closes it and returns ``name``."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, name), dpi=120)
    plt.close(fig)
    return name
