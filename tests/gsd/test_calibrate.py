"""Temperature scaling, the gesture threshold and the decision rule, on numbers whose
answer is known."""

from __future__ import annotations

import numpy as np
import pytest

from services.gsd.calibrate import choose_threshold, coverage_curve, decide, fit_temperature, softmax


def sample(n: int, temperature: float, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Logits, and labels drawn from softmax(logits / temperature): a model that is
    ``temperature`` times over-confident."""
    rng = np.random.default_rng(seed)
    logits = rng.normal(0, 3, (n, 3))
    p = softmax(logits, temperature)
    y = np.array([rng.choice(3, p=row) for row in p])
    return logits, y


@pytest.mark.parametrize("true_t", [0.5, 1.0, 2.5])
def test_temperature_recovers_how_over_confident_the_logits_are(true_t):
    logits, y = sample(4000, true_t)
    assert fit_temperature(logits, y) == pytest.approx(true_t, rel=0.15)


def test_decision_mimics_when_consent_and_instruction_together_pass_the_threshold():
    p = np.array([[0.30, 0.25, 0.45], [0.10, 0.10, 0.80], [0.05, 0.60, 0.35]])
    k, conf = decide(p, 0.5)
    assert k.tolist() == [0, 2, 1]  # 0.55 of gesture: the likelier of the two; 0.2: NEITHER
    assert conf.tolist() == [0.30, 0.80, 0.60]
    assert decide(p, 0.6)[0].tolist() == [2, 2, 1]


def test_threshold_is_chosen_for_the_gesture_decision():
    # positives (class 1) sit at P(gesture) 0.3-0.4, negatives below 0.2: only a low threshold finds them
    p = np.array([[0.0, g, 1 - g] for g in [0.30, 0.35, 0.40, 0.10, 0.15, 0.05, 0.12]])
    y = np.array([1, 1, 1, 2, 2, 2, 2])
    th = choose_threshold(p, y)
    assert 0.15 < th <= 0.30
    assert decide(p, th)[0].tolist() == [1, 1, 1, 2, 2, 2, 2]


def test_coverage_falls_and_accuracy_rises_as_the_floor_rises():
    logits, y = sample(2000, 1.0, seed=1)
    curve = coverage_curve(softmax(logits), y, 0.5)
    cov = [c["coverage"] for c in curve]
    assert cov[0] == 1.0 and all(a >= b for a, b in zip(cov, cov[1:]))
    assert curve[12]["accuracy"] > curve[0]["accuracy"] + 0.05
