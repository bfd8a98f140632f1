import json

import numpy as np
import pytest

import apps.cli
from common.joints import JOINT_NAMES, REST_POSE
from common.trajfile import load, save
from tests.motion.helpers import gesture


@pytest.fixture
def medgest(monkeypatch):
    # only this service's commands: the others may not be importable in isolation
    monkeypatch.setattr(apps.cli, "COMMAND_MODULES", ("services.motion.cli",))
    return apps.cli.main


def test_check_reports_and_writes_a_safe_trajectory(medgest, tmp_path, capsys):
    t, a = gesture(1.0, 26, amp=0.8)
    a = a.copy()
    a[5, 2] = -9.0
    src = tmp_path / "t.json"
    d = {"joint_names": list(JOINT_NAMES), "times": (t / 10).tolist(), "angles": a.tolist()}
    d["angles"][7][4] = float("nan")
    d["times"][9] = d["times"][8]
    src.write_text(json.dumps(d))
    out, rep = tmp_path / "safe.json", tmp_path / "rep.json"
    assert medgest(["motion", "check", str(src), "--out", str(out), "--json", str(rep), "--from-rest"]) == 0
    r = json.loads(rep.read_text())
    assert r["input_violations"]["position"] >= 1 and r["input_violations"]["velocity"] >= 1
    assert r["input_violations"]["nonfinite"] == 1
    assert sum(r["output_violations"].values()) == 0
    assert r["repairs"]["nonfinite_repaired"] == 1 and r["repairs"]["times_repaired"] >= 1
    assert r["played_duration_s"] > r["input_duration_s"]
    safe = load(out)  # strict: a valid trajectory file
    assert np.allclose(safe.angles[0], REST_POSE)
    assert "output violations 0" in capsys.readouterr().out


