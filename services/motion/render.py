"""Film the simulated Pepper: pybullet's TinyRenderer (DIRECT mode, no GPU or display),
frames piped to ffmpeg (Debian's, else imageio-ffmpeg's) with an optional audio track.

Rendering costs time in proportion to the pixels drawn, so the robot is drawn alone,
only inside the screen box its links occupy (an off-centre projection of the same
camera), and pasted onto a background drawn once (the floor from the same camera).
A pose equal to the previous frame's is not drawn again (the robot at rest), and the
frames are shared out to worker processes in order. Everything is a deterministic
function of the input: the same poses give the same pixels.
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import os
import shutil
import subprocess
import tempfile
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import IO, Any

import numpy as np

from common.joints import LOWER, N_JOINTS, UPPER

log = logging.getLogger(__name__)
_LIGHT = [1.0, 1.0, 2.0]
_WALL_TOP, _WALL_BOTTOM = np.array([214, 222, 232]), np.array([244, 246, 248])
CHUNK = 12  #: frames per work unit of a worker process


class RenderError(RuntimeError):
    """A film cannot be made (ffmpeg missing or failing, an empty timeline); one line."""


@dataclass(frozen=True)
class View:
    """Where the camera stands. The robot faces +x: yaw 90 films it from straight ahead,
    45 from its right-front (the front three-quarter view). ``shift_x`` moves the robot
    across the picture (NDC units, -1..1: negative to the left)."""

    width: int = 1280
    height: int = 720
    yaw: float = 45.0
    pitch: float = -10.0
    distance: float = 2.4
    target: tuple[float, float, float] = (0.0, 0.0, 0.68)
    fov: float = 40.0
    shift_x: float = 0.0
    scale: float = 1.0  #: < 1: the robot is drawn at this fraction of the resolution and scaled up (faster)


@dataclass
class Layer:
    """The robot's pixels in the box ``[y0:y0+h, x0:x0+w]`` of the picture."""

    rgb: np.ndarray  #: (h, w, 3) uint8
    alpha: np.ndarray  #: (h, w) uint8, 255 where the robot is, 0 where it is not, between at its edges
    x0: int
    y0: int


def sample(times: np.ndarray, angles: np.ndarray, fps: float, duration: float | None = None) -> np.ndarray:
    """The poses at frames 0, 1/fps, ... up to the last time (or ``duration``), linearly interpolated."""
    t = np.asarray(times, float) - float(times[0])
    a = np.asarray(angles, float).reshape(-1, N_JOINTS)
    end = float(t[-1]) if duration is None else float(duration)
    n = max(1, int(np.floor(end * fps + 1e-9)) + 1)
    grid = np.arange(n) / fps
    return np.stack([np.interp(grid, t, a[:, j]) for j in range(N_JOINTS)], axis=1)


def _matrices(p, view: View, client: int) -> tuple[np.ndarray, np.ndarray]:
    v = p.computeViewMatrixFromYawPitchRoll(
        view.target, view.distance, view.yaw, view.pitch, 0, 2, physicsClientId=client
    )
    pr = p.computeProjectionMatrixFOV(view.fov, view.width / view.height, 0.05, 10, physicsClientId=client)
    proj = np.array(pr, float).reshape(4, 4).T  # pybullet is column-major
    proj = _offset(-view.shift_x, 0.0, 1.0, 1.0) @ proj
    return np.array(v, float).reshape(4, 4).T, proj


def _offset(cx: float, cy: float, sx: float, sy: float) -> np.ndarray:
    """Clip-space transform mapping the NDC box centred (cx, cy), half-size (sx, sy) to [-1, 1]^2."""
    return np.array([[1 / sx, 0, 0, -cx / sx], [0, 1 / sy, 0, -cy / sy], [0, 0, 1, 0], [0, 0, 0, 1]], float)


