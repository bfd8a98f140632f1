"""``medgest gsd ...``: run the service, train the head, evaluate a backend,
materialise the evaluation set, build the training set, run the dataset pipeline.
Only stdlib + common at the top; models load inside the handlers."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from common.cli import UsageError
from common.paths import shared_data
from common.service import add_service_parser

BACKEND_NAMES = ("embedded", "rules", "ollama", "cascade")


def register(sub: argparse._SubParsersAction) -> None:
    from services.gsd.evalset import SPLITS  # light: csv and paths only
    acts = add_service_parser(sub, "gsd", help="gesture sentence detection: CONSENT / INSTRUCTION / NEITHER",
                              run_help="run the gsd service on the bus")


    t = acts.add_parser("train", help="train the embedded backend's head on a text<TAB>label TSV")
    t.add_argument("--input", required=True, help="TSV with header text<TAB>label")
    t.add_argument("--out", default=None, help="weights file (default: the committed services/gsd/data/head.npz)")
    t.add_argument("--l2", type=float, default=3e-3, help="L2 penalty (default 3e-3)")
    t.add_argument("--epochs", type=int, default=600, help="full-batch Adam steps (default 600)")
    t.set_defaults(func=_train)

    e = acts.add_parser("eval", help="score a backend on a labelled TSV")
    e.add_argument("--input", required=True, help="TSV with header text<TAB>label")
    e.add_argument("--backend", default="embedded", choices=BACKEND_NAMES)
    e.add_argument("--json", required=True, dest="json_out", help="where to write the metrics JSON")
    e.add_argument("--plot", default=None, help="confusion-matrix PNG")
    e.add_argument("--predictions", default=None, help="also write each sentence's prediction (JSON lines)")
    e.add_argument("--set", dest="overrides", action="append", default=[], metavar="FIELD=VALUE",
                   help="a gsd setting for the backend, e.g. ollama_model=qwen3:0.6b (repeatable)")
    e.add_argument("--settings", default=None, help="TOML host file whose [gsd] table sets the backend")
    e.add_argument("--no-progress", action="store_true", help="no progress bar")
    e.set_defaults(func=_eval)

    s = acts.add_parser("eval-set", help="materialise the hand-labelled evaluation set from the transcripts")
    s.add_argument("--out", required=True, help="TSV to write (text<TAB>label); keep it out of git")
    s.add_argument("--transcripts", default=str(shared_data("transcripts")), help="shared transcripts folder")
    s.add_argument("--split", default="all", choices=SPLITS,
                   help="dev (error analysis), test (held out), random (real class balance), all (default)")
    s.set_defaults(func=_eval_set)

    m = acts.add_parser("make-trainset", help="write the synthetic training set built from services/gsd/phrases.py")
    m.add_argument("--out", required=True, help="TSV to write")
    m.add_argument("--seed", type=int, default=7)
    m.set_defaults(func=_make_trainset)

    from services.gsd.dataset_cli import register_dataset

    register_dataset(acts)


def _train(args: argparse.Namespace) -> int:
    from services.gsd.config import DEFAULT_HEAD
    from services.gsd.embedded import train
    from services.gsd.tsv import TsvError, read_labelled

    try:
        rows = read_labelled(args.input)
    except TsvError as exc:
        raise UsageError(str(exc)) from None
    labels = {lab for _, lab in rows}
    if len(labels) < 3:
        raise UsageError(f"{args.input}: need examples of CONSENT, INSTRUCTION and NEITHER, got {sorted(labels)}")
    if args.epochs < 1 or args.l2 < 0:
        raise UsageError("--epochs must be >= 1 and --l2 >= 0")
    head = train(rows, l2=args.l2, epochs=args.epochs)
    out = Path(args.out) if args.out else DEFAULT_HEAD
    try:
        head.save(out)
    except OSError as exc:
        raise UsageError(f"cannot write {out}: {exc}") from None
    print(json.dumps({"out": str(out), "model": head.model_id, **head.info}, indent=2))
    return 0


def _backend(args: argparse.Namespace):
    from common.settings import SettingsError, load_settings
    from services.gsd.backend import make_backend
    from services.gsd.config import Settings
    from services.gsd.head import HeadError

    try:
        settings = load_settings(Settings, "gsd", args.settings, [*args.overrides, f"backend={args.backend}"])
        return make_backend(args.backend, settings)
    except (SettingsError, HeadError, ValueError) as exc:
        raise UsageError(str(exc)) from None


def _eval(args: argparse.Namespace) -> int:
    from services.gsd.backend import BackendError
    from services.gsd.evaluate import plot_confusion, run_eval
    from services.gsd.tsv import TsvError, read_labelled

    try:
        rows = read_labelled(args.input)
    except TsvError as exc:
        raise UsageError(str(exc)) from None
    backend = _backend(args)
    try:
        result, records = run_eval(backend, rows, progress=not args.no_progress and sys.stderr.isatty())
    except BackendError as exc:
        print(f"medgest gsd eval: {exc}", file=sys.stderr)
        return 1
    result["input"] = str(args.input)
    try:
        Path(args.json_out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json_out).write_text(json.dumps(result, indent=2))
        if args.predictions:
            Path(args.predictions).write_text("".join(json.dumps(r) + "\n" for r in records))
        if args.plot:
            plot_confusion(result, args.plot)
    except OSError as exc:
        raise UsageError(f"cannot write results: {exc}") from None
    keys = ("n", "accuracy", "weighted_precision", "weighted_recall", "weighted_f1", "macro_f1", "unknown",
            "latency_ms_p50", "latency_ms_p95", "peak_rss_mb")
    print(json.dumps({k: round(result[k], 4) if isinstance(result[k], float) else result[k] for k in keys}))
    return 0


def _eval_set(args: argparse.Namespace) -> int:
    from services.gsd.evalset import EvalSetError, materialise
    from services.gsd.tsv import write_labelled

    try:
        rows = materialise(args.transcripts, split=args.split)
        write_labelled(args.out, rows)
    except (EvalSetError, OSError) as exc:
        raise UsageError(str(exc)) from None
    counts = {lab: sum(1 for _, l in rows if l == lab) for lab in ("CONSENT", "INSTRUCTION", "NEITHER")}
    print(json.dumps({"out": args.out, "n": len(rows), **counts}))
    return 0


def _make_trainset(args: argparse.Namespace) -> int:
    from services.gsd.evalset import transcript_runs
    from services.gsd.trainset import build
    from services.gsd.tsv import write_labelled

    rows = build(seed=args.seed, avoid=transcript_runs())
    try:
        write_labelled(args.out, rows)
    except OSError as exc:
        raise UsageError(f"cannot write {args.out}: {exc}") from None
    print(json.dumps({"out": args.out, "n": len(rows)}))
    return 0
