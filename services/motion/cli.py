"""``medgest motion run | check | render | command`` (stdlib + common at the top).

``command`` and its one-word forms (``medgest motion activate``...) join the bus like
every tool: transport flags, or ``--settings HOST.toml`` whose [transport] table sets
them (deploy/hosts/robot.toml on the robot host), flags overriding the file."""

from __future__ import annotations

import argparse
import sys

from common.cliargs import UsageError, add_json_arg, write_json

COMMANDS = {
    "activate": "let the arbiter move the robot",
    "deactivate": "stop gesturing, return to rest, stiffness off",
    "estop": "emergency stop: halt at once (needs release, then activate)",
    "release": "clear an emergency stop (the robot stays inactive until activate)",
}


def register(sub: argparse._SubParsersAction) -> None:
    from common.service import add_service_parser

    acts = add_service_parser(
        sub,
        "motion",
        help="the motion arbiter: safety stage, backends, simulated Pepper",
        run_help="run the arbiter service",
    )

    c = acts.add_parser("check", help="run the safety stage offline on a trajectory file")
    c.add_argument("traj", metavar="TRAJ.json")
    c.add_argument("--out", required=True, metavar="SAFE.json", help="the trajectory that would be sent")
    add_json_arg(c, "the report")
    c.add_argument("--from-rest", action="store_true", help="start from the rest pose (default: the first frame)")
    c.add_argument("--to-rest", action="store_true", help="end with the blend back to rest, as the arbiter does")
    _safety_args(c)
    c.set_defaults(func=_check)

    v = acts.add_parser("render", help="film the simulated Pepper playing a trajectory file (mp4)")
    v.add_argument("traj", metavar="TRAJ.json")
    v.add_argument("--out", required=True, metavar="VIDEO.mp4")
    v.add_argument("--fps", type=int, default=25)
    v.add_argument("--width", type=int, default=480)
    v.add_argument("--height", type=int, default=360)
    v.add_argument("--raw", action="store_true", help="play the file as it is (default: through the safety stage)")
    v.add_argument("--from-rest", action="store_true", help="blend in from the rest pose")
    _safety_args(v)
    v.set_defaults(func=_render)

    # the transport flags and --settings HOST.toml ([transport]) of every bus tool
    from common.cliargs import add_bus_args

    m = acts.add_parser("command", help="send activate / deactivate / estop / release to the arbiter")
    # not dest "command": that is medgest's own (which tool), named in its error lines
    m.add_argument("motion_command", metavar="command", choices=COMMANDS)
    m.add_argument("--reason", default="operator")
    add_bus_args(m)
    m.set_defaults(func=_command)
    for name, text in COMMANDS.items():  # the same, one word: medgest motion estop
        a = acts.add_parser(name, help=text)
        a.add_argument("--reason", default="operator")
        add_bus_args(a)
        a.set_defaults(func=_command, motion_command=name)


def _safety_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--margin", type=float, default=0.02, help="rad kept clear of every limit (default 0.02)")
    p.add_argument("--vel-scale", type=float, default=0.9, help="fraction of max velocity used (default 0.9)")
    p.add_argument("--accel-per-s", type=float, default=5.0, help="max accel = vmax * this (default 5)")


def _safety(args: argparse.Namespace):
    from services.motion.safety import SafetyConfig

    if not (0 <= args.margin <= 0.2 and 0 < args.vel_scale <= 1 and args.accel_per_s > 0):
        raise UsageError("need 0 <= --margin <= 0.2, 0 < --vel-scale <= 1, --accel-per-s > 0")
    return SafetyConfig(margin=args.margin, vel_scale=args.vel_scale, accel_per_s=args.accel_per_s)


def _load(path: str, strict: bool):
    from common.trajfile import TrajectoryFileError, load

    try:
        return load(path, strict=strict)
    except TrajectoryFileError as exc:
        raise UsageError(str(exc)) from None


