"""The demo's run: processes up, consultation played, outcomes collected, summary."""

from __future__ import annotations

import json
import logging
import sys
import threading
import time
from pathlib import Path

from apps.demo.consultation import Line
from apps.demo.procs import SERVICES, Procs, accepts, free_port, wait_for
from common import keys
from common.bus import Bus, TransportConfig
from common.messages import Label, Outcome, Trajectory, Utterance
from common.presence import alive_services

log = logging.getLogger(__name__)
#: streams the demo records (camera frames are left out: ~1 MB each)
RECORDED = (
    keys.AUDIO,
    keys.UTTERANCE,
    keys.LABEL,
    keys.MIMIC_TRAJECTORY,
    keys.SGEN_TRAJECTORY,
    keys.MOTION_OUTCOME,
    keys.MOTION_SENT,
    keys.MOTION_STATE,
    keys.MOTION_COMMAND,
)
QUIET_S = 4.0  #: after the audio ends, this long without news means ASR has said everything


class DemoRun:
    def __init__(self, out: Path, robot: str, video: Path, procs: Procs, render: bool = True):
        self.out, self.robot, self.video, self.procs, self.render = out, robot, video, procs, render
        self.utterances: dict[str, Utterance] = {}
        self.labels: dict[str, Label] = {}
        self.outcomes: dict[str, Outcome] = {}
        self.sent: list[Trajectory] = []
        self._lock = threading.Lock()
        self._last_news = time.monotonic()

    # -- bus handlers --------------------------------------------------------
    def _keep(self, table: dict, msg) -> None:
        with self._lock:
            table.setdefault(msg.utterance_id, msg)
            self._last_news = time.monotonic()

    def _on_sent(self, msg: Trajectory) -> None:
        with self._lock:
            self.sent.append(msg)

    # -- the run -------------------------------------------------------------
    def execute(self, lines: list[Line], timeout: float) -> int:
        port = free_port()
        endpoint = f"tcp/127.0.0.1:{port}"
        py = sys.executable
        transport = ["--mode", "client", "--connect", endpoint, "--robot", self.robot]
        self.procs.start("router", [py, "-m", "apps", "router", "--listen", endpoint])
        started = time.monotonic()
        if not wait_for(lambda: accepts(port), 30, 0.1, abort=lambda: bool(self.procs.dead())):
            return self._fail(f"the router did not start; see {self.out}/logs/router.log")
        try:
            with Bus(TransportConfig(mode="client", connect=[endpoint], robot=self.robot), "demo") as bus:
                return self._run(bus, lines, endpoint, transport, timeout, started)
        except ConnectionError as exc:
            print(f"medgest demo: {exc}", file=sys.stderr)
            return 1
        finally:
            self.procs.stop_all(["camera", "audio", *SERVICES, "recorder", "router"])

    def _run(self, bus: Bus, lines, endpoint, transport, timeout, started) -> int:
        py = sys.executable
        bus.subscribe(keys.UTTERANCE, Utterance, lambda m: self._keep(self.utterances, m))
        bus.subscribe(keys.LABEL, Label, lambda m: self._keep(self.labels, m))
        bus.subscribe(keys.MOTION_OUTCOME, Outcome, lambda m: self._keep(self.outcomes, m))
        bus.subscribe(keys.MOTION_SENT, Trajectory, self._on_sent)
        recorded = [keys.key(self.robot, s) for s in RECORDED]
        self.procs.start(
            "recorder", [py, "-m", "apps", "record", "--out", str(self.out / "recording.mcap"), *transport, *recorded]
        )
        # the simulated robot says each sentence (its own audio) as it gestures: the film's sound track
        extra = {"motion": ["--set", "auto_activate=true", "--set", "backend=pybullet", "--set", "speech=utterance"]}
        for name in SERVICES:
            self.procs.start(name, [py, "-m", f"services.{name}", *transport, *extra.get(name, [])])
        want = set(SERVICES) | {"record"}

        def all_alive() -> bool:
            return want <= set(alive_services(bus, 1.0).get(self.robot, {}))

        if not wait_for(all_alive, 120, 0.5, abort=lambda: bool(self.procs.dead())):
            return self._fail(f"services did not come up: dead {self.procs.dead()}; see {self.out}/logs")
        status = alive_services(bus, 1.5)
        (self.out / "status.json").write_text(json.dumps({"robots": status}, indent=2, sort_keys=True))
        log.info("alive: %s", {r: sorted(s) for r, s in status.items()})
        start_at = time.time() + 1.5
        self.procs.start(
            "camera",
            [
                py,
                "-m",
                "apps",
                "bridge",
                "camera",
                str(self.video),
                "--loop",
                "--start-at",
                f"{start_at:.3f}",
                "--width",
                "640",
                *transport,
            ],
        )
        self.procs.start(
            "audio",
            [
                py,
                "-m",
                "apps",
                "bridge",
                "audio",
                str(self.out / "consultation.wav"),
                "--start-at",
                f"{start_at:.3f}",
                *transport,
            ],
        )
        audio = self.procs.procs["audio"]
        remaining = timeout - (time.monotonic() - started)
        if not wait_for(lambda: audio.poll() is not None, remaining, 0.2):
            return self._fail("the audio publisher did not finish in time")
        if audio.returncode != 0:
            return self._fail(f"the audio publisher failed (exit {audio.returncode}); see logs/audio.log")

        def settled() -> bool:
            with self._lock:
                quiet = time.monotonic() - self._last_news > QUIET_S
                return quiet and bool(self.utterances) and set(self.utterances) <= set(self.outcomes)

        remaining = timeout - (time.monotonic() - started)
        wait_for(settled, max(remaining, 5.0), 0.2, abort=lambda: bool(self.procs.dead()))
        return self._finish(lines)

    def _fail(self, reason: str) -> int:
        print(f"medgest demo: {reason}", file=sys.stderr)
        return 1

    # -- results -------------------------------------------------------------
    def summary(self) -> dict:
        with self._lock:
            utts = sorted(self.utterances.values(), key=lambda u: (u.t0, u.seq))
            rows = []
            for u in utts:
                o, lab = self.outcomes.get(u.utterance_id), self.labels.get(u.utterance_id)
                rows.append(
                    {
                        "id": u.utterance_id,
                        "text": u.text,
                        "label": lab.label.value if lab else None,
                        "label_backend": lab.backend if lab else None,
                        "source": o.source if o else None,
                        "status": o.status if o else "dropped",
                        "reason": (o.reason if o else "no outcome from the arbiter before the demo ended"),
                        "latency_ms": round(o.latency_ms, 1) if o and o.latency_ms is not None else None,
                    }
                )
        labels: dict[str, int] = {}
        for r in rows:
            if r["label"]:
                labels[str(r["label"])] = labels.get(str(r["label"]), 0) + 1
        return {
            "utterances": len(rows),
            "executed": sum(r["status"] == "executed" for r in rows),
            "dropped": sum(r["status"] != "executed" for r in rows),
            "labels": labels,
            "sources": {s: sum(r["source"] == s for r in rows) for s in ("mimic", "sgen", "rest")},
            "per_utterance": rows,
        }

    def _finish(self, lines: list[Line]) -> int:
        s = self.summary()
        s["script"] = [{"text": ln.text, "expected": ln.expected, "t0": ln.t0, "t1": ln.t1} for ln in lines]
        (self.out / "summary.json").write_text(json.dumps(s, indent=2))
        self.procs.stop_all(["camera", "audio", *SERVICES, "recorder"])  # free the CPU for filming
        if self.render and self.sent:
            try:
                self._render(self.out / "robot.mp4")
            except Exception as exc:
                log.warning("could not film the simulated robot: %s", exc)
        ok = s["utterances"] > 0 and s["dropped"] == 0
        print(
            f"demo: {s['utterances']} utterances, {s['executed']} executed, {s['dropped']} dropped; "
            f"labels {s['labels']}; sources {s['sources']}; results in {self.out}"
        )
        return 0 if ok else 1

    def _render(self, path: Path) -> None:
        from apps.demo.film import film, read_script

        film(read_script(self.out / "recording.mcap"), path, camera=self.video)