class Camera:
    """A pybullet DIRECT client with the robot loaded (no floor), filmed from ``view``."""

    def __init__(self, view: View = View()):
        import pybullet as p

        from services.motion.backends.sim import load_robot

        self.p, self.view = p, view
        self.client = p.connect(p.DIRECT)
        self.body, self.joints = load_robot(self.client)
        self.links = list(range(-1, p.getNumJoints(self.body, physicsClientId=self.client)))
        self.view_m, self.proj_m = _matrices(p, view, self.client)
        self._last: tuple[bytes, Layer] | None = None

    def _pose(self, q: np.ndarray) -> None:
        for j, v in zip(self.joints, np.clip(q, LOWER, UPPER)):
            self.p.resetJointState(self.body, j, float(v), physicsClientId=self.client)

    def _box(self) -> tuple[int, int, int, int] | None:
        """The robot's screen box (x0, y0, x1, y1) from its links' bounding boxes, padded."""
        p, c = self.p, self.client
        p.performCollisionDetection(physicsClientId=c)
        pts = []
        for link in self.links:
            lo, hi = p.getAABB(self.body, link, physicsClientId=c)
            lo, hi = np.array(lo), np.array(hi)
            for k in range(8):
                pts.append([hi[i] if (k >> i) & 1 else lo[i] for i in range(3)] + [1.0])
        clip = (self.proj_m @ self.view_m @ np.array(pts).T).T
        w = clip[:, 3]
        if np.any(w <= 1e-6):
            return 0, 0, self.view.width, self.view.height
        x = (clip[:, 0] / w + 1) / 2 * self.view.width
        y = (1 - clip[:, 1] / w) / 2 * self.view.height
        pad = 4
        x0, x1 = max(0, int(np.floor(x.min())) - pad), min(self.view.width, int(np.ceil(x.max())) + pad)
        y0, y1 = max(0, int(np.floor(y.min())) - pad), min(self.view.height, int(np.ceil(y.max())) + pad)
        return (x0, y0, x1, y1) if x1 > x0 and y1 > y0 else None

    def layer(self, q: np.ndarray) -> Layer:
        q = np.asarray(q, float).reshape(N_JOINTS)
        key = np.round(q, 6).tobytes()
        if self._last is not None and self._last[0] == key:
            return self._last[1]
        self._pose(q)
        box = self._box()
        if box is None:
            out = Layer(np.zeros((1, 1, 3), np.uint8), np.zeros((1, 1), np.uint8), 0, 0)
        else:
            out = self._draw(*box)
        self._last = (key, out)
        return out

    def _draw(self, x0: int, y0: int, x1: int, y1: int) -> Layer:
        p, view = self.p, self.view
        w, h = x1 - x0, y1 - y0
        cx, sx = (x0 + x1) / view.width - 1, w / view.width
        cy, sy = 1 - (y0 + y1) / view.height, h / view.height
        proj = _offset(cx, cy, sx, sy) @ self.proj_m
        rw, rh = (max(1, round(w * view.scale)), max(1, round(h * view.scale))) if view.scale < 1 else (w, h)
        _, _, rgba, depth, _ = p.getCameraImage(
            rw,
            rh,
            self.view_m.T.ravel().tolist(),
            proj.T.ravel().tolist(),
            lightDirection=_LIGHT,
            shadow=0,
            flags=p.ER_NO_SEGMENTATION_MASK,
            renderer=p.ER_TINY_RENDERER,
            physicsClientId=self.client,
        )
        rgb = np.asarray(rgba, np.uint8).reshape(rh, rw, 4)[:, :, :3].copy()
        alpha = np.where(np.asarray(depth, np.float32).reshape(rh, rw) < 0.9999, 255, 0).astype(np.uint8)
        if (rw, rh) != (w, h):
            import cv2

            rgb = np.asarray(cv2.resize(rgb, (w, h), interpolation=cv2.INTER_LINEAR), np.uint8)
            alpha = np.asarray(cv2.resize(alpha, (w, h), interpolation=cv2.INTER_LINEAR), np.uint8)  # soft edges
        return Layer(rgb, alpha, x0, y0)

    def close(self) -> None:
        self.p.disconnect(physicsClientId=self.client)