def check_report(traj_path: str, times, angles, cfg, from_rest: bool, to_rest: bool):
    """(SafeTrajectory, report dict) for ``medgest motion check``."""
    from common.joints import REST_POSE
    from services.motion.safety import SafetyError, make_safe, violations

    try:
        safe = make_safe(
            times, angles, cfg, start_pose=REST_POSE if from_rest else None, end_pose=REST_POSE if to_rest else None
        )
    except SafetyError as exc:
        raise UsageError(f"{traj_path}: rejected: {exc}") from None
    report = {
        "input": traj_path,
        "input_violations": violations(times, angles, amax=cfg.amax),
        "output_violations": violations(safe.times, safe.angles, amax=cfg.amax * (1 + 1e-4)),
        "repairs": {
            k: safe.report[k]
            for k in ("nonfinite_repaired", "times_repaired", "clamped_values", "segments_shortened", "frames_merged")
        },
        "input_frames": safe.report["input_frames"],
        "output_frames": safe.report["output_frames"],
        "input_duration_s": safe.report["input_duration_s"],
        "played_duration_s": safe.report["played_duration_s"],
        "main_duration_s": safe.report["main_duration_s"],
        "blend_in_s": safe.report["blend_in_s"],
        "blend_out_s": safe.report["blend_out_s"],
        "uniform_slowdown": safe.report.get("uniform_slowdown", 1.0),
        "options": {
            "margin": cfg.margin,
            "vel_scale": cfg.vel_scale,
            "accel_per_s": cfg.accel_per_s,
            "from_rest": from_rest,
            "to_rest": to_rest,
        },
    }
    return safe, report


def _check(args: argparse.Namespace) -> int:
    from common.trajfile import save

    cfg = _safety(args)
    data = _load(args.traj, strict=False)
    safe, report = check_report(args.traj, data.times, data.angles, cfg, args.from_rest, args.to_rest)
    try:
        save(args.out, safe.times, safe.angles, info={"safety": report})
    except OSError as exc:
        raise UsageError(f"cannot write output: {exc}") from None
    if args.json_out:
        write_json(args.json_out, report)
        if args.json_out == "-":
            return 0
    iv, ov = report["input_violations"], report["output_violations"]
    print(
        f"{args.traj}: input violations position={iv['position']} velocity={iv['velocity']} "
        f"acceleration={iv['acceleration']} nonfinite={iv['nonfinite']}; output violations "
        f"{sum(ov.values())}; played {report['played_duration_s']:.2f} s "
        f"(input {report['input_duration_s']:.2f} s) -> {args.out}"
    )
    return 0


def _render(args: argparse.Namespace) -> int:
    if args.fps <= 0 or args.width < 16 or args.height < 16 or args.width > 4096 or args.height > 4096:
        raise UsageError("need --fps > 0 and 16 <= --width/--height <= 4096")
    if args.raw:
        data = _load(args.traj, strict=True)
        times, angles = data.times, data.angles
    else:
        data = _load(args.traj, strict=False)
        safe, _ = check_report(args.traj, data.times, data.angles, _safety(args), args.from_rest, False)
        times, angles = safe.times, safe.angles
    from services.motion.render import render_video

    try:
        info = render_video(times, angles, args.out, fps=args.fps, width=args.width, height=args.height)
    except (OSError, RuntimeError) as exc:
        raise UsageError(f"cannot write {args.out}: {exc}") from None
    print(f"{args.out}: {info['frames']} frames, {info['duration_s']:.2f} s")
    return 0


def _command(args: argparse.Namespace) -> int:
    import threading

    from common import keys
    from common.bus import Bus, has_subscribers
    from common.cliargs import host_transport
    from common.messages import MotionCommand

    transport = host_transport(args)  # --settings' [transport] table, then flags (UsageError: one line)
    robot = transport.robot
    if robot == keys.ANY_ROBOT:
        raise UsageError("a motion command goes to one robot: give --robot (or [transport] robot), not '*'")
    try:
        with Bus(transport, "motion-command") as bus:
            pub = bus.session.declare_publisher(keys.key(robot, keys.MOTION_COMMAND))
            deadline = threading.Event()
            for _ in range(100):  # wait up to 1 s for the arbiter's subscriber
                if has_subscribers(pub):
                    break
                deadline.wait(0.01)
            matched = has_subscribers(pub)
            pub.undeclare()
            bus.publish(
                keys.MOTION_COMMAND, MotionCommand(robot=robot, command=args.motion_command, reason=args.reason)
            )
    except ConnectionError as exc:
        print(f"medgest motion: {exc}", file=sys.stderr)
        return 1
    print(f"sent {args.motion_command} to {robot}" + ("" if matched else " (no arbiter seen listening)"))
    return 0 if matched else 1
