"""The embedded generator's gesture library, authored in Pepper's joint space.

Each shape is given for the RIGHT arm as (ShoulderPitch, ShoulderRoll, ElbowYaw,
ElbowRoll): a ``home`` pose the stroke is prepared from and an ``apex`` the stroke
ends on (where the hand stops, on the stressed syllable); the left arm is the
mirror image (roll and yaw negated). Authored here, not derived from any dataset,
so the library ships with the product. Angles in radians; common.joints signs:
ShoulderPitch 0 forward / +pi/2 down, right ShoulderRoll negative outward, right
ElbowRoll positive bent, right ElbowYaw +pi/2 neutral.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from common.joints import INDEX, REST_POSE

ARM_JOINTS = ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll")
MIRROR = np.array([1.0, -1.0, -1.0, -1.0])  #: right-arm angles -> left-arm angles


@dataclass(frozen=True)
class Shape:
    name: str
    home: tuple[float, float, float, float]
    apex: tuple[float, float, float, float]
    hands: str  #: "one" (dominant or other hand) or "both"
    head_pitch: float = 0.05  #: added at the apex (+: a small nod down)
    loop: tuple[float, float, float, float] = (0.0, -0.6, 0.6, 0.0)  #: direction the hand drifts through home


SHAPES: dict[str, Shape] = {
    # a small downward baton in front of the body
    "beat": Shape("beat", home=(0.80, -0.20, 1.30, 1.05), apex=(1.05, -0.16, 1.20, 0.70), hands="one"),
    # both hands spread, forearms turned palm-up
    "open_palms": Shape(
        "open_palms", home=(0.95, -0.28, 1.35, 0.90), apex=(0.72, -0.62, 1.80, 0.50), hands="both", head_pitch=-0.03
    ),
    # point forward at the listener
    "deictic": Shape(
        "deictic",
        home=(0.80, -0.22, 1.25, 0.75),
        apex=(0.30, -0.12, 1.05, 0.12),
        hands="one",
        head_pitch=0.02,
        loop=(0.0, -0.4, 0.3, 0.0),
    ),
    # elbows out, forearms rolled outward, head tilted up a little
    "shrug": Shape(
        "shrug",
        home=(1.25, -0.20, 1.50, 0.70),
        apex=(1.10, -0.50, 2.00, 1.05),
        hands="both",
        head_pitch=-0.07,
        loop=(0.0, -0.3, 0.3, 0.0),
    ),
    # a calm hold near the rest pose (used when the voice is soft)
    "rest": Shape(
        "rest",
        home=(1.35, -0.15, 1.25, 0.50),
        apex=(1.40, -0.13, 1.22, 0.42),
        hands="both",
        head_pitch=0.0,
        loop=(0.0, -0.1, 0.1, 0.0),
    ),
}

#: words that call for a shape other than the beat (lower case)
CUES: dict[str, frozenset[str]] = {
    "deictic": frozenset({"you", "your", "yours", "yourself", "this", "that", "these", "those", "here", "there"}),
    "shrug": frozenset(
        {"maybe", "perhaps", "might", "possibly", "probably", "unsure", "whatever", "sometimes", "guess", "depends"}
    ),
    "open_palms": frozenset(
        {
            "all",
            "every",
            "everything",
            "everyone",
            "anything",
            "any",
            "whole",
            "many",
            "welcome",
            "together",
            "always",
            "both",
            "lot",
            "nothing",
            "never",
            "no",
            "none",
        }
    ),
}


def arm_columns(side: str) -> list[int]:
    return [INDEX[f"{side}{j}"] for j in ARM_JOINTS]


def pose_with(arms: dict[str, np.ndarray], base: np.ndarray = REST_POSE) -> np.ndarray:
    """A 12-joint pose: ``base`` with the given right-arm-convention angles per side."""
    out = np.array(base, dtype=float, copy=True)
    for side, right_angles in arms.items():
        out[arm_columns(side)] = right_angles * (MIRROR if side == "L" else 1.0)
    return out


def cue_for(word: str) -> str | None:
    w = word.lower().strip("'")
    for shape, words in CUES.items():
        if w in words:
            return shape
    return None
