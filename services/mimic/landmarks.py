"""One person's pose as MediaPipe BlazePose gives it (33 landmarks), free of mediapipe.

``world`` is MediaPipe's metric world frame (hip-centred, metres): x to the image
right, y DOWN, z away from the camera. ``image`` holds normalised image
coordinates (x, y in [0, 1] of width / height, y down; z relative depth).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

NOSE = 0
L_EYE, R_EYE = 2, 5
L_EAR, R_EAR = 7, 8
L_SHOULDER, R_SHOULDER = 11, 12
L_ELBOW, R_ELBOW = 13, 14
L_WRIST, R_WRIST = 15, 16
L_HIP, R_HIP = 23, 24
N_LANDMARKS = 33

#: (shoulder, elbow, wrist) of each arm, keyed by the side of the PERSON's body
ARM = {"L": (L_SHOULDER, L_ELBOW, L_WRIST), "R": (R_SHOULDER, R_ELBOW, R_WRIST)}
HEAD = (NOSE, L_EAR, R_EAR)
HIPS = (L_HIP, R_HIP)
#: bones drawn in pictures: pairs of landmark indices
BONES = (
    (11, 12),
    (11, 13),
    (13, 15),
    (12, 14),
    (14, 16),
    (11, 23),
    (12, 24),
    (23, 24),
    (0, 7),
    (0, 8),
    (23, 25),
    (25, 27),
    (24, 26),
    (26, 28),
)

#: MediaPipe world (x right, y down, z away) -> a frame like Pepper's torso frame for
#: a person facing the camera: x towards the camera, y the person's left, z up.
MP_TO_FACING = np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


@dataclass(frozen=True)
class PoseObs:
    """One frame's landmarks: world (33, 3) m, image (33, 3), visibility (33,)."""

    world: np.ndarray
    image: np.ndarray
    visibility: np.ndarray
    width: int = 0
    height: int = 0

    def __post_init__(self) -> None:
        for name, shape in (("world", (N_LANDMARKS, 3)), ("image", (N_LANDMARKS, 3)), ("visibility", (N_LANDMARKS,))):
            a = np.asarray(getattr(self, name), dtype=float)
            if a.shape != shape or not np.all(np.isfinite(a)):
                raise ValueError(f"{name} must be a finite array of shape {shape}, got {a.shape}")
            object.__setattr__(self, name, a)

    def facing(self) -> np.ndarray:
        """World landmarks in the facing frame (x to camera, y person-left, z up)."""
        return self.world @ MP_TO_FACING.T

    def seen(self, idx: tuple[int, ...] | list[int], threshold: float, margin: float | None = None) -> bool:
        """All of ``idx`` visible; with ``margin``, also inside the picture widened by
        that fraction (MediaPipe extrapolates off-picture joints, often with a high
        visibility: an elbow far below the frame is a guess)."""
        i = list(idx)
        if np.min(self.visibility[i]) < threshold:
            return False
        if margin is not None:
            xy = self.image[i, :2]
            return bool(np.all(xy >= -margin) and np.all(xy <= 1 + margin))
        return True

    def pixels(self) -> np.ndarray:
        """Image landmarks in pixels (x right, y down); needs width/height."""
        return self.image[:, :2] * np.array([max(self.width, 1), max(self.height, 1)], dtype=float)


def from_facing(points: dict[int, np.ndarray], visibility: float = 1.0) -> PoseObs:
    """A PoseObs from landmarks given in the facing frame (tests, synthetic poses).
    Landmarks not given sit at the origin with visibility 0."""
    world = np.zeros((N_LANDMARKS, 3))
    vis = np.zeros(N_LANDMARKS)
    for i, p in points.items():
        world[i] = MP_TO_FACING.T @ np.asarray(p, dtype=float)
        vis[i] = visibility
    image = np.zeros((N_LANDMARKS, 3))
    # orthographic picture for the 2-D method: image x = person-left, image y = down
    image[:, 0] = 0.5 + world[:, 0] * 0.5
    image[:, 1] = 0.5 + world[:, 1] * 0.5
    image[:, 2] = world[:, 2]
    return PoseObs(world, image, vis, width=1000, height=1000)