@lru_cache(maxsize=4)
def background(view: View) -> np.ndarray:
    """The empty set from ``view``: the floor (drawn by the same renderer) under a soft wall."""
    import pybullet as p

    c = p.connect(p.DIRECT)
    try:
        floor = p.createVisualShape(
            p.GEOM_BOX, halfExtents=[4, 4, 0.005], rgbaColor=[0.75, 0.72, 0.68, 1], physicsClientId=c
        )
        p.createMultiBody(0, -1, floor, basePosition=[0, 0, -0.005], physicsClientId=c)
        vm, pm = _matrices(p, view, c)
        _, _, rgba, depth, _ = p.getCameraImage(
            view.width,
            view.height,
            vm.T.ravel().tolist(),
            pm.T.ravel().tolist(),
            lightDirection=_LIGHT,
            shadow=0,
            flags=p.ER_NO_SEGMENTATION_MASK,
            renderer=p.ER_TINY_RENDERER,
            physicsClientId=c,
        )
    finally:
        p.disconnect(physicsClientId=c)
    img = np.asarray(rgba, np.uint8).reshape(view.height, view.width, 4)[:, :, :3].copy()
    empty = np.asarray(depth, np.float32).reshape(view.height, view.width) >= 0.9999
    ramp = np.linspace(0, 1, view.height)[:, None, None]
    wall = (_WALL_TOP * (1 - ramp) + _WALL_BOTTOM * ramp).astype(np.uint8)
    img[empty] = np.broadcast_to(wall, img.shape)[empty]
    img.setflags(write=False)
    return img


def paste(frame: np.ndarray, layer: Layer, x: int = 0, y: int = 0) -> None:
    """Draw ``layer`` into ``frame`` (in place), its picture's origin at (x, y) of the frame."""
    h, w = layer.alpha.shape
    region = frame[y + layer.y0 : y + layer.y0 + h, x + layer.x0 : x + layer.x0 + w]
    a = layer.alpha
    np.copyto(region, layer.rgb, where=(a == 255)[:, :, None])
    edge = np.nonzero((a > 0) & (a < 255))  # only the edges are mixed with the set
    if len(edge[0]):
        w16 = a[edge][:, None].astype(np.uint16)
        region[edge] = ((layer.rgb[edge] * w16 + region[edge] * (255 - w16) + 127) // 255).astype(np.uint8)


# -- workers ------------------------------------------------------------------------
_worker_cam: Camera | None = None


def _init_worker(view: View) -> None:
    global _worker_cam
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    _worker_cam = Camera(view)


def _work(poses: np.ndarray) -> list[Layer]:
    assert _worker_cam is not None
    return [_worker_cam.layer(q) for q in poses]


class Renderer:
    """Draws the robot's layers for many poses, in order, in ``workers`` processes (0: one
    per CPU; 1: in this process). Open it once for many clips: a worker takes a second to start."""

    def __init__(self, view: View, workers: int = 0):
        self.view = view
        self.workers = workers or (os.cpu_count() or 1)
        self._pool: Any = None
        self._cam: Camera | None = None

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, kind: object, *exc: object) -> None:
        self.close(abort=kind is not None)

    def layers(self, poses: np.ndarray) -> Iterator[Layer]:
        poses = np.asarray(poses, float).reshape(-1, N_JOINTS)
        if self.workers <= 1 or len(poses) <= CHUNK:
            if self._cam is None:
                self._cam = Camera(self.view)
            for q in poses:
                yield self._cam.layer(q)
            return
        if self._pool is None:
            ctx = mp.get_context("spawn")
            self._pool = ctx.Pool(self.workers, initializer=_init_worker, initargs=(self.view,))
        chunks = [poses[i : i + CHUNK] for i in range(0, len(poses), CHUNK)]
        for part in self._pool.imap(_work, chunks):
            yield from part

    def frames(self, poses: np.ndarray, backdrop: Callable[[int], np.ndarray] | None = None) -> Iterator[np.ndarray]:
        """Whole pictures of the robot, one per pose, on ``backdrop(i)`` (default: its empty set)."""
        bg = background(self.view)
        for i, layer in enumerate(self.layers(poses)):
            frame = (bg if backdrop is None else backdrop(i)).copy()
            paste(frame, layer)
            yield frame

    def close(self, abort: bool = False) -> None:
        """Stop the workers: at once when ``abort`` (an error: the frames left are not wanted)."""
        if self._pool is not None:
            if abort:
                self._pool.terminate()
            else:
                self._pool.close()
            self._pool.join()
            self._pool = None
        if self._cam is not None:
            self._cam.close()
            self._cam = None


