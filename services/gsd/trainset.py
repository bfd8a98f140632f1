"""Builds the synthetic training set (data/train.tsv) from our own phrases
(services/gsd/phrases.py) and frames: every label gets many surface forms, and
each sentence may be spoken-ified (fillers, restarts, lower-cased ASR text,
tokenised punctuation) so the head sees what ASR really emits. Deterministic."""
from __future__ import annotations

import random
import re
from pathlib import Path

from services.gsd import phrases as P
from services.gsd import phrases_compose as PC
from services.gsd.evalset import runs
from services.gsd.tsv import read_labelled

#: hand-written sentences in spoken clinical style (our own writing, never the transcripts)
WRITTEN = Path(__file__).parent / "data" / "written"

INSTR_FRAMES = [
    "{a}.", "{a} for me.", "{a} for me, please.", "can you {a}?", "can you {a} for me?", "could you {a}, please?",
    "could you just {a} for me?", "would you {a} for me?", "will you {a} for me?", "i'd like you to {a}.",
    "i want you to {a}.", "i need you to {a}.", "i'm gonna get you to {a}.", "i'm just gonna get you to {a}.",
    "if you could {a}.", "if you could just {a} for me.", "if you can {a} for me, that's great.", "would you mind {g}?",
    "do you mind {g} for me?", "just {a}.", "now {a}.", "okay, now {a}.", "please {a}.", "go ahead and {a}.",
    "and {a} again.", "{a}, that's it.", "right, the thing i'd like you to do is {a}.", "what i want is for you to {a}.",
    "i'll get you to {a}.", "right, {a} for me.", "lovely, and {a}.", "and then {a}.", "so first of all, {a}.",
    "{a} and then {b}.", "{a}, and {b}.", "can you {a} and {b}?", "now i'd like you to {a}.", "good, now {a}.",
    "let's get you to {a}.", "i would like you to {a} please.", "try to {a}.", "okay, can you {a} for me please?",
    "alright, if you could {a}.", "perfect, and now {a}.", "brilliant, just {a}.", "if you wouldn't mind {g}.",
    "could i get you to {a}?", "can i get you to {a} for me?", "i'll just get you to {a}.",
]
TREAT_FRAMES = [
    "{a}.", "you should {a}.", "you need to {a}.", "make sure you {a}.", "i'd like you to {a}.", "i want you to {a}.",
    "so {a}.", "try to {a}.", "remember to {a}.", "please {a}.", "what i'd like is for you to {a}.",
    "i'd recommend you {a}.", "you'll need to {a}.", "and {a}.", "in the meantime, {a}.", "it's important you {a}.",
    "so what you need to do is {a}.", "okay, so {a}, and {b}.", "{a} and {b}.", "you must {a}.",
    "i'd suggest you {a}.", "could you {a}?", "if you could {a}, that would be great.",
]
INSTR_SHORT = [
    "and relax.", "and again.", "keep going.", "hold it there.", "and breathe out.", "and in.", "and out.",
    "big breath in.", "deep breath.", "and let go.", "push.", "pull.", "squeeze.", "lovely, and relax.",
    "one more time.", "again for me.", "come on in and have a seat.", "have a seat.", "take a seat.",
    "come and sit down.", "pop yourself on the bed.", "don't move.", "stop there.", "keep it there.", "harder.",
    "and the other side.", "now the other arm.", "same on this side.", "and the other leg.", "and back down.",
    "don't let me move it.", "come in.", "follow me through here.", "sit down wherever you like.",
]
CONSENT_FRAMES = [
    "may i {p}?", "can i {p}?", "could i {p}?", "is it okay if i {p}?", "is it alright if i {p}?",
    "would it be alright if i {p}?", "would it be okay with you for me to {p}?", "do you mind if i {p}?",
    "would you mind if i {p}?", "are you happy for me to {p}?", "are you okay with me {pg}?",
    "are you comfortable with me {pg}?", "i'd like to {p}, if that's okay.", "i'd like to {p} if you're happy with that.",
    "is it okay with you if we {p}?", "would you be happy for me to {p}?", "do i have your permission to {p}?",
    "would you be comfortable if i {p}?", "i'd just like to {p}, would that be alright?", "is that okay if i {p}?",
    "would that be okay if i {p}?", "am i okay to {p}?", "is it all right for me to {p}?", "can i just {p}?",
    "could i just quickly {p}?", "would you allow me to {p}?", "are you happy if i {p}?", "okay if i {p}?",
    "i'd like to {p}, is that alright?", "would it be okay if i {p} now?", "so, may i {p}?", "do you give me permission to {p}?",
    "is it fine if i {p}?", "are you alright with me {pg}?", "i'm going to {p} if that's alright with you.",
    "with your permission, i'd like to {p}.", "would you be okay with me {pg}?", "i was hoping to {p}, if that's alright?",
    "are you happy for us to {p}?", "shall i now {p}?", "would you like me to {p}?",
]
CONSENT_NOUN_FRAMES = [
    "are you happy to go ahead with {n}?", "are you okay to have {n}?", "do you agree to {n}?", "do you consent to {n}?",
    "can we go ahead with {n}?", "are you happy to proceed with {n}?", "is it okay to go ahead with {n}?",
    "are you comfortable with {n}?", "do we have your consent for {n}?", "are you happy with {n} going ahead?",
]
CONSENT_SHORT = [
    "is it okay if i examine you?", "may i?", "is that alright with you if i have a look?", "can i have a look?",
    "do you mind if i have a look?", "can i take a look?", "may i have a look?", "okay if i have a quick feel?",
    "are you happy for me to go ahead?", "can i go ahead?", "is it alright to examine you now?",
    "yes, go ahead.", "yeah, that's fine, go ahead.", "sure, go ahead.", "of course, please do.", "yes, you can.",
    "go ahead, that's fine.", "yes please, go ahead.", "yes, that's fine by me.", "okay, go ahead and examine me.",
    "is it okay to examine you?", "are you okay for me to examine you?", "can i examine you?", "may i examine you?",
]
NEITHER_FRAMES = ["{x}", "so, {x}", "okay, {x}", "and {x}", "right, {x}", "alright, {x}", "um, {x}", "okay so {x}"]
FILLERS = ["um", "uh", "erm", "er", "so", "like", "you know"]
LEADS = ["okay", "right", "alright", "so", "and", "now", "okay so", "right then", "lovely", "great", "good", "yeah"]


