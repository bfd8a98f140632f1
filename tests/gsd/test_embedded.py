"""The embedded backend: the committed fine-tuned classifier, its bundle, and what it
does with text it should not guess on."""

from __future__ import annotations

import json
import shutil

import pytest

from services.gsd import encoders
from services.gsd.backend import LABELS, UNKNOWN
from services.gsd.embedded import MAX_CHARS, EmbeddedBackend, clip, screen
from services.gsd.model import DEFAULT_BUNDLE, HEAD_TOKENS, MAX_TOKENS, Bundle, Encoder, ModelError

GUIDELINE_EXAMPLES = [
    ("Would it be alright if I pressed on your tummy?", "CONSENT"),
    ("May I take a look at that rash?", "CONSENT"),
    ("I'd like to feel the glands in your neck, if you're comfortable with that.", "CONSENT"),
    ("Are you happy for me to refer you to the clinic?", "CONSENT"),
    ("Yes, go ahead.", "CONSENT"),
    ("Does that make sense?", "NEITHER"),
    ("Could I get your address?", "NEITHER"),
    ("Breathe in slowly through your nose.", "INSTRUCTION"),
    ("Lie back on the couch.", "INSTRUCTION"),
    ("Follow my finger with your eyes.", "INSTRUCTION"),
    ("Take one tablet twice a day with food.", "INSTRUCTION"),
    ("Point to where it hurts the most.", "INSTRUCTION"),
    ("Can you grip my hand?", "INSTRUCTION"),
    ("Would you mind rolling onto your side?", "INSTRUCTION"),
    ("Does it hurt when you climb stairs?", "NEITHER"),
    ("What makes the pain worse?", "NEITHER"),
    ("I'm going to listen to your chest", "NEITHER"),
    ("Smoking is bad for your lungs", "NEITHER"),
    ("Computer, open the last scan", "NEITHER"),
    ("Is it OK if I get you to lie down?", "CONSENT"),
    ("Could you lie down for me, please?", "INSTRUCTION"),
]


def test_committed_model_takes_the_guidelines_path_on_their_own_examples(embedded):
    """The gesture path (mimic for CONSENT or INSTRUCTION, co-speech otherwise) of the
    annotation guidelines' examples: sentences no training set holds verbatim."""
    preds = [embedded.classify(t) for t, _ in GUIDELINE_EXAMPLES]
    assert all(p.label in LABELS and 0.0 <= p.confidence <= 1.0 and p.backend == "embedded" for p in preds)
    wrong = [
        (t, p.label) for p, (t, gold) in zip(preds, GUIDELINE_EXAMPLES) if (p.label == "NEITHER") != (gold == "NEITHER")
    ]
    assert len(wrong) <= 2, wrong


def test_committed_bundle_is_calibrated_and_carries_its_record():
    b = Bundle.load(DEFAULT_BUNDLE)
    assert b.temperature > 0 and 0 < b.threshold < 1
    r = b.record
    assert r["frozen_test"]["score"]["n"] > 500 and r["train"]["n"] > 10_000
    assert (DEFAULT_BUNDLE / "MODEL_CARD.md").read_text().count("frozen test") >= 1
    # one set of weights: <= 30 MB for MiniLM, <= 120 MB for an encoder that won on leave-one-corpus-out
    assert b.onnx_path.stat().st_size < (30 if b.encoder == "minilm-l6" else 120) * 2**20


def test_committed_bundle_reads_its_own_tokenizer_with_its_encoders_marks():
    b = Bundle.load(DEFAULT_BUNDLE)
    assert b.tokenizer_path is not None  # the service needs no encoder package
    enc = Encoder(encoder=b.encoder, tokenizer=b.tokenizer_path)
    spec = encoders.get(b.encoder)
    ids, _ = enc.ids("Breathe in for me.")
    assert (enc.cls, enc.sep) == (enc._tok.token_to_id(spec.cls), enc._tok.token_to_id(spec.sep))
    assert ids[0] == enc.cls and ids[-1] == enc.sep and len(ids) > 4


