"""The labelled-sentence TSV every gsd command reads (header ``text<TAB>label``, and an
optional third column ``context``: the speaker's sentence before), and the plain reader
of the committed reference tables (eval_refs, agreement_refs)."""

from __future__ import annotations

import csv
from pathlib import Path

from services.gsd.backend import LABELS, UNKNOWN


class TsvError(ValueError):
    """A TSV file that cannot be used; one line naming the file and row."""


Row = tuple[str, str, str]  #: text, label, context ("" when the file has no context column)


def read_labelled(path: str | Path, allow_unknown: bool = False) -> list[Row]:
    path = Path(path)
    accepted = LABELS + ((UNKNOWN,) if allow_unknown else ())
    try:
        with path.open(newline="", encoding="utf-8") as f:
            reader = csv.reader(f, delimiter="\t", quoting=csv.QUOTE_NONE)
            header = next(reader, None)
            if header is None or [h.strip().lower() for h in header[:2]] != ["text", "label"]:
                raise TsvError(f"{path}: first line must be the header text<TAB>label[<TAB>context], got {header}")
            has_context = len(header) > 2 and header[2].strip().lower() == "context"
            rows = []
            for i, row in enumerate(reader, start=2):
                if not row or not "".join(row).strip():
                    continue
                if len(row) < 2:
                    raise TsvError(f"{path}:{i}: need text<TAB>label, got {len(row)} column(s)")
                text, label = row[0].strip(), row[1].strip().upper()
                if label not in accepted:
                    raise TsvError(f"{path}:{i}: label {row[1]!r} is not one of {', '.join(accepted)}")
                if not text:
                    raise TsvError(f"{path}:{i}: empty text")
                context = row[2].strip() if has_context and len(row) > 2 else ""
                rows.append((text, label, context))
    except FileNotFoundError:
        raise TsvError(f"{path} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise TsvError(f"cannot read {path}: {exc}") from None
    if not rows:
        raise TsvError(f"{path} has no labelled rows")
    return rows


def read_table(path: str | Path, header: list[str], error: type[Exception]) -> list[list[str]]:
    """The rows after a header that must start with ``header``; ``error`` (one line) when
    the file is missing or its header is not that."""
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f, delimiter="\t", quoting=csv.QUOTE_NONE))
    except FileNotFoundError:
        raise error(f"{path} does not exist") from None
    if not rows or rows[0][: len(header)] != header:
        raise error(f"{path}: header must be {'<TAB>'.join(header)}")
    return rows[1:]


def write_labelled(path: str | Path, rows: list[Row]) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", encoding="utf-8") as f:
        f.write("text\tlabel\tcontext\n")
        for text, label, context in rows:
            f.write(f"{' '.join(text.split())}\t{label}\t{' '.join(context.split())}\n")
