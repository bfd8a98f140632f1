"""Reading frames from a video file or a camera device (OpenCV), as RGB uint8."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np


class SourceError(ValueError):
    """A video file or device that cannot be opened or read; one line."""


@dataclass
class Source:
    cap: Any
    fps: float
    is_device: bool
    name: str
    frame_count: int

    def frames(self, width: int | None = None) -> Iterator[np.ndarray]:
        import cv2

        while True:
            ok, bgr = self.cap.read()
            if not ok or bgr is None:
                return
            if width and bgr.shape[1] != width:
                h = max(8, round(bgr.shape[0] * width / bgr.shape[1]))
                bgr = cv2.resize(bgr, (width, h), interpolation=cv2.INTER_AREA)
            yield cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)

    def rewind(self) -> bool:
        import cv2

        return bool(not self.is_device and self.cap.set(cv2.CAP_PROP_POS_FRAMES, 0))

    def close(self) -> None:
        self.cap.release()

    def __enter__(self) -> Source:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def open_source(spec: str, default_fps: float = 30.0) -> Source:
    """A file path, or a device: an integer index (``0``) or ``/dev/videoN``."""
    import cv2

    is_device = spec.isdigit() or spec.startswith("/dev/video")
    if not is_device:
        p = Path(spec)
        if not p.is_file():
            raise SourceError(f"{spec}: no such video file")
    cap = cv2.VideoCapture(int(spec) if spec.isdigit() else spec)
    if not cap.isOpened():
        cap.release()
        raise SourceError(f"{spec}: cannot open as a video {'device' if is_device else 'file'}")
    fps = float(cap.get(cv2.CAP_PROP_FPS) or 0.0)
    if not np.isfinite(fps) or fps <= 0 or fps > 1000:
        fps = default_fps
    count = int(cap.get(cv2.CAP_PROP_FRAME_COUNT) or 0) if not is_device else 0
    if not is_device:
        ok, first = cap.read()
        if not ok or first is None:
            cap.release()
            raise SourceError(f"{spec}: no video frames could be decoded")
        cap.set(cv2.CAP_PROP_POS_FRAMES, 0)
    return Source(cap, fps, is_device, Path(spec).name if not is_device else spec, count)
