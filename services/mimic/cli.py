"""``medgest mimic run | video | picture`` (stdlib + common at the top)."""

from __future__ import annotations

import argparse
from pathlib import Path

from common.cliargs import UsageError, add_json_arg, write_json

METHODS = ("world-3d", "reference-2d")


def register(sub: argparse._SubParsersAction) -> None:
    from common.service import add_service_parser

    acts = add_service_parser(
        sub,
        "mimic",
        help="re-enact the clinician's gesture from the camera (pose -> 12 Pepper angles)",
        run_help="run the mimic service",
    )

    v = acts.add_parser("video", help="map a whole video file to a trajectory file (+ report, plot)")
    v.add_argument("file", metavar="FILE", help="video file")
    v.add_argument("--out", required=True, metavar="TRAJ.json", help="trajectory file (times from the clip start)")
    v.add_argument("--method", choices=METHODS, default="world-3d", help="mapping method (default world-3d)")
    add_json_arg(v, "the report (frames, fps, fidelity_deg)")
    v.add_argument("--plot", metavar="PNG", help="plot the 12 angles over time")
    v.add_argument("--every", type=int, default=12, metavar="N", help="keep every Nth frame + the last (default 12)")
    v.add_argument("--picture", metavar="PNG", help="side-by-side image: frame + landmarks | robot in that pose")
    v.add_argument(
        "--picture-frame",
        type=int,
        default=None,
        metavar="K",
        help="frame for --picture (default: the one with the most visible landmarks)",
    )
    v.add_argument("--max-frames", type=int, default=None, metavar="N", help="stop after N frames")
    v.add_argument("--max-width", type=int, default=640, metavar="W", help="downscale wider frames before pose")
    v.add_argument("--no-best", action="store_true", help="skip the best-reachable search in the report (faster)")
    v.set_defaults(func=_video)


def _open(spec: str):
    from services.mimic.frames import SourceError, open_source

    try:
        return open_source(spec)
    except SourceError as exc:
        raise UsageError(str(exc)) from None


def _writable(path: str | None, what: str) -> None:
    if path and not Path(path).resolve().parent.is_dir():
        raise UsageError(f"{what} {path}: folder does not exist")


def _video(args: argparse.Namespace) -> int:
    if args.every < 1:
        raise UsageError("--every must be >= 1")
    if args.max_frames is not None and args.max_frames < 1:
        raise UsageError("--max-frames must be >= 1")
    for path, what in (
        (args.out, "--out"),
        (None if args.json_out == "-" else args.json_out, "--json"),
        (args.plot, "--plot"),
        (args.picture, "--picture"),
    ):
        _writable(path, what)
    src = _open(args.file)
    from common import trajfile
    from services.mimic.config import Settings
    from services.mimic.pipeline import Mimic
    from services.mimic.pose import PoseEstimator
    from services.mimic.video import report, run_clip, trajectory

    settings = Settings(method=args.method, keyframe_every=args.every, max_width=args.max_width)
    mimic = Mimic(args.method, settings.neutral_pose(), settings.map_options(), settings.track_options())
    keep = () if args.picture_frame is None else (args.picture_frame,)
    with src, PoseEstimator(max_width=args.max_width) as est:
        res = run_clip(src, mimic, est, args.max_frames, keep_frames=keep)
    if not res.steps:
        raise UsageError(f"{args.file}: no frames decoded")
    times, angles = trajectory(res, args.every)
    rep = report(res, args.method, args.every, with_best=not args.no_best)
    trajfile.save(
        args.out,
        times,
        angles,
        {
            "source": "mimic",
            "method": args.method,
            "clip": str(args.file),
            "keyframe_every": args.every,
            "frames": rep["frames"],
            "frames_with_person": rep["frames_with_person"],
        },
    )
    if args.json_out:
        write_json(args.json_out, rep)
    if args.plot:
        from services.mimic.video import plot_angles

        plot_angles(args.plot, res, times, angles, f"{Path(args.file).name} - {args.method}, every {args.every}")
    if args.picture:
        _picture(args, res)
    if args.json_out == "-":
        return 0
    fid = rep["fidelity_deg"]
    best = (fid.get("best_reachable") or {}).get("mean")
    print(
        f"{rep['frames']} frames ({rep['frames_with_person']} with a person) at {rep['fps']} frames/s; "
        f"{len(times)} keyframes over {times[-1]:.2f} s -> {args.out}; limb error mean {fid['mean']} deg "
        f"(p90 {fid['p90']})" + (f", best reachable {best} deg" if best is not None else "")
    )
    return 0


def _picture(args: argparse.Namespace, res) -> None:
    from services.mimic.picture import side_by_side

    k = args.picture_frame
    if k is None:
        scores = [float(o.visibility[11:17].sum()) if o is not None else -1.0 for o in res.obs]
        k = int(max(range(len(scores)), key=lambda i: scores[i]))
        src = _open(args.file)
        with src:
            for i, rgb in enumerate(src.frames()):
                if i == k:
                    res.frames_rgb[k] = rgb
                    break
    if k not in res.frames_rgb or k >= len(res.steps):
        raise UsageError(f"--picture-frame {k}: the clip has {len(res.steps)} frames")
    side_by_side(
        args.picture,
        res.frames_rgb[k],
        res.obs[k],
        res.steps[k].angles,
        f"{Path(args.file).name} frame {k} ({args.method})",
    )
