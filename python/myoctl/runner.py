"""Runs one experiment into one folder: resolve the config, check the output
place before any work, run, write everything into a temporary folder and
rename it into place only when complete.

A run folder holds ``result.json`` (experiment, preset, seed, the fully
resolved config, metrics, timing, versions, machine, command), the config
as ``config.toml`` (``myoctl run NAME --config DIR/config.toml`` reruns the
result exactly, seed included), the figures and, with ``--video``, the MP4.
A kill or Ctrl-C mid-run leaves only a hidden ``.NAME.tmp-*`` folder beside
the target, never a half-written result or new figures beside an old one.
"""
from __future__ import annotations

import os
import shutil
import sys
import time
from typing import Iterable, Optional

from . import config as cfgmod
from .results import machine, make_temp_dir, versions, write_json_atomic, write_text_atomic

RESULT = "result.json"
CONFIG = "config.toml"


def resolve(spec, preset: Optional[str] = None, config_file: Optional[str] = None,
            assignments: Iterable[str] = (), quick: bool = False):
    """The experiment's config: the preset, the file, the quick transform, then
    the ``--set`` assignments (what the user names last wins). Returns ``(config, seed from the file or None)``.

    A config file is a full config (as written next to every result), read on
    top of the preset; its optional top-level ``seed`` is the run's seed.
    """
    if not spec.available:
        raise NotImplementedError(f"experiment {spec.name!r} cannot run yet ({spec.pending})")
    cfg = spec.preset(preset)
    seed = None
    if config_file:
        try:
            with open(config_file, "rb") as f:
                text = f.read().decode("utf-8")
        except OSError as e:
            raise ValueError(f"--config {config_file}: cannot read it ({e.strerror})") from None
        import tomllib

        try:
            tree = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ValueError(f"--config {config_file}: not valid TOML: {e}") from None
        seed = tree.pop("seed", None)
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
            raise ValueError(f"--config {config_file}: seed must be an integer >= 0, got {seed!r}")
        cfg = cfgmod.from_dict(cfg, tree)
    overrides = cfgmod.parse_assignments(spec.config_class, assignments)  # checked before any work
    if quick:
        cfg = spec.quick(cfg)
    if overrides:
        cfg = cfgmod.with_overrides(cfg, overrides)
    return cfg, seed


def check_out_dir(out: str) -> str:
    """The absolute output folder, or ValueError / OSError saying why it cannot be one.

    An existing folder is replaced only if it is a previous result (it holds a
    result.json) or empty: ``--out .`` never deletes a working tree.
    """
    if out is None or not str(out).strip():
        raise ValueError("--out: empty path; give a folder to write the results into")
    path = os.path.abspath(os.path.expanduser(out))
    if os.path.exists(path) and not os.path.isdir(path):
        raise ValueError(f"--out {out}: exists and is not a folder")
    if os.path.isdir(path) and os.listdir(path) and not os.path.isfile(os.path.join(path, RESULT)):
        raise ValueError(f"--out {out}: an existing folder that is not a myoctl result (no {RESULT}); "
                         f"refusing to replace it")
    parent = os.path.dirname(path)
    probe = parent
    while not os.path.exists(probe):
        probe = os.path.dirname(probe)
    if not os.path.isdir(probe):
        raise ValueError(f"--out {out}: {probe} is a file, so no folder can be made under it")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise PermissionError(f"--out {out}: {probe} is not writable")
    return path


def _swap_into_place(tmp: str, path: str) -> None:
    """Renames the finished ``tmp`` folder to ``path``, replacing a previous result."""
    if os.path.isdir(path):
        old = make_temp_dir(path, "old")
        os.rmdir(old)
        os.rename(path, old)
        os.rename(tmp, path)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.rename(tmp, path)


def run_to_folder(spec, cfg, seed: int, out: str, *, video: bool = False, figures: bool = True,
                  progress: bool = True, preset: str = "") -> dict:
    """Runs ``spec`` with ``cfg`` and ``seed`` into folder ``out``; returns the result document."""
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    if video and not spec.video:
        raise ValueError(f"experiment {spec.name!r} drives no plant to film; --video is not available")
    path = check_out_dir(out)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = make_temp_dir(path)
    recorder = None
    try:
        hooks = {"progress": progress, "video": None}
        if video:
            from .video import VideoRecorder

            recorder = VideoRecorder(os.path.join(tmp, f"{spec.name}.mp4"))
            hooks["video"] = recorder
        t0 = time.perf_counter()
        result = spec.run(cfg, seed, hooks)
        wall = time.perf_counter() - t0
        videos = []
        if recorder is not None:
            videos = recorder.close()
        names = spec.figures(cfg, result, tmp) if figures and spec.figures else []
        preset = preset or spec.preset_name_of(cfg)
        doc = {
            "experiment": spec.name,
            "preset": preset,
            "seed": seed,
            "config": cfgmod.to_dict(cfg),
            "metrics": result["metrics"],
            "timing_s": dict(result.get("timing", {}), wall=wall),
            "summary": spec.summary(cfg, result) if spec.summary else "",
            "figures": names,
            "videos": videos,
            "versions": versions(),
            "machine": machine(),
            "command": sys.argv,
        }
        header = (f"myoctl {spec.name} config{f' (from preset {preset})' if preset else ''}.\n"
                  f"Rerun exactly: myoctl run {spec.name} --config THIS_FILE")
        comments = "".join(f"# {h}\n" for h in header.splitlines())
        write_text_atomic(os.path.join(tmp, CONFIG), f"{comments}seed = {seed}\n" + cfgmod.to_toml(cfg))
        write_json_atomic(os.path.join(tmp, RESULT), doc)
        _swap_into_place(tmp, path)
    except BaseException:
        if recorder is not None:
            recorder.abort()
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    doc["path"] = path
    return doc

