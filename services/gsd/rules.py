"""Hand-written rules for the structure that marks a speech act: permission phrases
(CONSENT), directive forms (INSTRUCTION) and the look-alikes that are neither
(symptom questions, clinician plans, requests for details, commands to devices).

``features(text)`` gives the rule vector the embedded head is trained on; the
``rules`` backend decides from the same matches alone (a baseline to compare with).
The regular expressions live by what they mark: ``rule_directions`` (INSTRUCTION forms),
``rule_asks`` (CONSENT forms) and ``rule_lookalikes`` (forms that are neither), built on the
shared words of ``rule_words``. Pure: no model, no I/O.
"""
from __future__ import annotations

import re
from functools import lru_cache

import numpy as np

from services.gsd import rule_asks as A
from services.gsd import rule_directions as D
from services.gsd import rule_lookalikes as L
from services.gsd.backend import Prediction

MODEL_ID = "gsd-rules-v35"

_FILLERS = re.compile(r"(?<!\bthe )(?<!\ban )\b(um+|uh+|erm+|er|uhm+|hmm+|mm+|mhm|ah+|eh)\b[,.]?\s*")
_CLITICS = {"thats": "that's", "dont": "don't", "cant": "can't", "youre": "you're", "youd": "you'd", "youll": "you'll",
            "youve": "you've", "im": "i'm", "ive": "i've", "isnt": "isn't", "doesnt": "doesn't", "didnt": "didn't",
            "shouldnt": "shouldn't", "wouldnt": "wouldn't", "couldnt": "couldn't", "havent": "haven't", "hasnt": "hasn't",
            "wasnt": "wasn't", "arent": "aren't", "whats": "what's", "theres": "there's", "itll": "it'll", "shes": "she's"}
_BARE_CLITIC = re.compile(r"\b(" + "|".join(_CLITICS) + r")\b")
_SPACED = [(re.compile(r"\s+([,.?!;:])"), r"\1"), (re.compile(r"\s+(n't|'s|'m|'re|'ll|'d|'ve)\b"), r"\1")]


@lru_cache(maxsize=4096)
def normalise(text: str) -> str:
    """Lower-case, re-attach tokenised punctuation and clitics, drop fillers."""
    t = text.lower().replace("\u2019", "'").replace("`", "'")
    for pat, rep in _SPACED:
        t = pat.sub(rep, t)
    t = _FILLERS.sub("", t)
    t = _BARE_CLITIC.sub(lambda m: _CLITICS[m.group(1)], t)  # "thats fine", "if youd rather", as typed or transcribed
    t = re.sub(r"\b(gon|wan|got) na\b", r"\1na", t).replace("lem me", "let me")
    t = re.sub(r"\bgot ta\b", "gotta", t)  # "you got ta keep it dry", as the corpora tokenise it
    t = re.sub(r"\blet us (?!know\b)", "let's ", t)  # "let us discuss" is "let's"; "let us know" directs
    t = re.sub(r"\b([\w']+)(,? \1\b)+", r"\1", t)  # stutters: "i i i", "stand, stand up" -> one
    t = re.sub(r"\b([\w']+ [\w']+ [\w']+),? \1\b", r"\1", t)  # "you can get, you can get" -> one
    t = re.sub(r"\b([\w']+ [\w']+),? \1\b", r"\1", t)  # restarts: "can i, can i" -> "can i"
    return re.sub(r"\s+", " ", t).strip()


FEATURE_NAMES = ("imperative", "dont", "polite", "want_you", "if_you_could", "mind_ing", "should", "medication",
                 "lets_you", "may_i", "ok_if", "mind_if", "happy", "permission", "tail_ok", "grant", "plan",
                 "aux_question", "when_you", "info", "device", "understand", "third_party", "question_mark",
                 "short", "ask_ok_end", "okay_end", "exam_plan", "how_can", "recommend", "have_you", "cond_imp",
                 "you_can", "go_ahead", "ellipsis", "ask_perm", "tail_ok2", "fp_plan", "grant2", "reported",
                 "device2", "ability", "youre_going", "safety_net", "i_would", "real_question",
                 "open_question", "dose", "soft")
