"""``medgest sgen run | retarget | generate | report`` (stdlib + common at the top)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from common.cliargs import UsageError, add_json_arg, write_json


def register(sub: argparse._SubParsersAction) -> None:
    from common.service import add_service_parser

    acts = add_service_parser(
        sub,
        "sgen",
        help="co-speech gestures: BVH retargeting, the embedded generator, measures",
        run_help="run the sgen service",
    )

    t = acts.add_parser("retarget", help="retarget a BVH file (any humanoid skeleton) to Pepper's 12 joints")
    t.add_argument("file", metavar="FILE.bvh")
    t.add_argument("--out", required=True, metavar="TRAJ.json", help="trajectory file (times from the clip start)")
    t.add_argument(
        "--skeleton",
        default="auto",
        help="auto (default), trinity, sg72, cmu, bandai, generic, or a .json bone-name table",
    )
    g = t.add_mutually_exclusive_group()
    g.add_argument("--rate", type=float, default=None, metavar="HZ", help="resample to HZ (default 25)")
    g.add_argument(
        "--every",
        type=int,
        default=None,
        metavar="N",
        help="keep every Nth frame + the last, with their true times (the paper: 12 at 60 fps)",
    )
    t.add_argument("--up-axis", choices=("x", "y", "z"), default="y", help="the file's vertical axis (default y)")
    t.set_defaults(func=_retarget)

    gen = acts.add_parser("generate", help="generate a gesture for a speech recording with the embedded generator")
    gen.add_argument("audio", metavar="AUDIO", help="WAV/FLAC/OGG speech (mono or the channels' mean)")
    gen.add_argument("--text", default="", help="what is said (word cues pick deictic / shrug / open palms)")
    gen.add_argument("--out", required=True, metavar="TRAJ.json")
    gen.add_argument("--seed", type=int, default=0, help="variation seed (default 0)")
    gen.add_argument("--rate", type=float, default=25.0, metavar="HZ", help="frame rate (default 25)")
    gen.add_argument("--amplitude", type=float, default=1.0, help="stroke scale 0..1.5 (default 1)")
    gen.set_defaults(func=_generate)

    rep = acts.add_parser("report", help="objective measures of a trajectory (beat alignment needs --audio)")
    rep.add_argument("traj", metavar="TRAJ.json")
    rep.add_argument("--audio", metavar="WAV", help="the speech the trajectory goes with (for beat alignment)")
    add_json_arg(rep, "the report")
    rep.set_defaults(func=_report)


def _read_audio(path: str):
    import numpy as np
    import soundfile as sf

    p = Path(path)
    if not p.is_file():
        raise UsageError(f"{p}: no such file")
    try:
        data, sr = sf.read(str(p), dtype="int16", always_2d=True)
    except Exception as exc:
        raise UsageError(f"{p}: not a readable audio file ({str(exc).splitlines()[0][:120]})") from None
    if data.shape[0] == 0:
        raise UsageError(f"{p}: no audio samples")
    mono = data.mean(axis=1).astype(np.int16) if data.shape[1] > 1 else data[:, 0]
    return mono, int(sr)


def _retarget(args: argparse.Namespace) -> int:
    from services.sgen.bvh import BVHError, read_bvh
    from services.sgen.retarget import RetargetOptions, retarget_motion

    if args.rate is not None and not (0 < args.rate <= 1000):
        raise UsageError("--rate must be in (0, 1000] Hz")
    if args.every is not None and args.every < 1:
        raise UsageError("--every must be >= 1")
    rate = None if args.every else (args.rate if args.rate is not None else 25.0)
    try:
        r = retarget_motion(
            read_bvh(args.file),
            RetargetOptions(skeleton=args.skeleton, rate_hz=rate, every=args.every, up_axis=args.up_axis),
        )
    except BVHError as exc:
        raise UsageError(str(exc)) from None
    _save(args.out, r.times, r.angles, {"source": Path(args.file).name, **r.info})
    print(
        f"{args.file}: {r.info['skeleton']} skeleton, {r.info['source_frames']} frames at "
        f"{r.info['source_fps']:g} fps -> {len(r.times)} frames over {r.times[-1]:.2f} s -> {args.out}"
    )
    return 0


def _save(path: str, times, angles, info: dict) -> None:
    from common import trajfile

    try:
        trajfile.save(path, times, angles, info)
    except OSError as exc:
        raise UsageError(f"cannot write {path}: {exc}") from None


def _generate(args: argparse.Namespace) -> int:
    from services.sgen.embedded import EmbeddedOptions, generate
    from services.sgen.prosody import AudioError

    if not (0 < args.rate <= 100):
        raise UsageError("--rate must be in (0, 100] Hz")
    if not (0 <= args.amplitude <= 1.5):
        raise UsageError("--amplitude must be in [0, 1.5]")
    samples, sr = _read_audio(args.audio)
    try:
        g = generate(
            samples, sr, args.text, seed=args.seed, opts=EmbeddedOptions(rate_hz=args.rate, amplitude=args.amplitude)
        )
    except AudioError as exc:
        raise UsageError(f"{args.audio}: {exc}") from None
    _save(args.out, g.times, g.angles, {"audio": Path(args.audio).name, **g.info})
    print(
        f"{args.audio}: {g.info['strokes']} strokes ({', '.join(g.info['gestures']) or 'none'}) over "
        f"{g.times[-1]:.2f} s in {g.info['compute_ms']:.0f} ms -> {args.out}"
    )
    return 0


def _report(args: argparse.Namespace) -> int:
    from common import trajfile
    from services.sgen.metrics import report
    from services.sgen.prosody import AudioError, analyse

    try:
        data = trajfile.load(args.traj)
    except trajfile.TrajectoryFileError as exc:
        raise UsageError(str(exc)) from None
    onsets = None
    if args.audio:
        samples, sr = _read_audio(args.audio)
        try:
            onsets = analyse(samples, sr).onsets
        except AudioError as exc:
            raise UsageError(f"{args.audio}: {exc}") from None
    rep = {"trajectory": args.traj, **report(data.times, data.angles, onsets)}
    if args.json_out:
        write_json(args.json_out, rep)
        if args.json_out == "-":
            return 0
    ba = rep.get("beat_alignment")
    lines = [
        f"{args.traj}: {rep['frames']} frames over {rep['duration_s']:.2f} s",
        f"  mean |jerk|            {rep['mean_abs_jerk']:.2f} rad/s^3",
        f"  frames at a limit      {100 * rep['frac_frames_at_limit']:.1f} %",
        f"  peak velocity / VMAX   {rep['peak_velocity_ratio']:.2f}"
        + (f"  (over: {', '.join(rep['over_vmax_joints'])})" if rep["over_vmax_joints"] else ""),
        f"  motion beats           {rep['motion_beats']}",
    ]
    if ba:
        s, b = ba["score"], ba["random_baseline"]
        lines.append(
            f"  beat alignment         {'-' if s is None else f'{s:.3f}'} (random timing "
            f"{'-' if b is None else f'{b:.3f}'}; {ba['onsets']} onsets, sigma {ba['sigma_s']} s)"
        )
    print("\n".join(lines), file=sys.stdout)
    return 0
