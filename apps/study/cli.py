"""``medgest study {make, serve, analyse}``: the paper's user study (GENEA 2023 protocol)
as a kit a lab can run: clips, a local rating page, the paired tests."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from common.cliargs import UsageError
from common.paths import shared_dir

log = logging.getLogger(__name__)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("study", help="the user study: make clips, serve the rating page, analyse the answers")
    acts = p.add_subparsers(dest="study_command", metavar="ACTION")
    acts.required = True
    m = acts.add_parser("make", help="build every clip, the participants' orders and the private manifest")
    m.add_argument("--sentences", required=True, metavar="TSV", help="id[, text, video, video_start] per row")
    m.add_argument("--out", required=True, metavar="DIR")
    m.add_argument("--participants", type=int, default=26, help="orders to make (default 26, as the paper)")
    m.add_argument("--checks", type=int, default=2, help="attention checks per block (default 2)")
    m.add_argument(
        "--seed",
        type=int,
        default=0,
        help="seed of the orders and check values (recorded in the manifest; names are random)",
    )
    m.add_argument("--width", type=int, default=1280)
    m.add_argument("--height", type=int, default=720)
    m.add_argument("--fps", type=int, default=25)
    m.add_argument("--workers", type=int, default=0, help="render processes (0: one per CPU)")
    m.add_argument("--shared", default=str(shared_dir()), help="the shared data folder (transcripts, default video)")
    m.set_defaults(func=_make)
    s = acts.add_parser("serve", help="the rating page on this machine, one participant at a time")
    s.add_argument("dir", metavar="DIR")
    s.add_argument("--host", default="127.0.0.1")
    s.add_argument("--port", type=int, default=8765)
    s.add_argument("--participant", default=None, help="serve this participant (default: the first not finished)")
    s.set_defaults(func=_serve)
    a = acts.add_parser("analyse", help="paired tests, Wilcoxon check, box plots and a markdown report")
    a.add_argument("dir", metavar="DIR")
    a.add_argument("--max-failed-checks", type=int, default=0, help="attention checks a kept participant may fail")
    a.set_defaults(func=_analyse)


def _make(args: argparse.Namespace) -> int:
    from common.logs import setup_logging

    if args.participants < 1 or args.checks < 0 or args.fps < 1:
        raise UsageError("need --participants >= 1, --checks >= 0 and --fps >= 1")
    if not (64 <= args.width <= 3840 and 64 <= args.height <= 2160):
        raise UsageError("--width must be 64-3840 and --height 64-2160")
    setup_logging(None, "study")
    from apps.study.clips import StudyGestures
    from apps.study.make import MakeOptions, make
    from apps.study.sentences import SentenceFileError, load
    from services.motion.speech import espeak

    try:
        sentences, errors = load(Path(args.sentences), Path(args.shared))
    except SentenceFileError as exc:
        raise UsageError(str(exc)) from None
    for e in errors:
        print(f"medgest study make: {e}", file=sys.stderr)
    if not sentences:
        raise UsageError(f"{args.sentences}: no usable sentence")
    opts = MakeOptions(args.participants, args.checks, args.seed, args.fps, args.width, args.height, args.workers)
    made = make(sentences, Path(args.out), espeak, StudyGestures(seed=args.seed), opts, errors)  # logs its own
    print(
        f"study: {len(made.sentences)} sentences, {len(made.clips)} clips, {args.participants} participants "
        f"-> {args.out} ({len(made.errors)} problems, listed in {args.out}/private/errors.txt)"
    )
    return 0 if made.sentences else 1


def _serve(args: argparse.Namespace) -> int:
    from common.logs import setup_logging

    setup_logging(None, "study")
    from apps.study.answers import AnswerError, Study
    from apps.study.serve import StudyServer

    root = Path(args.dir)
    if not (root / "study.json").is_file():
        raise UsageError(f"{root} is no study folder (no study.json): run medgest study make first")
    try:
        study = Study(root, args.participant)
        server = StudyServer(study, args.host, args.port)
    except AnswerError as exc:
        raise UsageError(str(exc)) from None
    except OSError as exc:
        raise UsageError(f"cannot listen on {args.host}:{args.port}: {exc.strerror}") from None
    print(f"study: rating page at {server.url} (participant {study.active or 'none left'}); answers -> {study.path}")
    try:
        server.serve_forever()
    finally:
        server.httpd.server_close()
    return 0


def _analyse(args: argparse.Namespace) -> int:
    from common.logs import setup_logging

    if args.max_failed_checks < 0:
        raise UsageError("--max-failed-checks must be >= 0")
    setup_logging(None, "study")
    from apps.study.analyse import AnalysisError, run

    try:
        results, out = run(Path(args.dir), args.max_failed_checks)
    except AnalysisError as exc:
        raise UsageError(str(exc)) from None
    for msg in results["problems"]:
        print(f"medgest study analyse: {msg}", file=sys.stderr)
    for q, r in results["questions"].items():
        if r.get("n"):
            print(
                f"{q}: n={r['n']} mimic {r['mimic_mean']:.2f} vs sgen {r['sgen_mean']:.2f}, "
                f"diff {r['diff_mean']:.2f} (95% CI {r['diff_ci95'][0]:.2f}..{r['diff_ci95'][1]:.2f}), p={r['p']:.4f}"
            )
        else:
            print(f"{q}: no complete participant")
    print(f"report: {out / 'report.md'}")
    return 0
