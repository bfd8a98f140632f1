"""``medgest demo --out DIR``: the whole chain on one machine.

Starts a router, a recorder and the five services as separate processes on
loopback, plays a sample consultation (clinician sentences spoken with espeak-ng
as the microphone, a shared video as the camera, both on one clock), waits until
every utterance ASR published has an outcome from the arbiter, stops everything
cleanly and writes DIR/summary.json, DIR/recording.mcap, DIR/status.json,
DIR/robot.mp4 (the simulated robot, filmed) and DIR/logs/.
"""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path

from common.paths import shared_dir

log = logging.getLogger(__name__)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="run the whole pipeline on one machine on a sample consultation")
    p.add_argument("--out", default="demo-out", help="output folder (default ./demo-out)")
    p.add_argument(
        "--shared", default=str(shared_dir()), help="the shared data folder (default ../shared, or $MEDGEST_SHARED)"
    )
    p.add_argument("--video", default=None, help="camera clip (default shared raise_arm_thumbs_up.mp4)")
    p.add_argument(
        "--sentences",
        default=None,
        metavar="TSV",
        help="speak your own script (TSV text<TAB>expected) instead of the shared sentences",
    )
    p.add_argument("--robot", default="pepper1", help="robot id")
    p.add_argument("--timeout", type=float, default=180.0, help="give up after this many seconds")
    p.add_argument("--no-render", action="store_true", help="skip filming the simulated robot")
    p.set_defaults(func=cmd_demo)


def cmd_demo(args: argparse.Namespace) -> int:
    from apps.demo.consultation import (
        ConsultationError,
        build_track,
        load_lines,
        load_own_lines,
    )
    from common.cliargs import UsageError
    from common.logs import setup_logging

    setup_logging(None, "demo")
    shared = Path(args.shared)
    video = Path(args.video) if args.video else shared / "data" / "video" / "raise_arm_thumbs_up.mp4"
    if not video.is_file():
        raise UsageError(f"camera clip {video} does not exist")
    out = Path(args.out)
    (out / "logs").mkdir(parents=True, exist_ok=True)
    try:
        script = load_own_lines(Path(args.sentences)) if args.sentences else load_lines(shared)
        lines = build_track(script, out / "consultation.wav")
    except ConsultationError as exc:
        raise UsageError(str(exc)) from None
    (out / "script.json").write_text(json.dumps([ln.__dict__ for ln in lines], indent=2))
    from apps.demo.procs import Procs
    from apps.demo.run import DemoRun

    run = DemoRun(out, args.robot, video, Procs(out / "logs"), render=not args.no_render)
    return run.execute(lines, args.timeout)
