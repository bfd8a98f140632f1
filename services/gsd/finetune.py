"""Fine-tuning the sentence encoder end to end, and its export to int8 ONNX.

Needs torch and transformers (``pip install -e .[train]``); the service never imports
this module. The network is a pretrained sentence encoder (services/gsd/encoders.py:
all-MiniLM-L6-v2 or all-mpnet-base-v2) whose last layer is mean-pooled over the tokens
and fed to a linear layer of three logits. Text is tokenised by ``services.gsd.model.Encoder``,
the same code the service runs, so training and serving see identical ids."""

from __future__ import annotations

import logging
import os
import random
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from services.gsd import encoders
from services.gsd.backend import LABELS
from services.gsd.corpus import WRITTEN_CORPUS, Example
from services.gsd.model import DEFAULT_ENCODER, Encoder

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class TrainConfig:
    """The defaults are the committed model's recipe."""

    epochs: int = 2
    batch_size: int = 32
    lr: float = 5e-5
    weight_decay: float = 0.01
    warmup: float = 0.1  #: share of the steps with a rising learning rate
    dropout: float = 0.1
    class_weight_power: float = 0.5  #: weight of a class = (n / (3 * count)) ** power
    real_weight: float = 2.0  #: weight of a transcript sentence against one of our written ones
    use_context: bool = False
    encoder: str = "mpnet-base"
    seed: int = 0
    threads: int = 2

    def as_dict(self) -> dict:
        return asdict(self)


def _batches(n_tokens: Sequence[int], batch_size: int, rng: random.Random) -> list[list[int]]:
    """Index batches of similar length (little padding), in a random order."""
    order = list(range(len(n_tokens)))
    rng.shuffle(order)
    pool = batch_size * 50
    out = []
    for s in range(0, len(order), pool):
        chunk = sorted(order[s : s + pool], key=lambda i: n_tokens[i])
        out += [chunk[i : i + batch_size] for i in range(0, len(chunk), batch_size)]
    rng.shuffle(out)
    return out