_PATTERNS = (D.IMPERATIVE, D.DONT, D.POLITE, D.WANT_YOU, D.IF_YOU_COULD, D.MIND_ING, D.SHOULD, D.MEDICATION, D.LETS,
             A.MAY_I, A.OK_IF, A.MIND_IF, A.HAPPY, A.PERMISSION, A.TAIL_OK, A.GRANT, L.PLAN, L.AUX_Q, L.WHEN_YOU, L.INFO,
             L.DEVICE, L.UNDERSTAND, L.THIRD)
_EXTRA = (("ask_ok_end", A.ASK_OK_END), ("okay_end", A.OKAY_END), ("exam_plan", A.EXAM_PLAN), ("how_can", L.HOW_CAN),
          ("recommend", D.RECOMMEND), ("have_you", D.HAVE_YOU), ("cond_imp", D.COND_IMP), ("you_can", D.YOU_CAN),
          ("go_ahead", D.GO_AHEAD), ("ellipsis", D.ELLIPSIS), ("ask_perm", A.ASK_PERM), ("tail_ok2", A.TAIL_OK2),
          ("fp_plan", L.FP_PLAN), ("grant2", A.GRANT2), ("reported", L.REPORTED), ("device2", L.DEVICE2),
          ("ability", L.ABILITY), ("youre_going", D.YOURE_GOING), ("safety_net", D.SAFETY_NET), ("i_would", D.I_WOULD),
          ("dose", D.DOSE), ("soft", D.SOFT))
_CLAUSE_SPLIT = re.compile(r"(?<=[.!?;])\s+|,\s+(?=(?:ok(?:ay)?|so|now|and|then|just|please|right|you can|breathe|"
                           r"take a (?:deep |big )?breath|relax|(?:hold|keep|stay) still|look (?:up|down|straight|ahead|at me)|avoid|"
                           r"try (?:to|not to)|come back (?:and see|to (?:us|me|see))|make sure (?:you|to)\b(?!'re| are))\b)")
_CLAUSE_PATS = {0, 1, 8, 15, 17}  # anchored at a clause start
#: a turn of this many words or more is labelled by its main act: an incidental follow-up visit does not direct, and
#: a closing "any questions?" does not veto its directions
LONG_TURN = 20
#: the features that mark a direction (decide's strong and weak sets)
_DIRECTIONS = ("want_you", "if_you_could", "mind_ing", "should", "recommend", "have_you", "cond_imp", "go_ahead", "youre_going",
               "i_would", "dose", "soft", "polite", "imperative", "dont", "medication", "lets_you", "you_can", "ellipsis",
               "safety_net")
#: the clinician's own plan ("we'll ...", "so i'm going to ..."), at the start of a clause or after a comma, "so", "and" or "but" in it
_OWN_PLAN = re.compile(r"(?:^|,\s+|\b(?:so|and|then|but|also)\s+)(?:(?:so|and|okay|ok|well|right|alright|yeah)[,.]?\s+)*(i'll|i will|we'll|we will|i'm going to|"
                       r"i'm gonna|we're going to|we're gonna)\b")
_AND = re.compile(r"^(and|and then|and also|then)\b(?!,? just\b)(?!.*\bme\b)")  # "..., and then come back to see me": the listener
_CLAUSE_EXTRA = {"you_can", "ellipsis", "device2", "dose"}
#: a question proper inverts its subject ("do you", "is it", "have there been", "what")
_INVERSION = re.compile(r"\b((do|does|did|are|is|was|were|have|has|had|can|could|will|would)(n't| not)? (you|he|she|they|it|we|"
                        r"i|there|these|those|this|that|the|your|his|her|any)|what|when|where|which|how|why|who)\b")
#: a question mark after a tag ("..., okay?", "lie back, for me?") does not make a direction a question
_TAG_END = re.compile(r"\b(ok|okay|alright|all right|yeah|yes|right|please|for me|can you|will you|would you|"
                      r"can you do that( for me)?|is that (ok|okay|alright|all right)|have you got that)\W*$")


def _clauses(t: str) -> list[str]:
    return [c.strip() for c in _CLAUSE_SPLIT.split(t) if c.strip()]


