"""The commands: medgest mimic video (registered on a fresh parser)."""

import argparse
import json

import pytest

from common import trajfile
from common.cliargs import UsageError
from common.joints import within_limits
from services.mimic import cli
from tests.mimic.conftest import DANCE, RAISE, need


def medgest(*argv: str) -> int:
    p = argparse.ArgumentParser(prog="medgest")
    sub = p.add_subparsers(dest="command")
    cli.register(sub)
    args = p.parse_args(list(argv))
    try:
        return int(args.func(args) or 0)
    except UsageError:
        return 2


def test_register_adds_mimic():
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="command")
    cli.register(sub)
    assert "mimic" in sub.choices


def test_bad_inputs_exit_2(tmp_path, capsys):
    junk = tmp_path / "junk.mp4"
    junk.write_bytes(b"not a video at all")
    assert medgest("mimic", "video", str(junk), "--out", str(tmp_path / "t.json")) == 2
    assert medgest("mimic", "video", str(junk), "--out", str(tmp_path / "no" / "t.json")) == 2
    assert medgest("mimic", "video", str(junk), "--out", str(tmp_path / "t.json"), "--every", "0") == 2


@pytest.mark.slow
def test_mimic_video_writes_trajectory_report_plot_picture(tmp_path, capsys):
    clip = need(DANCE)
    out, rep, png, pic = (tmp_path / n for n in ("t.json", "r.json", "a.png", "s.png"))
    rc = medgest(
        "mimic",
        "video",
        str(clip),
        "--out",
        str(out),
        "--json",
        str(rep),
        "--plot",
        str(png),
        "--picture",
        str(pic),
        "--every",
        "6",
        "--max-frames",
        "30",
    )
    assert rc == 0
    t = trajfile.load(out)
    assert t.times[0] == 0 and t.times[-1] == pytest.approx(29 / 20.0)  # 20 fps clip: duration kept
    assert len(t.times) == len(range(0, 30, 6)) + 1 and within_limits(t.angles)
    r = json.loads(rep.read_text())
    assert r["frames"] == 30 and 0 < r["frames_with_person"] <= 30 and r["fps"] > 0
    f = r["fidelity_deg"]
    assert (
        f["mean"] is not None
        and f["p90"] >= f["mean"] * 0.5
        and set(f["per_limb"]) <= {"L_upper", "L_fore", "R_upper", "R_fore"}
    )
    assert f["best_reachable"]["mean"] <= f["mean"] + 1e-6
    assert png.read_bytes()[:4] == b"\x89PNG" and pic.read_bytes()[:4] == b"\x89PNG"
    assert "frames" in capsys.readouterr().out


@pytest.mark.slow
def test_world3d_beats_reference2d_on_the_same_frames(tmp_path):
    clip = need(RAISE)
    res = {}
    for m in ("world-3d", "reference-2d"):
        rep = tmp_path / f"{m}.json"
        assert (
            medgest(
                "mimic",
                "video",
                str(clip),
                "--out",
                str(tmp_path / f"{m}.t.json"),
                "--method",
                m,
                "--json",
                str(rep),
                "--max-frames",
                "100",
                "--no-best",
            )
            == 0
        )
        res[m] = json.loads(rep.read_text())["fidelity_deg"]
    assert res["world-3d"]["samples"] == res["reference-2d"]["samples"] > 0
    assert res["world-3d"]["mean"] + 5 < res["reference-2d"]["mean"]


def test_service_rejects_bad_settings():
    import subprocess
    import sys

    r = subprocess.run(
        [sys.executable, "-m", "services.mimic", "--set", "method=nope"], capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 2 and "method" in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