def build_net(dropout: float = 0.1, encoder: str = DEFAULT_ENCODER):
    spec = encoders.get(encoder)
    folder = spec.folder()
    os.environ.setdefault("HF_HUB_OFFLINE", "1")  # the weights are on disk; never ask a hub
    import torch
    from transformers import AutoModel

    class Net(torch.nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.encoder = AutoModel.from_pretrained(str(folder))
            self.drop = torch.nn.Dropout(dropout)
            self.head = torch.nn.Linear(self.encoder.config.hidden_size, len(LABELS))

        def forward(self, input_ids, attention_mask, token_type_ids):
            types = {"token_type_ids": token_type_ids} if spec.type_ids else {}
            h = self.encoder(input_ids=input_ids, attention_mask=attention_mask, **types).last_hidden_state
            m = attention_mask.unsqueeze(-1).to(h.dtype)
            pooled = (h * m).sum(1) / m.sum(1).clamp(min=1.0)
            return self.head(self.drop(pooled))

    return Net()


def fit(examples: Sequence[Example], cfg: TrainConfig, progress: bool = True):
    """The fine-tuned network (eval mode) for ``examples``; deterministic for a seed."""
    import torch
    from tqdm import tqdm

    torch.manual_seed(cfg.seed)
    torch.set_num_threads(cfg.threads)
    rng = random.Random(cfg.seed)
    enc = Encoder(cfg.use_context, cfg.encoder)
    ids = [enc.ids(e.text, e.context) for e in examples]
    y = np.array([LABELS.index(e.label) for e in examples])
    counts = np.bincount(y, minlength=len(LABELS)).astype(float)
    class_w = (len(y) / (len(LABELS) * np.maximum(counts, 1.0))) ** cfg.class_weight_power
    source_w = np.array([1.0 if e.corpus == WRITTEN_CORPUS else cfg.real_weight for e in examples])
    weights = torch.tensor(class_w[y] * source_w, dtype=torch.float32)
    net = build_net(cfg.dropout, cfg.encoder)
    steps = cfg.epochs * len(_batches([len(i[0]) for i in ids], cfg.batch_size, random.Random(0)))
    no_decay = [p for n, p in net.named_parameters() if n.endswith("bias") or "LayerNorm" in n]
    decay = [p for n, p in net.named_parameters() if not (n.endswith("bias") or "LayerNorm" in n)]
    opt = torch.optim.AdamW(
        [{"params": decay, "weight_decay": cfg.weight_decay}, {"params": no_decay, "weight_decay": 0.0}], lr=cfg.lr
    )
    warm = max(1, int(cfg.warmup * steps))
    sched = torch.optim.lr_scheduler.LambdaLR(
        opt, lambda s: min((s + 1) / warm, max(0.0, (steps - s) / max(1, steps - warm)))
    )
    net.train()
    t0 = time.perf_counter()
    with tqdm(total=steps, desc="gsd fine-tune", unit="batch", disable=not progress, mininterval=1.0) as bar:
        for _epoch in range(cfg.epochs):
            for batch in _batches([len(i[0]) for i in ids], cfg.batch_size, rng):
                feeds = {k: torch.from_numpy(v) for k, v in Encoder.pad([ids[i] for i in batch]).items()}
                w = weights[batch]
                ce = torch.nn.functional.cross_entropy(net(**feeds), torch.from_numpy(y[batch]), reduction="none")
                loss = (ce * w).sum() / w.sum()
                opt.zero_grad()
                loss.backward()
                torch.nn.utils.clip_grad_norm_(net.parameters(), 1.0)
                opt.step()
                sched.step()
                bar.update()
                bar.set_postfix(loss=f"{loss.item():.3f}", refresh=False)
    net.eval()
    log.info("fine-tuned on %d sentences, %d steps, in %.0f s", len(examples), steps, time.perf_counter() - t0)
    return net


def export_onnx(net, path: str | Path, quantize: bool = True, encoder: str = DEFAULT_ENCODER) -> Path:
    """Write ``net`` as ONNX (int8 dynamic quantisation unless ``quantize`` is False). An
    encoder that reads no type ids leaves that input out of the graph."""
    import torch

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    dummy = Encoder.pad([Encoder(encoder=encoder).ids("hello there, how are you today?")])
    args = tuple(torch.from_numpy(dummy[k]) for k in ("input_ids", "attention_mask", "token_type_ids"))
    fp32 = path.with_suffix(".fp32.onnx")
    axes = {0: "batch", 1: "tokens"}
    torch.onnx.export(
        net,
        args,
        str(fp32),
        input_names=["input_ids", "attention_mask", "token_type_ids"],
        output_names=["logits"],
        dynamic_axes={"input_ids": axes, "attention_mask": axes, "token_type_ids": axes, "logits": {0: "batch"}},
        opset_version=17,
        dynamo=False,
    )
    if not quantize:
        fp32.replace(path)
        return path
    from onnxruntime.quantization import QuantType, quantize_dynamic

    quantize_dynamic(str(fp32), str(path), weight_type=QuantType.QInt8)
    fp32.unlink()
    return path


def torch_logits(
    net, examples: Sequence[Example], use_context: bool = False, batch_size: int = 64, encoder: str = DEFAULT_ENCODER
) -> np.ndarray:
    """Logits of the torch network (to check an export against)."""
    import torch

    enc = Encoder(use_context, encoder)
    out = []
    with torch.no_grad():
        for s in range(0, len(examples), batch_size):
            chunk = examples[s : s + batch_size]
            feeds = Encoder.pad([enc.ids(e.text, e.context) for e in chunk])
            out.append(net(**{k: torch.from_numpy(v) for k, v in feeds.items()}).numpy())
    return np.concatenate(out) if out else np.zeros((0, len(LABELS)), dtype=np.float32)