def matches(text: str) -> dict[str, bool]:
    """Which rule patterns fire on ``text`` (by FEATURE_NAMES)."""
    t = normalise(text)
    clauses = _clauses(t) or [t]
    out: dict[str, bool] = {}
    # "we will run the bloods, and also check your iron": a verb after "and" shares the plan's subject
    plan = [bool(_OWN_PLAN.search(c)) for c in clauses]
    own = [any(plan[:k]) for k in range(len(clauses))]  # a plan said in an earlier clause
    for i, pat in enumerate(_PATTERNS):
        if i in _CLAUSE_PATS:
            out[FEATURE_NAMES[i]] = any(pat.search(c) for k, c in enumerate(clauses)
                                        if not (pat is D.IMPERATIVE and own[k] and _AND.match(c)))
        elif pat is L.UNDERSTAND:  # "call us if you have any questions" checks no understanding
            out[FEATURE_NAMES[i]] = bool(pat.search(L.CONTACT_QUESTIONS.sub(" ", t)))
        else:
            out[FEATURE_NAMES[i]] = bool(pat.search(t))
    out["question_mark"] = "?" in t
    n_words = len(t.split())
    out["short"] = n_words <= 3
    for name, pat in _EXTRA:
        out[name] = any(pat.search(c) for c in clauses) if name in _CLAUSE_EXTRA else bool(pat.search(t))
    long_turn = n_words >= LONG_TURN
    if not long_turn and D.SEE_AGAIN.search(t):  # in a long plan a follow-up visit is incidental to the main act
        out["i_would"] = True
    open_q = t.rstrip().endswith("?") and not _TAG_END.search(t.rstrip(" ?"))
    out["real_question"] = open_q and bool(_INVERSION.search(t))
    out["open_question"] = open_q
    # in a long turn, "any questions?" or "does that sound like a plan?" closes a plan whose directions
    # are its main act: it vetoes nothing (a short "use the spray daily, any questions?" still checks, and is NEITHER)
    if out["understand"] and long_turn and any(out[n] for n in _DIRECTIONS):
        out["understand"] = False
    return out


#: the head also sees the rules' own decision, one-hot
DECISION_NAMES = ("rule_consent", "rule_instruction", "rule_neither")
N_FEATURES = len(FEATURE_NAMES) + len(DECISION_NAMES)


def features(text: str) -> np.ndarray:
    """FEATURE_NAMES matches then the one-hot rules decision, as float32 (N_FEATURES,)."""
    m = matches(text)
    label, _ = decide(m)
    decision = [1.0 if label == lab else 0.0 for lab in ("CONSENT", "INSTRUCTION", "NEITHER")]
    return np.array([1.0 if m[n] else 0.0 for n in FEATURE_NAMES] + decision, dtype=np.float32)


def decide(m: dict[str, bool]) -> tuple[str, float]:
    """The rules-only decision and a rough confidence."""
    if m["device"] or m["device2"] or m["third_party"] or m["understand"]:
        return "NEITHER", 0.8
    if m["grant"] or (m["grant2"] and not m["medication"]):  # "yeah, you can take two twice a day" directs
        return "CONSENT", 0.85
    consent = (m["may_i"] or m["ok_if"] or m["mind_if"] or m["happy"] or m["permission"]
               or (m["ask_perm"] and not m["info"]))
    strong = (m["want_you"] or m["if_you_could"] or m["mind_ing"] or (m["should"] and not m["real_question"]) or m["recommend"]
              or m["have_you"] or m["cond_imp"] or m["go_ahead"] or m["youre_going"] or m["i_would"] or m["dose"]
              or (m["soft"] and not m["open_question"])
              or (m["polite"] and not (m["how_can"] or m["ability"])))
    weak = ((m["imperative"] or m["dont"] or m["medication"] or m["lets_you"] or m["you_can"] or m["ellipsis"]
             or m["safety_net"]) and not m["ability"])
    if consent:
        return "CONSENT", 0.85
    asks_ok = (m["tail_ok"] or m["tail_ok2"] or (m["ask_ok_end"] and (m["plan"] or m["exam_plan"] or m["fp_plan"]) and not m["ability"])
               or (m["okay_end"] and m["exam_plan"]))
    if asks_ok and not (strong or weak):
        return "CONSENT", 0.7
    if m["info"] or m["how_can"] and not strong:
        return "NEITHER", 0.7
    if m["reported"] and not strong:
        return "NEITHER", 0.7
    if strong or (weak and not (m["aux_question"] or m["open_question"])):
        return "INSTRUCTION", 0.8
    return "NEITHER", 0.7


class RulesBackend:
    name = "rules"
    model = MODEL_ID

    def classify(self, text: str) -> Prediction:
        label, conf = decide(matches(text))
        return Prediction(label, conf, self.name, self.model)


def from_settings(_settings: object) -> RulesBackend:
    return RulesBackend()
