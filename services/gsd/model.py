"""The fine-tuned classifier as the service runs it: tokeniser + int8 ONNX network on
onnxruntime (no torch), and the bundle it is stored in.

A bundle is a folder (``data/model`` by default) holding ``classifier.onnx``,
``tokenizer.json`` (the encoder's, as trained) and ``model.json``: the encoder's name
(services/gsd/encoders.py), labels, temperature, gesture threshold, token limits, whether
the previous sentence is read, and the training record (data, splits, scores)."""

from __future__ import annotations

import json
import logging
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from services.gsd import encoders
from services.gsd.backend import LABELS

log = logging.getLogger(__name__)

MAX_TOKENS = 128  #: a sentence longer than this keeps its first HEAD_TOKENS and its end
HEAD_TOKENS = 32
CONTEXT_TOKENS = 32  #: the end of the previous sentence, when the model reads it
DEFAULT_BUNDLE = Path(__file__).parent / "data" / "model"
ONNX_NAME = "classifier.onnx"
META_NAME = "model.json"
TOKENIZER_NAME = "tokenizer.json"
DEFAULT_ENCODER = "minilm-l6"  #: the encoder of a bundle whose model.json names none


class ModelError(ValueError):
    """A bundle that cannot be used; one line."""


class Encoder:
    """Text (and optionally the sentence before it) -> token ids, as one input:
    ``[CLS] context [SEP] text [SEP]`` with type ids 0 / 1, or ``[CLS] text [SEP]``
    (``<s>`` and ``</s>`` for MPNet). The tokenizer is ``tokenizer`` if given (a bundle's),
    else the encoder's own."""

    def __init__(self, use_context: bool = False, encoder: str = DEFAULT_ENCODER, tokenizer: Path | None = None):
        from tokenizers import Tokenizer

        try:
            spec = encoders.get(encoder)
            path = tokenizer or spec.folder() / TOKENIZER_NAME
        except encoders.EncoderError as exc:
            raise ModelError(str(exc)) from None
        try:
            self._tok = Tokenizer.from_file(str(path))
        except Exception as exc:  # the tokenizers library raises its own untyped errors
            raise ModelError(f"cannot read tokenizer {path}: {str(exc).splitlines()[0]}") from None
        self._tok.no_truncation()
        self._tok.no_padding()
        cls, sep = self._tok.token_to_id(spec.cls), self._tok.token_to_id(spec.sep)
        if cls is None or sep is None:
            raise ModelError(f"tokenizer {path} has no {spec.cls} / {spec.sep} token")
        self.cls, self.sep = cls, sep
        self.use_context = use_context

    def _pieces(self, text: str) -> list[int]:
        return self._tok.encode(text, add_special_tokens=False).ids

    def ids(self, text: str, context: str = "") -> tuple[list[int], list[int]]:
        """(input ids, type ids) of one sentence."""
        body = self._pieces(text)
        room = MAX_TOKENS - 2
        if len(body) > room:
            body = body[:HEAD_TOKENS] + body[len(body) - (room - HEAD_TOKENS) :]
        ids = [self.cls, *body, self.sep]
        types = [0] * len(ids)
        if self.use_context:
            ctx = self._pieces(context)[-CONTEXT_TOKENS:] if context else []
            lead = [self.cls, *ctx, self.sep]
            ids = lead + ids[1:]
            types = [0] * len(lead) + [1] * (len(body) + 1)
        return ids, types

    @staticmethod
    def pad(rows: Sequence[tuple[list[int], list[int]]]) -> dict[str, np.ndarray]:
        n = max(len(r[0]) for r in rows)
        out = {k: np.zeros((len(rows), n), dtype=np.int64) for k in ("input_ids", "attention_mask", "token_type_ids")}
        for i, (ids, types) in enumerate(rows):
            out["input_ids"][i, : len(ids)] = ids
            out["attention_mask"][i, : len(ids)] = 1
            out["token_type_ids"][i, : len(ids)] = types
        return out


