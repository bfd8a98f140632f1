"""The privacy check: the whole demo runs in a namespace with nothing but loopback."""

from __future__ import annotations

import json
import shutil
import subprocess

import pytest

from common.paths import shared_data
from tests.deploy.conftest import REPO

VIDEO = shared_data("video", "raise_arm_thumbs_up.mp4")


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="espeak-ng is not installed")
@pytest.mark.skipif(not VIDEO.is_file(), reason=f"{VIDEO} is missing")
def test_the_demo_runs_with_no_network_but_loopback(tmp_path):
    out = tmp_path / "out"
    r = subprocess.run(
        [str(REPO / "deploy" / "privacy-check.sh"), str(out), "--no-render"],
        capture_output=True,
        text=True,
        timeout=400,
    )
    if r.returncode == 3:
        pytest.skip(r.stderr.strip())
    assert r.returncode == 0, (r.stdout[-2000:], r.stderr[-2000:])
    interfaces = [line.split()[0] for line in (out / "interfaces.txt").read_text().splitlines()]
    assert interfaces == ["lo"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["utterances"] > 0 and summary["dropped"] == 0
