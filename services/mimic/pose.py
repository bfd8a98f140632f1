"""MediaPipe BlazePose in video (tracking) mode on the CPU.

mediapipe 0.10.21 ships the full model, so ``model_complexity=1`` works offline
(platform-notes.md); the model is built when a ``PoseEstimator`` is made, never
at import. Frames wider than ``max_width`` are downscaled first (the network sees
256x256 anyway; the resize keeps the per-frame conversion cheap).
"""

from __future__ import annotations

import logging
from typing import Any

import numpy as np

from services.mimic.landmarks import N_LANDMARKS, PoseObs

log = logging.getLogger(__name__)


class PoseEstimator:
    def __init__(
        self, max_width: int = 640, min_detection_confidence: float = 0.5, min_tracking_confidence: float = 0.5
    ):
        import mediapipe as mp  # heavy: only when a service or command runs

        self.max_width = max_width
        self._pose: Any = mp.solutions.pose.Pose(
            model_complexity=1,
            static_image_mode=False,
            smooth_landmarks=True,
            min_detection_confidence=min_detection_confidence,
            min_tracking_confidence=min_tracking_confidence,
        )

    def __enter__(self) -> PoseEstimator:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def close(self) -> None:
        if self._pose is not None:
            self._pose.close()
            self._pose = None

    def process(self, rgb: np.ndarray) -> PoseObs | None:
        """Landmarks of the person in an RGB uint8 (h, w, 3) image, or None."""
        if self._pose is None:
            raise RuntimeError("estimator is closed")
        h, w = rgb.shape[:2]
        img = rgb
        if self.max_width and w > self.max_width:
            import cv2

            nh = max(8, round(h * self.max_width / w))
            img = cv2.resize(rgb, (self.max_width, nh), interpolation=cv2.INTER_AREA)
        if not img.flags["C_CONTIGUOUS"] or not img.flags["WRITEABLE"]:
            img = np.ascontiguousarray(img).copy()
        res = self._pose.process(img)
        if res.pose_world_landmarks is None or res.pose_landmarks is None:
            return None
        wl = res.pose_world_landmarks.landmark
        il = res.pose_landmarks.landmark
        if len(wl) != N_LANDMARKS:
            return None
        world = np.array([[p.x, p.y, p.z] for p in wl], dtype=float)
        image = np.array([[p.x, p.y, p.z] for p in il], dtype=float)
        vis = np.array([p.visibility for p in il], dtype=float)
        try:
            return PoseObs(world, image, vis, width=w, height=h)
        except ValueError:
            log.debug("pose with non-finite landmarks dropped")
            return None
