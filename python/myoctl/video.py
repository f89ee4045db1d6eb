"""Rollout videos: RGB frames from the off-screen renderer piped into ffmpeg.

An experiment that drives a plant receives a :class:`VideoRecorder` from the
runner (``--video``), calls :meth:`VideoRecorder.open` once with the frame
size and rate, then :meth:`VideoRecorder.add` per frame. ``close`` finishes
the MP4 (H.264, yuv420p: plays in browsers) and a short, small GIF of its
last seconds for a README.
"""
from __future__ import annotations

import os
import shutil
import subprocess
from typing import Optional

import numpy as np


def ffmpeg_path() -> str:
    """Path of ffmpeg, or RuntimeError saying how to install it."""
    path = shutil.which("ffmpeg")
    if path is None:
        raise RuntimeError("--video needs ffmpeg, which is not on PATH; on Debian: apt-get install ffmpeg")
    return path


class VideoRecorder:
    """Writes ``path`` (.mp4) from frames; not thread-safe (one producer)."""

    def __init__(self, path: str, gif_seconds: float = 6.0, gif_width: int = 320):
        if not path.endswith(".mp4"):
            raise ValueError(f"path: must end in .mp4, got {path!r}")
        if gif_seconds < 0 or gif_width < 16:
            raise ValueError(f"gif_seconds must be >= 0 and gif_width >= 16, got {gif_seconds}, {gif_width}")
        self.path = path
        self.gif_seconds = gif_seconds
        self.gif_width = gif_width
        self._ffmpeg = ffmpeg_path()  # fail before the experiment's work, not after
        self._proc: Optional[subprocess.Popen] = None
        self._shape: Optional[tuple[int, int]] = None
        self.fps = 0.0
        self.frames = 0

    def open(self, width: int, height: int, fps: float) -> None:
        if self._proc is not None:
            raise RuntimeError("VideoRecorder.open: already open")
        if width < 2 or height < 2 or width % 2 or height % 2:
            raise ValueError(f"width and height must be even and >= 2 (H.264 4:2:0), got {width}x{height}")
        if not (0 < fps <= 240):
            raise ValueError(f"fps must be in (0, 240], got {fps}")
        self._shape = (height, width)
        self.fps = float(fps)
        self._proc = subprocess.Popen(
            [self._ffmpeg, "-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24",
             "-s", f"{width}x{height}", "-r", f"{fps:.6g}", "-i", "-", "-an", "-c:v", "libx264",
             "-pix_fmt", "yuv420p", "-crf", "23", "-preset", "veryfast", "-movflags", "+faststart", self.path],
            stdin=subprocess.PIPE, stderr=subprocess.PIPE)

    def add(self, frame: np.ndarray) -> None:
        """One (height, width, 3) uint8 RGB frame, rows top to bottom."""
        if self._proc is None:
            raise RuntimeError("VideoRecorder.add: call open() first")
        frame = np.asarray(frame)
        if frame.dtype != np.uint8 or frame.shape != (*self._shape, 3):
            raise ValueError(f"frame: expected uint8 {(*self._shape, 3)}, got {frame.dtype} {frame.shape}")
        self._proc.stdin.write(np.ascontiguousarray(frame).tobytes())
        self.frames += 1

    def close(self) -> list[str]:
        """Finishes the files; returns their names (relative to the MP4's folder)."""
        if self._proc is None:
            return []
        self._proc.stdin.close()
        err = self._proc.stderr.read().decode(errors="replace")
        if self._proc.wait() != 0:
            raise RuntimeError(f"ffmpeg failed writing {self.path}: {err.strip()}")
        self._proc = None
        names = [os.path.basename(self.path)]
        if self.gif_seconds > 0 and self.frames:
            gif = self.path[:-4] + ".gif"
            start = max(0.0, self.frames / self.fps - self.gif_seconds)
            gif_fps = min(self.fps, 12.0)
            filters = (f"fps={gif_fps:.6g},scale={self.gif_width}:-2:flags=lanczos,split[a][b];"
                       f"[a]palettegen=max_colors=64[p];[b][p]paletteuse=dither=bayer")
            out = subprocess.run([self._ffmpeg, "-hide_banner", "-loglevel", "error", "-y", "-ss", f"{start:.3f}",
                                  "-i", self.path, "-vf", filters, gif], capture_output=True, text=True)
            if out.returncode != 0:
                raise RuntimeError(f"ffmpeg failed writing {gif}: {out.stderr.strip()}")
            names.append(os.path.basename(gif))
        return names

    def abort(self) -> None:
        if self._proc is not None:
            self._proc.kill()
            self._proc.wait()
            self._proc = None
