"""The commands: medgest mimic video, medgest camera (registered on a fresh parser)."""

import argparse
import json
import threading
import time

import numpy as np
import pytest

from common import keys, trajfile
from common.cliargs import UsageError
from common.joints import within_limits
from common.messages import CameraFrame
from services.mimic import cli
from tests.conftest import wait_matched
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


def test_register_adds_mimic_and_camera():
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="command")
    cli.register(sub)
    assert {"mimic", "camera"} <= set(sub.choices)
    a = p.parse_args(["camera", "x.mp4", "--fps", "10", "--loop", "--start-at", "5", "--connect", "tcp/1.2.3.4:7447"])
    assert a.loop and a.start_at == 5.0 and a.connect == ["tcp/1.2.3.4:7447"]


def test_bad_inputs_exit_2(tmp_path, capsys):
    junk = tmp_path / "junk.mp4"
    junk.write_bytes(b"not a video at all")
    assert medgest("camera", str(tmp_path / "missing.mp4")) == 2
    assert medgest("camera", str(junk)) == 2
    assert medgest("camera", str(junk), "--fps", "0") == 2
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


@pytest.mark.slow
def test_camera_publishes_paced_frames_on_the_bus(bus_pair, collector):
    from services.mimic.camera import publish
    from services.mimic.frames import open_source

    listener, cam = bus_pair
    listener.subscribe(keys.CAMERA, CameraFrame, collector)
    wait_matched(cam, keys.key("pepper1", keys.CAMERA))
    start = time.time() + 0.2
    with open_source(str(need(DANCE))) as src:
        n = publish(src, cam, threading.Event(), fps=20.0, start_at=start, width=160, duration=0.5)
    assert n == 10
    got = collector.wait_for(10, timeout=10)
    assert len(got) >= 8  # latest-only QoS may drop under load, but not on an idle loopback
    for f in got:
        assert f.image.dtype == np.uint8 and f.image.shape == (160, 160, 3)
        assert f.t == pytest.approx(start + f.seq / 20.0)
    assert time.time() >= start + 0.45  # paced in real time, not dumped at once


def _tiny_clip(path, n=5, fps=50.0, size=(1280, 720)):
    import cv2

    w = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, size)
    for i in range(n):
        w.write(np.full((size[1], size[0], 3), 40 * i, np.uint8))
    w.release()
    return path


def test_camera_loops_with_increasing_times_at_full_size(tmp_path, bus_pair, collector):
    """--loop keeps counting frames (t keeps increasing) until --duration; full-size
    1280x720 frames (2.7 MB each) cross the loopback bus."""
    from services.mimic.camera import publish
    from services.mimic.frames import open_source

    clip = _tiny_clip(tmp_path / "tiny.mp4")
    listener, cam = bus_pair
    listener.subscribe(keys.CAMERA, CameraFrame, collector)
    wait_matched(cam, keys.key("pepper1", keys.CAMERA))
    start = time.time()
    with open_source(str(clip)) as src:
        assert src.fps == pytest.approx(50.0)
        n = publish(src, cam, threading.Event(), loop=True, start_at=start, duration=0.29)
    assert n == 15  # three passes over the 5-frame clip
    got = collector.wait_for(1, timeout=10)
    assert got and got[0].image.shape == (720, 1280, 3)
    ts = [f.t for f in collector.wait_for(n, timeout=5)]
    assert all(b > a for a, b in zip(ts, ts[1:]))
    assert max(f.seq for f in collector.items) <= 14


def test_service_rejects_bad_settings():
    import subprocess
    import sys

    r = subprocess.run(
        [sys.executable, "-m", "services.mimic", "--set", "method=nope"], capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 2 and "method" in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