@dataclass
class Bundle:
    folder: Path
    temperature: float = 1.0
    threshold: float = 0.5  #: P(CONSENT) + P(INSTRUCTION) at or above which the robot mimics
    use_context: bool = False
    encoder: str = DEFAULT_ENCODER
    labels: tuple[str, ...] = LABELS
    record: dict = field(default_factory=dict)  #: how it was trained and what it scored

    @property
    def onnx_path(self) -> Path:
        return self.folder / ONNX_NAME

    @property
    def tokenizer_path(self) -> Path | None:
        """The bundle's own tokenizer; None for a bundle that relies on its encoder's."""
        path = self.folder / TOKENIZER_NAME
        return path if path.is_file() else None

    @property
    def model_id(self) -> str:
        return f"{self.encoder}-finetuned-int8:{self.record.get('id', '?')}"

    def save_meta(self) -> None:
        meta = {
            "encoder": self.encoder,
            "labels": list(self.labels),
            "temperature": self.temperature,
            "threshold": self.threshold,
            "use_context": self.use_context,
            "max_tokens": MAX_TOKENS,
            "record": self.record,
        }
        (self.folder / META_NAME).write_text(json.dumps(meta, indent=2, sort_keys=True) + "\n")

    @classmethod
    def load(cls, folder: str | Path) -> Bundle:
        folder = Path(folder)
        try:
            meta = json.loads((folder / META_NAME).read_text())
            bundle = cls(
                folder=folder,
                temperature=float(meta["temperature"]),
                threshold=float(meta["threshold"]),
                use_context=bool(meta["use_context"]),
                encoder=str(meta.get("encoder", DEFAULT_ENCODER)),
                labels=tuple(meta["labels"]),
                record=dict(meta.get("record", {})),
            )
        except FileNotFoundError:
            raise ModelError(f"model {folder} has no {META_NAME} (train one: medgest gsd train)") from None
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise ModelError(f"model {folder}/{META_NAME} is not a gsd model: {exc}") from None
        if bundle.encoder not in encoders.ENCODERS:
            raise ModelError(f"model {folder} has encoder {bundle.encoder!r}; accepted: {', '.join(encoders.ENCODERS)}")
        if bundle.labels != LABELS:
            raise ModelError(f"model {folder} has labels {bundle.labels}, this build needs {LABELS}")
        if not bundle.onnx_path.is_file():
            raise ModelError(f"model {folder} has no {ONNX_NAME}")
        if not (bundle.temperature > 0 and 0 < bundle.threshold < 1):
            raise ModelError(f"model {folder}: temperature must be > 0 and threshold in (0, 1)")
        return bundle


class OnnxClassifier:
    """Logits for sentences, from an ONNX file, on the CPU."""

    def __init__(
        self,
        onnx_path: str | Path,
        use_context: bool = False,
        threads: int = 2,
        encoder: str = DEFAULT_ENCODER,
        tokenizer: Path | None = None,
    ):
        import onnxruntime as ort

        opts = ort.SessionOptions()
        opts.intra_op_num_threads = threads
        opts.inter_op_num_threads = 1
        opts.log_severity_level = 3
        try:
            self._session = ort.InferenceSession(str(onnx_path), sess_options=opts, providers=["CPUExecutionProvider"])
        except Exception as exc:  # onnxruntime raises its own untyped errors for unreadable files
            raise ModelError(f"cannot load {onnx_path}: {str(exc).splitlines()[0]}") from None
        self._inputs = {i.name for i in self._session.get_inputs()}  # MPNet's graph reads no type ids
        self.encoder = Encoder(use_context, encoder, tokenizer)
        log.info("gsd classifier %s loaded (%d thread(s))", onnx_path, threads)

    def logits(self, texts: Sequence[str], contexts: Sequence[str] | None = None) -> np.ndarray:
        """One sentence per run, as the service classifies: int8 dynamic quantisation scales
        activations per run, so padding a batch would change the answers."""
        contexts = contexts if contexts is not None else [""] * len(texts)
        out = [self._session.run(["logits"], self._feeds(t, c))[0] for t, c in zip(texts, contexts)]
        return np.concatenate(out) if out else np.zeros((0, len(LABELS)), dtype=np.float32)

    def _feeds(self, text: str, context: str) -> dict[str, np.ndarray]:
        return {k: v for k, v in Encoder.pad([self.encoder.ids(text, context)]).items() if k in self._inputs}

    @classmethod
    def for_bundle(cls, bundle: Bundle, threads: int = 2) -> OnnxClassifier:
        return cls(bundle.onnx_path, bundle.use_context, threads, bundle.encoder, bundle.tokenizer_path)