# -- encoding -----------------------------------------------------------------------
def ffmpeg_exe() -> str:
    exe = shutil.which("ffmpeg")
    if exe:
        return exe
    try:
        import imageio_ffmpeg

        return str(imageio_ffmpeg.get_ffmpeg_exe())
    except Exception:
        raise RenderError("ffmpeg is not installed (apt-get install ffmpeg; deploy/setup.sh does it)") from None


class Encoder:
    """An mp4 (H.264, and AAC when ``audio`` is given) written frame by frame through
    ffmpeg; bit-exact flags, so the same frames and audio give the same file."""

    def __init__(
        self,
        path: str | Path,
        width: int,
        height: int,
        fps: float,
        audio: np.ndarray | None = None,
        rate: int = 16000,
        crf: int = 20,
        preset: str = "veryfast",
    ):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.size = (height, width)
        self._tmp = tempfile.TemporaryDirectory(prefix="medgest-render-")
        cmd = [ffmpeg_exe(), "-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24"]
        cmd += ["-s", f"{width}x{height}", "-r", f"{fps:g}", "-i", "-"]
        if audio is not None:
            import soundfile as sf

            wav = Path(self._tmp.name) / "audio.wav"
            sf.write(wav, np.asarray(audio, np.int16), rate, subtype="PCM_16")
            cmd += ["-i", str(wav), "-c:a", "aac", "-b:a", "96k", "-flags:a", "+bitexact"]
        cmd += ["-c:v", "libx264", "-preset", preset, "-crf", str(crf), "-pix_fmt", "yuv420p"]
        cmd += ["-flags:v", "+bitexact", "-fflags", "+bitexact", "-map_metadata", "-1", "-movflags", "+faststart"]
        cmd += [str(self.path)]
        self._proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
        assert self._proc.stdin is not None
        self._stdin: IO[bytes] = self._proc.stdin
        self._closed = False
        self.frames = 0

    def write(self, frame: np.ndarray) -> None:
        if frame.shape[:2] != self.size or frame.dtype != np.uint8:
            raise RenderError(f"frame {self.frames}: {frame.dtype} {frame.shape}, want uint8 {self.size}")
        try:
            self._stdin.write(np.ascontiguousarray(frame[:, :, :3]).tobytes())
        except BrokenPipeError:
            self.close()  # ffmpeg is gone: raises RenderError with its last message
            raise RenderError(f"ffmpeg stopped reading frames for {self.path}") from None
        self.frames += 1

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        if self._proc.poll() is None or not self._stdin.closed:
            try:
                self._stdin.close()
            except BrokenPipeError:
                pass
        err = self._proc.stderr.read().decode(errors="replace") if self._proc.stderr else ""
        rc = self._proc.wait()
        self._tmp.cleanup()
        if rc != 0:
            last = (err.strip().splitlines() or ["no message"])[-1]
            raise RenderError(f"ffmpeg failed writing {self.path}: {last}")

    def __enter__(self) -> Encoder:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def mux(video: str | Path, audio: np.ndarray, rate: int, out: str | Path) -> None:
    """``video``'s pictures (copied, not re-encoded) with ``audio`` as its sound track."""
    import soundfile as sf

    with tempfile.TemporaryDirectory(prefix="medgest-mux-") as d:
        wav = Path(d) / "audio.wav"
        sf.write(wav, np.asarray(audio, np.int16), rate, subtype="PCM_16")
        cmd = [ffmpeg_exe(), "-hide_banner", "-loglevel", "error", "-y", "-i", str(video), "-i", str(wav)]
        cmd += ["-map", "0:v", "-map", "1:a", "-c:v", "copy", "-c:a", "aac", "-b:a", "96k", "-flags:a", "+bitexact"]
        cmd += ["-fflags", "+bitexact", "-map_metadata", "-1", "-movflags", "+faststart", str(out)]
        res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        last = (res.stderr.strip().splitlines() or ["no message"])[-1]
        raise RenderError(f"ffmpeg failed writing {out}: {last}")