def gerund(phrase: str) -> str:
    verb, _, rest = phrase.partition(" ")
    irregular = {"lie": "lying", "die": "dying", "tie": "tying", "be": "being", "see": "seeing", "get": "getting",
                 "put": "putting", "sit": "sitting", "let": "letting", "pop": "popping", "hop": "hopping",
                 "shut": "shutting", "stop": "stopping", "step": "stepping", "tap": "tapping", "slip": "slipping",
                 "swim": "swimming", "run": "running", "cut": "cutting", "grip": "gripping", "nod": "nodding"}
    if verb in irregular:
        ing = irregular[verb]
    elif verb.endswith("ee"):
        ing = verb + "ing"
    elif verb.endswith("e") and verb not in ("be",):
        ing = verb[:-1] + "ing"
    else:
        ing = verb + "ing"
    return f"{ing} {rest}".strip()


def spoken(s: str, rng: random.Random) -> str:
    """One noisy spoken variant of ``s``."""
    words = s.split()
    r = rng.random()
    if r < 0.25 and len(words) > 2:  # a filler somewhere
        i = rng.randrange(1, len(words))
        words.insert(i, rng.choice(FILLERS) + rng.choice(["", ","]))
    elif r < 0.4 and len(words) > 2:  # a restart: "can you can you"
        k = rng.choice([1, 2])
        words = words[:k] + words[:k] + words[k:]
    elif r < 0.55:
        words.insert(0, rng.choice(LEADS) + ",")
    s = " ".join(words)
    r = rng.random()
    if r < 0.3:  # lower-cased ASR text without punctuation
        s = re.sub(r"[.,?!]", "", s.lower())
    elif r < 0.5:  # tokenised, like some transcripts
        s = re.sub(r"([.,?!])", r" \1", s.lower())
        s = re.sub(r"(\w)('s|'m|'re|'ll|'d|'ve|n't)\b", r"\1 \2", s)
    elif r < 0.8:
        s = s[0].upper() + s[1:]
        s = re.sub(r"\bi\b", "I", s)
        s = re.sub(r"\bi'", "I'", s)
    return " ".join(s.split())


def _instructions(rng: random.Random, n: int) -> list[str]:
    out = []
    for _ in range(n):
        if rng.random() < 0.72:
            a, b = rng.sample(P.EXAM_ACTIONS, 2)
            frame = rng.choice(INSTR_FRAMES)
        else:
            a, b = rng.sample(P.TREATMENT_ACTIONS, 2)
            frame = rng.choice(TREAT_FRAMES)
        out.append(frame.format(a=a, b=b, g=gerund(a)))
    out += INSTR_SHORT * 2
    return out


def _consents(rng: random.Random, n: int) -> list[str]:
    out = []
    for _ in range(n):
        if rng.random() < 0.85:
            p = rng.choice(P.PROCEDURES)
            out.append(rng.choice(CONSENT_FRAMES).format(p=p, pg=gerund(p)))
        else:
            out.append(rng.choice(CONSENT_NOUN_FRAMES).format(n=rng.choice(P.CONSENT_NOUNS)))
    out += CONSENT_SHORT * 2
    return out


