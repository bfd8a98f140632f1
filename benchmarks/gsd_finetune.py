"""Experiment: does fine-tuning the encoder beat the rules-driven embedded backend?

    .venv/bin/pip install torch transformers       # not project dependencies: this script only
    .venv/bin/python benchmarks/gsd_finetune.py [--epochs 1] [--out gsd_finetune.json]

Fine-tunes all-MiniLM-L6-v2 (the registry package's weights, mean pooling as the embedded
backend pools) with a linear head on services/gsd/data/train.tsv alone (our own sentences;
never a transcript), then scores, one forward pass per split:

- ``written-heldout``: services/gsd/data/heldout/*.tsv, phrasing no set we learnt from holds;
- ``random`` and ``dev-side`` (every dev part and random): real clinical sentences. The rules
  were written while looking at these, so they favour the rules; the held-out ``test``
  splits are not scored here, so this experiment spends none of their looks.

For each split: the rules alone, the fine-tuned model alone, and "the rules, unless the model
is at least T sure of another label" for a few T. Weighted / macro F1 as ``medgest gsd eval``
computes them.
"""
from __future__ import annotations

import argparse
import json
import random
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parents[1]))

from services.gsd import evalset, rules  # noqa: E402
from services.gsd.backend import LABELS  # noqa: E402
from services.gsd.evaluate import metrics  # noqa: E402
from services.gsd.tsv import read_labelled  # noqa: E402

DATA = Path(__file__).parents[1] / "services" / "gsd" / "data"
THRESHOLDS = (0.8, 0.9, 0.95, 0.98)


def splits() -> dict[str, list[tuple[str, str]]]:
    held = [row for p in sorted((DATA / "heldout").glob("*.tsv")) for row in read_labelled(p)]
    dev_side = [p for p in evalset.PARTS if not p.startswith("test")]
    return {"written-heldout": held, "random": evalset.materialise(split="random"),
            "dev-side": [row for p in dev_side for row in evalset.materialise(split=p)]}


def finetune(train: list[tuple[str, str]], epochs: int, lr: float, seed: int = 0):
    import torch
    from tqdm import tqdm
    from transformers import AutoModel, AutoTokenizer

    from services.gsd.embed import tokenizer_path

    torch.manual_seed(seed)
    rng = random.Random(seed)
    folder = tokenizer_path().parent
    tok = AutoTokenizer.from_pretrained(folder)

    class Net(torch.nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.enc = AutoModel.from_pretrained(folder)
            self.head = torch.nn.Linear(384, len(LABELS))

        def forward(self, texts: list[str]):
            b = tok(texts, padding=True, truncation=True, max_length=128, return_tensors="pt")
            h = self.enc(input_ids=b["input_ids"], attention_mask=b["attention_mask"]).last_hidden_state
            m = b["attention_mask"].unsqueeze(-1).float()
            pooled = torch.nn.functional.normalize((h * m).sum(1) / m.sum(1).clamp(min=1e-9), dim=-1)
            return self.head(pooled * 20)  # unit vectors: a fixed scale lets the head reach confident logits

    net = Net()
    batch = 32
    steps = epochs * ((len(train) + batch - 1) // batch)
    opt = torch.optim.AdamW(net.parameters(), lr=lr, weight_decay=0.01)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, lr, total_steps=steps, pct_start=0.1)
    rows = list(train)
    with tqdm(total=steps, desc="fine-tune", unit="batch") as bar:
        for _ in range(epochs):
            rng.shuffle(rows)
            for i in range(0, len(rows), batch):
                chunk = rows[i:i + batch]
                y = torch.tensor([LABELS.index(lab) for _, lab in chunk])
                loss = torch.nn.functional.cross_entropy(net([t for t, _ in chunk]), y, label_smoothing=0.05)
                opt.zero_grad()
                loss.backward()
                opt.step()
                sched.step()
                bar.update()
                bar.set_postfix(loss=f"{loss.item():.3f}")
    net.eval()

    def proba(texts: list[str]) -> np.ndarray:
        with torch.no_grad():
            return np.concatenate([torch.softmax(net(texts[i:i + 128]), -1).numpy()
                                   for i in range(0, len(texts), 128)])
    return proba


def score(rows: list[tuple[str, str]], p: np.ndarray) -> dict[str, dict]:
    gold = [lab for _, lab in rows]
    ruled = [rules.decide(rules.matches(t))[0] for t, _ in rows]
    model = [LABELS[k] for k in p.argmax(1)]
    out = {"rules": ruled, "model": model}
    for th in THRESHOLDS:
        out[f"rules unless model >= {th}"] = [m if c >= th else r for r, m, c in zip(ruled, model, p.max(1))]
    return {name: {k: metrics(gold, pred)[k] for k in ("n", "weighted_f1", "macro_f1")} for name, pred in out.items()}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--epochs", type=int, default=1)
    ap.add_argument("--lr", type=float, default=4e-5)
    ap.add_argument("--out", type=Path, default=None, help="write the results here (JSON)")
    args = ap.parse_args(argv)
    try:
        import torch  # noqa: F401
        import transformers  # noqa: F401
    except ImportError:
        print("gsd_finetune: needs torch and transformers (.venv/bin/pip install torch transformers)", file=sys.stderr)
        return 2
    try:
        data = splits()
    except evalset.EvalSetError as exc:
        print(f"gsd_finetune: {exc}", file=sys.stderr)
        return 2
    proba = finetune(read_labelled(DATA / "train.tsv"), args.epochs, args.lr)
    results = {name: score(rows, proba([t for t, _ in rows])) for name, rows in data.items()}
    for name, res in results.items():
        print(f"\n{name} ({res['rules']['n']} sentences)")
        for how, m in res.items():
            print(f"  {how:28s} weighted F1 {m['weighted_f1']:.3f}  macro F1 {m['macro_f1']:.3f}")
    if args.out:
        args.out.write_text(json.dumps({"epochs": args.epochs, "lr": args.lr, "results": results}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