# -- text -----------------------------------------------------------------------------
@lru_cache(maxsize=8)
def _font(px: int, bold: bool = False):
    import matplotlib
    from PIL import ImageFont

    name = "DejaVuSans-Bold.ttf" if bold else "DejaVuSans.ttf"
    return ImageFont.truetype(str(Path(matplotlib.get_data_path()) / "fonts" / "ttf" / name), px)


def text_box(
    lines: Sequence[tuple[str, int, bool]],
    width: int,
    pad: int | None = None,
    fill: tuple[int, int, int, int] = (20, 24, 32, 200),
    color: tuple[int, int, int] = (255, 255, 255),
) -> np.ndarray:
    """An RGBA picture (h, width, 4) of ``lines`` ((text, size px, bold) each, wrapped to the
    width) on a translucent box; the same font (matplotlib's DejaVu) everywhere, so the
    same text gives the same pixels."""
    from PIL import Image, ImageDraw

    pad = max(4, min(px for _, px, _ in lines) // 2) if pad is None else pad
    wrapped: list[tuple[str, Any, int]] = []
    for text, px, bold in lines:
        font = _font(px, bold)
        words, cur = text.split(), ""
        for w in words:
            trial = f"{cur} {w}".strip()
            if cur and font.getlength(trial) > width - 2 * pad:
                wrapped.append((cur, font, px))
                cur = w
            else:
                cur = trial
        wrapped.append((cur, font, px))
    height = 2 * pad + sum(int(px * 1.3) for _, _, px in wrapped)
    img = Image.new("RGBA", (width, height), fill)
    draw = ImageDraw.Draw(img)
    y = pad
    for text, font, px in wrapped:
        draw.text((pad, y), text, font=font, fill=(*color, 255))
        y += int(px * 1.3)
    return np.asarray(img)


def blend(frame: np.ndarray, rgba: np.ndarray, x: int, y: int) -> None:
    """Draw the RGBA picture ``rgba`` into ``frame`` at (x, y), in place, clipped to the frame."""
    sx, sy = max(0, -x), max(0, -y)
    x, y = max(0, x), max(0, y)
    h = min(rgba.shape[0] - sy, frame.shape[0] - y)
    w = min(rgba.shape[1] - sx, frame.shape[1] - x)
    if h <= 0 or w <= 0:
        return
    over = rgba[sy : sy + h, sx : sx + w]
    a = over[:, :, 3:4].astype(np.uint16)
    region = frame[y : y + h, x : x + w]
    region[:] = ((over[:, :, :3] * a + region * (255 - a) + 127) // 255).astype(np.uint8)


# -- the simple film ------------------------------------------------------------------
def timeline(sent: Sequence) -> tuple[np.ndarray, np.ndarray]:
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
    yaw: float = 45.0,
    workers: int = 0,
) -> dict:
    """Write an mp4 of the robot playing (times, angles); returns {"frames", "duration_s", "path"}."""
    poses = sample(times, angles, fps)
    view = View(width=width, height=height, yaw=yaw)
    with Renderer(view, workers) as r, Encoder(out_path, width, height, fps) as enc:
        for frame in r.frames(poses):
            enc.write(frame)
    log.info("rendered %d frames to %s", len(poses), out_path)
    return {"frames": int(len(poses)), "duration_s": len(poses) / fps, "path": str(out_path)}


def render_png(q: np.ndarray, out_path: str | Path, width: int = 480, height: int = 360, yaw: float = 45.0) -> None:
    import imageio.v2 as imageio

    view = View(width=width, height=height, yaw=yaw)
    with Renderer(view, workers=1) as r:
        imageio.imwrite(str(out_path), next(r.frames(np.asarray(q, float)[None, :])))