def _neithers(rng: random.Random, n: int) -> list[str]:
    pools = [
        (0.22, lambda: rng.choice(P.SYMPTOM_Q).format(s=rng.choice(P.SYMPTOM_ACTIONS))),
        (0.18, lambda: rng.choice(P.HISTORY_Q)),
        (0.07, lambda: rng.choice(P.INFO_REQ)),
        (0.14, lambda: rng.choice(P.PLANS) + rng.choice([".", ".", " now.", ", just to check.", " first."])),
        (0.05, lambda: rng.choice(P.DEVICE_CMDS)),
        (0.07, lambda: rng.choice(P.UNDERSTAND)),
        (0.15, lambda: rng.choice(P.EXPLAIN) + "."),
        (0.12, lambda: rng.choice(P.SOCIAL) + rng.choice([".", ".", "!"])),
    ]
    weights = [w for w, _ in pools]
    out = []
    for _ in range(n):
        make = rng.choices([f for _, f in pools], weights)[0]
        out.append(rng.choice(NEITHER_FRAMES).format(x=make()))
    return out


def _round_two(rng: random.Random) -> list[tuple[str, str]]:
    """Categories named by the guidelines that the first set under-covered."""
    out = []
    for _ in range(120):
        out.append((rng.choice(P.ASSISTANT_CMDS).format(r=rng.choice(P.RECORDS)) + rng.choice([".", "", " now."]), "NEITHER"))
    for f in P.FAREWELLS:
        for n in rng.sample(P.NAMES, 3):
            out.append((f.format(n=n), "NEITHER"))
    for _ in range(70):
        out.append((rng.choice(P.CHECK_WRAPS).format(q=rng.choice(P.HISTORY_Q)), "NEITHER"))
    out += [(s, "NEITHER") for s in P.CHECK_ALONE * 2]
    for _ in range(60):
        i = rng.choice(P.INFO_ACTS)
        out.append((rng.choice(P.INFO_YOU_WRAPS).format(i=i, ig=gerund(i)), "NEITHER"))
    out += [(s + ".", "NEITHER") for s in P.SENSATIONS] + [(s, "NEITHER") for s in P.ABILITY_Q + P.TOPIC_Q]
    out += [(s + rng.choice([".", "", ", okay."]), "NEITHER") for s in P.NARRATION for _ in range(2)]
    out += [(s, "NEITHER") for s in P.EXPLAIN_OKAY]
    for _ in range(220):
        p = rng.choice(P.TALK_PROCEDURES + P.PROCEDURES)
        out.append((rng.choice(P.PLAN_LEADS) + " " + p + rng.choice(P.CONSENT_TAILS), "CONSENT"))
    for _ in range(40):
        p = rng.choice(P.TALK_PROCEDURES)
        out.append((rng.choice(CONSENT_FRAMES).format(p=p, pg=gerund(p)), "CONSENT"))
    for _ in range(30):
        out.append((rng.choice(P.CONTEXT_ASKS).format(d=rng.choice(P.DEVICES_REC)), "CONSENT"))
    for _ in range(90):
        out.append((rng.choice(P.TREAT_AGREE_FRAMES).format(t=rng.choice(P.TREAT_AGREE)), "CONSENT"))
    out += [(s, "CONSENT") for s in P.PROCEED_ASKS * 2]
    for _ in range(80):
        a = rng.choice(P.EXAM_ACTIONS[:60])
        out.append((f"{a} and {rng.choice(['let me', 'i will', 'i can', 'we can'])} "
                    f"{rng.choice(['have a look at you', 'take a look', 'check it', 'have a listen', 'feel your tummy'])}.",
                    "INSTRUCTION"))
    for _ in range(120):
        out.append((f"{rng.choice(P.CONDITIONS)}, {rng.choice(P.TREATMENT_ACTIONS)}.", "INSTRUCTION"))
    out += [(s + rng.choice([".", " for me.", ", that's great."]), "INSTRUCTION") for s in P.CONTINUE_INSTR for _ in range(2)]
    return out


