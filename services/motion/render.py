"""Film the simulated Pepper: pybullet's TinyRenderer (DIRECT mode, no GPU or
display) into an mp4 through imageio-ffmpeg. The joints are set kinematically
from the trajectory, sampled at ``fps``."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from common.joints import LOWER, N_JOINTS, UPPER

log = logging.getLogger(__name__)


def _sample(times: np.ndarray, angles: np.ndarray, fps: float) -> np.ndarray:
    t = np.asarray(times, float) - float(times[0])
    a = np.asarray(angles, float).reshape(-1, N_JOINTS)
    n = max(1, int(np.floor(t[-1] * fps)) + 1)
    grid = np.arange(n) / fps
    return np.stack([np.interp(grid, t, a[:, j]) for j in range(N_JOINTS)], axis=1)


class Camera:
    """A pybullet DIRECT client with the robot loaded, looking at it from the front."""

    def __init__(
        self,
        width: int = 480,
        height: int = 360,
        distance: float = 2.0,
        yaw: float = 60.0,
        pitch: float = -12.0,
        target: tuple[float, float, float] = (0.0, 0.0, 0.75),
    ):
        import pybullet as p

        from services.motion.backends.sim import load_robot

        self.p = p
        self.width, self.height = width, height
        self.client = p.connect(p.DIRECT)
        self.body, self.joints = load_robot(self.client)
        floor = p.createVisualShape(
            p.GEOM_BOX, halfExtents=[2, 2, 0.005], rgbaColor=[0.75, 0.72, 0.68, 1], physicsClientId=self.client
        )
        p.createMultiBody(0, -1, floor, basePosition=[0, 0, -0.005], physicsClientId=self.client)
        # the robot faces +x; yaw 90 films it from straight ahead, 60 from its right-front
        self.view = p.computeViewMatrixFromYawPitchRoll(target, distance, yaw, pitch, 0, 2, physicsClientId=self.client)
        self.proj = p.computeProjectionMatrixFOV(45, width / height, 0.05, 10, physicsClientId=self.client)

    def frame(self, q: np.ndarray) -> np.ndarray:
        p = self.p
        for j, v in zip(self.joints, np.clip(q, LOWER, UPPER)):
            p.resetJointState(self.body, j, float(v), physicsClientId=self.client)
        _, _, rgba, _, _ = p.getCameraImage(
            self.width,
            self.height,
            self.view,
            self.proj,
            lightDirection=[1, 1, 2],
            shadow=0,
            renderer=p.ER_TINY_RENDERER,
            physicsClientId=self.client,
        )
        img = np.asarray(rgba, dtype=np.uint8).reshape(self.height, self.width, 4)
        return img[:, :, :3]

    def close(self) -> None:
        self.p.disconnect(physicsClientId=self.client)


def timeline(sent: list) -> tuple[np.ndarray, np.ndarray]:
    """One (times, angles) from MOTION_SENT Trajectory messages, placed by their
    ``info["t_start"]`` on one clock from the first start (gaps are interpolated by
    the renderer: the robot rests between gestures)."""
    parts = sorted((m for m in sent if len(m.times)), key=lambda m: float(m.info.get("t_start", 0.0)))
    if not parts:
        raise ValueError("no sent trajectories")
    t0 = float(parts[0].info.get("t_start", 0.0))
    ts, qs = [], []
    last = -np.inf
    for m in parts:
        t = np.asarray(m.times, float) + float(m.info.get("t_start", 0.0)) - t0
        keep = t > last
        ts.append(t[keep])
        qs.append(np.asarray(m.angles, float)[keep])
        if keep.any():
            last = float(t[keep][-1])
    return np.concatenate(ts), np.concatenate(qs)


def render_video(
    times: np.ndarray,
    angles: np.ndarray,
    out_path: str | Path,
    fps: int = 25,
    width: int = 480,
    height: int = 360,
    yaw: float = 60.0,
) -> dict:
    """Write an mp4 of the robot playing (times, angles); returns {"frames", "duration_s", "path"}."""
    import imageio.v2 as imageio

    frames = _sample(times, angles, fps)
    out = Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    cam = Camera(width, height, yaw=yaw)
    try:
        with imageio.get_writer(
            str(out), fps=fps, codec="libx264", quality=7, macro_block_size=8, ffmpeg_log_level="error"
        ) as w:
            for q in frames:
                w.append_data(cam.frame(q))  # type: ignore[attr-defined]  # imageio types its writers as the base class
    finally:
        cam.close()
    log.info("rendered %d frames to %s", len(frames), out)
    return {"frames": int(len(frames)), "duration_s": len(frames) / fps, "path": str(out)}


def render_png(q: np.ndarray, out_path: str | Path, width: int = 480, height: int = 360, yaw: float = 60.0) -> None:
    import imageio.v2 as imageio

    cam = Camera(width, height, yaw=yaw)
    try:
        imageio.imwrite(str(out_path), cam.frame(np.asarray(q, float)))
    finally:
        cam.close()
