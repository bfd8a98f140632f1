"""Sentence reconstruction: Whisper words -> complete sentences (pure, no I/O).

Whisper cuts its output into segments that follow pauses and its 30 s window,
not sentences: one segment may hold two sentences, and one sentence may run over
two segments or two voice-activity segments. We therefore throw the segments away
and work on the flat list of timed words:

1. ``split_sentences`` cuts after every word that ends with terminal punctuation
   (``.``, ``?``, ``!``, also inside closing quotes), but not after a known
   abbreviation ("Dr.", "e.g.") or a decimal number, nor after an ellipsis ("Can I...":
   a speaker restarting, which the held piece joins to what follows).
2. A run-on (longer than ``max_words`` words or ``max_s`` seconds) is cut again at
   its longest pause between words if that pause is at least ``min_gap_s``,
   otherwise after its most central comma, otherwise in the middle; recursively.
3. The streaming core keeps the last piece when it does not end a sentence
   (``is_complete``) and puts it in front of the words of the next speech segment.
4. A sentence that is only a politeness tag ("Please.", "Thank you.", ``TAILS``) and
   starts soon after the previous sentence is joined to it (``attach_tails``):
   "Can I check your date of birth?" + "Please!" -> "..., please?".

Times here are sample indices on the core's absolute 16 kHz timeline, so the
caller can map them to the audio clock and cut the audio exactly.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace

_TERMINAL = re.compile(r"[.?!\u2026]+[\"'\u201d\u2019)\]]*$")
_TRAILING_OFF = re.compile(r"(\.\.\.|\u2026)[\"'\u201d\u2019)\]]*$")
_ABBREV = {
    "dr.",
    "mr.",
    "mrs.",
    "ms.",
    "prof.",
    "st.",
    "vs.",
    "etc.",
    "e.g.",
    "i.e.",
    "approx.",
    "no.",
    "mg.",
    "ml.",
    "jr.",
    "sr.",
    "a.m.",
    "p.m.",
}


@dataclass(frozen=True)
class Word:
    """One recognised word: text as Whisper writes it (leading space kept)."""

    text: str
    start: int  #: first sample (absolute index at 16 kHz)
    end: int  #: one past the last sample
    probability: float = 1.0


@dataclass
class Sentence:
    """A run of words that forms one sentence."""

    words: list[Word] = field(default_factory=list)

    @property
    def text(self) -> str:
        return normalise_text("".join(w.text for w in self.words))

    @property
    def start(self) -> int:
        return self.words[0].start

    @property
    def end(self) -> int:
        return self.words[-1].end

    @property
    def confidence(self) -> float:
        if not self.words:
            return 0.0
        p = sum(min(1.0, max(0.0, w.probability)) for w in self.words) / len(self.words)
        return float(min(1.0, max(0.0, p)))

    def is_complete(self) -> bool:
        return bool(self.words) and ends_sentence(self.words[-1].text)


def normalise_text(text: str) -> str:
    """Collapse whitespace and drop spaces before punctuation."""
    text = re.sub(r"\s+", " ", text).strip()
    return re.sub(r"\s+([,.?!;:])", r"\1", text)


def ends_sentence(word: str) -> bool:
    """True when ``word`` ends a sentence (terminal punctuation, not an abbreviation)."""
    w = word.strip()
    if not _TERMINAL.search(w):
        return False
    if w.lower() in _ABBREV:
        return False
    if re.fullmatch(r"\d+\.", w):  # "3." of "3.5" split by the tokenizer
        return False
    if _TRAILING_OFF.search(w):  # "Can I..." trails off: the sentence goes on after the pause
        return False
    return True


def continues(word: str) -> bool:
    """True when ``word`` (the first of a new speech segment) reads as the continuation
    of a sentence: it starts in lower case ("ask not...", "on your tummy")."""
    m = re.search(r"[A-Za-z]", word)
    return m is not None and m.group(0).islower()


#: closing politeness tags a speaker adds after a pause ("..., please?"): no speech act
#: of their own, so a clip that is only one of these belongs to the sentence before it.
#: Kept to pure politeness on purpose: "okay?" or "is that alright?" can carry the
#: consent the classifier looks for and are never treated as tails.
TAILS = frozenset(
    {
        "please",
        "thank you",
        "thanks",
        "thank you very much",
        "thanks very much",
        "for me",
        "for me please",
        "please thank you",
        "thank you please",
    }
)


def is_tail(text: str) -> bool:
    """True when ``text`` is only a politeness tag (see TAILS)."""
    key = " ".join(re.findall(r"[a-z']+", text.lower()))
    return key in TAILS


def join_tail(prev: Sentence, tail: Sentence) -> Sentence:
    """``prev`` with ``tail`` appended as one sentence: "for me?" + "Please." ->
    "for me, please?" (a question stays a question, otherwise the tail's mark ends it)."""
    if not prev.words or not tail.words:
        return Sentence(prev.words + tail.words)
    last = prev.words[-1]
    m = _TERMINAL.search(last.text.rstrip())
    mark = m.group(0) if m else ""
    base = last.text.rstrip()[: m.start()] if m else last.text.rstrip()
    words = prev.words[:-1] + [replace(last, text=base.rstrip(",;:") + ",")]
    tw = list(tail.words)
    first = tw[0].text
    i = next((k for k, c in enumerate(first) if c.isalpha()), None)
    if i is not None and not re.match(r"I\b", first[i:]):
        first = first[:i] + first[i].lower() + first[i + 1 :]
    tw[0] = replace(tw[0], text=first if first[:1].isspace() else " " + first)
    tm = _TERMINAL.search(tw[-1].text.rstrip())
    tbase = tw[-1].text.rstrip()[: tm.start()] if tm else tw[-1].text.rstrip()
    final = "?" if "?" in mark else (tm.group(0) if tm else (mark or "."))
    tw[-1] = replace(tw[-1], text=tbase + final)
    return Sentence(words + tw)


def attach_tails(sentences: list[Sentence], max_gap: int) -> list[Sentence]:
    """Join every sentence that is only a politeness tag to the one before it when it
    starts at most ``max_gap`` samples after it ends."""
    out: list[Sentence] = []
    for snt in sentences:
        if out and out[-1].words and snt.words and is_tail(snt.text) and snt.start - out[-1].end <= max_gap:
            out[-1] = join_tail(out[-1], snt)
        else:
            out.append(snt)
    return out


def split_sentences(
    words: list[Word], max_words: int = 40, max_s: float = 12.0, min_gap_s: float = 0.3, rate: int = 16000
) -> list[Sentence]:
    """Cut ``words`` into sentences (terminal punctuation, then run-on splitting).

    The last sentence may be incomplete (no terminal punctuation): the caller decides
    whether to hold it for the next segment or to emit it."""
    out: list[Sentence] = []
    current: list[Word] = []
    for w in words:
        if not w.text.strip():
            continue
        current.append(w)
        if ends_sentence(w.text):
            out.append(Sentence(current))
            current = []
    if current:
        out.append(Sentence(current))
    result: list[Sentence] = []
    for s in out:
        result.extend(_split_run_on(s.words, max_words, max_s, min_gap_s, rate))
    return result


def _split_run_on(words: list[Word], max_words: int, max_s: float, min_gap_s: float, rate: int) -> list[Sentence]:
    too_long = len(words) > max_words or (words[-1].end - words[0].start) / rate > max_s
    if not too_long or len(words) < 2:
        return [Sentence(list(words))]
    cut = _best_cut(words, min_gap_s, rate)
    return _split_run_on(words[:cut], max_words, max_s, min_gap_s, rate) + _split_run_on(
        words[cut:], max_words, max_s, min_gap_s, rate
    )


def _best_cut(words: list[Word], min_gap_s: float, rate: int) -> int:
    """Index i: the run-on is cut between words[i-1] and words[i]."""
    n = len(words)
    gaps = [(words[i].start - words[i - 1].end, i) for i in range(1, n)]
    # prefer cuts that leave at least two words on each side
    inner = [g for g in gaps if 2 <= g[1] <= n - 2] or gaps
    gap, idx = max(inner, key=lambda g: (g[0], -abs(g[1] - n / 2)))
    if gap >= min_gap_s * rate:
        return idx
    commas = [i + 1 for i in range(n - 1) if words[i].text.rstrip().endswith((",", ";", ":"))]
    commas = [c for c in commas if 2 <= c <= n - 2] or commas
    if commas:
        return min(commas, key=lambda c: abs(c - n / 2))
    return n // 2


def ends_firmly(words: list[Word], max_words: int = 40, max_s: float = 12.0) -> bool:
    """Whether a transcript ends a sentence firmly enough to end its speech segment
    early (services.asr.stream, ``end_silence_s``): its last sentence ends in terminal
    punctuation (not an ellipsis), has two words or more and is not a politeness tag."""
    sentences = split_sentences(words, max_words, max_s)
    if not sentences:
        return False
    last = sentences[-1]
    return last.is_complete() and len(last.words) >= 2 and not is_tail(last.text)