def _composed(rng: random.Random, n_neither: int = 1400, n_instruction: int = 450) -> list[tuple[str, str]]:
    """Breadth from combining slots: many NEITHER forms (as in real consultations) and treatment directions."""
    def fill(frame: str) -> str:
        return frame.format(s=rng.choice(PC.SYMPTOMS), t=rng.choice(PC.TIMES), b=rng.choice(PC.BODY),
                            m=rng.choice(PC.MEDS), x=rng.choice(PC.TESTS), d=rng.choice(PC.CONDITIONS_DX),
                            dose=rng.choice(PC.DOSES), f=rng.choice(PC.FREQS), s2=rng.choice(PC.SYMPTOMS))
    out = []
    for _ in range(n_neither):
        r = rng.random()
        if r < 0.45:
            out.append((fill(rng.choice(PC.Q_FRAMES)), "NEITHER"))
        elif r < 0.8:
            out.append((fill(rng.choice(PC.EXPLAIN_FRAMES)) + ".", "NEITHER"))
        else:
            out.append((fill(rng.choice(PC.PLAN_FRAMES)) + rng.choice([".", ".", " next.", " today."]), "NEITHER"))
    for _ in range(n_instruction):
        out.append((fill(rng.choice(PC.TREAT_FRAMES_C)) + rng.choice([".", ".", ", okay.", " for me."]), "INSTRUCTION"))
    return out + _round_three(rng, fill)


def _round_three(rng: random.Random, fill) -> list[tuple[str, str]]:
    """Longer talk: summaries, transitions, findings, soft plans (NEITHER); narrated exam
    directives and directions to a parent (INSTRUCTION); more consent forms."""
    out = []
    neither = PC.SUMMARIES + PC.TRANSITIONS + PC.FINDINGS + PC.SOFT_PLANS
    for _ in range(700):
        text = fill(rng.choice(neither))
        out.append((text + rng.choice([".", ".", ", okay.", "?"]) if text[-1] != "?" else text, "NEITHER"))
    for _ in range(160):
        a = rng.choice(P.EXAM_ACTIONS)
        out.append((rng.choice(PC.EXAM_NARRATED).format(a=a, b=rng.choice(PC.BODY)), "INSTRUCTION"))
    out += [(s + ".", "INSTRUCTION") for s in PC.PARENT_DIRECTIVES for _ in range(2)]
    for _ in range(160):
        p = rng.choice(P.PROCEDURES + P.TALK_PROCEDURES)
        text = rng.choice(PC.CONSENT_EXTRA).format(p=p)
        out.append((text if text.endswith("?") else text + ".", "CONSENT"))
    # preamble + main act: the label is the main act's (ASR often merges a lead-in)
    combined = []
    for text, label in out + [(x, lab) for x, lab in _samples(rng)]:
        if rng.random() < 0.25:
            combined.append((f"{rng.choice(PC.PREAMBLES)}, {text}", label))
    return out + combined


def _samples(rng: random.Random) -> list[tuple[str, str]]:
    acts = [(f"{a}.", "INSTRUCTION") for a in rng.sample(P.EXAM_ACTIONS, 60)]
    cons = [(f"{f.format(p=p, pg=gerund(p))}", "CONSENT")
            for f, p in zip(rng.choices(CONSENT_FRAMES, k=60), rng.choices(P.PROCEDURES, k=60))]
    neit = [(q, "NEITHER") for q in rng.sample(P.HISTORY_Q, 30)]
    return acts + cons + neit


def build(seed: int = 7, n_instruction: int = 1000, n_consent: int = 700, n_neither: int = 1500,
          avoid: set[tuple[str, ...]] = frozenset()) -> list[tuple[str, str]]:
    """The training rows; a row holding any 8-word run in ``avoid`` (evalset.transcript_runs)
    is dropped."""
    rng = random.Random(seed)
    rows: dict[str, str] = {}
    for label, sentences in (("INSTRUCTION", _instructions(rng, n_instruction)),
                             ("CONSENT", _consents(rng, n_consent)),
                             ("NEITHER", _neithers(rng, n_neither))):
        for s in sentences:
            v = spoken(s, rng) if rng.random() < 0.7 else s[0].upper() + s[1:]
            key = v.lower()
            if key not in rows:
                rows[key] = (v, label)
    for s, label in _round_two(rng) + _composed(rng):
        v = spoken(s, rng) if rng.random() < 0.7 else s[0].upper() + s[1:]
        rows.setdefault(v.lower(), (v, label))
    for s, label in written():  # each as written, and once more as ASR might emit it
        rows.setdefault(s.lower(), (s, label))
        v = spoken(s, rng)
        rows.setdefault(v.lower(), (v, label))
    out = [row for row in rows.values() if not _collides(row[0], avoid)]
    rng.shuffle(out)
    return out


def _collides(text: str, avoid: set[tuple[str, ...]]) -> bool:
    return bool(avoid) and not avoid.isdisjoint(runs(text))


def written(folder: Path = WRITTEN) -> list[tuple[str, str]]:
    """Every (text, label) row of the hand-written TSV files, in file-name order."""
    return [row for path in sorted(folder.glob("*.tsv")) for row in read_labelled(path)]
