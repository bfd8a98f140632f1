"""The paper's few-shot prompt: 11 examples (4 INSTRUCTION, 4 CONSENT, 3 NEITHER) and
the answer format ``Classification: [INSTRUCTION/CONSENT/NEITHER]`` then
``Reasoning: [...]``. The examples are our own sentences (never the transcripts).
``parse`` turns any answer into a label, UNKNOWN when it is off-label."""

from __future__ import annotations

import re

PROMPT_VERSION = "paper-11shot-v1"

SYSTEM = """You label sentences spoken by a clinician during a medical consultation.
Choose exactly one class:
- INSTRUCTION: the clinician directs the patient to perform an action, now or later (a movement or posture during an examination, a breathing or swallowing action, a step of a procedure, or how to take a treatment). Polite or indirect forms count ("I'd like you to...", "Could you...?", "Would you mind...?").
- CONSENT: the clinician asks for, or the speaker gives, permission or agreement before something is done to, with, or about the patient (an examination, a procedure, a treatment, touching, recording, sharing information).
- NEITHER: everything else: questions about symptoms or history, requests for personal details, explanations, the clinician's own plans, checks of understanding, greetings, commands to a device or to another person.

Answer in exactly this format:
Classification: [INSTRUCTION/CONSENT/NEITHER]
Reasoning: [one short sentence]

Examples:"""

#: (sentence, class, reasoning); 6 in the style of consultation speech, 5 made by hand
EXAMPLES = (
    (
        "Okay, so if you could just slide back on the couch for me.",
        "INSTRUCTION",
        "A polite request that the patient moves into position.",
    ),
    ("Squeeze both my hands as hard as you can.", "INSTRUCTION", "The patient is told to perform a movement."),
    (
        "Use the brown inhaler two puffs every morning and rinse your mouth after.",
        "INSTRUCTION",
        "It tells the patient how to take a treatment.",
    ),
    (
        "would you mind turning your head slowly towards the window",
        "INSTRUCTION",
        "A polite directive asking for a movement, not a request for permission.",
    ),
    (
        "Is it alright with you if I feel the glands under your jaw?",
        "CONSENT",
        "The clinician asks permission before touching the patient.",
    ),
    (
        "Would you be happy for me to send a copy of this letter to your practice nurse?",
        "CONSENT",
        "It asks agreement before sharing information about the patient.",
    ),
    (
        "um before we go on, are you okay with me recording today's appointment",
        "CONSENT",
        "It asks permission to record the consultation.",
    ),
    (
        "I'd like to examine your tummy now, if that's alright.",
        "CONSENT",
        "The clinician seeks permission for an examination.",
    ),
    (
        "Does the ache get worse when you lift your arm above your shoulder?",
        "NEITHER",
        "A question about symptoms; it mentions a movement but asks the patient to do nothing.",
    ),
    (
        "Could you give me your date of birth and your home postcode?",
        "NEITHER",
        "A request for personal details, not an action or a permission.",
    ),
    (
        "Next I'll listen to your heart, then your back.",
        "NEITHER",
        "The clinician states what they will do; no permission is asked.",
    ),
)
assert [c for _, c, _ in EXAMPLES].count("INSTRUCTION") == 4
assert [c for _, c, _ in EXAMPLES].count("CONSENT") == 4
assert [c for _, c, _ in EXAMPLES].count("NEITHER") == 3


def system_prompt() -> str:
    lines = [SYSTEM]
    for i, (text, cls, why) in enumerate(EXAMPLES, start=1):
        lines.append(f'\nExample {i}:\nSentence: "{text}"\nClassification: {cls}\nReasoning: {why}')
    return "\n".join(lines)


def user_prompt(text: str) -> str:
    return f'Sentence: "{text}"'


_THINK = re.compile(r"<think>.*?</think>", re.S | re.I)
_CLASS = re.compile(r"classification\s*[:\-]\s*[\*\[\(\"'`\s]*([A-Za-z_]+)(\s*[/|])?", re.I)
_LABELS = ("INSTRUCTION", "CONSENT", "NEITHER")


def parse(answer: str) -> str:
    """The class of a model answer: the word after ``Classification:`` (brackets,
    markdown and quotes tolerated, a <think> block ignored); UNKNOWN otherwise."""
    text = _THINK.sub("", answer or "")
    text = re.sub(r"<think>.*", "", text, flags=re.S | re.I)  # an unterminated think block
    m = _CLASS.search(text)
    if not m:
        return "UNKNOWN"
    if m.group(2):  # the template echoed back: "[INSTRUCTION/CONSENT/NEITHER]"
        return "UNKNOWN"
    word = m.group(1).upper()
    return word if word in _LABELS else "UNKNOWN"