def test_a_bare_json_flag_prints_the_report_as_json_and_nothing_else(medgest, tmp_path, capsys):
    t, a = gesture(1.0, 26, amp=0.3)
    src, out = tmp_path / "t.json", tmp_path / "safe.json"
    save(src, t, a)
    capsys.readouterr()
    assert medgest(["motion", "check", str(src), "--out", str(out), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)  # only the JSON: it parses whole
    assert printed["output_violations"] and sum(printed["output_violations"].values()) == 0
    assert out.exists()


def test_check_leaves_a_slow_trajectory_alone(medgest, tmp_path):
    t, a = gesture(3.0, 76, amp=0.4)
    src, out = tmp_path / "t.json", tmp_path / "s.json"
    save(src, t, a)
    assert medgest(["motion", "check", str(src), "--out", str(out)]) == 0
    s = load(out)
    np.testing.assert_allclose(s.times, t, atol=1e-6)
    np.testing.assert_allclose(s.angles, a, atol=1e-6)


@pytest.mark.parametrize(
    "text,needle",
    [
        ("{nope", "not JSON"),
        ('{"joint_names": ["A"], "times": [0], "angles": [[0]]}', "joint_names"),
        ('{"joint_names": %s, "times": [0, 1], "angles": [[0,0,0,0,0,0,0,0,0,0,0,0]]}', "times but"),
        ('{"joint_names": %s, "times": [0], "angles": [[0, 0]]}', "row 0"),
        ('{"joint_names": %s, "times": [0], "angles": [["x",0,0,0,0,0,0,0,0,0,0,0]]}', "non-numeric"),
    ],
)
def test_check_malformed_input_is_one_line_exit_2(medgest, tmp_path, capsys, text, needle):
    from common.joints import JOINT_NAMES

    src = tmp_path / "bad.json"
    src.write_text(text.replace("%s", json.dumps(list(JOINT_NAMES))))
    assert medgest(["motion", "check", str(src), "--out", str(tmp_path / "o.json")]) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and "\n" not in err and "Traceback" not in err
    assert medgest(["motion", "check", str(tmp_path / "missing.json"), "--out", "x.json"]) == 2


def test_render_films_the_robot(medgest, tmp_path):
    import imageio.v2 as imageio

    t, a = gesture(0.8, 21, amp=0.8)
    src, video = tmp_path / "t.json", tmp_path / "v.mp4"
    save(src, t, a)
    assert medgest(["motion", "render", str(src), "--out", str(video), "--width", "160", "--height", "120"]) == 0
    reader = imageio.get_reader(str(video), format="FFMPEG")
    frames = []
    for f in reader:  # list(reader) asks ffmpeg for a length it may not know
        frames.append(f)
    reader.close()
    assert len(frames) == 21 and frames[0].shape == (120, 160, 3)
    diff = np.abs(frames[0].astype(int) - frames[len(frames) // 2].astype(int)).sum(axis=2)
    assert (diff > 60).sum() > 30  # the arms moved on screen
    assert medgest(["motion", "render", str(tmp_path / "none.json"), "--out", str(video)]) == 2


def test_timeline_places_sent_trajectories_by_their_start():
    from common.messages import Trajectory
    from services.motion.render import timeline

    t, a = gesture(1.0, 26)
    m1 = Trajectory(robot="pepper1", utterance_id="a", source="mimic", times=t, angles=a, info={"t_start": 100.0})
    m2 = Trajectory(robot="pepper1", utterance_id="b", source="sgen", times=t, angles=a, info={"t_start": 103.0})
    times, angles = timeline([m2, m1])
    assert times[0] == 0.0 and abs(times[-1] - 4.0) < 1e-9 and np.all(np.diff(times) > 0)
    assert angles.shape == (52, 12)


def test_estop_command_reaches_the_arbiter(medgest, endpoint, capsys):
    from common import keys
    from common.bus import Bus, TransportConfig
    from common.messages import MotionCommand
    from tests.conftest import Collector

    got = Collector()
    with Bus(TransportConfig(listen=[endpoint]), "motion") as arbiter:
        arbiter.subscribe(keys.MOTION_COMMAND, MotionCommand, got)
        assert medgest(["motion", "estop", "--connect", endpoint, "--reason", "test"]) == 0
        (cmd,) = got.wait_for(1, 10)
    assert cmd.command == "estop" and cmd.reason == "test"
    assert "sent estop" in capsys.readouterr().out


def _host_file(tmp_path, **transport) -> str:
    lines = ["[transport]"] + [f"{k} = {json.dumps(v)}" for k, v in transport.items()]
    lines += ["[motion]", 'backend = "naoqi"']  # the host's other tables are not the command's
    path = tmp_path / "robot.toml"
    path.write_text("\n".join(lines) + "\n")
    return str(path)


@pytest.mark.parametrize("argv", [["activate"], ["command", "deactivate"]])
def test_commands_join_the_bus_from_the_host_file_and_flags_override_it(medgest, endpoint, tmp_path, capsys, argv):
    from common import keys
    from common.bus import Bus, TransportConfig
    from common.messages import MotionCommand
    from tests.conftest import Collector

    host = _host_file(tmp_path, mode="peer", connect=[endpoint], robot="pepper7")
    got, other = Collector(), Collector()
    with Bus(TransportConfig(listen=[endpoint], robot="pepper7"), "motion") as arbiter:
        arbiter.subscribe(keys.MOTION_COMMAND, MotionCommand, got)
        arbiter.subscribe(keys.MOTION_COMMAND, MotionCommand, other, robot="pepper8")
        assert medgest(["motion", *argv, "--settings", host]) == 0  # [transport]: endpoint and robot
        (cmd,) = got.wait_for(1, 10)
        assert cmd.robot == "pepper7" and cmd.command == argv[-1]
        assert "sent" in capsys.readouterr().out
        assert medgest(["motion", *argv, "--settings", host, "--robot", "pepper8"]) == 0  # a flag wins
        (cmd,) = other.wait_for(1, 10)
        assert cmd.robot == "pepper8" and len(got.items) == 1


@pytest.mark.parametrize(
    "text,needle",
    [
        (None, "does not exist"),
        ("[transport\n", "not valid TOML"),
        ('[transport]\nmode = "sideways"\n', "mode"),
        ('[transport]\nrobot = "*"\n', "one robot"),
    ],
)
def test_command_with_a_bad_host_file_is_one_line_exit_2(medgest, tmp_path, capsys, text, needle):
    path = tmp_path / "host.toml"
    if text is not None:
        path.write_text(text)
    assert medgest(["motion", "estop", "--settings", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("medgest motion: ") and needle in err and "\n" not in err and "Traceback" not in err
