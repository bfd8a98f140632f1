from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from common.paths import shared_data

DATA = shared_data()
RAISE = DATA / "video" / "raise_arm_thumbs_up.mp4"
DANCE = DATA / "video" / "dancing_man.mp4"
SITTING = DATA / "images" / "sitting_woman.jpg"


def need(path: Path) -> Path:
    if not path.exists():
        pytest.skip(f"shared data {path} not on this machine")
    return path


@pytest.fixture(scope="session")
def raise_frames() -> list[np.ndarray]:
    """The first 110 frames of the raise-arm clip at 640 px wide (RGB)."""
    from services.mimic.frames import open_source

    with open_source(str(need(RAISE))) as src:
        out = []
        for rgb in src.frames(width=640):
            out.append(rgb)
            if len(out) == 110:
                break
    return out


@pytest.fixture(scope="session")
def estimator_factory():
    from services.mimic.pose import PoseEstimator

    made = []

    def make() -> PoseEstimator:
        est = PoseEstimator(max_width=640)
        made.append(est)
        return est

    yield make
    for est in made:
        est.close()
