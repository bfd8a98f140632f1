"""``medgest console --demo DIR`` (``deploy/demo.sh --console``): the one-machine demo
chain of ``medgest demo`` with the console watching it from the start, both kept up
after the scripted sentences until Ctrl-C, so the operator can keep clicking.

The run is ``apps.demo.run.DemoRun``: this one starts the console next to the
services, writes the same summary.json at the end instead of filming the robot, and
then waits; on stop, the console goes first, then the chain as the demo stops it.
"""

from __future__ import annotations

import json
import logging
import sys
import threading
from collections.abc import Callable
from pathlib import Path

from apps.demo.consultation import Line
from apps.demo.procs import Procs, accepts, wait_for
from apps.demo.run import DemoRun

log = logging.getLogger(__name__)


class ConsoleDemo(DemoRun):
    def __init__(
        self,
        out: Path,
        robot: str,
        video: Path,
        procs: Procs,
        listen: str,
        stop: threading.Event,
        say: Callable[[str], None],
    ):
        super().__init__(out, robot, video, procs, render=False)
        self.listen, self.stop, self.say = listen, stop, say

    def execute(self, lines: list[Line], timeout: float) -> int:
        try:
            return super().execute(lines, timeout)
        finally:
            self.procs.stop("console")

    def _run(self, bus, lines, endpoint, transport, timeout, started) -> int:
        self.procs.start("console", [sys.executable, "-m", "apps", "console", *transport, "--listen", self.listen])
        port = int(self.listen.rsplit(":", 1)[1])
        if not wait_for(lambda: accepts(port), 30, 0.1, abort=lambda: bool(self.procs.dead())):
            return self._fail(f"the console did not start; see {self.out}/logs/console.log")
        self.say(f"console: http://{self.listen}/ (the chain starts; the sentences follow)")
        return super()._run(bus, lines, endpoint, transport, timeout, started)

    def _finish(self, lines: list[Line]) -> int:
        s = self.summary()
        s["script"] = [{"text": ln.text, "expected": ln.expected, "t0": ln.t0, "t1": ln.t1} for ln in lines]
        (self.out / "summary.json").write_text(json.dumps(s, indent=2))
        self.say(
            f"demo: {s['utterances']} utterances, {s['executed']} executed, {s['dropped']} dropped; "
            f"labels {s['labels']}; results in {self.out}"
        )
        self.say(f"console: http://{self.listen}/ -- chain and console stay up; Ctrl-C stops them")
        self.stop.wait()
        return 0 if s["utterances"] > 0 and s["dropped"] == 0 else 1
