"""Console latency, measured in a real headless chromium (Debian's, driven by playwright).

    .venv/bin/python -m benchmarks.console_bench [--sentences 60] [--estops 20] [--robots 4]

- bus -> page: an utterance published on the bus until its row is on the page (the
  page's own mark, window.medgest.rows, on the same host clock);
- E-STOP click -> e-stopped: the click in the page until the arbiter's MotionState says
  e-stopped (its stamp) and until the page shows it (window.medgest.modes);
- with ``--robots N`` the page follows N robots; the N-1 others stream a MotionState at
  20 Hz and a 640x480 camera frame at 15 fps each (from a process of their own) while
  the first is measured.

The real motion arbiter (record backend), the console's bus adapter and web server run
in this process on two zenoh peers on 127.0.0.1; the browser is a separate process.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from apps.console.app import ConsoleServer
from apps.console.auth import Auth
from apps.console.live import LiveBus
from apps.console.model import ConsoleState
from apps.console.settings import ConsoleSettings
from apps.demo.procs import free_port
from common import keys
from common.bus import Bus, TransportConfig
from common.joints import REST_POSE
from common.messages import CameraFrame, MotionState, Utterance
from tests.browser import CHROMIUM_ARGS


def pct(xs: list[float], q: float) -> float:
    return float(np.percentile(np.asarray(xs), q)) if xs else float("nan")


def summary(xs: list[float]) -> dict[str, float]:
    return {"n": len(xs), "p50": round(pct(xs, 50), 1), "p95": round(pct(xs, 95), 1), "max": round(max(xs), 1)}


def others_stream(endpoint: str, robots: list[str], fps: float, stop) -> None:
    """The other robots' arbiter states (20 Hz) and cameras (``fps``), from a process of their own."""
    img = np.random.default_rng(0).integers(0, 255, (480, 640, 3), dtype=np.uint8)
    seq = 0
    next_frame = time.monotonic()
    with Bus(TransportConfig(connect=[endpoint]), "bench-load") as bus:
        while not stop.wait(0.05):
            for r in robots:
                state = MotionState(robot=r, active=True, estop=False, backend="bench", pose=REST_POSE)
                bus.publish(keys.MOTION_STATE, state)
            while time.monotonic() >= next_frame:
                next_frame += 1 / fps if fps > 0 else 3600.0
                for r in robots:
                    bus.publish(keys.CAMERA, CameraFrame(robot=r, seq=seq, t=time.time(), image=img))
                seq += 1


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sentences", type=int, default=60)
    ap.add_argument("--estops", type=int, default=20)
    ap.add_argument("--robots", type=int, default=1, help="robots the page follows (the others stream load)")
    ap.add_argument("--load-fps", type=float, default=15.0, help="camera frames per second of each other robot")
    ap.add_argument("--camera-fps", type=float, default=5.0, help="the console's camera_fps setting")
    ap.add_argument("--chromium", default="/usr/bin/chromium")
    args = ap.parse_args()
    from playwright.sync_api import sync_playwright

    from services.motion.config import Settings
    from services.motion.node import run

    console_settings = ConsoleSettings(listen="127.0.0.1:0", camera_fps=args.camera_fps)
    robots = ["pepper1", *[f"pepper{i}" for i in range(2, args.robots + 1)]]
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    tmp = Path(tempfile.mkdtemp(prefix="console-bench-"))
    os.environ["MEDGEST_STATE_DIR"] = str(tmp)
    settings = Settings(backend="record", record_path=str(tmp / "sent.jsonl"), journal=False, auto_activate=True)
    a = Bus(TransportConfig(listen=[endpoint]), "motion")
    b = Bus(TransportConfig(connect=[endpoint]), "console")
    stop = threading.Event()
    with a, b:
        a.announce()
        arbiter = threading.Thread(target=run, args=(settings, a, stop), daemon=True)
        arbiter.start()
        state = ConsoleState(robots)
        live = LiveBus(b, state, args.camera_fps).start()
        estop_stamps: list[float] = []
        a.subscribe(keys.MOTION_STATE, MotionState, lambda m: estop_stamps.append(m.stamp) if m.estop else None)
        mp = multiprocessing.get_context("spawn")
        load_stop = mp.Event()
        load = mp.Process(target=others_stream, args=(endpoint, robots[1:], args.load_fps, load_stop), daemon=True)
        if len(robots) > 1:
            load.start()
        server = ConsoleServer(console_settings, state, Auth(""), sender=live).start()
        try:
            with sync_playwright() as pw:
                ctx = pw.chromium.launch_persistent_context(
                    str(tmp / "profile"), executable_path=args.chromium, headless=True, args=CHROMIUM_ARGS
                )
                page = ctx.new_page()
                page.goto(server.url)
                robot = page.locator('[data-robot="pepper1"]')
                robot.locator("h2 .mode", has_text="active").wait_for(timeout=30_000)

                sent: dict[str, float] = {}
                arrived: dict[str, float] = {}  # when the console's bus handed each to the core

                def on_utterance(m: Utterance) -> None:
                    arrived.setdefault(m.utterance_id, time.time() * 1000)

                b.subscribe(keys.UTTERANCE, Utterance, on_utterance)
                for i in range(args.sentences):
                    uid = f"bench-{i:04d}"
                    msg = Utterance(
                        robot="pepper1", utterance_id=uid, seq=i, text=f"sentence {i}", t0=0.0, t1=1.0, confidence=0.9
                    )
                    sent[uid] = time.time() * 1000
                    a.publish(keys.UTTERANCE, msg)
                    time.sleep(0.1)
                deadline = time.monotonic() + 30
                seen: dict[str, float] = {}
                while time.monotonic() < deadline and len(seen) < len(sent):
                    seen = page.evaluate("() => window.medgest.rows")
                    time.sleep(0.2)
                bus_to_page = [seen[u] - sent[u] for u in sent if u in seen]
                bus_to_console = [arrived[u] - sent[u] for u in sent if u in arrived]
                console_to_page = [seen[u] - arrived[u] for u in sent if u in seen and u in arrived]

                click_to_arbiter, click_to_page = [], []
                for _ in range(args.estops):
                    robot.locator("h2 .mode", has_text="active").wait_for(timeout=30_000)
                    n_modes = page.evaluate("() => window.medgest.modes.length")
                    t_click = page.evaluate(
                        "() => { const t = Date.now(); "
                        "document.querySelector('[data-robot=\"pepper1\"] button.estop').click(); return t; }"
                    )
                    robot.locator("button.estop", has_text="STOPPED").wait_for(timeout=30_000)
                    modes = page.evaluate("() => window.medgest.modes")[n_modes:]
                    shown = next(m["at"] for m in modes if m["mode"] == "e-stopped" and m["robot"] == "pepper1")
                    click_to_page.append(shown - t_click)
                    first = next((s for s in estop_stamps if s * 1000 >= t_click), None)
                    if first is not None:
                        click_to_arbiter.append(first * 1000 - t_click)
                    estop_stamps.clear()
                    robot.locator('button[data-command="release"]').click()
                    robot.locator("h2 .mode", has_text="inactive").wait_for(timeout=30_000)
                    robot.locator('button[data-command="activate"]').click()
                ctx.close()
        finally:
            load_stop.set()
            if load.is_alive():
                load.join(10)
            server.stop()
            live.close()
            stop.set()
            arbiter.join(10)
    result = {
        "robots": len(robots),
        "load_camera_fps": args.load_fps if len(robots) > 1 else 0,
        "load_average_1min": round(os.getloadavg()[0], 2),
        "bus_to_page_ms": summary(bus_to_page),
        "of_which_bus_to_console_ms": summary(bus_to_console),
        "of_which_console_to_page_ms": summary(console_to_page),
        "missing_rows": len(sent) - len(bus_to_page),
        "estop_click_to_arbiter_estopped_ms": summary(click_to_arbiter),
        "estop_click_to_page_stopped_ms": summary(click_to_page),
    }
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
