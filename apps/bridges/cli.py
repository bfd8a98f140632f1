"""``medgest bridge audio | camera | naoqi``: the sensor bridges (stdlib + common at the top)."""

from __future__ import annotations

import argparse
import json
import math
import sys
import threading

from common.bus import add_transport_args, transport_from_args
from common.cliargs import UsageError
from common.logs import setup_logging


def register(sub: argparse._SubParsersAction) -> None:
    from common.service import add_service_args

    p = sub.add_parser(
        "bridge",
        help="sensor bridges: a file, microphone, camera or Pepper (NAOqi) onto the bus",
        description="sensor bridges: audio chunks and camera frames onto the bus",
    )
    acts = p.add_subparsers(dest="action", metavar="ACTION")
    acts.required = True

    a = acts.add_parser(
        "audio",
        help="publish a file's (or, with --mic, a live microphone's) "
        "audio as AudioChunks (the microphone needs the optional sounddevice)",
    )
    a.add_argument("file", nargs="?", default=None, help="wav/flac/mp3 or a video file")
    a.add_argument("--mic", action="store_true", help="publish the microphone instead of a file")
    _publisher_args(a, "Unix time of the first sample (default: now); start the camera on the same")
    a.add_argument("--no-realtime", action="store_true", help="publish as fast as possible")
    a.add_argument("--chunk-ms", type=int, default=100, help="chunk length in ms (default 100)")
    a.add_argument(
        "--tail-silence", type=float, default=0.0, metavar="S", help="seconds of silence appended after the file"
    )
    a.add_argument(
        "--wait",
        type=float,
        default=5.0,
        metavar="S",
        help="wait up to S seconds for a subscriber before starting (default 5)",
    )
    a.add_argument(
        "--mic-device",
        default=None,
        metavar="NAME|INDEX",
        help="--mic: the input device (default: the system's default input)",
    )
    a.add_argument("--duration", type=float, default=None, metavar="S", help="--mic: stop after S seconds")
    a.set_defaults(func=_audio)

    c = acts.add_parser("camera", help="publish a video file or camera device as camera frames on the bus")
    c.add_argument("source", metavar="FILE|DEVICE", help="video file, device index (0) or /dev/videoN")
    c.add_argument("--fps", type=float, default=None, help="frame rate (default: the file's; 30 for a device)")
    c.add_argument("--loop", action="store_true", help="repeat the file until --duration or a signal")
    _publisher_args(c, "Unix time of frame 0 (default now); share it with the audio publisher")
    c.add_argument("--width", type=int, default=None, metavar="W", help="resize frames to this width")
    c.add_argument("--duration", type=float, default=None, metavar="S", help="stop after S seconds of video")
    c.set_defaults(func=_camera)

    n = acts.add_parser("naoqi", help="publish Pepper's front microphone and top camera (NAOqi) on the bus")
    add_service_args(n, "bridge")
    n.set_defaults(func=_naoqi)


def _publisher_args(p: argparse.ArgumentParser, start_help: str) -> None:
    """What the file and device publishers share: their clock's start, logging, the bus."""
    p.add_argument("--start-at", type=float, default=None, metavar="EPOCH", help=start_help)
    p.add_argument("--log-level", default=None)
    add_transport_args(p)


def _publisher_transport(args: argparse.Namespace):
    """The transport of a publisher, for one named robot; a bad flag is a UsageError."""
    from pydantic import ValidationError

    if args.start_at is not None and not math.isfinite(args.start_at):
        raise UsageError("--start-at must be a Unix time")
    try:
        transport = transport_from_args(args)
    except ValidationError as exc:
        raise UsageError(f"transport: {exc.errors()[0]['msg']}") from None
    if transport.robot == "*":
        raise UsageError("--robot must name one robot to publish for")
    return transport


def _audio(args: argparse.Namespace) -> int:
    from apps.bridges.audio import MicUnavailable, check_mic, publish_file, publish_mic
    from common.bus import Bus
    from common.outbox import outbox_for
    from common.service import StatePublisher, install_stop_handlers
    from services.asr.audio import AudioFileError

    setup_logging(args.log_level, "asr-bridge")
    if (args.file is None) == (not args.mic):
        raise UsageError("give exactly one of FILE or --mic")
    if not 10 <= args.chunk_ms <= 2000:
        raise UsageError(f"--chunk-ms {args.chunk_ms}: accepted 10..2000")
    if args.tail_silence < 0:
        raise UsageError("--tail-silence must be >= 0")
    transport = _publisher_transport(args)
    if args.mic_device is not None and not args.mic:
        raise UsageError("--mic-device needs --mic")
    device = int(args.mic_device) if args.mic_device and args.mic_device.isdigit() else args.mic_device
    samples = None
    if args.mic:
        try:
            check_mic(device)  # fail with one line before joining the bus
        except MicUnavailable as exc:
            raise UsageError(str(exc)) from None
    if args.file is not None:
        from services.asr.audio import load_file

        try:
            samples = load_file(args.file)  # fail with one line before joining the bus
        except AudioFileError as exc:
            raise UsageError(str(exc)) from None
    stop = threading.Event()
    install_stop_handlers(stop)
    try:
        with Bus(transport, "asr-bridge") as bus:
            bus.announce()
            box = outbox_for(bus)  # held across an ASR restart; what is dropped shows in the state
            StatePublisher(bus, extra=box.stats).start(stop)
            if args.mic:
                n = publish_mic(bus, transport.robot, args.chunk_ms, stop, device, duration_s=args.duration, outbox=box)
                print(f"published {n} microphone chunks")
            else:
                r = publish_file(
                    bus,
                    args.file,
                    transport.robot,
                    args.start_at,
                    not args.no_realtime,
                    args.chunk_ms,
                    args.tail_silence,
                    stop,
                    args.wait,
                    samples,
                    box,
                )
                print(json.dumps(r))
    except (AudioFileError, MicUnavailable) as exc:
        raise UsageError(str(exc)) from None
    except ConnectionError as exc:
        print(f"medgest bridge: {exc}", file=sys.stderr)
        return 1
    return 0


def _camera(args: argparse.Namespace) -> int:
    from common.service import install_stop_handlers
    from services.mimic.frames import SourceError, open_source

    for name in ("fps", "width", "duration"):
        v = getattr(args, name)
        if v is not None and not (math.isfinite(v) and v > 0):
            raise UsageError(f"--{name} must be a positive number")
    transport = _publisher_transport(args)
    setup_logging(args.log_level, "camera")
    try:
        src = open_source(args.source)
    except SourceError as exc:
        raise UsageError(str(exc)) from None
    from apps.bridges.camera import run_camera

    stop = threading.Event()
    install_stop_handlers(stop)
    with src:
        try:
            n = run_camera(
                src,
                transport,
                stop,
                fps=args.fps,
                loop=args.loop,
                start_at=args.start_at,
                width=int(args.width) if args.width else None,
                duration=args.duration,
            )
        except ConnectionError as exc:
            print(f"medgest bridge: {exc}", file=sys.stderr)
            return 1
    print(f"camera: {n} frames published")
    return 0


def _naoqi(args: argparse.Namespace) -> int:
    from apps.bridges.naoqi import BridgeSettings, run_bridge
    from common.service import run_from_args

    return run_from_args(args, "bridge", BridgeSettings, run_bridge)
