"""Reading back what the renderers wrote: one video frame as RGB, through Debian's ffmpeg."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np


def video_frame(path: str | Path, at: float, width: int, height: int) -> np.ndarray:
    """The frame shown at ``at`` seconds, as a (height, width, 3) array of ints."""
    argv = ["ffmpeg", "-v", "error", "-ss", str(at), "-i", str(path), "-frames:v", "1"]
    raw = subprocess.run([*argv, "-f", "rawvideo", "-pix_fmt", "rgb24", "-"], capture_output=True, check=True).stdout
    return np.frombuffer(raw, np.uint8).reshape(height, width, 3).astype(int)