@pytest.mark.parametrize(
    "text, kind, reason",
    [
        ("hello \x00\x01\x02 there", "binary", "binary"),
        ("Пожалуйста, сделайте глубокий вдох", "not_english", "not English"),
        ("12345 678", "no_letters", "no letters"),
    ],
)
def test_text_it_should_not_guess_on_is_unknown_with_a_reason(embedded, text, kind, reason):
    before = embedded.refused[kind]
    p = embedded.classify(text)
    assert p.label == UNKNOWN and p.confidence == 0.0 and reason in p.reason
    assert embedded.refused[kind] == before + 1


def test_long_text_is_cut_to_its_start_and_end_and_says_so(embedded):
    text = "so " * 6000 + "take a deep breath in for me."
    kept, note = clip(text)
    assert len(kept) <= MAX_CHARS + 1 and kept.endswith("take a deep breath in for me.") and "truncated" in note
    p = embedded.classify(text)
    assert p.label in LABELS and "truncated" in p.reason
    assert screen("Take a deep breath in for me.") == ("", "") and clip("short")[1] == ""


def test_a_confidence_floor_turns_unsure_answers_into_unknown():
    low = EmbeddedBackend(Bundle.load(DEFAULT_BUNDLE), unknown_below=0.999)
    p = low.classify("mm, right, so the thing is, you know")
    assert p.label == UNKNOWN and "unknown_below" in p.reason
    assert low.refused["unsure"] == 1 and 0 < p.confidence < 0.999


def test_encoder_keeps_the_start_and_end_of_long_sentences_and_marks_the_context():
    enc = Encoder()
    ids, types = enc.ids("one two three " * 100 + "breathe in")
    assert len(ids) == MAX_TOKENS and ids[0] == enc.cls and ids[-1] == enc.sep and set(types) == {0}
    tail = enc.ids("breathe in")[0][1:-1]
    assert (
        ids[-1 - len(tail) : -1] == tail
        and ids[1 : 1 + HEAD_TOKENS] == enc.ids("one two three " * 20)[0][1 : 1 + HEAD_TOKENS]
    )
    ctx = Encoder(use_context=True)
    ids, types = ctx.ids("the other one too", "lift this arm")
    n_ctx = len(enc.ids("lift this arm")[0])
    assert types == [0] * n_ctx + [1] * (len(ids) - n_ctx) and ids.count(ctx.sep) == 2
    assert ctx.ids("hello", "")[0] == [ctx.cls, ctx.sep, *enc.ids("hello")[0][1:]]


def test_bad_bundles_are_one_line_errors(tmp_path):
    with pytest.raises(ModelError, match="no model.json"):
        Bundle.load(tmp_path)
    shutil.copytree(DEFAULT_BUNDLE, tmp_path / "m")
    meta = json.loads((tmp_path / "m" / "model.json").read_text())
    (tmp_path / "m" / "model.json").write_text(json.dumps({**meta, "labels": ["A", "B", "C"]}))
    with pytest.raises(ModelError, match="labels"):
        Bundle.load(tmp_path / "m")
    (tmp_path / "m" / "model.json").write_text(json.dumps({**meta, "encoder": "bert-huge"}))
    with pytest.raises(ModelError, match="encoder 'bert-huge'"):
        Bundle.load(tmp_path / "m")
    (tmp_path / "m" / "model.json").write_text(json.dumps({**meta, "threshold": 1.5}))
    with pytest.raises(ModelError, match="threshold"):
        Bundle.load(tmp_path / "m")
    (tmp_path / "m" / "model.json").write_text("{not json")
    with pytest.raises(ModelError, match="not a gsd model"):
        Bundle.load(tmp_path / "m")
    (tmp_path / "m" / "model.json").write_text(json.dumps(meta))
    (tmp_path / "m" / "tokenizer.json").write_text("{not a tokenizer")
    with pytest.raises(ModelError, match="cannot read tokenizer"):
        EmbeddedBackend(Bundle.load(tmp_path / "m"))
    (tmp_path / "m" / "classifier.onnx").write_bytes(b"not a network")
    with pytest.raises(ModelError, match="cannot load"):
        EmbeddedBackend(Bundle.load(tmp_path / "m"))
